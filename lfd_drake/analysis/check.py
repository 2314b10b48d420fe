"""``lfd-drake check``: every closed loop of an experiment linearised along its trials.

Two views of stability, as Drake and the thesis give them. **Linearisation:** each phase of
an experiment is a different closed loop: the teleoperation alone (chapter 3's
child on the master, the slave following), the demonstration (a therapist on the robot), the
assisted trials (T–N impedance or TNVIC and the position controller, the chapter 5 fields and
tank). For each, the trial is simulated as the experiment runs it and, at operating points
along it, the Jacobian of one discrete step of the whole Diagram is taken
(:mod:`lfd_drake.analysis.stability`). A loop passes when, at every point, its spectral radius is at
most 1 − ``margin`` after setting aside neutral modes (|λ − 1| < ``NEUTRAL``: an integrator
such as the energy tank S, whose level the loop stores rather than returns); a mode with
|λ| > 1 fails whatever the margin. **Lyapunov:** each controller of the experiment is
simulated unforced from seeded starts and its storage must never rise
(:mod:`lfd_drake.analysis.lyapunov`).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from lfd_drake.analysis import lyapunov
from lfd_drake.analysis.progress import Progress
from lfd_drake.analysis.stability import LoopModes, modes_of, step_map

POINTS = (0.0, 0.1, 0.5, 0.9)  # operating points, as fractions of each trial (0: the start)
MARGIN = 1e-4  # 1 − ρ: a mode decaying slower than ~10 s at 1 kHz is not counted as stable
NEUTRAL = 1e-6  # |λ − 1| below this: a neutral (storage) mode, reported apart
# Chapter 5's fields are autonomous: a point on a moving trajectory is no equilibrium (nearby
# trajectories along the flow part or meet at the field's own rate); those points are
# reported, and the loop is judged where it comes to rest at the goal (passivity is what
# holds along the way: PassivityMonitor).
REST = 0.995
# Along the way they must show no fast growth: |λ| ≤ exp(h · FLOW_GROWTH). Nearby trajectories
# of a learned field may part at the field's own rate (measured ≤ 1.3 /s on the shipped
# fields, exp. 3's stiffer field); a loop instability grows at the step's rate (the smoothed
# tank switch once gave |λ| = 1.107 per 1 ms step, 100 /s; the former chapter 3 grip 1.366,
# 310 /s). 10 /s lies between, with a factor of 7 either way.
FLOW_GROWTH = 10.0  # 1/s


class _Enough(Exception):
    """Raised by the probe once the last operating point is linearised: the rest of the
    trial is not needed."""


def _probe(loop, duration, h, integrator, parameters, found, points, judged):
    def probe(diagram, simulator):
        step = step_map(diagram, h, integrator)
        for f in points:
            t = round(f * duration / h) * h
            simulator.AdvanceTo(t)
            a = step.jacobian(simulator.get_context())
            modes = modes_of(loop, a, step.names, t, h, parameters)
            modes.parameters["judged"] = f in judged
            modes.parameters["jacobian"] = step.method
            found.append(modes)
        raise _Enough

    return probe


def linearise_trial(found, loop, duration, sim, parameters, simulate, points=POINTS, judged=POINTS):
    """Simulate one trial with ``simulate(probe)`` and linearise it at ``points`` (fractions
    of ``duration``); only the ``judged`` ones decide the verdict."""
    Progress.say(f"linearising {loop} at {len(points)} points")
    try:
        simulate(
            _probe(
                loop,
                duration,
                sim.time_step,
                sim.simulator_config,
                parameters,
                found,
                points,
                judged,
            )
        )
    except _Enough:
        pass


def therapist_parameters(therapist) -> dict:
    """The therapist's impedance, as the verdicts list it."""
    return {"stiffness": therapist.stiffness, "damping": therapist.damping}


def lyapunov_rng(config) -> np.random.Generator:
    """The seeded starts of the Lyapunov runs (a stream of their own)."""
    return np.random.default_rng([config.seed, 9])


