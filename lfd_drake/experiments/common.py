"""Pieces every experiment shares: the therapist's corrective reference, learning from the
demonstrations, and the per-trial log and metrics."""

from __future__ import annotations

import io
import re
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.systems.analysis import SimulatorConfig
from pydrake.visualization import VisualizationConfig

from lfd_drake.experiments.human_configs import VaryingTherapistConfig
from lfd_drake.experiments.reference_path import SmoothPath, bump, walk
from lfd_drake.io.atomic import write_atomically, write_bytes_atomically, write_json
from lfd_drake.io.config_file import drake_config_copy, drake_config_plain, is_drake_struct
from lfd_drake.learning import Gmr, rotation
from lfd_drake.learning.learned_models import GmrModel, kind_name, learn_gmr_model
from lfd_drake.reporting.results import RunResult
from lfd_drake.station.visualization import (
    TrialVisualizer,
    check_visualization_config,
    default_visualization_config,
)
from lfd_drake.systems.controllers.gmr_trajectory_source import held_tangent_angles
from lfd_drake.systems.humans import SampledReference


def _default_simulator_config() -> SimulatorConfig:
    return SimulatorConfig(
        integration_scheme="explicit_euler", max_step_size=1e-3, publish_every_time_step=False
    )


@dataclass(frozen=True, eq=False)
class SimulationConfig:
    """The simulator, in Drake's own config structs as a Drake user writes them:
    ``plant_config`` (``MultibodyPlantConfig``: its ``time_step`` is the step of the discrete
    plant and of every controller, 1 kHz as on the hardware) and ``simulator_config``
    (``SimulatorConfig``: the ``integration_scheme`` and ``max_step_size`` for the continuous
    states — PID integrals, the energy tank) and ``visualization_config``
    (``VisualizationConfig``: what Meshcat shows when a run is visualized), with the trial's
    length. Fields a block leaves out keep this project's defaults (explicit Euler at 1 ms, no
    publish every step; the illustration alone at 30 Hz)."""

    trial_duration: float = 14.0
    plant_config: MultibodyPlantConfig = field(
        default_factory=lambda: MultibodyPlantConfig(time_step=1e-3)
    )
    simulator_config: SimulatorConfig = field(default_factory=_default_simulator_config)
    visualization_config: VisualizationConfig = field(default_factory=default_visualization_config)

    MOVED_KEYS = {  # earlier spellings, for the error that names the new key
        "time_step": "plant_config.time_step",
        "integrator": "simulator_config.integration_scheme",
    }

    def __post_init__(self) -> None:
        if not (self.time_step > 0.0 and self.trial_duration > 0.0):
            raise ValueError("simulation.plant_config.time_step and trial_duration must be > 0")
        check_visualization_config(self.visualization_config, "simulation.visualization_config")

    @property
    def time_step(self) -> float:
        return self.plant_config.time_step

    @property
    def integrator(self) -> str:
        return self.simulator_config.integration_scheme

    def with_time_step(self, time_step: float) -> SimulationConfig:
        """This configuration with the plant (and controllers) stepping at ``time_step``, and
        the continuous states too when they stepped with the plant."""
        plant = drake_config_copy(self.plant_config)
        simulator = drake_config_copy(self.simulator_config)
        if simulator.max_step_size == plant.time_step:
            simulator.max_step_size = time_step
        plant.time_step = time_step
        return replace(self, plant_config=plant, simulator_config=simulator)

    def _key(self) -> tuple:
        blocks = (self.plant_config, self.simulator_config, self.visualization_config)
        return (self.trial_duration, *(repr(drake_config_plain(block)) for block in blocks))

    def __eq__(self, other) -> bool:
        return isinstance(other, SimulationConfig) and self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    def __repr__(self) -> str:
        return (
            f"SimulationConfig(trial_duration={self.trial_duration!r}, "
            f"plant_config={self.plant_config!r}, simulator_config={self.simulator_config!r}, "
            f"visualization_config={self.visualization_config!r})"
        )


@dataclass(frozen=True)
class LearningConfig:
    sample_period: float = 0.01
    k_min: int = 1
    k_max: int = 12
    covariance: str = "exact"
    bic_correlation_time: float | None = None  # s; None: estimated from the demonstrations


