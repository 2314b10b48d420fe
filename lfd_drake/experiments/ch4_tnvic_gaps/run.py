"""Chapter 4 experiment in simulation: the TNVIC gap game (thesis §4.3, figs. 4.7–4.10).

(1) the TENS patient alone, (2) cooperative demonstrations with a therapist, (3) GMM/GMR
learning, (4) TNVIC-assisted trials, (5) the worst case: F_P,max along the four T–N diagonals.
Parameters live in ``diagrams/ch4_tnvic_gaps.yaml``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from lfd_drake.experiments.ch4_tnvic_gaps import MODEL_KIND
from lfd_drake.experiments.ch4_tnvic_gaps.trial_diagram import (
    GapTrialDiagram,
    gap_trial_diagram,
    injected_faults,
)
from lfd_drake.experiments.common import (
    LearningConfig,
    RunOptions,
    SimulationConfig,
    TrialLog,
    chatter_metrics,
    check_model,
    deviation_metrics,
    fault_events,
    injected_fault_keys,
    injected_fault_report,
    learn,
    no_chatter,
    run_and_write_experiment,
    therapist_reference,
)
from lfd_drake.experiments.human_configs import TensPatientConfig, VaryingTherapistConfig
from lfd_drake.experiments.kept_diagrams import run_trial
from lfd_drake.experiments.reference_path import SmoothPath
from lfd_drake.learning import Gmr, TnvicParameters
from lfd_drake.learning.learned_models import GmrModel
from lfd_drake.station.live_tuning import tnvic_tunables
from lfd_drake.station.robots import RobotDescription
from lfd_drake.station.visualization import TrialVisualizer
from lfd_drake.systems.controllers.position_controller import PidGains
from lfd_drake.systems.environment.gap_game import Gap, GapGame
from lfd_drake.systems.humans import (
    SampledReference,
)
from lfd_drake.systems.safety.fault_injection import SignalFault, check_signals

# ----------------------------------------------------------------------------- configuration


@dataclass(frozen=True)
class GapConfig:
    centre: tuple[float, float]
    wall_angle_deg: float
    width: float
    wall_length: float = 0.06


@dataclass(frozen=True)
class GameConfig:
    start: tuple[float, float]
    goal: tuple[float, float]
    gaps: dict[str, GapConfig]
    path_waypoints: tuple[tuple[float, float], ...]
    goal_radius: float = 0.01
    cursor_radius: float = 0.005

    def game(self) -> GapGame:
        gaps = tuple(
            Gap(g.centre, np.deg2rad(g.wall_angle_deg), g.width, g.wall_length)
            for g in self.gaps.values()
        )
        return GapGame(self.start, self.goal, gaps, self.goal_radius, self.cursor_radius)


@dataclass(frozen=True)
class ControllerConfig:
    pid: PidGains = field(default_factory=PidGains)
    max_force: float = 40.0
    workspace_lower: tuple[float, float] = (-0.25, -0.15)
    workspace_upper: tuple[float, float] = (0.25, 0.15)


@dataclass(frozen=True)
class CriteriaConfig:
    patient_alone_fails: bool = True
    assisted_all_succeed: bool = True
    worst_case_max_total_wall_contacts: int = 1
    max_force_sign_flip_fraction: float = 0.05  # chatter: see common.sign_flip_fraction
    max_k: int | None = None  # BIC's K at most this (learning from the simulated demos only)


@dataclass(frozen=True)
class Ch4Config:
    experiment: str
    game: GameConfig
    patient: TensPatientConfig
    seed: int = 0
    demonstrations: int = 5
    assisted_trials: int = 3
    patient_alone_trials: int = 3  # the thesis runs the patient alone three times (§4.3.2)
    worst_case_force: float = 10.0
    simulation: SimulationConfig = field(default_factory=SimulationConfig)
    therapist: VaryingTherapistConfig = field(default_factory=VaryingTherapistConfig)
    learning: LearningConfig = field(default_factory=LearningConfig)
    tnvic: TnvicParameters = field(default_factory=TnvicParameters)  # Table 4.1
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    criteria: CriteriaConfig = field(default_factory=CriteriaConfig)
    faults: tuple[SignalFault, ...] = ()  # injected sensor faults, in the assisted trials
    robot: RobotDescription | None = None  # the Quanser robot when absent
    NAME: ClassVar[str] = "ch4_tnvic_gaps"  # the experiment this configuration runs

    def __post_init__(self) -> None:
        check_signals(self.faults, ("patient_force",), self.experiment)
        if self.experiment != self.NAME:
            raise ValueError(f"experiment must be {self.NAME!r}, got {self.experiment!r}")
        if self.patient_alone_trials < 1:
            raise ValueError("patient_alone_trials must be ≥ 1")
        if self.demonstrations < 2:
            raise ValueError("demonstrations must be ≥ 2 (variability needs several trials)")
        if self.learning.covariance not in ("exact", "thesis"):
            raise ValueError("learning.covariance must be 'exact' or 'thesis'")


# ----------------------------------------------------------------------------- trials


def simulate_trial(
    config: Ch4Config,
    name: str,
    kind: str,
    rng: np.random.Generator,
    *,
    reference: SampledReference | None = None,
    gmr_source: tuple[Gmr, tuple[float, float]] | None = None,
    worst_case_force_tn: NDArray[np.float64] | None = None,
    visualizer: TrialVisualizer | None = None,
    probe=None,
    patient_forces: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None,
    voluntary: dict | None = None,
    stiffness_scale=None,
) -> TrialLog:
    """Simulate the trial for ``simulation.trial_duration`` on its kind's Diagram (built once
    and kept: :mod:`.trial_diagram`) and log it (``probe(diagram,
    simulator)`` first, when given: see ``lfd_drake.analysis.check``). In an assisted trial,
    ``patient_forces`` (times (N,), forces (N, 2)) replaces the TENS patient by that recorded
    profile; with it, or a ``visualizer``, the Diagram is built for this trial alone.

    ``kind``: "patient_alone" (passive robot), "demonstration" (patient and therapist on a
    passive robot), "assisted" (TENS patient, TNVIC), "worst_case" (constant T–N force, TNVIC)
    or "repetition" (the TENS patient with its own ``voluntary`` effort, the TNVIC's stiffness
    scaled by ``stiffness_scale``: :mod:`lfd_drake.experiments.ch4_adaptation`).
    """
    sim = config.simulation
    game = config.game.game()
    trial = {
        "reference": reference,
        "gmr_source": gmr_source,
        "worst_case_force_tn": worst_case_force_tn,
        "voluntary": voluntary,
        "stiffness_scale": stiffness_scale,
    }
    if visualizer is None and patient_forces is None:
        built = gap_trial_diagram(config, kind, **trial)
    else:
        built = GapTrialDiagram.build(
            config, kind, **trial, visualizer=visualizer, patient_forces=patient_forces
        )
    assistance = built.assistance
    simulator = built.simulator(config, rng, **trial)
    tuning = None
    if visualizer is not None and assistance is not None:
        tuning = (name, tnvic_tunables(assistance.tnvic))
    logs = run_trial(built, simulator, sim.trial_duration, visualizer, tuning, probe)
    states = logs["state"].data().T
    faults = sum(
        int(np.count_nonzero(logs[key].data()))
        for key in ("tnvic_fault", "controller_fault")
        if key in logs
    )
    outcome = game.outcome(states[:, :2])  # judged from the 1 kHz log, after the trial
    outcome["fault_events"] = fault_events(
        logs["state"].sample_times(),
        {
            stage: logs[key].data().T
            for stage, key in (
                ("tnvic", "tnvic_fault"),
                ("position_controller", "controller_fault"),
            )
            if key in logs
        },
    )
    outcome["injected_faults"] = injected_fault_report(
        logs["state"].sample_times(),
        injected_faults(config, kind),
        outcome["fault_events"],
        np.linalg.norm(states[:, 2:4], axis=1),
    )
    return TrialLog(
        name=name,
        kind=kind,
        times=logs["state"].sample_times(),
        position=states[:, :2],
        velocity=states[:, 2:],
        patient_force=logs["patient_force"].data().T,
        outcome=outcome,
        faults=faults,
        series={
            key: logs[key].data().T
            for key in ("desired", "stiffness", "therapist_force", "commanded_force")
            if key in logs
        },
        replay_html=visualizer.finish(name) if visualizer is not None else None,
        tuning=visualizer.tuning_changes if visualizer is not None else [],
    )


# ----------------------------------------------------------------------------- learning & metrics


def trial_summary(log: TrialLog, gmr: Gmr, time_range: tuple[float, float], goal) -> dict:
    """The per-trial keys of ``result.json``; deviations are from the learned target."""
    return {
        "name": log.name,
        "kind": log.kind,
        "success": bool(log.outcome["success"]),
        "reached_goal": bool(log.outcome["reached_goal"]),
        "wall_contacts": int(log.outcome["wall_contacts"]),
        "min_wall_clearance_m": float(log.outcome["min_clearance_m"]),
        "final_distance_to_goal_m": float(np.linalg.norm(log.position[-1] - np.asarray(goal))),
        **deviation_metrics(log, gmr, time_range),
        **chatter_metrics(log, ("therapist_force",)),
        "faults": int(log.faults),
        "fault_events": log.outcome["fault_events"],
        **injected_fault_keys(log),
    }


def worst_case_directions(force: float) -> list[NDArray[np.float64]]:
    """F_P,max along the four T–N diagonals: (±F/√2, ±F/√2) (fig. 4.10; docs §5: 7.07, not 7.14)."""
    component = force / np.sqrt(2.0)
    return [component * np.array(signs) for signs in ((1, 1), (1, -1), (-1, 1), (-1, -1))]


@dataclass
class Ch4Result:
    """Everything the experiment produced: trial logs, the learned model and the summary."""

    summary: dict
    logs: dict[str, TrialLog]
    gmm: object
    gmr: Gmr
    time_range: tuple[float, float]
    demonstration_data: NDArray[np.float64]
    config: Ch4Config  # as run (a given model's covariance method replaces the YAML's)


def run(
    config: Ch4Config,
    visualizer: TrialVisualizer | None = None,
    progress=None,
    model: GmrModel | None = None,
    options: RunOptions = RunOptions(),
) -> Ch4Result:
    """Run the five phases; ``progress(message)`` is told as each trial starts. With a
    learned ``model`` (a user's), phases (2) and (3) are skipped and the model is used.

    Seeds: one child of ``SeedSequence(config.seed)`` per trial, in a fixed order, so each
    trial's randomness depends only on the seed and its place in the experiment.
    """
    if options.trials is not None:
        raise ValueError("--trials: this experiment runs its phases whole; give no --trials")
    say = progress or (lambda message: None)
    children = np.random.SeedSequence(config.seed).spawn(
        1 + 2 * config.demonstrations + config.assisted_trials + config.patient_alone_trials - 1
    )
    # The further patient-alone trials take the last seeds, so the others keep theirs.
    seeds = iter(children[: len(children) - config.patient_alone_trials + 1])
    alone_seeds = children[len(children) - config.patient_alone_trials + 1 :]
    path = SmoothPath.through(config.game.path_waypoints)
    logs: dict[str, TrialLog] = {}

    def trial(name, kind, seed=None, **kwargs):
        say(name)
        if kind == "worst_case":
            rng = np.random.default_rng(0)
        else:
            rng = np.random.default_rng(next(seeds) if seed is None else seed)
        logs[name] = simulate_trial(config, name, kind, rng, visualizer=visualizer, **kwargs)
        return logs[name]

    trial("patient_alone", "patient_alone")
    for j, seed in enumerate(alone_seeds):
        trial(f"patient_alone_{j + 2}", "patient_alone", seed=seed)
    simulated = model is None  # learning from this run's own demonstrations
    if simulated:
        demos = []
        for j in range(config.demonstrations):
            reference_rng = np.random.default_rng(next(seeds))
            demos.append(
                trial(
                    f"demonstration_{j + 1}",
                    "demonstration",
                    reference=therapist_reference(
                        config.therapist,
                        path,
                        [g.centre for g in config.game.gaps.values()],
                        config.simulation.time_step,
                        reference_rng,
                    ),
                )
            )
        say("learning")
        model = learn(demos, config.learning, config.seed)
    else:
        check_model(model, MODEL_KIND, config.experiment)
        config = replace(config, learning=replace(config.learning, covariance=model.covariance))
        for _ in range(2 * config.demonstrations):  # the assisted trials keep their seeds
            next(seeds)
    gmm, gmr, time_range, data = model.gmm, model.gmr, model.time_range, model.data

    for j in range(config.assisted_trials):
        trial(
            f"assisted_{j + 1}",
            "assisted",
            gmr_source=(gmr, time_range),
            patient_forces=options.patient_forces,
        )
    for force in worst_case_directions(config.worst_case_force):
        trial(
            f"worst_case_T{force[0]:+.2f}_N{force[1]:+.2f}",
            "worst_case",
            gmr_source=(gmr, time_range),
            worst_case_force_tn=force,
        )

    trials = [trial_summary(log, gmr, time_range, config.game.goal) for log in logs.values()]
    by_kind = lambda kind: [t for t in trials if t["kind"] == kind]  # noqa: E731
    criteria = config.criteria
    checks = {}
    if criteria.patient_alone_fails:
        checks["patient_alone_fails"] = not any(t["success"] for t in by_kind("patient_alone"))
    if criteria.assisted_all_succeed:
        checks["assisted_all_succeed"] = all(t["success"] for t in by_kind("assisted"))
    worst_contacts = sum(t["wall_contacts"] for t in by_kind("worst_case"))
    checks["worst_case_total_wall_contacts_within_limit"] = (
        worst_contacts <= criteria.worst_case_max_total_wall_contacts
    )
    checks["no_faults"] = all(t["faults"] == 0 for t in trials)
    checks["no_chatter"] = no_chatter(trials, criteria.max_force_sign_flip_fraction)
    if criteria.max_k is not None and simulated:
        checks["k_at_most_max_k"] = gmm.n_components <= criteria.max_k
    summary = {
        "experiment": config.experiment,
        "seed": config.seed,
        "chosen_k": gmm.n_components,
        "bic": {str(k): v for k, v in gmm.bic.items()},
        "learned_from": model.parameters.get("sources", []),
        "demonstration_samples": int(len(data)),
        "time_range_s": list(time_range),
        "worst_case_total_wall_contacts": worst_contacts,
        "criteria": checks,
        "passed": all(checks.values()),
        "trials": trials,
    }
    return Ch4Result(summary, logs, gmm, gmr, time_range, data, config)


Config = Ch4Config


def run_and_write(config: Ch4Config, out_dir: Path, **options) -> dict:
    """Run the experiment and write ``result.json``, the figures and any Meshcat replays."""
    from lfd_drake.experiments.ch4_tnvic_gaps.figures import write_figures  # matplotlib: 1 s

    result, summary = run_and_write_experiment(run, write_figures, config, out_dir, **options)
    return summary
