"""Chapter 5 experiments in simulation: position-indexed assistance with a learned potential
field, a velocity-field controller and its energy tank (thesis §5.4, figs. 5.8–5.18).

One demonstration (a therapist drags the robot, with the patient on it, from A to B) is
learned as a potential field and a velocity field; then each trial runs the assistance from
its own start, with its own environment damping, tangential damping c_T or stiffness scale.
The same module runs the three experiments; ``diagrams/ch5_exp*.yaml`` say which:

- ``ch5_exp1_reaching``: spring-array patient, environment damping absent in the
  demonstration, five start points; all must converge to B, at close to the demonstrated
  speed by the last third of the reach.
- ``ch5_exp2_wire_loop``: the wire-in-the-loop game, four values of c_T; the velocity
  tracking error falls as c_T rises.
- ``ch5_exp3_tens``: tremor in section 1 only; K 200/600 touches the wire, 3× does not; the
  tank fills in section 1 and drains in section 2.

Every trial reports the passivity margin min_t [∫ẋᵀ(F_pa + F_ext) − (V(t) − V(0))].
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from lfd_drake.experiments.ch5_fields import MODEL_KIND
from lfd_drake.experiments.ch5_fields.trial_diagram import (
    AssistanceDiagram,
    add_environment,
    assistance_diagram,
    draw_tremor,
    patient_ports,
)
from lfd_drake.experiments.ch5_fields.velocity_tracking import (
    STRETCHES,
    progress,
    stretch_tracking,
    within,
)
from lfd_drake.experiments.ch5_fields.velocity_tracking import metrics as tracking_metrics
from lfd_drake.experiments.common import (
    RunOptions,
    SimulationConfig,
    TrialLog,
    chatter_metrics,
    check_model,
    fault_events,
    finite_or_null,
    injected_fault_keys,
    injected_fault_report,
    no_chatter,
    run_and_write_experiment,
    therapist_arguments,
)
from lfd_drake.experiments.human_configs import SpringArrayPatientConfig, TherapistConfig
from lfd_drake.experiments.kept_diagrams import run_trial
from lfd_drake.experiments.reference_path import SmoothPath, walk
from lfd_drake.learning.arc_length import Demonstration
from lfd_drake.learning.learned_models import FieldModel, TimedDemonstration, learn_field_model
from lfd_drake.learning.potential_field import PotentialFieldParameters
from lfd_drake.station.field_assistance import bounded_field
from lfd_drake.station.live_tuning import field_tunables
from lfd_drake.station.quanser_rig import QuanserRig
from lfd_drake.station.robots import RobotDescription
from lfd_drake.station.visualization import TrialVisualizer
from lfd_drake.systems.controllers.velocity_field_controller import TankParameters
from lfd_drake.systems.environment.friction import FrictionParameters
from lfd_drake.systems.environment.walls import EnvironmentDamping
from lfd_drake.systems.environment.wire_loop import distance_to_polyline
from lfd_drake.systems.humans import (
    SampledReference,
    Therapist,
)
from lfd_drake.systems.safety.fault_injection import SignalFault, check_signals
from lfd_drake.systems.safety.limits import ForceLimit, SafetyLimits

EXPERIMENTS = ("ch5_exp1_reaching", "ch5_exp2_wire_loop", "ch5_exp3_tens")
STATE_SIGNALS = ("end_effector_position", "end_effector_velocity")  # what the fields read


@dataclass(frozen=True)
class FieldConfig:
    """Table 5.1 (K_min, K_max, σ, Lim) and the number of arc-length samples M."""

    min_stiffness: float = 200.0
    max_stiffness: float = 600.0
    sigma: float = 0.02
    lim: float = 0.03
    samples: int = 100


@dataclass(frozen=True)
class TrialConfig:
    name: str
    start: tuple[float, float]
    environment_damping: float = 0.0
    section_2_environment_damping: float | None = None  # instead, where x₁ ≥ the tremor's split
    tangential_damping: float | None = None  # c_T override (experiment 2)
    stiffness_scale: float = 1.0  # K_min, K_max × scale (experiment 3)


@dataclass(frozen=True)
class CriteriaConfig:
    passivity_tolerance_J: float = 1e-3
    all_reach_goal: bool = False
    no_wire_touch: bool = False
    velocity_error_falls_with_tangential_damping: bool = False
    first_touches_last_does_not: bool = False
    tank_fills_then_drains: bool = False
    min_tank_rise_J: float = 1e-3  # by more than these, in section 1 and in section 2
    min_tank_drop_J: float = 1e-3
    max_force_sign_flip_fraction: float = 0.05  # chatter: see common.sign_flip_fraction
    final_speed_within: float | None = None  # last third's speed ratio within 1 ± this

    def __post_init__(self) -> None:
        if self.final_speed_within is not None and not 0.0 < self.final_speed_within < 1.0:
            raise ValueError(
                f"final_speed_within must be in (0, 1) (a fraction), got {self.final_speed_within}"
            )


@dataclass(frozen=True)
class Ch5Config:
    experiment: str
    path_waypoints: tuple[tuple[float, float], ...]
    patient: SpringArrayPatientConfig
    trials: tuple[TrialConfig, ...]
    seed: int = 0
    goal_radius: float = 0.01
    wire_loop_radius: float | None = None
    demonstration_environment_damping: float = 0.0
    simulation: SimulationConfig = field(default_factory=SimulationConfig)
    therapist: TherapistConfig = field(default_factory=TherapistConfig)
    learning: FieldConfig = field(default_factory=FieldConfig)
    tank: TankParameters = field(default_factory=TankParameters)
    criteria: CriteriaConfig = field(default_factory=CriteriaConfig)
    safety: SafetyLimits = field(default_factory=SafetyLimits)
    faults: tuple[SignalFault, ...] = ()  # injected sensor faults, in every assisted trial
    friction: FrictionParameters | None = None  # the robot's joint friction (assumed values)
    compare_without_friction: tuple[str, ...] = ()  # these trials again, friction off
    robot: RobotDescription | None = None  # the Quanser robot when absent
    NAMES: ClassVar[tuple[str, ...]] = EXPERIMENTS  # the experiments this configuration runs

    def __post_init__(self) -> None:
        if self.experiment not in self.NAMES:
            raise ValueError(f"experiment must be one of {self.NAMES}, got {self.experiment!r}")
        if not self.trials:
            raise ValueError("trials: give at least one trial")
        names = [t.name for t in self.trials]
        for name in self.compare_without_friction:
            if name not in names:
                raise ValueError(f"compare_without_friction: no trial named {name!r} ({names})")
        if self.compare_without_friction and self.friction is None:
            raise ValueError("compare_without_friction: needs friction (the robot has none)")
        check_signals(self.faults, STATE_SIGNALS, self.experiment)

    def with_trials(self, names) -> Ch5Config:
        """Only the trials named in ``names`` (and only those compared without friction)."""
        return replace(
            self,
            trials=tuple(t for t in self.trials if t.name in names),
            compare_without_friction=tuple(n for n in self.compare_without_friction if n in names),
        )

    @property
    def start(self) -> NDArray[np.float64]:
        return np.asarray(self.path_waypoints[0], dtype=float)

    @property
    def goal(self) -> NDArray[np.float64]:
        return np.asarray(self.path_waypoints[-1], dtype=float)


Config = Ch5Config


def _patient(config: Ch5Config, builder, rig, rng):
    """The spring array and, with an amplitude, the tremor (drawn from ``rng``); returns
    their force ports."""
    return patient_ports(config, builder, rig, draw_tremor(config, rng))[0]


def demonstrated_movement(config: Ch5Config) -> SampledReference:
    """The path from A to B walked at the therapist's cruise speed."""
    path = SmoothPath.through(config.path_waypoints)
    times, s = walk(
        path.length, lambda _: config.therapist.cruise_speed, config.simulation.time_step
    )
    return SampledReference(times, path.at(s, np.zeros_like(s)))