def check_experiment(config, model=None) -> tuple[list[LoopModes], list[lyapunov.StorageRun]]:
    """Every closed loop of the experiment ``config`` at operating points along its trials,
    and every controller's storage along unforced runs from seeded starts."""
    storages: list[lyapunov.StorageRun] = []
    from lfd_drake.experiments import experiment_for

    loops = experiment_for(config.experiment).stability_loops(config, model, storages)
    return loops, storages


def verdict(modes: LoopModes, margin: float = MARGIN) -> dict:
    """Stability of one loop at one point: ``stable`` when ρ (neutral modes aside) ≤ 1 −
    ``margin`` and no |λ| > 1; at a point along a chapter 5 trial (not judged as an
    equilibrium), when no mode grows faster than ``FLOW_GROWTH``."""
    judged = modes.parameters.get("judged", True)
    magnitudes = np.abs(modes.eigenvalues)
    neutral = np.abs(modes.eigenvalues - 1.0) < NEUTRAL
    rho = float(magnitudes[~neutral].max()) if (~neutral).any() else 0.0
    largest = magnitudes.max(initial=0.0)
    return {
        **modes.summary(),
        "spectral_radius_without_neutral": rho,
        "neutral_modes": int(neutral.sum()),
        "judged": judged,
        "stable": bool(
            (rho <= 1.0 - margin and largest <= 1.0 + NEUTRAL)
            if judged
            else largest <= np.exp(modes.time_step * FLOW_GROWTH)
        ),
    }


def shortened(config, duration: float):
    """``config`` with every trial ``duration`` long (for quick checks)."""
    return replace(config, simulation=replace(config.simulation, trial_duration=duration))


def load(config_path, model_path=None):
    """The experiment's configuration and, when given, its learned model (checked)."""
    from lfd_drake.experiments import experiment_for, load_experiment

    config, _ = load_experiment(config_path)
    if model_path is None:
        return config, None
    from lfd_drake.experiments.common import check_model
    from lfd_drake.io.model_file import load_model

    kind = experiment_for(config.experiment, config_path).model_kind
    model = load_model(model_path, kind=kind)
    check_model(model, kind, config.experiment)
    return config, model


def _mode(mode: dict | None, h: float) -> str:
    """A mode of a loop stepped at ``h`` in the words of discrete-time control: a real λ in
    (0, 1) decays with time constant τ = −h / ln λ; a real negative λ flips sign every step
    (it oscillates at the Nyquist frequency 1/2h); a complex pair oscillates at |∠λ|/2πh
    (below Nyquist) with damping ratio ζ; λ = 0 is gone in one step."""
    if mode is None:
        return "—"
    real, imag = mode.get("eigenvalue", (None, None))
    if real is None or mode["frequency_Hz"] is None:
        return "λ = 0: gone in one step"
    if abs(imag) <= 1e-12 * max(1.0, abs(real)):
        if real > 0.0:
            tau = -h / np.log(real) if real < 1.0 else np.inf
            return f"real λ={real:.4g}: decays, τ={1e3 * tau:.3g} ms"
        return f"real λ={real:.4g}: flips sign each step ({0.5 / h:.4g} Hz)"
    oscillation, damping = mode["oscillation_Hz"], mode["damping"]
    return f"|λ|={mode['abs']:.4g}: oscillates {oscillation:.3g} Hz, ζ={damping:.2f}"


MODE_LEGEND = (
    "modes, as eigenvalues λ of one step h of the loop: a real λ in (0, 1) decays with time "
    "constant τ = −h/ln λ; a real negative λ flips sign every step, the fastest a discrete "
    "loop can oscillate (its Nyquist frequency 1/2h); a complex pair oscillates at |∠λ|/2πh "
    "with damping ratio ζ; slowest and fastest are by the natural frequency |ln λ|/2πh"
)


