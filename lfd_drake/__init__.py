"""lfd_drake: learning from demonstration for assist-as-needed therapy, in Drake."""

__version__ = "0.1.0"