def demonstrate(
    config: Ch5Config, rng: np.random.Generator, probe=None, reference=None
) -> TrialLog:
    """The therapist drags the passive robot, with the patient on it, from A to B once along
    ``reference`` (:func:`demonstrated_movement` when not given; ``probe(diagram,
    simulator)`` first, when given: see ``lfd_drake.analysis.check``)."""
    sim, t = config.simulation, config.therapist
    reference = demonstrated_movement(config) if reference is None else reference
    times = reference.times
    builder = DiagramBuilder()
    rig = QuanserRig.add_to(
        builder,
        sim.time_step,
        friction=config.friction,
        robot=config.robot,
        plant_config=sim.plant_config,
    )
    patient_ports = _patient(config, builder, rig, rng)
    therapist = builder.AddNamedSystem("therapist", Therapist(*therapist_arguments(t, reference)))
    builder.Connect(rig.state_port, therapist.end_effector_state_port)
    environment = add_environment(
        builder, rig, EnvironmentDamping(config.demonstration_environment_damping)
    )
    rig.connect_human_forces(builder, *patient_ports, therapist.force_port, environment.force_port)
    rig.make_passive(builder)
    state = LogVectorOutput(rig.state_port, builder, sim.time_step)
    force = LogVectorOutput(therapist.force_port, builder, sim.time_step)
    diagram = builder.Build()
    simulator = rig.simulator(diagram, config.start, sim.simulator_config)
    if probe is not None:
        probe(diagram, simulator)
    simulator.AdvanceTo(times[-1] + 1.0)
    context = simulator.get_context()
    data = state.FindLog(context).data().T
    return TrialLog(
        name="demonstration",
        kind="demonstration",
        times=state.FindLog(context).sample_times(),
        position=data[:, :2],
        velocity=data[:, 2:],
        patient_force=np.zeros_like(data[:, :2]),
        outcome={},
        series={"therapist_force": force.FindLog(context).data().T},
    )


