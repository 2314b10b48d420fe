"""``lfd-drake inspect``."""

from __future__ import annotations

import argparse
from pathlib import Path

INSPECT_HELP = """\
Print what a model file from `lfd-drake learn` holds: its kind and format version, the
sources and parameters it was learned from, and its main numbers (GMR: K and the BIC of
every K tried, the time range; field: M, σ, K_min/K_max, the residual force at the target).
With --plot FILE.png, also draw it on the x1-x2 plane (the GMR mean with its 3σ tube over
the samples, or the potential and velocity fields over the demonstrated path).
"""


def main(args) -> int:
    from lfd_drake.io import load_model
    from lfd_drake.reporting.model_summary import describe, plot_model

    model = load_model(args.model)
    print(describe(model))
    if args.plot is not None:
        print(f"picture: {plot_model(model, args.plot)}")
    return 0


def add_parser(commands) -> None:
    parser = commands.add_parser(
        "inspect",
        help="print (and plot) what a learned model file holds",
        description=INSPECT_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("model", type=Path, metavar="FILE.npz", help="a model file")
    parser.add_argument("--plot", type=Path, default=None, metavar="FILE.png")