def report(verdicts: list[dict], margin: float = MARGIN) -> tuple[str, bool]:
    """A table, one row per loop (its worst operating point), and whether all are stable;
    every unstable loop and point is then named with the parameters involved."""
    loops: dict[str, list[dict]] = {}
    for v in verdicts:
        loops.setdefault(v["loop"], []).append(v)
    lines = [
        f"{'loop':<58} {'points':>6} {'max ρ':>9} {'margin':>9} {'slowest mode':>42} "
        f"{'fastest mode':>42}  stable"
    ]
    failures = []
    for loop, points in loops.items():
        judged = [v for v in points if v["judged"]] or points
        worst = max(judged, key=lambda v: v["spectral_radius_without_neutral"])
        rho = worst["spectral_radius_without_neutral"]
        stable = all(v["stable"] for v in points)
        if len(judged) < len(points):
            along = max(v["spectral_radius"] for v in points)
            loop = f"{loop} [at rest; along the way max |λ| = {along:.4f}]"
        lines.append(
            f"{loop:<58} {len(judged):>6} {rho:>9.6f} {1.0 - rho:>9.2e} "
            f"{_mode(worst['slowest_mode'], worst['time_step_s']):>42} "
            f"{_mode(worst['fastest_mode'], worst['time_step_s']):>42}  "
            f"{'yes' if stable else 'NO'}"
        )
        for v in points:
            if not v["stable"]:
                failures.append(
                    f"UNSTABLE: {loop} at t = {v['time_s']:.3f} s: ρ = "
                    f"{v['spectral_radius_without_neutral']:.6f} (dominant mode "
                    f"{_mode(v['dominant_mode'], v['time_step_s'])}, "
                    f"|λ| = {v['dominant_mode']['abs']:.4f}); "
                    f"parameters: {v['parameters']}"
                )
    ok = not failures
    lines += failures
    lines.append(MODE_LEGEND)
    lines.append(
        f"all loops stable with margin {margin:g}: {'yes' if ok else 'NO'} "
        f"(neutral modes |λ − 1| < {NEUTRAL:g} set aside; along a chapter 5 trial, no mode "
        f"growing faster than {FLOW_GROWTH:g} /s)"
    )
    return "\n".join(lines), ok


def lyapunov_report(storages: list[lyapunov.StorageRun]) -> tuple[str, bool]:
    """One line per controller setting (its seeded starts together), and whether every
    storage was non-increasing."""
    settings: dict[str, list[lyapunov.StorageRun]] = {}
    for run in storages:
        settings.setdefault(run.label.rsplit(" start ", 1)[0], []).append(run)
    lines = [f"{'Lyapunov storage, unforced':<58} {'starts':>6} {'largest rise (J)':>17}  holds"]
    for setting, runs in settings.items():
        rise = max(r.largest_rise for r in runs)
        holds = all(r.non_increasing for r in runs)
        lines.append(f"{setting:<58} {len(runs):>6} {rise:>17.3e}  {'yes' if holds else 'NO'}")
    ok = all(r.non_increasing for r in storages)
    lines.append(
        f"every storage non-increasing (a rise above {lyapunov.ROUNDING:g} × V(0) fails): "
        f"{'yes' if ok else 'NO'}"
    )
    return "\n".join(lines), ok


RESULT_FILES = ("stability.json", "lyapunov_storage.png")


def write_results(out, verdicts, storages, margin: float, ok: bool) -> list[str]:
    """``stability.json`` (every point and storage run) and the Lyapunov figure in ``out``,
    beside a run's ``result.json`` (the report shows them); returns the files written."""
    import json
    import tempfile
    from pathlib import Path

    from lfd_drake.io.output_folder import write_into_result

    files = {}
    figure = None
    if storages:
        with tempfile.TemporaryDirectory() as scratch:
            figure = lyapunov.write_figure(storages, Path(scratch) / RESULT_FILES[1])
            files[figure] = (Path(scratch) / figure).read_bytes()
    document = {
        "stable": ok,
        "margin": margin,
        "points": verdicts,
        "lyapunov": lyapunov.summary(storages),
        "figure": figure,
    }
    stability = json.dumps(document, indent=2, default=float).encode("utf-8")
    files = {RESULT_FILES[0]: stability, **files}
    write_into_result(Path(out), files)
    return list(files)
