"""``lfd-drake bench``."""

from __future__ import annotations

import argparse
import sys

BENCH_HELP = """\
Measure the figures the project targets and print a table (or, with --json, one JSON object:
for every figure its value, unit, target and met). Times are medians over --repeats, and
every comparison is measured side by side in this process: closed-loop simulation cost
against the bare plant (the same MultibodyPlant with a constant zero input, same simulator
settings) and the least one Python output port adds to a step, the controller tick (the
assistance systems alone at 1 kHz, driven by a recorded trial: median, 99th and 99.9th
percentile and maximum, in µs, with the garbage collector enabled), GMR queries against the gmr
package, field queries, learning time (BIC on a LASA shape, potential fields for
M = 100 … 2000), peak RSS and RSS growth over 100 Diagram rebuilds. The loops are those the
experiments offer (the gap trial of ch4_tnvic_gaps, the reach of ch5_exp1_reaching, the
assisted trial of ch5_exp3_tens for memory); with --experiment, those of the files given
(an experiment of your own offers its loops through its protocol's bench_loops). Takes a few
minutes; run it on a quiet machine. Exit code 0 when every target is met, 1 otherwise.
"""


def main(args) -> int:
    import json

    from lfd_drake.analysis import bench
    from lfd_drake.station.resources import experiment_file

    if args.repeats < 1:
        raise ValueError("--repeats must be ≥ 1")
    figures = bench.run(
        args.repeats,
        args.only,
        lambda group: print(f"bench: {group}", file=sys.stderr, flush=True),
        [experiment_file(name) for name in args.experiment] if args.experiment else None,
    )
    print(json.dumps(bench.as_json(figures), indent=2) if args.json else bench.table(figures))
    return 0 if all(f.met for f in figures) else 1


def add_parser(commands) -> None:
    parser = commands.add_parser(
        "bench",
        help="measure speed and memory against the project's targets",
        description=BENCH_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object instead")
    parser.add_argument("--repeats", type=int, default=5, help="repeats per timing (median)")
    parser.add_argument(
        "--only",
        nargs="+",
        choices=["closed_loop", "tick", "gmr", "fields", "learning", "memory"],
        help="run only these groups",
    )
    parser.add_argument(
        "--experiment",
        action="append",
        metavar="CONFIG",
        help="time the loops of this experiment file or shipped name (repeatable; default: "
        "every shipped file)",
    )