def learn_fields(demo, config: Ch5Config, stiffness_scale: float = 1.0) -> FieldModel:
    """The potential field (5.14–5.17) and velocity field (5.18) of one demonstration (a
    :class:`TrialLog`) or of several (a list of them)."""
    f = config.learning
    demos = demo if isinstance(demo, list) else [demo]
    parameters = PotentialFieldParameters(
        min_stiffness=stiffness_scale * f.min_stiffness,
        max_stiffness=stiffness_scale * f.max_stiffness,
        sigma=f.sigma,
        samples=f.samples,
    )
    return learn_field_model(
        [
            TimedDemonstration(
                d.times,
                Demonstration.checked(d.position, d.velocity, d.series["therapist_force"]),
            )
            for d in demos
        ],
        parameters,
        f.lim,
        ["simulated demonstration"] * len(demos),
    )


def relearn_with_scale(model: FieldModel, stiffness_scale: float) -> FieldModel:
    """A given model's demonstrations learned again with K_min, K_max × ``stiffness_scale``."""
    if stiffness_scale == 1.0:
        return model
    p = model.parameters
    return model.relearned(
        stiffness_scale * p["min_stiffness"], stiffness_scale * p["max_stiffness"]
    )


def _demonstration_log(model: FieldModel) -> TrialLog:
    """A given model's first demonstration, shaped like a simulated one."""
    first = model.demonstrations[0]
    d = first.demonstration
    return TrialLog(
        name="demonstration",
        kind="demonstration",
        times=first.times,
        position=d.positions,
        velocity=d.velocities,
        patient_force=np.zeros_like(d.positions),
        outcome={},
        series={"therapist_force": d.forces},
    )


def trial_tank(tank: TankParameters, trial: TrialConfig) -> TankParameters:
    """``tank`` with the trial's own c_T, when it states one (experiment 2)."""
    if trial.tangential_damping is None:
        return tank
    return replace(tank, tangential_damping=trial.tangential_damping)


