"""lfd_drake: learning from demonstration for assist-as-needed therapy, in Drake.

Equation numbers in docstrings are the thesis's; ``docs §N`` cites section N of
``docs/mathematics.md``, the formulas as implemented, with the thesis's errata.
"""

__version__ = "0.1.0"
