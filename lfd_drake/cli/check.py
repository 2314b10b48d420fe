"""``lfd-drake check``."""

from __future__ import annotations

import argparse
from pathlib import Path

from lfd_drake.cli.common import CONFIG_HELP

CHECK_HELP = """\
Linearise every closed loop of an experiment and say whether each is stable, before anyone
runs it on a robot. Each phase (chapter 3: teleoperation with the child alone, the
therapist's demonstration, every Table 3.1 assisted set; chapter 4: demonstration, TNVIC
assisted and worst case; chapter 5: demonstration and every assisted trial) is simulated as
the experiment runs it, and at operating points along the trial (its start, 10, 50, 90 %) the
Jacobian of one discrete step of the whole Diagram (plant, controllers, humans, and the
continuous PID integrals and tank under the experiment's integrator) is taken by Drake's
AutoDiffXd (every shipped system converts; a Diagram with one that does not is
differentiated by central finite differences instead). Printed per loop: the largest
spectral radius ρ over the points, its margin 1 − ρ, and the slowest and fastest modes (Hz,
damping ratio). Chapter 5's trials are judged at rest at the goal; along the way no mode may
grow faster than 10 /s. Without --model, the assisted loops use a model learned
from the experiment's simulated demonstrations, as `run` does.

Then the Lyapunov check by simulation: every controller of the experiment (each Table 3.1
T–N impedance, the TNVIC on the learned schedule, the chapter 5 fields and tank of each
trial) is simulated with no patient from 3 seeded starts, and its storage V must never rise.

Exit code: 0 when every loop is stable with the margin (ρ ≤ 1 − margin, neutral storage
modes such as the energy tank set aside) and every storage is non-increasing, 1 when any is
not (the loop, the operating point and its parameters are named), 2 on a usage or input
error. With --out DIR, DIR/stability.json and DIR/lyapunov_storage.png are written too: give
a run's results folder and `lfd-drake report` shows them beside the run.
"""


def main(args) -> int:
    import json
    import sys
    import time

    from lfd_drake.analysis import check
    from lfd_drake.analysis.progress import Progress

    start = time.monotonic()
    Progress.to(
        lambda message: print(
            f"[{time.monotonic() - start:6.1f} s] {message}", file=sys.stderr, flush=True
        )
    )

    config, model = check.load(args.config, args.model)
    if args.out is not None:  # before the long check: a folder it may write into
        from lfd_drake.io.output_folder import check_result_folder

        check_result_folder(args.out, list(check.RESULT_FILES))
    modes, storages = check.check_experiment(config, model)
    verdicts = [check.verdict(m, args.margin) for m in modes]
    text, linear_ok = check.report(verdicts, args.margin)
    lyapunov_text, lyapunov_ok = check.lyapunov_report(storages)
    ok = linear_ok and lyapunov_ok
    if args.out is not None:
        check.write_results(args.out, verdicts, storages, args.margin, ok)
    if args.json:
        from lfd_drake.analysis.lyapunov import summary

        document = {"stable": ok, "margin": args.margin, "points": verdicts}
        print(json.dumps({**document, "lyapunov": summary(storages)}, indent=2))
    else:
        print(f"{text}\n\n{lyapunov_text}")
    return 0 if ok else 1


def add_parser(commands) -> None:
    parser = commands.add_parser(
        "check",
        help="linearise every closed loop of an experiment: spectral radii and modes",
        description=CHECK_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("config", type=Path, metavar="CONFIG", help=CONFIG_HELP)
    parser.add_argument("--model", type=Path, default=None, metavar="FILE.npz")
    parser.add_argument("--json", action="store_true", help="print every point as JSON")
    parser.add_argument("--margin", type=float, default=1e-4, help="required 1 − ρ (default 1e-4)")
    parser.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help="also write DIR/stability.json and DIR/lyapunov_storage.png (a run's results "
        "folder: the report shows them)",
    )