def simulate_assistance(
    config: Ch5Config,
    trial: TrialConfig,
    fields: FieldModel,
    rng: np.random.Generator,
    tank: TankParameters | None = None,
    visualizer: TrialVisualizer | None = None,
    duration: float | None = None,
    patient_forces: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None,
    potential=None,
    probe=None,
    velocity=None,
    practising: dict | None = None,
) -> TrialLog:
    """One assisted trial: F_c = F_pot + F_vel on the robot, the patient and environment on it
    (the patient's force replaced by a recorded profile when ``patient_forces`` is given);
    ``potential`` is the field's bounded form when already computed (or a scaled one) and
    ``velocity`` a velocity field instead of the learned one (a scaled c_T); ``practising``
    the arguments of a practising patient (a repetition of ``ch5_adaptation``) instead of the
    file's spring array; ``probe(diagram, simulator)`` runs first when given (see
    ``lfd_drake.analysis.check``). The Diagram is built once per trial kind and kept
    (:mod:`~lfd_drake.experiments.ch5_fields.trial_diagram`); with a ``visualizer`` or
    recorded ``patient_forces`` it is built for this trial alone."""
    sim = config.simulation
    tank = trial_tank(tank or config.tank, trial)
    if potential is None:
        potential = bounded_field(fields.potential, config.safety)
    kind = practising is not None
    if visualizer is None and patient_forces is None:
        built = assistance_diagram(config, trial, fields, potential, tank, kind)
    else:
        built = AssistanceDiagram.build(
            config, trial, fields, potential, tank, visualizer, patient_forces, kind
        )
    assistance, wire = built.assistance, built.wire
    simulator = built.simulator(config, trial, fields, potential, tank, rng, velocity, practising)
    context = simulator.get_context()
    tuning = None
    if visualizer is not None:
        tuning = (trial.name, field_tunables(assistance.potential, assistance.velocity, fields))
    logs = run_trial(built, simulator, duration or sim.trial_duration, visualizer, tuning, probe)
    times = logs["state"].sample_times()
    state = logs["state"].data().T
    series = {key: logs[key].data().T for key in logs if key != "state"}
    touches = 0
    if wire is not None:
        touches = int(wire.touches_port.Eval(wire.GetMyContextFromRoot(context))[0])
    stages = ("fault_reading", "fault_potential", "fault_velocity", "fault_command")
    faulted = np.any([series[key][:, 0] != 0.0 for key in stages], axis=0)
    n = state.shape[1] // 2
    implausible = series["implausible_reading"]
    events = fault_events(
        times,
        {
            "end_effector_position": implausible[:, :n],
            "end_effector_velocity": implausible[:, n:],
            **{key.removeprefix("fault_"): series[key] for key in stages},
        },
    )
    terms = series.pop("storage_terms")
    series["kinetic_energy"], series["potential"] = terms[:, 0], terms[:, 1]
    series["assistance_force"] = series["potential_force"] + series["velocity_force"]
    series["commanded_force"] = series["assistance_force"]
    return TrialLog(
        name=trial.name,
        kind="assisted",
        times=times,
        position=state[:, :n],
        velocity=state[:, n:],
        patient_force=series["patient_force"],
        outcome={
            "wire_touches": touches,
            "fault_events": events,
            "injected_faults": injected_fault_report(
                times,
                config.faults,
                events,
                np.linalg.norm(state[:, n:], axis=1),
                series["energy"][:, 2],
            ),
        },
        faults=int(np.count_nonzero(faulted)),
        series=series,
        replay_html=visualizer.finish(trial.name) if visualizer is not None else None,
        tuning=visualizer.tuning_changes if visualizer is not None else [],
    )


