"""The ``lfd-drake`` command line."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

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


SWEEP_HELP = """\
Run every combination of --grid values × --seeds of an experiment, each as a task on Dask
distributed (a LocalCluster of --workers processes on localhost, or the cluster at
--scheduler). Keys are dotted paths into the YAML file, list items by index, for example
  --grid tnvic.max_stiffness=900,1800 --grid trials.0.tangential_damping=0,20,40
Each task's seed is derived from --seed, the combination and the seed index, so the results
do not depend on scheduling or the number of workers. A failed task is a row with its error.
Written into --out: sweep.csv (one row per task: parameters, seed, passed, error, the
criteria and every trial's metrics), criteria.csv (in how many tasks each criterion and
observation held) and sweep.png (pass rate per combination).
"""


def _sweep(args) -> int:
    from lfd_drake.sweep import criterion_rates, parse_grid, sweep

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


BENCH_HELP = """\
Measure the figures the project targets and print a table (or, with --json, one JSON object:
for every figure its value, unit, target and met). Times are medians over --repeats, and
every comparison is measured side by side in this process: closed-loop simulation cost
against the bare plant (the same MultibodyPlant with a constant zero input, same simulator
settings) and the least one Python output port adds to a step, GMR queries against the gmr
package, field queries, learning time (BIC on a LASA shape, potential fields for
M = 100 … 2000), peak RSS and RSS growth over 100 Diagram rebuilds. Takes a few minutes;
run it on a quiet machine. Exit code 0 when every target is met, 1 otherwise.
"""


def _bench(args) -> int:
    import json

    from lfd_drake import bench

    if args.repeats < 1:
        raise ValueError("--repeats must be ≥ 1")
    figures = bench.run(
        args.repeats, args.only, lambda group: print(f"bench: {group}", file=sys.stderr, flush=True)
    )
    print(json.dumps(bench.as_json(figures), indent=2) if args.json else bench.table(figures))
    return 0 if all(f.met for f in figures) else 1


CAMPAIGN_HELP = """\
Run seeded adversarial patients on the chapter 5 loop (the Quanser robot, the bounded
potential field, the velocity field and its tank) and book each case's energy from its logs,
independently of the passivity monitor: W_k = (J(q_k)ᵀF_k)ᵀ(q_k+1 − q_k) against
V = kinetic energy + U + S, up to the first sensor fault. Patients: multi-sines to 20 N and
15 Hz, impulses to 150 N, pushes of 25–60 N, bang-bang, stiff springs, far starts.

  lfd-drake campaign --cases 100 --steps 0.5,1,2,5

