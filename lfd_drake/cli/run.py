"""``lfd-drake run``."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from lfd_drake.cli.common import CONFIG_HELP

RUN_HELP = """\
Run a thesis experiment in simulation and write its results.

CONFIG is a shipped experiment's name (ch3_pick_and_place, ch4_tnvic_gaps,
ch5_exp1_reaching, ch5_exp2_wire_loop, ch5_exp3_tens; `lfd-drake list` shows their files),
which works from any folder, or the path of an experiment file such as your copy of one; it
holds every parameter of the experiment. With --model FILE.npz (from `lfd-drake learn`: a gmr
model for ch3/ch4, a potential model for ch5) the run uses that model instead of simulating
demonstrations. Written into --out: result.json (per trial: name, success, wall_contacts,
max_normal_deviation_m, max_tangential_deviation_m, peak_patient_force_N and the
experiment's own metrics; at top level the criteria, passed and what it learned from), PNG
figures (chapter 3 also table_3_1.md), and with --meshcat an offline Meshcat replay
(replay_<trial>.html) per trial. `lfd-drake report DIR` turns them into one page.

With --meshcat, the assisted trials show sliders for what a therapist tunes (S of Table 3.1;
F_P,max and k_max; K_min, K_max and c_T) that act on the running simulation (changes are
recorded in result.json under live_tuning), and a Stop button that ends the run; add
--realtime-rate 1 to have time to tune. Meshcat listens on localhost only.

Exit code: 0 when the run passed the YAML's criteria, 1 when it ran but did not pass, 2 on a
usage or input error, 3 when stopped from Meshcat (nothing written).
"""


def main(args) -> int:
    from lfd_drake.experiments import experiment_for, load_experiment
    from lfd_drake.io.output_folder import check_output_folder, output_folder
    from lfd_drake.reporting.results import RunResult

    config, run_and_write = load_experiment(args.config, seed=args.seed, model=args.model)
    check_output_folder(args.out, "run", config.experiment)
    meshcat = None
    if args.meshcat:
        from lfd_drake.station.visualization import start_meshcat

        meshcat = start_meshcat(args.meshcat_port)
        print(f"Meshcat: {meshcat.web_url()}", file=sys.stderr)
    elif args.realtime_rate:
        raise ValueError("--realtime-rate needs --meshcat")
    start = time.monotonic()

    trials = None
    if args.trials is not None:
        trials = tuple(name.strip() for name in args.trials.split(",") if name.strip())
        if not trials:
            raise ValueError("--trials: give at least one trial name")
    # The trials this run runs, in the experiment's order: "trial k of n" counts these.
    trial_names = [
        t.name for t in getattr(config, "trials", ()) if trials is None or t.name in trials
    ]

    def progress(message: str) -> None:
        if message in trial_names:  # the experiment's own list of trials: say where it is
            place = trial_names.index(message) + 1
            message = f"trial {place} of {len(trial_names)}: {message}"
        print(f"[{time.monotonic() - start:6.1f} s] {message}", file=sys.stderr, flush=True)

    from lfd_drake.experiments.common import RunOptions
    from lfd_drake.station.live_tuning import StoppedFromMeshcat

    patient_forces = None
    if args.patient_forces is not None:
        refusal = experiment_for(config.experiment).patient_forces_refusal
        if refusal is not None:
            raise ValueError(f"--patient-forces: {refusal}")
        from lfd_drake.io.force_profile import load_force_profile
        from lfd_drake.io.units import parse_units_option

        patient_forces = load_force_profile(
            args.patient_forces,
            2,
            parse_units_option(args.units),
            config.simulation.trial_duration,
        )
    elif args.units is not None:
        raise ValueError("--units applies to --patient-forces; give the profile too")
    options = RunOptions(trials=trials, patient_forces=patient_forces, logs=args.logs)
    try:
        with output_folder(args.out, "run", config.experiment) as folder:
            summary = run_and_write(
                config,
                folder,
                meshcat=meshcat,
                progress=progress,
                realtime_rate=args.realtime_rate,
                options=options,
            )
    except StoppedFromMeshcat as stop:
        print(f"lfd-drake: {stop}; no results written", file=sys.stderr)
        return 3
    result = RunResult.from_json(summary)
    for trial in result.trials:
        m = trial.metrics
        outcome = experiment_for(config.experiment).trial_outcome(m)
        print(f"{trial.name:<28} success={trial.success!s:<5} {outcome}")
    learned = "" if result.chosen_k is None else f"chosen K = {result.chosen_k}; "
    print(f"{learned}passed = {result.passed}; results in {args.out}")
    return 0 if result.passed else 1


def add_parser(commands) -> None:
    parser = commands.add_parser(
        "run",
        help="run a thesis experiment (a shipped one by name, or an experiment file)",
        description=RUN_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("config", type=Path, metavar="CONFIG", help=CONFIG_HELP)
    parser.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder")
    parser.add_argument("--seed", type=int, default=None, help="override the YAML's seed")
    parser.add_argument(
        "--meshcat",
        action="store_true",
        help="visualise in Meshcat (localhost only) with live tuning sliders and a Stop "
        "button, and write replay_<trial>.html files",
    )
    parser.add_argument(
        "--realtime-rate",
        type=float,
        default=0.0,
        metavar="R",
        help="with --meshcat: pace the simulation at R × real time (1 for tuning by hand; "
        "default 0, as fast as it runs)",
    )
    parser.add_argument(
        "--model",
        type=Path,
        default=None,
        metavar="FILE.npz",
        help="use this learned model (from `lfd-drake learn`) instead of simulated demonstrations",
    )
    parser.add_argument(
        "--meshcat-port", type=int, default=None, help="Meshcat port (default: free)"
    )
    parser.add_argument(
        "--trials",
        default=None,
        metavar="NAME[,NAME…]",
        help="run only these trials (after whatever learning they need)",
    )
    parser.add_argument(
        "--patient-forces",
        type=Path,
        default=None,
        metavar="FILE.csv",
        help="in the assisted trials, replace the simulated patient's force by this recorded "
        "profile (columns t, f1, f2 or time, fx, fy; s and N unless the header, a units row or "
        "--units says otherwise; from t = 0 to at least the trial's duration, each sample "
        "held until the next; chapters 4 and 5)",
    )
    parser.add_argument(
        "--units",
        default=None,
        metavar="Q=UNIT,…",
        help="with --patient-forces: units of columns whose header declares none, e.g. "
        "t=ms,f=kN (t: s ms min; f: N mN kN); default SI",
    )
    parser.add_argument(
        "--logs",
        action="store_true",
        help="write each trial's time series to OUT/logs/<trial>.npz",
    )