@dataclass(frozen=True)
class RunOptions:
    """What ``lfd-drake run`` may ask of an experiment beyond its file: only the named
    ``trials``; a recorded ``patient_forces`` profile (times (N,), forces (N, n), held between
    samples) in place of the simulated patient in assisted trials; each trial's time series
    written as ``logs/<trial>.npz``."""

    trials: tuple[str, ...] | None = None
    patient_forces: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None
    logs: bool = False

    def selected(self, names: list[str]) -> list[str]:
        """The trial names to run, in the file's order; unknown names are an error."""
        if self.trials is None:
            return names
        unknown = [name for name in self.trials if name not in names]
        if unknown:
            raise ValueError(f"--trials: no trial named {unknown[0]!r} (trials: {names})")
        return [name for name in names if name in self.trials]


def fault_events(times, flags: dict[str, NDArray[np.float64]]) -> list[dict]:
    """Each interval in which a signal's flag ``(N,)`` was set: ``{signal, start_s, end_s}``."""
    events = []
    for signal, flag in flags.items():
        on = np.asarray(flag, dtype=float).reshape(len(times), -1).max(axis=1) > 0.0
        edges = np.flatnonzero(np.diff(np.concatenate([[0], on.astype(int), [0]])))
        for start, end in zip(edges[::2], edges[1::2], strict=True):
            events.append(
                {
                    "signal": signal,
                    "start_s": float(times[start]),
                    "end_s": float(times[min(end, len(times) - 1)]),
                }
            )
    return sorted(events, key=lambda e: (e["start_s"], e["signal"]))


AFTER_FAULT_S = 0.1  # s: how long after an injected fault its effect is looked for


def injected_fault_report(times, faults, events: list[dict], speed, margin=None) -> list[dict]:
    """Per injected fault (``faults``, :class:`SignalFault`s): ``{signal, kind, start_s, end_s,
    detected, peak_speed_mps, worst_margin_J}`` — detected when a fault event of any stage
    overlaps the fault or the :data:`AFTER_FAULT_S` after it; its effect over that window,
    the robot's peak speed (``speed`` (N,)) and, with ``margin`` (N,), the passivity
    margin's least value (None without one)."""
    times = np.asarray(times)
    report = []
    for fault in faults:
        start, end = fault.start, fault.start + fault.duration
        window = (times >= start) & (times <= end + AFTER_FAULT_S)
        detected = any(e["start_s"] <= end + AFTER_FAULT_S and e["end_s"] >= start for e in events)
        worst = None
        if margin is not None and window.any():
            worst = finite_or_null(float(np.min(margin[window])), "the booking is not finite")
        report.append(
            {
                "signal": fault.signal,
                "kind": fault.kind,
                "start_s": float(start),
                "end_s": float(end),
                "detected": bool(detected),
                "peak_speed_mps": float(np.max(speed[window])) if window.any() else 0.0,
                "worst_margin_J": worst,
            }
        )
    return report


def injected_fault_keys(log) -> dict:
    """A trial's ``injected_faults`` (:func:`injected_fault_report`) and how many of them no
    stage detected (``undetected_faults``)."""
    injected = log.outcome.get("injected_faults", [])
    return {
        "injected_faults": injected,
        "undetected_faults": sum(1 for fault in injected if not fault["detected"]),
    }


def finite_or_null(value: float, reason: str) -> dict | float:
    """``value`` when finite, else ``{"value": null, "reason": reason}`` (strict JSON)."""
    return float(value) if np.isfinite(value) else {"value": None, "reason": reason}


@dataclass
class TrialLog:
    """What one simulated trial recorded (1 kHz samples)."""

    name: str
    kind: str
    times: NDArray[np.float64]
    position: NDArray[np.float64]
    velocity: NDArray[np.float64]
    patient_force: NDArray[np.float64]
    outcome: dict
    faults: int = 0
    series: dict[str, NDArray[np.float64]] = field(default_factory=dict)  # other logged signals
    replay_html: str | None = None
    tuning: list[dict] = field(default_factory=list)  # live slider changes: time, parameter, value


FORCE_RESOLUTION_N = 1e-4  # an increment below 0.1 mN (no force sensor resolves it) is no change


def sign_flip_fraction(force, resolution: float = FORCE_RESOLUTION_N) -> float:
    """Chatter of a sampled force ``(N, n)``: the fraction of steps on which its increment
    ΔF_k = F_{k+1} − F_k changes sign (ΔF_k ΔF_{k−1} < 0, both larger than ``resolution``),
    the largest over the components. A limit cycle at the sampling rate gives ≈ 1; a smooth
    force a few flips per second of motion (≈ 0 at 1 kHz)."""
    force = np.asarray(force, dtype=float).reshape(len(force), -1)
    if len(force) < 3:
        return 0.0
    increment = np.diff(force, axis=0)
    increment[np.abs(increment) <= resolution] = 0.0
    flips = increment[1:] * increment[:-1] < 0.0
    return float(flips.mean(axis=0).max())


