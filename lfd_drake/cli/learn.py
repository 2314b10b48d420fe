"""``lfd-drake learn``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

LEARN_HELP = """\
Learn a model from demonstration logs and save it as one .npz file.

  lfd-drake learn gmr LOGS... -o model.npz        time-indexed: GMM (K by BIC) and GMR
  lfd-drake learn potential LOGS... -o field.npz  position-indexed: potential + velocity field

LOGS are CSV or NPZ files, folders of them, or lasa:<Shape> for a LASA handwriting shape.
Columns: t (s), x1 x2 [x3] (m), optional v1 v2 [v3] (m/s; derived from x and t when
absent), f1 f2 [f3] (N, the demonstrator's force; needed by `potential`), optional trial
(several trials in one file); time, x, y, z, vx …, fx … are read as t, x1 … . A CSV's
first line names the columns, with units in brackets when not SI, e.g.
  t [ms];x [mm];y [mm];f1;f2
  0;-160,0;-60,0;0;0
(a units row under the header, decimal commas in ';' files and empty trailing columns are
fine), or give the units with --units t=ms,x=mm. Values are converted to SI; a log whose
positions span over 2 m, speeds exceed 5 m/s or trials last over 10 min is refused with the
unit it is likely in. Each trial's time is taken from its first sample; a gmr model covers
the longest trial (shorter ones held at their end). The model file records the format
version, the parameters, the sources and the task (start, goal, time range, units); it is
written to a temporary file and renamed, so a failed run leaves nothing behind. Use it with
`lfd-drake run CONFIG --model FILE`: the experiment's set-up is placed on the model's task.
"""


def main(args) -> int:
    from lfd_drake.io import read_demonstrations, save_model
    from lfd_drake.io.model_file import check_model_path
    from lfd_drake.io.units import SI, parse_units_option
    from lfd_drake.learning.learned_models import (
        TimedDemonstration,
        learn_field_model,
        learn_gmr_model,
    )

    check_model_path(args.out)  # before the learning, which can take a while
    _check_learn_options(args)
    units = parse_units_option(args.units)
    logs = read_demonstrations(args.logs, units)
    sources = [str(source) for source in args.logs]
    given = {column: unit for log in logs for column, unit in log.units.items()}
    stated = {"given": given, "stored": SI}
    print(f"read {len(logs)} demonstration(s), {logs[0].dimension}-D", file=sys.stderr)
    if args.model == "gmr":
        from tqdm import tqdm

        ks = range(args.min_components, args.max_components + 1)
        with tqdm(total=len(ks), desc="EM per K", unit="K", file=sys.stderr) as bar:
            model = learn_gmr_model(
                [(log.times, log.positions) for log in logs],
                ks,
                args.sample_period,
                args.covariance,
                args.seed,
                sources,
                progress=lambda k: bar.update(),
                units=stated,
            )
        durations = model.parameters["durations_s"]
        held = (
            f" (shorter trials, from {min(durations):.2f} s, held at their end)"
            if max(durations) - min(durations) > args.sample_period
            else ""
        )
        detail = (
            f"K = {model.gmm.n_components} by BIC, time range 0–{model.time_range[1]:.2f} s over "
            f"all {len(durations)} trials{held}"
        )
    else:
        from lfd_drake.learning.potential_field import PotentialFieldParameters

        missing = [log.name for log in logs if log.forces is None]
        if missing:
            raise ValueError(
                f"{missing[0]}: no force columns (f1, f2, …); a potential field is learned "
                "from the demonstrator's force"
            )
        model = learn_field_model(
            [TimedDemonstration(log.times - log.times[0], log.demonstration()) for log in logs],
            PotentialFieldParameters(
                min_stiffness=args.min_stiffness,
                max_stiffness=args.max_stiffness,
                sigma=args.sigma,
                samples=args.samples,
            ),
            args.lim,
            sources,
            units=stated,
        )
        detail = (
            f"M = {len(model.potential.samples)} samples, residual force at the target "
            f"{model.potential.residual_force:.3g} N"
        )
    save_model(model, args.out)
    print(f"{args.model} model: {detail}; written to {args.out}")
    return 0


LEARN_OPTIONS = {  # option: the experiment file's key it stands for, bounded there
    "min_components": "learning.k_min",
    "max_components": "learning.k_max",
    "sample_period": "learning.sample_period",
    "min_stiffness": "learning.min_stiffness",
    "max_stiffness": "learning.max_stiffness",
    "sigma": "learning.sigma",
    "lim": "learning.lim",
    "samples": "learning.samples",
}


def _check_learn_options(args) -> None:
    """Every numeric option finite and within its range; the pairs in order."""
    import math

    from lfd_drake.experiments.bounds import rule

    for name, key in LEARN_OPTIONS.items():
        value = getattr(args, name, None)
        bound = rule(key)
        if value is not None and not (math.isfinite(value) and bound.holds(value)):
            raise ValueError(
                f"--{name.replace('_', '-')}: {value:g} is outside the allowed range {bound} "
                f"(as {key} in an experiment file)"
            )
    for low, high in (("min_components", "max_components"), ("min_stiffness", "max_stiffness")):
        if hasattr(args, low) and getattr(args, low) > getattr(args, high):
            raise ValueError(
                f"--{low.replace('_', '-')} ({getattr(args, low):g}) is above "
                f"--{high.replace('_', '-')} ({getattr(args, high):g})"
            )


def _add_learn_parser(commands) -> None:
    learn = commands.add_parser(
        "learn",
        help="learn a GMR or potential-field model from demonstration logs",
        description=LEARN_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    kinds = learn.add_subparsers(dest="model", required=True, metavar="MODEL")
    for name, summary in (
        ("gmr", "time-indexed: GMM with K by BIC, then GMR (thesis ch. 4)"),
        ("potential", "position-indexed: potential field and velocity field (thesis ch. 5)"),
    ):
        kind = kinds.add_parser(
            name,
            help=summary,
            description=summary + "\n\n" + LEARN_HELP,
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        kind.add_argument("logs", nargs="+", metavar="LOGS", help="files, folders or lasa:<Shape>")
        kind.add_argument(
            "-o", "--out", type=Path, required=True, metavar="FILE.npz", help="model file to write"
        )
        kind.add_argument(
            "--units",
            default=None,
            metavar="Q=UNIT,…",
            help="units of columns whose header declares none, e.g. t=ms,x=mm (t: s ms min; "
            "x: m cm mm; v: m/s cm/s mm/s; f: N mN); default SI",
        )
        if name == "gmr":
            kind.add_argument("--min-components", type=int, default=1, help="smallest K (1)")
            kind.add_argument("--max-components", type=int, default=12, help="largest K (12)")
            kind.add_argument(
                "--sample-period", type=float, default=0.01, help="s between EM samples (0.01)"
            )
            kind.add_argument(
                "--covariance",
                choices=["exact", "thesis"],
                default="exact",
                help="GMR covariance: exact, or the thesis's (3.16)",
            )
            kind.add_argument("--seed", type=int, default=0, help="EM initialisation seed (0)")
        else:
            for flag, default, text in (
                ("--min-stiffness", 200.0, "K_min of (5.13), N/m"),
                ("--max-stiffness", 600.0, "K_max of (5.13), N/m"),
                ("--sigma", 0.02, "kernel width σ of (5.10), m"),
                ("--lim", 0.03, "Lim of the velocity field's transition (5.19), m"),
            ):
                kind.add_argument(flag, type=float, default=default, help=f"{text} ({default:g})")
            kind.add_argument(
                "--samples", type=int, default=100, help="M, arc-length samples per trial (100)"
            )


def add_parser(commands) -> None:
    _add_learn_parser(commands)