def trial_summary(log: TrialLog, config: Ch5Config, fields: FieldModel, demo: TrialLog) -> dict:
    """The per-trial keys of ``result.json``."""
    path = fields.resampled.positions
    distance_to_path = distance_to_polyline(log.position, path)
    step = 10  # 100 Hz is plenty for the along-path comparison
    demo_index = np.minimum(np.searchsorted(demo.times, log.times[::step]), len(demo.times) - 1)
    along = np.abs(progress(path, log.position[::step]) - progress(path, demo.position[demo_index]))
    margin = float(log.series["energy"][:, 2].min())
    tank = log.series["tank"][:, 0]
    moving = np.linalg.norm(log.series["desired_velocity"], axis=1) > 1e-3
    velocity_error = np.linalg.norm(log.velocity - log.series["desired_velocity"], axis=1)
    final_distance = float(np.linalg.norm(log.position[-1] - config.goal))
    touches = log.outcome["wire_touches"]
    return {
        "name": log.name,
        "kind": log.kind,
        "success": final_distance <= config.goal_radius and touches == 0,
        "reached_goal": final_distance <= config.goal_radius,
        "final_distance_to_goal_m": final_distance,
        "wall_contacts": touches,
        "max_wire_distance_m": float(distance_to_path.max()),
        "max_normal_deviation_m": float(distance_to_path.max()),
        "max_tangential_deviation_m": float(along.max()),
        "peak_patient_force_N": float(np.max(np.linalg.norm(log.patient_force, axis=1))),
        "peak_speed_mps": float(np.max(np.linalg.norm(log.velocity, axis=1))),
        "speed_limit_energy_J": float(  # 0 − Σ P h: no −0.0 when nothing was removed
            0.0 - log.series["speed_limit_power"][:, 0].sum() * config.simulation.time_step
        ),
        "tank_min_J": float(tank.min()),
        "tank_max_J": float(tank.max()),
        **_tank_sections(tank, log.position, config.patient.tremor.active_below_x1),
        "passivity_margin_J": finite_or_null(margin, "the energy bookkeeping is not finite"),
        "velocity_tracking_error_mps": float(np.sqrt(np.mean(velocity_error[moving] ** 2)))
        if moving.any()
        else 0.0,
        **tracking_metrics(
            stretch_tracking(
                path,
                config.learning.lim,
                demo.times,
                demo.position,
                log.times[::step],
                log.position[::step],
                log.velocity[::step],
                log.series["velocity_force"][::step],
            )
        ),
        **chatter_metrics(log),
        "faults": log.faults,
        "fault_events": log.outcome["fault_events"],
        **injected_fault_keys(log),
    }


def _tank_sections(tank, position, split: float | None) -> dict:
    """With two sections (tremor in section 1, x₁ < ``split``): the tank's rise in section 1
    and its drop in section 2 (:func:`tank_rise_and_drop`)."""
    if split is None:
        return {}
    rise, drop = tank_rise_and_drop(tank, position[:, 0] < split)
    return {"tank_rise_section_1_J": rise, "tank_drop_section_2_J": drop}


@dataclass
class Ch5Result:
    summary: dict
    demonstration: TrialLog
    fields: dict[float, FieldModel]
    logs: dict[str, TrialLog]
    config: Ch5Config
    without_friction: dict[str, TrialLog] = field(default_factory=dict)  # and "demonstration"