def chatter_metrics(log: TrialLog, human: tuple[str, ...] = ()) -> dict:
    """Per trial: the sign-flip fraction of the commanded force's increments (the series
    ``commanded_force``, zero when the trial commands none) and the largest of the human
    forces' (the patient's and the named ``human`` series)."""
    humans = [log.patient_force] + [log.series[key] for key in human if key in log.series]
    commanded = log.series.get("commanded_force")
    return {
        "commanded_force_sign_flip_fraction": 0.0
        if commanded is None
        else sign_flip_fraction(commanded),
        "human_force_sign_flip_fraction": max(sign_flip_fraction(f) for f in humans),
    }


def no_chatter(trials: list[dict], max_fraction: float) -> bool:
    """The pass criterion: no trial's commanded or human force chatters."""
    return all(
        t["commanded_force_sign_flip_fraction"] < max_fraction
        and t["human_force_sign_flip_fraction"] < max_fraction
        for t in trials
    )


def therapist_arguments(therapist, reference) -> tuple:
    """A :class:`~lfd_drake.systems.humans.Therapist`'s arguments: ``reference`` and the
    stiffness, damping and force limit of ``therapist`` (an experiment's therapist block)."""
    return (reference, therapist.stiffness, therapist.damping, therapist.max_force)


def therapist_reference(
    therapist: VaryingTherapistConfig,
    path: SmoothPath,
    careful_points,
    time_step: float,
    rng: np.random.Generator,
) -> SampledReference:
    """One trial's corrective reference along ``path``: slower and less variable near the
    ``careful_points`` (the gaps) and after the last of them (thesis §4.3.2)."""
    variability = therapist.variability
    careful_s = [path.nearest_arc_length(np.asarray(point)) for point in careful_points]
    speed_scale = 1.0 + variability.timing * rng.standard_normal()

    def speed(s):
        slow = bump(np.atleast_1d(s), careful_s, variability.gap_width)[0]
        return (
            therapist.cruise_speed * speed_scale * (1.0 - (1.0 - therapist.gap_speed_ratio) * slow)
        )

    times, s = walk(path.length, speed, time_step)
    last = max(careful_s) if careful_s else path.length
    base = variability.free + (variability.after_last_gap - variability.free) * 0.5 * (
        1.0 + np.tanh((s - last) / variability.gap_width)
    )
    sigma = variability.gaps + (base - variability.gaps) * (
        1.0 - bump(s, careful_s, variability.gap_width)
    )
    modes = np.arange(1, 4)
    shape = np.sin(np.outer(s / path.length, modes) * np.pi) @ (
        rng.standard_normal(3) / np.sqrt(1.5)
    )
    return SampledReference(times, path.at(s, sigma * shape))


def deviations_from_target(
    gmr: Gmr,
    time_range: tuple[float, float],
    times: NDArray[np.float64],
    positions: NDArray[np.float64],
    rest_fraction: float = 0.05,
) -> NDArray[np.float64]:
    """R(t) (x − μ̂(t)) in the trajectory source's held frame, ``(N, 2)`` columns [T, N]."""
    theta = held_tangent_angles(gmr, time_range, times, rest_fraction)
    return np.einsum(
        "nij,nj->ni", rotation(theta), positions - gmr.mean(np.clip(times, *time_range))
    )


def learn(demos: list[TrialLog], learning: LearningConfig, seed: int) -> GmrModel:
    """GMM (K by BIC) and GMR over the simulated demonstrations (4.1–4.3), over the time
    every demonstration covers (as in the thesis; stated in the model's ``time_span``)."""
    return learn_gmr_model(
        [(demo.times, demo.position) for demo in demos],
        range(learning.k_min, learning.k_max + 1),
        learning.sample_period,
        learning.covariance,
        seed,
        ["simulated demonstrations"],
        time_span="shortest",
        correlation_time=learning.bic_correlation_time,
    )


def check_model(model, kind: str, experiment: str, dimension: int = 2) -> None:
    """A user's learned model must be of the kind and dimension the experiment runs on."""
    if model.kind != kind:
        raise ValueError(
            f"{experiment} runs on a {kind_name(kind)!r} model, the file holds a "
            f"{kind_name(model.kind)!r} model"
        )
    if model.dimension != dimension:
        raise ValueError(
            f"{experiment} is {dimension}-D, the model was learned from "
            f"{model.dimension}-D demonstrations"
        )


