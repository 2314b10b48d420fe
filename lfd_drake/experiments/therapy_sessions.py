"""Therapy sessions: a task repeated by a patient who changes from one repetition to the next,
its learned assistance scaled segment by segment between repetitions by an
:class:`~lfd_drake.learning.adaptation.AdaptationLaw` (docs/adaptation.md). What every
adaptation experiment shares: the session and criteria configuration, the loop over
repetitions, the assistance measured, the session's summary and its criteria."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from lfd_drake.experiments.patient_progress import PatientProgress
from lfd_drake.learning.adaptation import AdaptationLaw


@dataclass(frozen=True)
class VoluntaryConfig:
    """The patient's own effort at full strength: a grip of ``stiffness`` (N/m) and
    ``damping`` (N s/m) towards the learned movement, limited to ``max_force`` (N)."""

    stiffness: float = 150.0
    damping: float = 10.0
    max_force: float = 4.0

    def __post_init__(self) -> None:
        if not (self.stiffness >= 0.0 and self.damping >= 0.0 and self.max_force >= 0.0):
            raise ValueError("stiffness, damping and max_force must be ≥ 0")


@dataclass(frozen=True)
class SessionConfig:
    """One therapy session: ``repetitions`` of the assisted task by ``patient``, the
    assistance adapted by ``law`` (the file's ``law`` when absent)."""

    name: str
    patient: PatientProgress = field(default_factory=PatientProgress)
    law: AdaptationLaw | None = None
    adapt: bool = True  # False: every repetition with the learned assistance (a control)


@dataclass(frozen=True)
class AdaptationCriteriaConfig:
    """Per adapted learner session: the assistance of the last five repetitions at most
    ``max_assistance_ratio`` of the first five's, and at least ``min_success_rate`` of its
    repetitions succeed. Per adapted tiring session: the last five's assistance A above
    ``1 + min_rise_share (m̄_last / m̄_least − 1)`` × the least A of any five running
    repetitions, m̄ the impairment's mean over the same five: the assistance rises by more
    than that share of what the impairment rose (at the learned assistance A ∝ m, the whole
    of it; a law that lets the assistance fade with the fatigue, none). Between two adapted
    slacker sessions: the slacker's effort over the last five under the law that relaxes
    faster (smaller forgetting factor) at least ``min_slacking_difference`` above its effort
    under the slower one."""

    max_assistance_ratio: float = 0.5
    min_success_rate: float = 0.95
    min_rise_share: float = 0.5
    min_slacking_difference: float = 0.15

    def __post_init__(self) -> None:
        for name, low, high in (
            ("max_assistance_ratio", 0.0, 1.0),
            ("min_success_rate", 0.0, 1.0),
            ("min_rise_share", 0.0, 1.0),
            ("min_slacking_difference", 0.0, 1.0),
        ):
            value = getattr(self, name)
            if not low <= value <= high:
                raise ValueError(f"{name} must be in [{low:g}, {high:g}], got {value}")


def check_sessions(config) -> None:
    """An adaptation configuration's ``repetitions`` (1 … 500) and ``sessions`` (≥ 1)."""
    if not 1 <= config.repetitions <= 500:
        raise ValueError(f"repetitions must be in [1, 500], got {config.repetitions}")
    if not config.sessions:
        raise ValueError("sessions: give at least one session")


def assistance_metrics(log, time_step: float) -> dict:
    """The robot's help in a repetition: the positive work of its commanded force F_c on the
    hand (J), its impulse ∫|F_c| dt (N s) and its peak (N)."""
    force = log.series["commanded_force"]
    power = np.sum(force * log.velocity, axis=1)
    norm = np.linalg.norm(force, axis=1)
    return {
        "assistance_energy_J": float(np.sum(np.maximum(power, 0.0)) * time_step),
        "assistance_impulse_Ns": float(np.sum(norm) * time_step),
        "peak_assistance_force_N": float(norm.max()),
    }


@dataclass(frozen=True)
class SessionAxes:
    """How an experiment names its two scaled axes and the two errors that set them: the
    row keys ``scale_<axes[k]>`` and ``error_keys[k]`` (each segment's error's RMS)."""

    axes: tuple[str, str]
    error_keys: tuple[str, str]


# repeat(name, scale (S, 2), impairment, effort, rng, keep) → (log, the row's own keys,
# each segment's error (S, 2)); ``keep``: the first or last repetition (recorded for Meshcat).
Repeat = Callable[..., tuple]


def run_session(
    config,
    session: SessionConfig,
    seeds,
    deadband: np.ndarray,
    repeat: Repeat,
    names: SessionAxes,
    say=lambda message: None,
    law_errors=None,
) -> tuple[list[dict], dict]:
    """One session's ``config.repetitions``: their rows and the logs of the first and last.
    Between repetitions the session's law (the file's when it has none) updates the scale
    from each segment's error against ``deadband`` (unless the session does not adapt) and
    the patient's state from the repetition; ``law_errors(errors, deadband)``, when given, is
    what the law is given instead of the errors measured (the rows keep those)."""
    law, repetitions = session.law or config.law, config.repetitions
    time_step = config.simulation.time_step
    progress, state = session.patient, session.patient.initial()
    scale = law.initial()
    rows, logs, first_assistance = [], {}, None
    for r in range(1, repetitions + 1):
        name = f"{session.name}_{r:02d}"
        say(name)
        impairment, effort = progress.applied(state)
        keep = r in (1, repetitions)
        log, own, errors = repeat(
            name, scale, impairment, effort, np.random.default_rng(seeds[r - 1]), keep
        )
        assistance = assistance_metrics(log, time_step)
        error_in_deadbands = float(np.nanmean(errors / deadband))
        first_axis, second_axis = names.axes
        row = {
            **own,
            "session": session.name,
            "repetition": r,
            **assistance,
            names.error_keys[0]: float(np.sqrt(np.nanmean(errors[:, 0] ** 2))),
            names.error_keys[1]: float(np.sqrt(np.nanmean(errors[:, 1] ** 2))),
            "error_in_deadbands": error_in_deadbands,
            f"scale_{first_axis}": scale[:, 0].tolist(),
            f"scale_{second_axis}": scale[:, 1].tolist(),
            "least_scale": float(scale.min()),
            "mean_scale": float(scale.mean()),
            "impairment": impairment,
            "effort": effort,
            "patient_state": dict(state),
        }
        rows.append(row)
        if keep:
            logs[name] = log
        if first_assistance is None:
            first_assistance = assistance["assistance_impulse_Ns"]
        if session.adapt:
            given = errors if law_errors is None else law_errors(errors, deadband)
            scale = law.update(scale, given, deadband)
        state = progress.after(
            state, r, error_in_deadbands, assistance["assistance_impulse_Ns"], first_assistance
        )
    return rows, logs


def first_and_last(rows: list[dict], key: str, count: int = 5) -> tuple[float, float]:
    """The mean of ``key`` over the first and over the last ``count`` repetitions."""
    count = min(count, len(rows))
    values = [row[key] for row in rows]
    return float(np.mean(values[:count])), float(np.mean(values[-count:]))


def session_summary(rows: list[dict]) -> dict:
    """What a session gave: assistance and error of its first and last five repetitions,
    its success rate, the patient's effort, the least scale reached, and the five running
    repetitions of least assistance (their mean assistance and impairment, beside the last
    five's impairment)."""
    summary = {"success_rate": float(np.mean([row["success"] for row in rows]))}
    for key in ("assistance_impulse_Ns", "assistance_energy_J", "rms_normal_error_m", "effort"):
        first, last = first_and_last(rows, key)
        summary[f"first_five_{key}"], summary[f"last_five_{key}"] = first, last
    summary["least_scale"] = min(row["least_scale"] for row in rows)
    window = min(5, len(rows))
    running = np.convolve(
        [row["assistance_impulse_Ns"] for row in rows], np.ones(window) / window, mode="valid"
    )
    least = int(np.argmin(running))  # the five running repetitions of least assistance
    summary["least_five_assistance_impulse_Ns"] = float(running[least])
    impairment = [row["impairment"] for row in rows]
    summary["least_five_impairment"] = float(np.mean(impairment[least : least + window]))
    summary["last_five_impairment"] = float(np.mean(impairment[-window:]))
    return summary


def session_criteria(config, sessions: dict[str, dict]) -> dict[str, bool]:
    """The sessions' criteria (:class:`AdaptationCriteriaConfig`) from their summaries."""
    c, criteria = config.adaptation_criteria, {}
    adapted = [s for s in config.sessions if s.adapt]
    for session in adapted:
        s = sessions[session.name]
        if session.patient.kind == "learner":
            criteria[f"{session.name}_assistance_falls"] = (
                s["last_five_assistance_impulse_Ns"]
                <= c.max_assistance_ratio * s["first_five_assistance_impulse_Ns"]
            )
            criteria[f"{session.name}_succeeds"] = s["success_rate"] >= c.min_success_rate
        if session.patient.kind == "tiring":
            impairment_rise = s["last_five_impairment"] / s["least_five_impairment"] - 1.0
            criteria[f"{session.name}_assistance_rises_again"] = bool(
                s["last_five_assistance_impulse_Ns"]
                > (1.0 + c.min_rise_share * impairment_rise) * s["least_five_assistance_impulse_Ns"]
            )
    slackers = [s for s in adapted if s.patient.kind == "slacker"]
    if len(slackers) == 2:
        slower, faster = sorted(slackers, key=lambda s: -(s.law or config.law).forgetting)
        criteria["slacking_only_under_the_slower_law"] = (
            sessions[faster.name]["last_five_effort"] - sessions[slower.name]["last_five_effort"]
            >= c.min_slacking_difference
        )
    return criteria


def sessions_result(config, run_one) -> tuple[list[dict], dict, dict, dict]:
    """Every session of ``config`` (``run_one(index, session)`` → its rows and kept logs):
    all the rows, the kept logs, each session's summary and the sessions' criteria."""
    trials, logs, sessions = [], {}, {}
    for i, session in enumerate(config.sessions):
        rows, kept = run_one(i, session)
        trials += rows
        logs.update(kept)
        sessions[session.name] = session_summary(rows)
    return trials, logs, sessions, session_criteria(config, sessions)
