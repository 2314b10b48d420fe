"""Chapter 4's TNVIC over a therapy session: assistance that fades as the patient improves
(the thesis's future work, its conclusion items 2 and 3; docs/adaptation.md).

The therapist's demonstrations are learned once (GMM/GMR, as ``ch4_tnvic_gaps``); then each
session repeats the TNVIC-assisted gap game with a patient who changes across repetitions
(:mod:`lfd_drake.experiments.patient_progress`), and between repetitions the
:class:`~lfd_drake.learning.adaptation.AdaptationLaw` scales each segment's k_T and k_N
from the error made there. Within a repetition the scale is fixed.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import ClassVar

import numpy as np

from lfd_drake.experiments.ch4_tnvic_gaps.run import Ch4Config, simulate_trial, trial_summary
from lfd_drake.experiments.common import (
    RunOptions,
    TrialLog,
    check_model,
    deviations_from_target,
    learn,
    run_and_write_experiment,
    therapist_reference,
)
from lfd_drake.experiments.patient_progress import PatientProgress
from lfd_drake.experiments.reference_path import SmoothPath
from lfd_drake.learning import rotation, tnvic_schedule
from lfd_drake.learning.adaptation import (
    AdaptationLaw,
    ScaleSchedule,
    segment_means,
    segment_of,
)
from lfd_drake.systems.controllers.gmr_trajectory_source import held_tangent_angles
from lfd_drake.systems.humans import SampledReference

NAME = "ch4_adaptation"


@dataclass(frozen=True)
class VoluntaryConfig:
    """The patient's own effort at full strength: a grip of ``stiffness`` (N/m) and
    ``damping`` (N s/m) towards the learned movement μ̂(t), limited to ``max_force`` (N)."""

    stiffness: float = 150.0
    damping: float = 10.0
    max_force: float = 4.0

    def __post_init__(self) -> None:
        if not (self.stiffness >= 0.0 and self.damping >= 0.0 and self.max_force >= 0.0):
            raise ValueError("stiffness, damping and max_force must be ≥ 0")


@dataclass(frozen=True)
class SessionConfig:
    """One therapy session: ``repetitions`` of the assisted game by ``patient``, the
    stiffness adapted by ``law`` (the file's ``law`` when absent)."""

    name: str
    patient: PatientProgress = field(default_factory=PatientProgress)
    law: AdaptationLaw | None = None
    adapt: bool = True  # False: every repetition at the learned stiffness (a control)


@dataclass(frozen=True)
class AdaptationCriteriaConfig:
    """Per adapted learner session: the assistance of the last five repetitions at most
    ``max_assistance_ratio`` of the first five's, and at least ``min_success_rate`` of its
    repetitions succeed. Per adapted tiring session: the last five's assistance A above
    ``1 + min_rise_share (m̄_last / m̄_least − 1)`` × the least A of any five running
    repetitions, m̄ the impairment's mean over the same five: the assistance rises by more
    than that share of what the impairment rose (at the learned stiffness A ∝ m, the whole of
    it; a law that lets the assistance fade with the fatigue, none). Between two adapted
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


@dataclass(frozen=True)
class Ch4AdaptationConfig(Ch4Config):
    repetitions: int = 30
    sessions: tuple[SessionConfig, ...] = (SessionConfig("learner", PatientProgress("learner")),)
    law: AdaptationLaw = field(default_factory=AdaptationLaw)
    voluntary: VoluntaryConfig = field(default_factory=VoluntaryConfig)
    adaptation_criteria: AdaptationCriteriaConfig = field(default_factory=AdaptationCriteriaConfig)
    NAME: ClassVar[str] = NAME

    def __post_init__(self) -> None:
        super().__post_init__()
        if not 1 <= self.repetitions <= 500:
            raise ValueError(f"repetitions must be in [1, 500], got {self.repetitions}")
        if not self.sessions:
            raise ValueError("sessions: give at least one session")


Config = Ch4AdaptationConfig


@dataclass
class Ch4AdaptationResult:
    summary: dict
    logs: dict[str, TrialLog]  # the first and last repetition of each session
    model: object
    config: Ch4AdaptationConfig


def segment_sigma(model, config, law: AdaptationLaw) -> np.ndarray:
    """The demonstrated σ_T, σ_N (4.11) averaged over each of the law's segments."""
    times = np.arange(*model.time_range, 0.01)
    frames = rotation(held_tangent_angles(model.gmr, model.time_range, times))
    sigma = tnvic_schedule(
        model.gmr.covariance(times, config.learning.covariance), frames, config.tnvic
    ).standard_deviation
    return segment_means(sigma, segment_of(times, model.time_range, law.segments), law.segments)


def repetition_errors(log: TrialLog, model, law: AdaptationLaw) -> np.ndarray:
    """(S, 2): each segment's RMS tangential and normal deviation from μ̂(t)."""
    deviation = deviations_from_target(model.gmr, model.time_range, log.times, log.position)
    segment = segment_of(log.times, model.time_range, law.segments)
    return segment_means(deviation, segment, law.segments, rms=True)


def assistance_metrics(log: TrialLog, time_step: float) -> dict:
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


def _patient_config(config, impairment: float):
    """The file's TENS patient with its wrong intent and tremor scaled by ``impairment``."""
    p = config.patient
    return replace(
        config,
        patient=replace(
            p,
            intent_gain=impairment * p.intent_gain,
            max_intent_force=impairment * p.max_intent_force,
            tremor=replace(p.tremor, amplitude=impairment * p.tremor.amplitude),
        ),
    )


def run_session(
    config, session: SessionConfig, model, reference, seeds, say, visualizer=None
) -> tuple:
    """One session's repetitions: their rows and the logs of the first and last (recorded
    for Meshcat by ``visualizer`` when given)."""
    law = session.law or config.law
    sigma = segment_sigma(model, config, law)
    deadband = law.deadband(sigma)
    progress, state = session.patient, session.patient.initial()
    scale = law.initial()
    rows, logs, first_assistance = [], {}, None
    for r in range(1, config.repetitions + 1):
        name = f"{session.name}_{r:02d}"
        say(name)
        impairment, effort = progress.applied(state)
        log = simulate_trial(
            _patient_config(config, impairment),
            name,
            "repetition",
            np.random.default_rng(seeds[r - 1]),
            gmr_source=(model.gmr, model.time_range),
            voluntary=voluntary_effort(config, reference, effort),
            stiffness_scale=ScaleSchedule.over(model.time_range, scale),
            visualizer=visualizer if r in (1, config.repetitions) else None,
        )
        errors = repetition_errors(log, model, law)
        assistance = assistance_metrics(log, config.simulation.time_step)
        error_in_deadbands = float(np.nanmean(errors / deadband))
        row = {
            **trial_summary(log, model.gmr, model.time_range, config.game.goal),
            "session": session.name,
            "repetition": r,
            **assistance,
            "rms_tangential_error_m": float(np.sqrt(np.nanmean(errors[:, 0] ** 2))),
            "rms_normal_error_m": float(np.sqrt(np.nanmean(errors[:, 1] ** 2))),
            "error_in_deadbands": error_in_deadbands,
            "scale_tangential": scale[:, 0].tolist(),
            "scale_normal": scale[:, 1].tolist(),
            "least_scale": float(scale.min()),
            "mean_scale": float(scale.mean()),
            "impairment": impairment,
            "effort": effort,
            "patient_state": dict(state),
        }
        rows.append(row)
        if r in (1, config.repetitions):
            logs[name] = log
        if first_assistance is None:
            first_assistance = assistance["assistance_impulse_Ns"]
        if session.adapt:
            scale = law.update(scale, errors, deadband)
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


def learned_model(config, children, say=lambda message: None):
    """The therapist's demonstrations (seeded by the first 2 × ``demonstrations`` of
    ``children``) learned by GMM/GMR, as in ``ch4_tnvic_gaps``."""
    path = SmoothPath.through(config.game.path_waypoints)
    demos = []
    for j in range(config.demonstrations):
        say(f"demonstration_{j + 1}")
        reference = therapist_reference(
            config.therapist,
            path,
            [g.centre for g in config.game.gaps.values()],
            config.simulation.time_step,
            np.random.default_rng(children[2 * j]),
        )
        demos.append(
            simulate_trial(
                config,
                f"demonstration_{j + 1}",
                "demonstration",
                np.random.default_rng(children[2 * j + 1]),
                reference=reference,
            )
        )
    say("learning")
    return learn(demos, config.learning, config.seed)


def learned_movement(config, model) -> SampledReference:
    """μ̂(t) over a trial, sampled at 100 Hz: what the patient's own effort moves along."""
    times = np.arange(0.0, config.simulation.trial_duration, 0.01)
    return SampledReference(times, model.gmr.mean(np.clip(times, *model.time_range)))


def voluntary_effort(config, reference, effort: float) -> dict:
    """The practising patient's grip at ``effort`` (a factor on its full strength)."""
    v = config.voluntary
    return {
        "reference": reference,
        "effort_force": effort * v.max_force,
        "grip_stiffness": v.stiffness,
        "grip_damping": v.damping,
    }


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


def run(
    config: Ch4AdaptationConfig,
    visualizer=None,
    progress=None,
    model=None,
    options: RunOptions = RunOptions(),
) -> Ch4AdaptationResult:
    """Demonstrations and learning (or a given ``model``), then every session.

    Seeds: two children of ``SeedSequence(config.seed)`` per demonstration (its reference,
    its patient), then one per repetition of each session, in order."""
    if options.trials is not None:
        raise ValueError("--trials: this experiment runs its sessions whole; give no --trials")
    say = progress or (lambda message: None)
    children = np.random.SeedSequence(config.seed).spawn(
        2 * config.demonstrations + len(config.sessions) * config.repetitions
    )
    if model is None:
        model = learned_model(config, children, say)
    else:
        check_model(model, "gmr", config.experiment)
        config = replace(config, learning=replace(config.learning, covariance=model.covariance))
    reference = learned_movement(config, model)
    trials, logs, sessions = [], {}, {}
    for i, session in enumerate(config.sessions):
        start = 2 * config.demonstrations + i * config.repetitions
        seeds = children[start : start + config.repetitions]
        rows, kept = run_session(config, session, model, reference, seeds, say, visualizer)
        trials += rows
        logs.update(kept)
        sessions[session.name] = session_summary(rows)
    criteria = session_criteria(config, sessions)
    criteria["no_faults"] = all(t["faults"] == 0 for t in trials)
    criteria["assistance_within_force_limit"] = all(
        t["peak_assistance_force_N"] <= config.controller.max_force + 1e-9 for t in trials
    )
    summary = {
        "experiment": config.experiment,
        "seed": config.seed,
        "chosen_k": model.gmm.n_components,
        "time_range_s": list(model.time_range),
        "sessions": sessions,
        "criteria": criteria,
        "passed": all(criteria.values()),
        "trials": trials,
    }
    return Ch4AdaptationResult(summary, logs, model, config)


def run_and_write(config: Ch4AdaptationConfig, out_dir: Path, **options) -> dict:
    """Run the sessions and write ``result.json`` and the figures."""
    from lfd_drake.experiments.ch4_adaptation.figures import write_figures  # matplotlib: 1 s

    result, summary = run_and_write_experiment(run, write_figures, config, out_dir, **options)
    return summary