def deviation_metrics(
    log: TrialLog, gmr: Gmr, time_range: tuple[float, float], rest_fraction: float = 0.05
) -> dict:
    """Largest |tangential| and |normal| deviation from the learned target (its frame held
    below ``rest_fraction`` × the peak speed, as the trajectory source's), and peak force."""
    deviation = deviations_from_target(gmr, time_range, log.times, log.position, rest_fraction)
    return {
        "max_tangential_deviation_m": float(np.max(np.abs(deviation[:, 0]))),
        "max_normal_deviation_m": float(np.max(np.abs(deviation[:, 1]))),
        "peak_patient_force_N": float(np.max(np.linalg.norm(log.patient_force, axis=1))),
    }


def run_and_write_experiment(
    run,
    write_figures,
    config,
    out_dir: Path,
    meshcat=None,
    progress=None,
    model=None,
    realtime_rate: float = 0.0,
    options: RunOptions = RunOptions(),
) -> tuple[object, dict]:
    """``run(config, …)`` with a Meshcat visualizer when given one, then :func:`write_run` with
    ``write_figures(result, config, out_dir)``; returns (the run's result, the summary)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    visualizer = None
    if meshcat is not None:
        visualizer = TrialVisualizer(meshcat, realtime_rate, config.simulation.visualization_config)
    result = run(config, visualizer=visualizer, progress=progress, model=model, options=options)
    if options.logs:
        write_logs(out_dir / "logs", result.logs)
    summary = write_run(
        out_dir,
        result.config,
        result.summary,
        result.logs,
        lambda d: write_figures(result, result.config, d),
    )
    return result, summary


def write_logs(folder: Path, logs: dict[str, TrialLog]) -> None:
    """Each trial's time series as ``<trial>.npz``: ``t``, ``x``, ``v`` and every logged series
    (``patient_force``, ``environment_force``, ``assistance_force``, ``tank``, ``potential``,
    ``kinetic_energy`` … where the experiment has them)."""
    folder.mkdir(parents=True, exist_ok=True)
    for name, log in logs.items():
        arrays = {"t": log.times, "x": log.position, "v": log.velocity}
        arrays.setdefault("patient_force", log.patient_force)
        for key, values in log.series.items():
            arrays.setdefault(
                key,
                np.asarray(values).squeeze()
                if np.ndim(values) == 2 and np.shape(values)[1] == 1
                else values,
            )
        buffer = io.BytesIO()
        np.savez_compressed(buffer, **arrays)
        write_bytes_atomically(
            folder / (re.sub(r"[^A-Za-z0-9_.+-]", "_", name) + ".npz"), buffer.getvalue()
        )


def _yaml_spelling(value):
    """``value`` with each non-finite number as the experiment file spells it (``.nan``,
    ``.inf``, ``-.inf``): a fault campaign's values, kept in strict JSON."""
    if is_drake_struct(type(value)):
        return _yaml_spelling(drake_config_plain(value))
    if isinstance(value, dict):
        return {key: _yaml_spelling(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [_yaml_spelling(item) for item in value]
    if isinstance(value, float) and not np.isfinite(value):
        return ".nan" if np.isnan(value) else (".inf" if value > 0 else "-.inf")
    return value


def write_run(out_dir: Path, config, summary: dict, logs: dict[str, TrialLog], figures) -> dict:
    """Write a run: the figures (``figures(out_dir)`` returns their names), one Meshcat
    replay per trial that recorded one, and ``result.json`` with the configuration used."""
    summary = dict(summary)
    summary["figures"] = figures(out_dir)
    replays = {}
    for name, log in logs.items():
        if log.replay_html is not None:
            replays[name] = "replay_" + re.sub(r"[^A-Za-z0-9_.+-]", "_", name) + ".html"
            write_atomically(out_dir / replays[name], log.replay_html)
    summary["replays"] = replays
    tuned = {name: log.tuning for name, log in logs.items() if log.tuning}
    if tuned:
        summary["live_tuning"] = tuned  # the run no longer follows the configuration alone
    summary["config"] = _yaml_spelling(asdict(config))
    RunResult.from_json(summary)  # the schema every reader relies on, checked before writing
    write_json(out_dir / "result.json", summary)
    return summary
