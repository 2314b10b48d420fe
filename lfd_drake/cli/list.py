"""``lfd-drake list``."""

from __future__ import annotations


def main(args) -> int:
    from lfd_drake.station.resources import DIAGRAMS, shipped_experiments

    for name in shipped_experiments():
        print(f"{name:<20} {DIAGRAMS / name}.yaml")
    return 0


def add_parser(commands) -> None:
    commands.add_parser(
        "list",
        help="list the shipped experiments and where their files are",
        description="Print each shipped experiment's name (usable as CONFIG from any folder) "
        "and its file; copy a file to change its parameters.",
    )
