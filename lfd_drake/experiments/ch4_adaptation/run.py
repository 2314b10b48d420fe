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

from lfd_drake.experiments import therapy_sessions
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
from lfd_drake.experiments.therapy_sessions import (
    AdaptationCriteriaConfig,
    SessionAxes,
    SessionConfig,
    VoluntaryConfig,
    sessions_result,
)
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
class Ch4AdaptationConfig(Ch4Config):
    repetitions: int = 30
    sessions: tuple[SessionConfig, ...] = (SessionConfig("learner", PatientProgress("learner")),)
    law: AdaptationLaw = field(default_factory=AdaptationLaw)
    voluntary: VoluntaryConfig = field(default_factory=VoluntaryConfig)
    adaptation_criteria: AdaptationCriteriaConfig = field(default_factory=AdaptationCriteriaConfig)
    NAME: ClassVar[str] = NAME

    def __post_init__(self) -> None:
        super().__post_init__()
        therapy_sessions.check_sessions(self)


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


NAMES = SessionAxes(("tangential", "normal"), ("rms_tangential_error_m", "rms_normal_error_m"))


def run_session(
    config, session: SessionConfig, model, reference, seeds, say, visualizer=None
) -> tuple:
    """One session's repetitions (:func:`~lfd_drake.experiments.therapy_sessions.run_session`):
    their rows and the logs of the first and last (recorded for Meshcat by ``visualizer``)."""
    law = session.law or config.law
    deadband = law.deadband(segment_sigma(model, config, law))

    def repeat(name, scale, impairment, effort, rng, keep):
        log = simulate_trial(
            _patient_config(config, impairment),
            name,
            "repetition",
            rng,
            gmr_source=(model.gmr, model.time_range),
            voluntary=voluntary_effort(config, reference, effort),
            stiffness_scale=ScaleSchedule.over(model.time_range, scale),
            visualizer=visualizer if keep else None,
        )
        own = trial_summary(log, model.gmr, model.time_range, config.game.goal)
        return log, own, repetition_errors(log, model, law)

    return therapy_sessions.run_session(config, session, seeds, deadband, repeat, NAMES, say)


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

    def run_one(i, session):
        start = 2 * config.demonstrations + i * config.repetitions
        seeds = children[start : start + config.repetitions]
        return run_session(config, session, model, reference, seeds, say, visualizer)

    trials, logs, sessions, criteria = sessions_result(config, run_one)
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