prints, per step (ms): cases, the worst margin with its case and step, the tank's range and
the largest assistance force; --json prints every case. Exit 0 when every case at steps
≤ 2 ms has margin ≥ −1e-9 J and the tank stayed in [0, S̄].
"""


def _campaign(args) -> int:
    import dataclasses
    import json

    from lfd_drake.campaign import run_campaign

    if args.cases < 1:
        raise ValueError("--cases must be ≥ 1")
    try:
        steps = [float(v) * 1e-3 for v in args.steps.split(",")]
    except ValueError:
        raise ValueError(
            f"--steps: expected milliseconds like 0.5,1,2, got {args.steps!r}"
        ) from None
    if not all(0.1e-3 <= h <= 10e-3 for h in steps):
        raise ValueError("--steps: each step must be within 0.1–10 ms")
    rows = run_campaign(args.cases, steps, progress=None)
    good = True
    lines = [
        f"{'step':>6} {'cases':>5} {'worst margin (J)':>17} {'case':>16} {'at':>6} "
        f"{'tank min..max (J)':>19} {'max |F_c| (N)':>13}"
    ]
    for h in steps:
        mine = [r for r in rows if r.time_step == h]
        worst = min(mine, key=lambda r: r.margin_J)
        low, high = min(r.tank_min_J for r in mine), max(r.tank_max_J for r in mine)
        lines.append(
            f"{1e3 * h:>4g}ms {len(mine):>5} {worst.margin_J:>17.3g} "
            f"{worst.kind + ' ' + str(worst.seed):>16} {worst.worst_step * h:>5.3f}s "
            f"{low:>9.4f}..{high:<9.4f} {max(r.peak_assistance_N for r in mine):>13.2f}"
        )
        if h <= 2e-3:
            good &= worst.margin_J >= -1e-9 and low >= -1e-9 and high <= 2.0 + 1e-9
    if args.json:
        print(json.dumps([dataclasses.asdict(r) for r in rows], indent=2))
    else:
        print("\n".join(lines))
    return 0 if good else 1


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


def _check(args) -> int:
    import json

    from lfd_drake import check

    config, model = check.load(args.config, args.model)
    if args.out is not None:  # before the long check: a folder it may write into
        from lfd_drake.files.output_folder import check_result_folder

        check_result_folder(args.out, list(check.RESULT_FILES))
    modes, storages = check.check_experiment(config, model)
    verdicts = [check.verdict(m, args.margin) for m in modes]
    text, linear_ok = check.report(verdicts, args.margin)
    lyapunov_text, lyapunov_ok = check.lyapunov_report(storages)
    ok = linear_ok and lyapunov_ok
    if args.out is not None:
        check.write_results(args.out, verdicts, storages, args.margin, ok)
    if args.json:
        from lfd_drake.lyapunov import summary

        document = {"stable": ok, "margin": args.margin, "points": verdicts}
        print(json.dumps({**document, "lyapunov": summary(storages)}, indent=2))
    else:
        print(f"{text}\n\n{lyapunov_text}")
    return 0 if ok else 1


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


def _learn(args) -> int:
    from lfd_drake.files import read_demonstrations, save_model
    from lfd_drake.files.model_file import check_model_path
    from lfd_drake.files.units import SI, parse_units_option
    from lfd_drake.learned_models import TimedDemonstration, learn_field_model, learn_gmr_model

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


LEARN_BOUNDS = {  # option: (low, high), both allowed
    "min_components": (1, 50),
    "max_components": (1, 50),
    "sample_period": (1e-4, 1.0),
    "min_stiffness": (1e-3, 1e5),
    "max_stiffness": (1e-3, 1e5),
    "sigma": (1e-4, 1.0),
    "lim": (1e-4, 1.0),
    "samples": (2, 10_000),
}


def _check_learn_options(args) -> None:
    """Every numeric option finite and within its range; the pairs in order."""
    import math

    for name, (low, high) in LEARN_BOUNDS.items():
        value = getattr(args, name, None)
        if value is not None and not (math.isfinite(value) and low <= value <= high):
            raise ValueError(
                f"--{name.replace('_', '-')}: {value:g} is outside [{low:g}, {high:g}]"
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


REPORT_HELP = """\
Write DIR/index.html for a run folder written by `lfd-drake run --out DIR`: the outcome and
criteria, a table of every trial's metrics, every figure of the run (embedded) and its Meshcat
replays (linked; the first shown in the page; record them with `run --meshcat`). For a folder
of run folders (such as results/ after `make demo`), each run gets its report and DIR gets
an index linking them. Everything works offline in a browser.
"""


def _report(args) -> int:
    from lfd_drake.report import write_report

    print(f"report: {write_report(args.folder)}")
    return 0


INSPECT_HELP = """\
Print what a model file from `lfd-drake learn` holds: its kind and format version, the
sources and parameters it was learned from, and its main numbers (GMR: K and the BIC of
every K tried, the time range; field: M, σ, K_min/K_max, the residual force at the target).
With --plot FILE.png, also draw it on the x1-x2 plane (the GMR mean with its 3σ tube over
the samples, or the potential and velocity fields over the demonstrated path).
"""


def _inspect(args) -> int:
    from lfd_drake.files import load_model
    from lfd_drake.model_summary import describe, plot_model

    model = load_model(args.model)
    print(describe(model))
    if args.plot is not None:
        print(f"picture: {plot_model(model, args.plot)}")
    return 0


CONFIG_HELP = "experiment YAML file, or a shipped experiment's name (see `lfd-drake list`)"


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="lfd-drake",
        description="Learning from demonstration for assist-as-needed therapy, in Drake.",
    )
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    run = commands.add_parser(
        "run",
        help="run a thesis experiment (a shipped one by name, or an experiment file)",
        description=RUN_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    run.add_argument("config", type=Path, metavar="CONFIG", help=CONFIG_HELP)
    run.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder")
    run.add_argument("--seed", type=int, default=None, help="override the YAML's seed")
    run.add_argument(
        "--meshcat",
        action="store_true",
        help="visualise in Meshcat (localhost only) with live tuning sliders and a Stop "
        "button, and write replay_<trial>.html files",
    )
    run.add_argument(
        "--realtime-rate",
        type=float,
        default=0.0,
        metavar="R",
        help="with --meshcat: pace the simulation at R × real time (1 for tuning by hand; "
        "default 0, as fast as it runs)",
    )
    run.add_argument(
        "--model",
        type=Path,
        default=None,
        metavar="FILE.npz",
        help="use this learned model (from `lfd-drake learn`) instead of simulated demonstrations",
    )
    run.add_argument("--meshcat-port", type=int, default=None, help="Meshcat port (default: free)")
    run.add_argument(
        "--trials",
        default=None,
        metavar="NAME[,NAME…]",
        help="run only these trials (after whatever learning they need)",
    )
    run.add_argument(
        "--patient-forces",
        type=Path,
        default=None,
        metavar="FILE.csv",
        help="in the assisted trials, replace the simulated patient's force by this recorded "
        "profile (columns t, f1 … fn in s and N, held between samples; chapters 4 and 5)",
    )
    run.add_argument(
        "--logs",
        action="store_true",
        help="write each trial's time series to OUT/logs/<trial>.npz",
    )
    commands.add_parser(
        "list",
        help="list the shipped experiments and where their files are",
        description="Print each shipped experiment's name (usable as CONFIG from any folder) "
        "and its file; copy a file to change its parameters.",
    )
    check = commands.add_parser(
        "check",
        help="linearise every closed loop of an experiment: spectral radii and modes",
        description=CHECK_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    check.add_argument("config", type=Path, metavar="CONFIG", help=CONFIG_HELP)
    check.add_argument("--model", type=Path, default=None, metavar="FILE.npz")
    check.add_argument("--json", action="store_true", help="print every point as JSON")
    check.add_argument("--margin", type=float, default=1e-4, help="required 1 − ρ (default 1e-4)")
    check.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help="also write DIR/stability.json and DIR/lyapunov_storage.png (a run's results "
        "folder: the report shows them)",
    )
    campaign = commands.add_parser(
        "campaign",
        help="adversarial patients on the chapter 5 loop, energy booked independently",
        description=CAMPAIGN_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    campaign.add_argument("--cases", type=int, default=100, help="cases per step (100)")
    campaign.add_argument(
        "--steps", default="0.5,1,2", metavar="MS[,MS…]", help="plant steps in ms (0.5,1,2)"
    )
    campaign.add_argument("--json", action="store_true", help="print every case as JSON")
    _add_learn_parser(commands)
    inspect = commands.add_parser(
        "inspect",
        help="print (and plot) what a learned model file holds",
        description=INSPECT_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    inspect.add_argument("model", type=Path, metavar="FILE.npz", help="a model file")
    inspect.add_argument("--plot", type=Path, default=None, metavar="FILE.png")
    report = commands.add_parser(
        "report",
        help="write index.html with the figures and replays of a run folder",
        description=REPORT_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    report.add_argument("folder", type=Path, metavar="DIR", help="a run's --out folder")
    sweep = commands.add_parser(
        "sweep",
        help="run a parameter grid × seeds of an experiment on Dask",
        description=SWEEP_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sweep.add_argument("config", type=Path, metavar="CONFIG", help=CONFIG_HELP)
    sweep.add_argument(
        "--grid",
        action="append",
        default=[],
        metavar="KEY=V1,V2",
        help="a dotted key of the YAML file and its values (repeatable)",
    )
    sweep.add_argument("--seeds", type=int, default=1, help="seeds per combination (default 1)")
    sweep.add_argument("--seed", type=int, default=0, help="the sweep's seed (default 0)")
    sweep.add_argument("--workers", type=int, default=2, help="local worker processes")
    sweep.add_argument(
        "--scheduler", default=None, metavar="ADDRESS", help="an existing Dask scheduler"
    )
    sweep.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder")
    bench = commands.add_parser(
        "bench",
        help="measure speed and memory against the project's targets",
        description=BENCH_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    bench.add_argument("--json", action="store_true", help="print one JSON object instead")
    bench.add_argument("--repeats", type=int, default=5, help="repeats per timing (median)")
    bench.add_argument(
        "--only",
        nargs="+",
        choices=["closed_loop", "gmr", "fields", "learning", "memory"],
        help="run only these groups",
    )
    return parser


def _run(args) -> int:
    from lfd_drake.files.output_folder import check_output_folder, output_folder
    from lfd_drake.results import RunResult
    from lfd_drake.scenarios import load_experiment

    config, run_and_write = load_experiment(args.config, seed=args.seed, model=args.model)
    check_output_folder(args.out, "run", config.experiment)
    meshcat = None
    if args.meshcat:
        from lfd_drake.scenarios.visualization import start_meshcat

        meshcat = start_meshcat(args.meshcat_port)
        print(f"Meshcat: {meshcat.web_url()}", file=sys.stderr)
    elif args.realtime_rate:
        raise ValueError("--realtime-rate needs --meshcat")
    start = time.monotonic()

    trial_names = [trial.name for trial in getattr(config, "trials", ())]

    def progress(message: str) -> None:
        if message in trial_names:  # the experiment's own list of trials: say where it is
            place = trial_names.index(message) + 1
            message = f"trial {place} of {len(trial_names)}: {message}"
        print(f"[{time.monotonic() - start:6.1f} s] {message}", file=sys.stderr, flush=True)

    from lfd_drake.scenarios.common import RunOptions
    from lfd_drake.scenarios.live_tuning import StoppedFromMeshcat

    patient_forces = None
    if args.patient_forces is not None:
        if config.experiment.startswith("ch3"):
            raise ValueError(
                "--patient-forces: chapter 3's child is a spring array on the master; the "
                "chapter 4 and 5 experiments take a recorded profile"
            )
        from lfd_drake.files.force_profile import load_force_profile

        patient_forces = load_force_profile(args.patient_forces, 2)
    trials = None
    if args.trials is not None:
        trials = tuple(name.strip() for name in args.trials.split(",") if name.strip())
        if not trials:
            raise ValueError("--trials: give at least one trial name")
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
        if "reached_b" in m:
            outcome = f"reached_b={m['reached_b']!s:<5}"
        elif "final_distance_to_goal_m" in m:
            outcome = (
                f"end to goal {1000 * m['final_distance_to_goal_m']:.1f} mm "
                f"contacts={m['wall_contacts']}"
            )
        else:
            outcome = f"contacts={m['wall_contacts']}"
        print(
            f"{trial.name:<28} success={trial.success!s:<5} {outcome} "
            f"normal={1000 * m['max_normal_deviation_m']:.1f} mm "
            f"tangential={1000 * m['max_tangential_deviation_m']:.1f} mm"
        )
    learned = "" if result.chosen_k is None else f"chosen K = {result.chosen_k}; "
    print(f"{learned}passed = {result.passed}; results in {args.out}")
    return 0 if result.passed else 1


def _list(args) -> int:
    from lfd_drake.resources import DIAGRAMS, shipped_experiments

    for name in shipped_experiments():
        print(f"{name:<20} {DIAGRAMS / name}.yaml")
    return 0


COMMANDS = {
    "bench": _bench,
    "campaign": _campaign,
    "check": _check,
    "inspect": _inspect,
    "learn": _learn,
    "list": _list,
    "report": _report,
    "run": _run,
    "sweep": _sweep,
}


def _warn(message, category, filename, lineno, file=None, line=None) -> None:
    print(f"lfd-drake: warning: {message}", file=sys.stderr, flush=True)


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("default")
        warnings.showwarning = _warn
        try:
            return COMMANDS[args.command](args)
        except ValueError as error:  # ConfigError and input validation: one clear line
            print(f"lfd-drake: error: {error}", file=sys.stderr)
            return 2
        except OSError as error:  # a path the system refused: say which and why
            where = f"{error.filename}: " if error.filename else ""
            print(f"lfd-drake: error: {where}{error.strerror or error}", file=sys.stderr)
            return 2
        except KeyboardInterrupt:
            print("lfd-drake: interrupted", file=sys.stderr)
            return 130


if __name__ == "__main__":
    sys.exit(main())