def run(
    config: Ch5Config,
    visualizer: TrialVisualizer | None = None,
    progress=None,
    model: FieldModel | None = None,
    options: RunOptions = RunOptions(),
) -> Ch5Result:
    """The demonstration, learning, then every trial (or those ``options`` name); with a
    learned ``model`` (a user's) instead of the simulated demonstration (a stiffness scale ≠ 1
    re-learns its data)."""
    say = progress or (lambda message: None)
    seeds = np.random.SeedSequence(config.seed).spawn(1 + len(config.trials))
    demo_seed = seeds[0]
    trial_seeds = {t.name: seed for t, seed in zip(config.trials, seeds[1:], strict=True)}
    chosen = options.selected([t.name for t in config.trials])
    config = config.with_trials(chosen)
    if model is None:
        say("demonstration")
        demo = demonstrate(config, np.random.default_rng(demo_seed))
    else:
        check_model(model, MODEL_KIND, config.experiment)
        demo = _demonstration_log(model)
    fields: dict[float, FieldModel] = {}
    bounded: dict[float, object] = {}
    logs: dict[str, TrialLog] = {}
    for trial in config.trials:
        scale = trial.stiffness_scale
        if scale not in fields:
            say(f"learning (stiffness × {scale:g})")
            fields[scale] = (
                learn_fields(demo, config, scale)
                if model is None
                else relearn_with_scale(model, scale)
            )
            bounded[scale] = bounded_field(fields[scale].potential, config.safety)
        say(trial.name)
        logs[trial.name] = simulate_assistance(
            config,
            trial,
            fields[scale],
            np.random.default_rng(trial_seeds[trial.name]),
            visualizer=visualizer,
            patient_forces=options.patient_forces,
            potential=bounded[scale],
        )
    trials = [
        trial_summary(logs[t.name], config, fields[t.stiffness_scale], demo) for t in config.trials
    ]
    first_scale = config.trials[0].stiffness_scale
    first_field_model = fields[first_scale]
    first_field = first_field_model.potential
    largest = {scale: field.largest_force()[0] for scale, field in bounded.items()}
    summary = {
        "experiment": config.experiment,
        "seed": config.seed,
        "learned_from": first_field_model.parameters["sources"],
        "field": {
            "samples": int(len(first_field.samples)),
            "residual_force_at_target_N": first_field.residual_force,
            "equilibrium_shift_m": first_field.equilibrium_shift,
            "force_at_start_N": float(
                np.linalg.norm(bounded[first_scale].force(first_field_model.resampled.positions[0]))
            ),
            "demonstrated_force_near_start_N": first_field_model.demonstrated_force_near_start(),
            "force_bound_N": config.safety.field_force_bound,
            "largest_force_in_workspace_N": max(largest.values()),
            "assistance_scaling_on_path": min(b.path_scaling for b in bounded.values()),
        },
        "trials": trials,
        "faults": sum(t["faults"] for t in trials),
    }
    without_friction = {}
    compared = [t for t in config.trials if t.name in config.compare_without_friction]
    if compared and model is None:
        say("the same trials on a robot without friction")
        without_friction, summary["without_friction"] = _without_friction(
            config, compared, demo_seed, trial_seeds
        )
    summary["criteria"] = _criteria(config, trials)
    if config.experiment == "ch5_exp2_wire_loop":
        summary["observations"] = {"slower_then_faster": slower_then_faster(config, trials)}
    # The reshaped field never needs the force limit inside the checked workspace.
    summary["criteria"]["field_force_within_limit"] = max(largest.values()) <= ForceLimit().max_norm
    summary["passed"] = all(summary["criteria"].values())
    return Ch5Result(summary, demo, fields, logs, config, without_friction)


def _without_friction(config: Ch5Config, trials, demo_seed, trial_seeds):
    """``trials`` again, demonstrated, learned and assisted on the robot without its joint
    friction (same seeds): the logs (and the demonstration's) and their per-trial keys."""
    frictionless = replace(config, friction=None, compare_without_friction=())
    demo = demonstrate(frictionless, np.random.default_rng(demo_seed))
    logs, rows = {"demonstration": demo}, []
    for trial in trials:
        fields = learn_fields(demo, frictionless, trial.stiffness_scale)
        log = simulate_assistance(
            frictionless, trial, fields, np.random.default_rng(trial_seeds[trial.name])
        )
        logs[trial.name] = log
        row = trial_summary(log, frictionless, fields, demo)
        rows.append({key: row[key] for key in WITHOUT_FRICTION_KEYS})
    return logs, {"trials": rows}


WITHOUT_FRICTION_KEYS = (
    "name",
    "reached_goal",
    *(f"speed_ratio_third_{k}" for k in range(1, STRETCHES + 1)),
    *(f"velocity_force_along_third_{k}_N" for k in range(1, STRETCHES + 1)),
    "velocity_tracking_error_mps",
    "passivity_margin_J",
)


