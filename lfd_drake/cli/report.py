"""``lfd-drake report``."""

from __future__ import annotations

import argparse
from pathlib import Path

REPORT_HELP = """\
Write DIR/index.html for a run folder written by `lfd-drake run --out DIR`: the outcome and
criteria, a table of every trial's metrics, every figure of the run (embedded) and its Meshcat
replays (linked; the first shown in the page; record them with `run --meshcat`). For a folder
of run folders (such as results/ after `make demo`), each run gets its report and DIR gets
an index linking them. Everything works offline in a browser.
"""


def main(args) -> int:
    from lfd_drake.reporting.report import write_report

    print(f"report: {write_report(args.folder)}")
    return 0


def add_parser(commands) -> None:
    parser = commands.add_parser(
        "report",
        help="write index.html with the figures and replays of a run folder",
        description=REPORT_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("folder", type=Path, metavar="DIR", help="a run's --out folder")
