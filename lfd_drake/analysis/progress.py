"""Where a long analysis is, told as it goes."""

from __future__ import annotations


class Progress:
    """Where a check is, told as it goes (``lfd-drake check`` prints it, with the time since
    the command started): each loop linearised and each controller's storage runs. Silent
    until :meth:`to` gives it somewhere to tell."""

    tell = None

    @classmethod
    def to(cls, tell) -> None:
        cls.tell = tell

    @classmethod
    def say(cls, message: str) -> None:
        if cls.tell is not None:
            cls.tell(message)