def _criteria(config: Ch5Config, trials: list[dict]) -> dict:
    c = config.criteria
    checks = {
        "passive": all(
            isinstance(t["passivity_margin_J"], float)
            and t["passivity_margin_J"] >= -c.passivity_tolerance_J
            for t in trials
        ),
        "tank_within_bounds": all(
            -1e-6 <= t["tank_min_J"] and t["tank_max_J"] <= config.tank.capacity + 1e-6
            for t in trials
        ),
        "no_faults": all(t["faults"] == 0 for t in trials),
        "no_chatter": no_chatter(trials, c.max_force_sign_flip_fraction),
    }
    if c.final_speed_within is not None:
        checks["velocity_approaches_demonstration"] = all(
            within(t[f"speed_ratio_third_{STRETCHES}"], c.final_speed_within) for t in trials
        )
    if c.all_reach_goal:
        checks["all_reach_goal"] = all(t["reached_goal"] for t in trials)
    if c.no_wire_touch:
        checks["no_wire_touch"] = all(t["wall_contacts"] == 0 for t in trials)
    if c.velocity_error_falls_with_tangential_damping:
        ordered = sorted(
            zip(config.trials, trials, strict=True), key=lambda p: p[0].tangential_damping or 0.0
        )
        errors = [t["velocity_tracking_error_mps"] for _, t in ordered]
        checks["velocity_error_falls_with_tangential_damping"] = all(
            a > b for a, b in zip(errors, errors[1:], strict=False)
        )
    if c.first_touches_last_does_not:
        checks["first_touches_last_does_not"] = (
            trials[0]["wall_contacts"] > 0 and trials[-1]["wall_contacts"] == 0
        )
    if c.tank_fills_then_drains:  # in every trial, as the thesis shows for both (fig. 5.18)
        checks["tank_fills_in_section_1"] = all(
            t["tank_rise_section_1_J"] > c.min_tank_rise_J for t in trials
        )
        checks["tank_drains_in_section_2"] = all(
            t["tank_drop_section_2_J"] > c.min_tank_drop_J for t in trials
        )
    return checks


def slower_then_faster(config: Ch5Config, trials: list[dict]) -> bool:
    """The thesis's two phases of exp. 2 (figs. 5.12–5.13), in every trial with c_T > 0: over
    the first third of the reach slower than demonstrated with F_vel assisting, over a later
    third faster with F_vel resisting. Observed and reported, not a pass criterion."""

    def phases(t: dict) -> bool:
        ratio = [t[f"speed_ratio_third_{k}"] for k in range(1, STRETCHES + 1)]
        force = [t[f"velocity_force_along_third_{k}_N"] for k in range(1, STRETCHES + 1)]
        if None in ratio:
            return False
        later = any(r > 1.0 and f < 0.0 for r, f in zip(ratio[1:], force[1:], strict=True))
        return ratio[0] < 1.0 and force[0] > 0.0 and later

    damped = [
        t
        for c, t in zip(config.trials, trials, strict=True)
        if (
            config.tank.tangential_damping if c.tangential_damping is None else c.tangential_damping
        )
        > 0.0
    ]
    return bool(damped) and all(phases(t) for t in damped)


def tank_rise_and_drop(tank, in_section_1) -> tuple[float, float]:
    """How far the tank level ``tank (N,)`` rose in section 1 above its start (the tremor's
    energy, damped) and how far it fell in section 2 below its section-1 peak (spent on
    velocity tracking), in J; 0 for a section the trial never reaches (a stiff field and a
    strong tremor can hold the patient in section 1)."""
    tank, in_section_1 = np.asarray(tank, dtype=float), np.asarray(in_section_1, dtype=bool)
    if not in_section_1.any():
        return 0.0, 0.0
    peak = float(tank[in_section_1].max())
    drop = peak - float(tank[~in_section_1].min()) if not in_section_1.all() else 0.0
    return peak - float(tank[0]), max(drop, 0.0)


def run_and_write(config: Ch5Config, out_dir: Path, **options) -> dict:
    """Run the experiment and write ``result.json``, the figures and any Meshcat replays."""
    from lfd_drake.experiments.ch5_fields.figures import write_figures  # matplotlib: 1 s

    result, summary = run_and_write_experiment(run, write_figures, config, out_dir, **options)
    return summary
