"""``lfd-drake sweep``."""

from __future__ import annotations

import argparse
from pathlib import Path

from lfd_drake.cli.common import CONFIG_HELP

SWEEP_HELP = """\
Run every combination of --grid values × --seeds of an experiment, each as a task on Dask
distributed (a LocalCluster of --workers processes on localhost, or the cluster at
--scheduler). Keys are dotted paths into the YAML file, list items by index, for example
  --grid tnvic.max_stiffness=900,1800 --grid trials.0.tangential_damping=0,20,40
Each task's seed is derived from --seed, the combination and the seed index, so the results
do not depend on scheduling or the number of workers. A failed task is a row with its error.
Written into --out: sweep.csv (one row per task: parameters, seed, passed, error, the
criteria and every trial's metrics), criteria.csv (in how many tasks each criterion and
observation held) and sweep.png (pass rate per combination). Each finished task is also kept,
as it finishes, in .<DIR>.sweep-journal.jsonl beside --out: the same sweep run again after a
stop runs only the tasks it lacks (the journal is removed once the results are written); a
journal of another sweep, or of other code, is never overwritten: remove it to start anew.
"""


def main(args) -> int:
    from lfd_drake.analysis.sweep import criterion_rates, parse_grid, sweep

    rows = sweep(
        args.config,
        parse_grid(args.grid),
        args.seeds,
        args.workers,
        args.out,
        sweep_seed=args.seed,
        scheduler=args.scheduler,
    )
    failed = sum(1 for row in rows if row["error"])
    passed = sum(1 for row in rows if row["passed"])
    for name, (held, total) in criterion_rates(rows).items():
        print(f"{name}: held in {held} of {total}")
    print(
        f"{len(rows)} tasks: {passed} passed, {failed} failed; results in {args.out / 'sweep.csv'}"
    )
    return 0 if failed == 0 else 1


def add_parser(commands) -> None:
    parser = commands.add_parser(
        "sweep",
        help="run a parameter grid × seeds of an experiment on Dask",
        description=SWEEP_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("config", type=Path, metavar="CONFIG", help=CONFIG_HELP)
    parser.add_argument(
        "--grid",
        action="append",
        default=[],
        metavar="KEY=V1,V2",
        help="a dotted key of the YAML file and its values (repeatable)",
    )
    parser.add_argument("--seeds", type=int, default=1, help="seeds per combination (default 1)")
    parser.add_argument("--seed", type=int, default=0, help="the sweep's seed (default 0)")
    parser.add_argument("--workers", type=int, default=2, help="local worker processes")
    parser.add_argument(
        "--scheduler", default=None, metavar="ADDRESS", help="an existing Dask scheduler"
    )
    parser.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder")
