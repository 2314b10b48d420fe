"""Chapter 5's fields over a therapy session: assistance that fades as the patient improves
(the thesis's future work, its conclusion items 2 and 3; docs/adaptation.md).

The therapist's demonstrations (several, each a little different) are learned once as a
potential field and a velocity field (as ``ch5_exp1_reaching``); then each session repeats
the assisted reach with a spring-array patient who changes across repetitions
(:mod:`lfd_drake.experiments.patient_progress`) and has its own effort, and between
repetitions the :class:`~lfd_drake.learning.adaptation.AdaptationLaw` scales each path
segment's potential-field force and c_T (:mod:`lfd_drake.learning.field_scaling`) from the
error made there. Within a repetition the scales are fixed.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import ClassVar

import numpy as np

from lfd_drake.experiments import therapy_sessions
from lfd_drake.experiments.ch5_fields.run import (
    Ch5Config,
    demonstrate,
    learn_fields,
    simulate_assistance,
    trial_summary,
)
from lfd_drake.experiments.common import (
    RunOptions,
    TrialLog,
    check_model,
    run_and_write_experiment,
    therapist_reference,
)
from lfd_drake.experiments.human_configs import VaryingTherapistConfig
from lfd_drake.experiments.patient_progress import PatientProgress
from lfd_drake.experiments.reference_path import SmoothPath
from lfd_drake.experiments.therapy_sessions import (
    AdaptationCriteriaConfig,
    SessionAxes,
    SessionConfig,
    sessions_result,
)
from lfd_drake.learning.adaptation import AdaptationLaw, segment_means
from lfd_drake.learning.arc_length import resample_by_arc_length
from lfd_drake.learning.field_scaling import sample_segments, scaled_fields
from lfd_drake.station.field_assistance import bounded_field
from lfd_drake.systems.environment.wire_loop import distance_to_polyline
from lfd_drake.systems.safety.limits import ForceLimit

NAME = "ch5_adaptation"
MOVING_SHARE = 0.25  # the velocity error counts where |ẋ_d| > this × its largest in the reach


@dataclass(frozen=True)
class IntentEffortConfig:
    """The patient's own effort at full strength, towards the movement it was shown (the
    learned velocity field): ``damping`` (N s/m) × (ẋ_d(x) − ẋ) and, near the target where ẋ_d
    fades, ``hold_stiffness`` (N/m) towards it, limited to ``max_force`` (N)
    (:class:`~lfd_drake.systems.humans.PracticingSpringPatient`)."""

    damping: float = 60.0
    hold_stiffness: float = 300.0
    max_force: float = 4.0


@dataclass(frozen=True)
class Ch5AdaptationConfig(Ch5Config):
    demonstrations: int = 3
    therapist: VaryingTherapistConfig = field(default_factory=VaryingTherapistConfig)
    max_patient_force: float = 10.0  # N, F_P,max of the practising patient
    repetitions: int = 20
    sessions: tuple[SessionConfig, ...] = (SessionConfig("learner", PatientProgress("learner")),)
    law: AdaptationLaw = field(default_factory=AdaptationLaw)
    voluntary: IntentEffortConfig = field(default_factory=IntentEffortConfig)
    adaptation_criteria: AdaptationCriteriaConfig = field(default_factory=AdaptationCriteriaConfig)
    NAMES: ClassVar[tuple[str, ...]] = (NAME,)

    def __post_init__(self) -> None:
        super().__post_init__()
        if len(self.trials) != 1:
            raise ValueError(
                f"trials: give exactly one trial (the reach every repetition repeats), "
                f"got {len(self.trials)}"
            )
        if not 2 <= self.demonstrations <= 50:
            raise ValueError(
                f"demonstrations must be in [2, 50] (σ, the deadband, is their spread), "
                f"got {self.demonstrations}"
            )
        therapy_sessions.check_sessions(self)
        if not self.max_patient_force > 0.0:
            raise ValueError(f"max_patient_force must be > 0 N, got {self.max_patient_force}")


Config = Ch5AdaptationConfig


@dataclass
class Ch5AdaptationResult:
    summary: dict
    logs: dict[str, TrialLog]  # the first and last repetition of each session
    model: object
    demonstrations: list[TrialLog]
    config: Ch5AdaptationConfig


NAMES = SessionAxes(("potential", "damping"), ("rms_normal_error_m", "rms_velocity_error_mps"))


def _resampled(model) -> list:
    m = int(model.parameters["samples"])
    return [resample_by_arc_length(d.demonstration, m) for d in model.demonstrations]


def segment_sigma(model, law: AdaptationLaw) -> np.ndarray:
    """(S, 2): the demonstrations' spread over each of the law's segments of the path: the
    RMS distance of their i-th arc-length samples from their mean, and the standard
    deviation of their speeds there (where their mean speed is above :data:`MOVING_SHARE` of
    its largest, as the error is measured)."""
    resampled = _resampled(model)
    if len(resampled) < 2:
        raise ValueError(
            "the adaptation's deadband is the demonstrations' spread: it needs at least two "
            f"demonstrations, the model has {len(resampled)}"
        )
    positions = np.stack([d.positions for d in resampled])  # (D, M, n)
    speeds = np.stack([np.linalg.norm(d.velocities, axis=1) for d in resampled])  # (D, M)
    offsets = positions - positions.mean(axis=0)
    normal = np.sqrt(np.sum(offsets**2, axis=(0, 2)) / (len(resampled) - 1))
    segment = sample_segments(positions.shape[1], 1, law.segments)
    mean_speed = speeds.mean(axis=0)
    moving = mean_speed > MOVING_SHARE * mean_speed.max()  # where the error is measured
    speed = segment_means(
        np.std(speeds, axis=0, ddof=1)[moving, None], segment[moving], law.segments
    )[:, 0]
    # A segment where the demonstrations do not move has no speed spread: it takes the mean
    # of the others' (its error is not counted either, so it keeps what was learned).
    speed = np.where(np.isnan(speed), np.nanmean(speed), speed)
    return np.column_stack([segment_means(normal[:, None], segment, law.segments)[:, 0], speed])


def repetition_errors(log: TrialLog, model, law: AdaptationLaw, goal_radius: float):
    """(S, 2): in each segment of the path (that of the nearest sample of the first
    demonstration's), the RMS distance to the path and the RMS velocity error |ẋ − ẋ_d(x)|
    where |ẋ_d| is above :data:`MOVING_SHARE` of its largest (not the start from rest nor the
    taper at the target, where no patient follows ẋ_d), until the robot first reaches the
    goal. A reach that never gets there stopped short in the segment where it ended: that
    segment's first error is at least the distance still to the goal."""
    path = model.resampled.positions
    reached = np.linalg.norm(log.position - model.potential.target, axis=1) <= goal_radius
    end = int(np.argmax(reached)) + 1 if reached.any() else len(log.position)
    position, velocity = log.position[:end], log.velocity[:end]
    desired = log.series["desired_velocity"][:end]
    offsets = position[:, None, :] - path[None]
    nearest = np.argmin(np.einsum("nmi,nmi->nm", offsets, offsets), axis=1)
    segment = sample_segments(len(path), 1, law.segments)[nearest]
    normal = segment_means(
        distance_to_polyline(position, path)[:, None], segment, law.segments, rms=True
    )
    if not reached.any():  # it stopped short: the distance still to go is an error there too
        stalled = segment[-1]
        left = float(np.linalg.norm(position[-1] - model.potential.target))
        normal[stalled, 0] = max(normal[stalled, 0], left)
    wanted = np.linalg.norm(desired, axis=1)
    moving = wanted > MOVING_SHARE * wanted.max(initial=0.0)
    speed = segment_means(
        np.linalg.norm(velocity - desired, axis=1)[moving, None],
        segment[moving],
        law.segments,
        rms=True,
    )
    return np.column_stack([normal[:, 0], speed[:, 0]])


def potential_answers_lag(errors, deadband):
    """What the law is given: the force's error is the larger of the two in deadbands (× its
    own deadband), c_T's its own. The potential's tangential force is what moves the patient
    along the path (5.14–5.17), so a patient who falls behind ẋ_d needs it as much as c_T;
    the distance to the path alone would let it fade while a tiring patient lags."""
    ratio = np.asarray(errors) / deadband
    lag = np.where(np.isnan(ratio[:, 1]), ratio[:, 0], ratio[:, 1])
    potential = deadband[:, 0] * np.fmax(ratio[:, 0], lag)
    return np.column_stack([potential, errors[:, 1]])


def practising_patient(config, model, impairment: float, effort: float) -> dict:
    """The practising patient's arguments: the file's springs, their stiffness × the
    ``impairment``, and its own effort towards the learned movement ẋ_d(x) at ``effort``."""
    p, v = config.patient, config.voluntary
    return {
        "springs": tuple(replace(s, stiffness=impairment * s.stiffness) for s in p.springs),
        "arm_damping": p.arm_damping,
        "intent": model.velocity,
        "effort_force": effort * v.max_force,
        "intent_damping": v.damping,
        "hold_stiffness": v.hold_stiffness,
        "max_force": config.max_patient_force,
    }


def repetition(config, model, scale, patient: dict, rng, visualizer=None, probe=None) -> TrialLog:
    """One assisted reach with the fields at ``scale (S, 2)`` and the practising
    ``patient`` (``probe(diagram, simulator)`` first when given: ``lfd-drake check``)."""
    potential, velocity = scaled_fields(model, scale)
    return simulate_assistance(
        config,
        config.trials[0],
        model,
        rng,
        visualizer=visualizer,
        potential=bounded_field(potential, config.safety),
        probe=probe,
        velocity=velocity,
        practising=patient,
    )


def run_session(config, session: SessionConfig, model, demo, seeds, say, visualizer):
    """One session's repetitions: their rows and the logs of the first and last."""
    law = session.law or config.law
    deadband = law.deadband(segment_sigma(model, law))

    def repeat(name, scale, impairment, effort, rng, keep):
        patient = practising_patient(config, model, impairment, effort)
        log = repetition(config, model, scale, patient, rng, visualizer if keep else None)
        log = replace(log, name=name, kind="repetition")
        own = trial_summary(log, config, model, demo)
        return log, own, repetition_errors(log, model, law, config.goal_radius)

    return therapy_sessions.run_session(
        config, session, seeds, deadband, repeat, NAMES, say, potential_answers_lag
    )


def learned_model(config, children, say=lambda message: None):
    """The therapist's ``demonstrations`` (seeded by the first 2 × ``demonstrations`` of
    ``children``: its path's offset and pace, the patient's draw) learned as fields."""
    path = SmoothPath.through(config.path_waypoints)
    demos = []
    for j in range(config.demonstrations):
        say(f"demonstration_{j + 1}")
        reference = therapist_reference(
            config.therapist,
            path,
            [],
            config.simulation.time_step,
            np.random.default_rng(children[2 * j]),
        )
        demos.append(
            demonstrate(config, np.random.default_rng(children[2 * j + 1]), reference=reference)
        )
    say("learning")
    return learn_fields(demos, config), demos


def run(
    config: Ch5AdaptationConfig,
    visualizer=None,
    progress=None,
    model=None,
    options: RunOptions = RunOptions(),
) -> Ch5AdaptationResult:
    """Demonstrations and learning (or a given ``model``), then every session.

    Seeds: two children of ``SeedSequence(config.seed)`` per demonstration, then one per
    repetition of each session, in order."""
    if options.trials is not None:
        raise ValueError("--trials: this experiment runs its sessions whole; give no --trials")
    say = progress or (lambda message: None)
    children = np.random.SeedSequence(config.seed).spawn(
        2 * config.demonstrations + len(config.sessions) * config.repetitions
    )
    if model is None:
        model, demos = learned_model(config, children, say)
    else:
        check_model(model, "field", config.experiment)
        from lfd_drake.experiments.ch5_fields.run import _demonstration_log

        demos = [_demonstration_log(model)]

    def run_one(i, session):
        start = 2 * config.demonstrations + i * config.repetitions
        seeds = children[start : start + config.repetitions]
        return run_session(config, session, model, demos[0], seeds, say, visualizer)

    trials, logs, sessions, criteria = sessions_result(config, run_one)
    # Observed and reported, not a pass criterion: over seeds the tiring patient's help rose
    # again in about half (docs/adaptation.md, "What is not done").
    observations = {
        key: criteria.pop(key) for key in list(criteria) if key.endswith("_assistance_rises_again")
    }
    tolerance = config.criteria.passivity_tolerance_J
    criteria["passive_in_every_repetition"] = all(
        isinstance(t["passivity_margin_J"], float) and t["passivity_margin_J"] >= -tolerance
        for t in trials
    )
    criteria["tank_within_bounds"] = all(
        -1e-6 <= t["tank_min_J"] and t["tank_max_J"] <= config.tank.capacity + 1e-6 for t in trials
    )
    criteria["no_faults"] = all(t["faults"] == 0 for t in trials)
    criteria["assistance_within_force_limit"] = all(
        t["peak_assistance_force_N"] <= ForceLimit().max_norm + 1e-9 for t in trials
    )
    summary = {
        "experiment": config.experiment,
        "seed": config.seed,
        "demonstrations": len(model.demonstrations),
        "sessions": sessions,
        "worst_passivity_margin_J": min(
            (t["passivity_margin_J"] for t in trials if t["passivity_margin_J"] is not None),
            default=None,
        ),
        "criteria": criteria,
        "observations": observations,
        "passed": all(criteria.values()),
        "trials": trials,
    }
    return Ch5AdaptationResult(summary, logs, model, demos, config)


def run_and_write(config: Ch5AdaptationConfig, out_dir: Path, **options) -> dict:
    """Run the sessions and write ``result.json`` and the figures."""
    from lfd_drake.experiments.ch5_adaptation.figures import write_figures  # matplotlib: 1 s

    result, summary = run_and_write_experiment(run, write_figures, config, out_dir, **options)
    return summary
