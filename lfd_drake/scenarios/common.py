"""Pieces every experiment shares: the therapist's corrective reference, learning from the
demonstrations, and the per-trial log and metrics."""

from __future__ import annotations

import re
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from lfd_drake.files.atomic import write_atomically, write_json
from lfd_drake.learned_models import GmrModel, learn_gmr_model
from lfd_drake.learning import Gmr, rotation
from lfd_drake.scenarios.reference_path import SmoothPath, bump, walk
from lfd_drake.scenarios.visualization import TrialVisualizer
from lfd_drake.systems.gmr_trajectory_source import held_tangent_angles
from lfd_drake.systems.humans import SampledReference


@dataclass(frozen=True)
class SimulationConfig:
    """The simulator: the discrete plant and controllers' step (1 kHz, as on the hardware),
    the integrator for continuous states (PID integrals, the energy tank), trial length."""

    time_step: float = 1e-3
    integrator: str = "explicit_euler"
    trial_duration: float = 14.0

    def __post_init__(self) -> None:
        if not (self.time_step > 0.0 and self.trial_duration > 0.0):
            raise ValueError("simulation.time_step and trial_duration must be > 0")


@dataclass(frozen=True)
class VariabilityConfig:
    """Standard deviation (m) of the therapist's normal offset from the corrective path."""

    free: float = 0.012
    gaps: float = 0.0015
    after_last_gap: float = 0.002
    gap_width: float = 0.025  # arc length (m) over which the therapist is careful at a gap
    timing: float = 0.05  # relative spread of the therapist's speed


@dataclass(frozen=True)
class TherapistConfig:
    stiffness: float = 2500.0
    damping: float = 100.0
    max_force: float = 40.0
    cruise_speed: float = 0.06
    gap_speed_ratio: float = 0.4
    variability: VariabilityConfig = field(default_factory=VariabilityConfig)


@dataclass(frozen=True)
class LearningConfig:
    sample_period: float = 0.01
    k_min: int = 1
    k_max: int = 12
    covariance: str = "exact"
    bic_correlation_time: float | None = None  # s; None: estimated from the demonstrations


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


def therapist_reference(
    therapist: TherapistConfig,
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
) -> NDArray[np.float64]:
    """R(t) (x − μ̂(t)) in the trajectory source's held frame, ``(N, 2)`` columns [T, N]."""
    theta = held_tangent_angles(gmr, time_range, times)
    return np.einsum(
        "nij,nj->ni", rotation(theta), positions - gmr.mean(np.clip(times, *time_range))
    )


def learn(demos: list[TrialLog], learning: LearningConfig, seed: int) -> GmrModel:
    """GMM (K by BIC) and GMR over the simulated demonstrations (4.1–4.3)."""
    return learn_gmr_model(
        [(demo.times, demo.position) for demo in demos],
        range(learning.k_min, learning.k_max + 1),
        learning.sample_period,
        learning.covariance,
        seed,
        ["simulated demonstrations"],
        correlation_time=learning.bic_correlation_time,
    )


def check_model(model, kind: str, experiment: str, dimension: int = 2) -> None:
    """A user's learned model must be of the kind and dimension the experiment runs on."""
    if model.kind != kind:
        raise ValueError(f"{experiment} runs on a {kind!r} model, the file holds a {model.kind!r}")
    if model.dimension != dimension:
        raise ValueError(
            f"{experiment} is {dimension}-D, the model was learned from "
            f"{model.dimension}-D demonstrations"
        )


def deviation_metrics(log: TrialLog, gmr: Gmr, time_range: tuple[float, float]) -> dict:
    """Largest |tangential| and |normal| deviation from the learned target, and peak force."""
    deviation = deviations_from_target(gmr, time_range, log.times, log.position)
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
) -> tuple[object, dict]:
    """``run(config, …)`` with a Meshcat visualizer when given one, then :func:`write_run` with
    ``write_figures(result, config, out_dir)``; returns (the run's result, the summary)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    visualizer = TrialVisualizer(meshcat, realtime_rate) if meshcat is not None else None
    result = run(config, visualizer=visualizer, progress=progress, model=model)
    summary = write_run(
        out_dir,
        result.config,
        result.summary,
        result.logs,
        lambda d: write_figures(result, result.config, d),
    )
    return result, summary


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
    summary["config"] = asdict(config)
    write_json(out_dir / "result.json", summary)
    return summary
