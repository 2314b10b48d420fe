"""Chapter 3 experiment in simulation: teleoperated pick and place with T–N impedance
assistance (thesis §3.4, figs. 3.7–3.11, Table 3.1).

The child (a spring array on the master) alone settles short of box B; a therapist acting on
the slave corrects five trials through direct force reflection; GMM/GMR learns the master's
motion; then the master runs the T–N impedance for every parameter set of Table 3.1 while
the slave follows it (unilateral). A contact test with a stiff wall measures the DFR loop's
transparency. Parameters live in ``diagrams/ch3_pick_and_place.yaml``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from lfd_drake.experiments.ch3_pick_and_place import MODEL_KIND
from lfd_drake.experiments.ch3_pick_and_place.trial_diagram import (
    PickAndPlaceDiagram,
    injected_faults,
    pick_and_place_diagram,
    teleoperation_rig,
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
from lfd_drake.experiments.human_configs import SpringArrayPatientConfig, VaryingTherapistConfig
from lfd_drake.experiments.kept_diagrams import run_trial
from lfd_drake.experiments.reference_path import SmoothPath
from lfd_drake.io.atomic import write_atomically
from lfd_drake.learning import Gmr
from lfd_drake.learning.learned_models import GmrModel
from lfd_drake.station.live_tuning import table_3_1_scale_tunable
from lfd_drake.station.robots import RobotDescription
from lfd_drake.station.visualization import TrialVisualizer
from lfd_drake.systems.controllers.position_controller import PidGains
from lfd_drake.systems.controllers.tangential_normal_impedance import (
    ImpedanceParameters,
)
from lfd_drake.systems.environment.pick_and_place import Box
from lfd_drake.systems.environment.walls import StiffWall
from lfd_drake.systems.safety.fault_injection import SignalFault, check_signals
from lfd_drake.systems.safety.limits import ForceLimit

# ----------------------------------------------------------------------------- configuration


@dataclass(frozen=True)
class GameConfig:
    """Boxes and the therapist's corrective path, in the slave's play plane (world x–y)."""

    box_a: tuple[float, float]
    box_b: tuple[float, float]
    path_waypoints: tuple[tuple[float, float], ...]
    box_half_size: float = 0.015


@dataclass(frozen=True)
class TeleoperationConfig:
    slave_offset: tuple[float, float] = (1.0, 0.0)  # slave play plane = master x–y + offset
    plane_height: float = -0.10  # z of the slave's play plane
    slave_pid: PidGains = field(default_factory=lambda: PidGains(2000.0, 10000.0, 40.0))
    master_pid: PidGains = field(default_factory=PidGains)
    max_force: float = 40.0
    workspace_lower: tuple[float, float] = (-0.25, -0.15)
    workspace_upper: tuple[float, float] = (0.25, 0.15)


@dataclass(frozen=True)
class SweepConfig:
    """Table 3.1: orderings and scales S; the T–N frame is held where μ̂ moves slower than
    ``frame_rest_fraction`` × its peak speed (docs §3)."""

    orderings: tuple[str, ...] = ("T<N", "N<T")
    scales: tuple[float, ...] = (1.0, 2.0, 4.0)
    frame_rest_fraction: float = 0.3

    def __post_init__(self) -> None:
        for ordering in self.orderings:
            ImpedanceParameters.table_3_1(ordering, 1.0)
        if not all(s > 0 for s in self.scales):
            raise ValueError("table_3_1.scales must be > 0")
        if not 0.0 <= self.frame_rest_fraction < 1.0:
            raise ValueError("table_3_1.frame_rest_fraction must be in [0, 1)")


@dataclass(frozen=True)
class TransparencyConfig:
    """The DFR contact test: the master pushed into a stiff wall on the slave side."""

    push_force: float = 5.0  # N along +x₁ on the master
    wall_x: float = 1.03  # slave x₁ of the wall (m)
    wall_stiffness: float = 5000.0
    wall_damping: float = 20.0
    duration: float = 4.0


@dataclass(frozen=True)
class CriteriaConfig:
    child_alone_fails: bool = True
    t_lt_n_scale_1_misses_b: bool = True
    t_lt_n_scale_2_reaches_b: bool = True
    larger_scale_less_deviation_in_stiffer_direction: bool = True
    n_lt_t_more_normal_less_tangential_deviation: bool = True
    max_transparency_position_error_m: float = 1e-4
    max_transparency_force_error_N: float = 0.05
    max_force_sign_flip_fraction: float = 0.05  # chatter: see common.sign_flip_fraction
    max_k: int | None = None  # BIC's K at most this (learning from the simulated demos only)


@dataclass(frozen=True)
class Ch3Config:
    experiment: str
    game: GameConfig
    child: SpringArrayPatientConfig
    seed: int = 0
    demonstrations: int = 5
    simulation: SimulationConfig = field(default_factory=SimulationConfig)
    teleoperation: TeleoperationConfig = field(default_factory=TeleoperationConfig)
    therapist: VaryingTherapistConfig = field(default_factory=VaryingTherapistConfig)
    learning: LearningConfig = field(default_factory=LearningConfig)
    table_3_1: SweepConfig = field(default_factory=SweepConfig)
    transparency: TransparencyConfig = field(default_factory=TransparencyConfig)
    criteria: CriteriaConfig = field(default_factory=CriteriaConfig)
    faults: tuple[SignalFault, ...] = ()  # injected sensor faults, in the assisted trials
    robot: RobotDescription | None = None  # the master (the child's robot); the Quanser when absent

    def __post_init__(self) -> None:
        check_signals(self.faults, ("patient_force",), self.experiment)
        if self.experiment != "ch3_pick_and_place":
            raise ValueError(f"experiment must be 'ch3_pick_and_place', got {self.experiment!r}")
        if self.demonstrations < 2:
            raise ValueError("demonstrations must be ≥ 2")
        if self.child.tremor.amplitude != 0.0:
            raise ValueError(
                "child.tremor.amplitude: the chapter 3 child has no tremor (leave it at 0)"
            )

    def master_point(self, slave_xy) -> NDArray[np.float64]:
        return np.asarray(slave_xy, dtype=float) - np.asarray(self.teleoperation.slave_offset)


Config = Ch3Config

# ----------------------------------------------------------------------------- trials


def simulate_trial(
    config: Ch3Config,
    name: str,
    kind: str,
    *,
    reference=None,
    gmr_source: tuple[Gmr, tuple[float, float]] | None = None,
    impedance: ImpedanceParameters | None = None,
    visualizer: TrialVisualizer | None = None,
    probe=None,
) -> TrialLog:
    """``kind``: "child_alone" (unilateral, passive master), "demonstration" (therapist on the
    slave, DFR) or "assisted" (T–N impedance on the master, unilateral), on the kind's
    Diagram (built once and kept: :mod:`.trial_diagram`; with a ``visualizer``, built for this trial
    alone). ``probe(diagram, simulator)``, when given, runs before the trial is advanced to its end
    (``lfd-drake check`` linearises the loop at points along the trial with it)."""
    sim = config.simulation
    trial = {"reference": reference, "gmr_source": gmr_source, "impedance": impedance}
    if visualizer is None:
        built = pick_and_place_diagram(config, kind, **trial)
    else:
        built = PickAndPlaceDiagram.build(config, kind, **trial, visualizer=visualizer)
    monitor = built.monitor
    impedance_system = built.impedance
    simulator = built.simulator(config, **trial)
    context = simulator.get_context()
    tuning = None
    if visualizer is not None and impedance_system is not None:
        tuning = (name, table_3_1_scale_tunable(impedance_system))
    logs = run_trial(built, simulator, sim.trial_duration, visualizer, tuning, probe)
    master = logs["master"].data().T
    faults = sum(
        int(np.count_nonzero(logs[key].data()))
        for key in ("fault", "controller_fault")
        if key in logs
    )
    outcome = monitor.outcome(monitor.GetMyContextFromRoot(context))
    outcome["fault_events"] = fault_events(
        logs["master"].sample_times(),
        {
            stage: logs[key].data().T
            for stage, key in (("impedance", "fault"), ("position_controller", "controller_fault"))
            if key in logs
        },
    )
    outcome["injected_faults"] = injected_fault_report(
        logs["master"].sample_times(),
        injected_faults(config, kind),
        outcome["fault_events"],
        np.linalg.norm(master[:, 2:], axis=1),
    )
    return TrialLog(
        name=name,
        kind=kind,
        times=logs["master"].sample_times(),
        position=master[:, :2],
        velocity=master[:, 2:],
        patient_force=logs["child_force"].data().T,
        outcome=outcome,
        faults=faults,
        series={
            "slave": logs["slave"].data().T[:, :2],  # slave position in its play plane
            **{
                key: logs[key].data().T
                for key in ("deviation", "therapist_force", "commanded_force")
                if key in logs
            },
        },
        replay_html=visualizer.finish(name) if visualizer is not None else None,
        tuning=visualizer.tuning_changes if visualizer is not None else [],
    )


def transparency(config: Ch3Config) -> dict:
    """DFR contact test: a constant push on the master drives the slave into a stiff wall;
    the wall's force is reflected to the master. Returns the steady-state master–slave
    position error, the reflected force against the force at the slave, and the peaks."""
    sim, teleop, test = config.simulation, config.teleoperation, config.transparency
    limit = ForceLimit(teleop.max_force)
    builder = DiagramBuilder()
    rig = teleoperation_rig(builder, config, limit)
    push = builder.AddNamedSystem("push", ConstantVectorSource([test.push_force, 0.0]))
    rig.child_acts_on_master(builder, push.get_output_port())
    wall = builder.AddNamedSystem(
        "wall", StiffWall((1.0, 0.0), test.wall_x, test.wall_stiffness, test.wall_damping)
    )
    builder.Connect(rig.slave_state_port, wall.end_effector_state_port)
    rig.acts_on_slave(builder, wall.force_port)
    rig.finish_human_forces(builder)
    reflection = rig.reflect_to_master(builder, wall.force_port, limit)
    logs = {
        "master": LogVectorOutput(rig.master_state_port, builder, sim.time_step),
        "slave": LogVectorOutput(rig.slave_state_port, builder, sim.time_step),
        "wall": LogVectorOutput(wall.force_port, builder, sim.time_step),
        "reflected": LogVectorOutput(reflection.master_force_port, builder, sim.time_step),
    }
    diagram = builder.Build()
    start = config.master_point((test.wall_x - 0.03, 0.0))
    simulator = rig.simulator(diagram, start, sim.simulator_config)
    simulator.AdvanceTo(test.duration)
    context = simulator.get_context()
    data = {key: logger.FindLog(context).data().T for key, logger in logs.items()}
    times = logs["master"].FindLog(context).sample_times()
    error = np.linalg.norm(
        data["master"][:, :2] + teleop.slave_offset - data["slave"][:, :2], axis=1
    )
    contact = np.linalg.norm(data["wall"], axis=1) > 0.0
    last = times >= test.duration - 0.5
    return {
        "push_force_N": test.push_force,
        "steady_position_error_m": float(np.max(error[last])),
        "peak_position_error_in_contact_m": float(np.max(error[contact]))
        if contact.any()
        else None,
        "steady_wall_force_N": float(np.mean(np.linalg.norm(data["wall"][last], axis=1))),
        "steady_reflected_force_N": float(np.mean(np.linalg.norm(data["reflected"][last], axis=1))),
        "max_reflected_minus_slave_force_N": float(
            np.max(np.linalg.norm(data["reflected"] - data["wall"], axis=1))
        ),
        "steady_force_balance_N": float(
            abs(np.mean(np.linalg.norm(data["reflected"][last], axis=1)) - test.push_force)
        ),
    }


# ----------------------------------------------------------------------------- the experiment


@dataclass
class Ch3Result:
    summary: dict
    logs: dict[str, TrialLog]
    gmm: object
    gmr: Gmr
    time_range: tuple[float, float]
    config: Ch3Config  # as run (a given model's covariance method replaces the YAML's)


def _set_name(ordering: str, scale: float) -> str:
    return f"{ordering} S={scale:g}"


def run(
    config: Ch3Config,
    visualizer: TrialVisualizer | None = None,
    progress=None,
    model: GmrModel | None = None,
    options: RunOptions = RunOptions(),
) -> Ch3Result:
    """Child alone, demonstrations, learning, the Table 3.1 sweep and the transparency test;
    with a learned ``model`` (a user's, of the master's motion) instead of the demonstrations."""
    if options.trials is not None:
        raise ValueError("--trials: this experiment runs its phases whole; give no --trials")
    say = progress or (lambda message: None)
    seeds = iter(np.random.SeedSequence(config.seed).spawn(config.demonstrations))
    path = SmoothPath.through(config.game.path_waypoints)
    logs: dict[str, TrialLog] = {}

    def trial(name, kind, **kwargs):
        say(name)
        logs[name] = simulate_trial(config, name, kind, visualizer=visualizer, **kwargs)
        return logs[name]

    trial("child_alone", "child_alone")
    simulated = model is None  # learning from this run's own demonstrations
    if simulated:
        demos = [
            trial(
                f"demonstration_{j + 1}",
                "demonstration",
                reference=therapist_reference(
                    config.therapist,
                    path,
                    [],
                    config.simulation.time_step,
                    np.random.default_rng(next(seeds)),
                ),
            )
            for j in range(config.demonstrations)
        ]
        say("learning")
        # The T–N impedance runs on the master: learn the master's motion.
        model = learn(demos, config.learning, config.seed)
    else:
        check_model(model, MODEL_KIND, config.experiment)
        config = replace(config, learning=replace(config.learning, covariance=model.covariance))
    gmm, gmr, time_range = model.gmm, model.gmr, model.time_range

    sets = {}
    for ordering in config.table_3_1.orderings:
        for scale in config.table_3_1.scales:
            name = _set_name(ordering, scale)
            sets[name] = (ordering, scale)
            trial(
                f"assisted {name}",
                "assisted",
                gmr_source=(gmr, time_range),
                impedance=ImpedanceParameters.table_3_1(ordering, scale),
            )
    say("transparency")
    transparency_result = transparency(config)

    box_b = Box(config.game.box_b, config.game.box_half_size)
    trials = []
    for log in logs.values():
        summary = {
            "name": log.name,
            "kind": log.kind,
            "parameter_set": log.name.removeprefix("assisted ") if log.kind == "assisted" else None,
            "success": bool(log.outcome["success"]),
            "reached_b": bool(log.outcome["reached_b"]),
            "time_to_b_s": log.outcome["time_to_b_s"],
            "b_clearance_m": box_b.clearance(log.series["slave"]),
            "wall_contacts": 0,  # the pick-and-place board has no walls
            **deviation_metrics(log, gmr, time_range, config.table_3_1.frame_rest_fraction),
            **chatter_metrics(log, ("therapist_force",)),
            "faults": int(log.faults),
            "fault_events": log.outcome["fault_events"],
            **injected_fault_keys(log),
        }
        trials.append(summary)
    summary = {
        "experiment": config.experiment,
        "seed": config.seed,
        "chosen_k": gmm.n_components,
        "bic": {str(k): v for k, v in gmm.bic.items()},
        "time_range_s": list(time_range),
        "learned_from": model.parameters.get("sources", []),
        "transparency": transparency_result,
        "trials": trials,
    }
    summary["criteria"] = _criteria(config.criteria, trials, transparency_result)
    if config.criteria.max_k is not None and simulated:
        summary["criteria"]["k_at_most_max_k"] = gmm.n_components <= config.criteria.max_k
    summary["passed"] = all(summary["criteria"].values())
    return Ch3Result(summary, logs, gmm, gmr, time_range, config)


def _criteria(criteria: CriteriaConfig, trials: list[dict], transparency_result: dict) -> dict:
    by_set = {t["parameter_set"]: t for t in trials if t["kind"] == "assisted"}
    checks = {}
    if criteria.child_alone_fails:
        checks["child_alone_fails"] = not next(t for t in trials if t["kind"] == "child_alone")[
            "reached_b"
        ]
    if criteria.t_lt_n_scale_1_misses_b and "T<N S=1" in by_set:
        checks["t_lt_n_scale_1_misses_b"] = not by_set["T<N S=1"]["reached_b"]
    if criteria.t_lt_n_scale_2_reaches_b and "T<N S=2" in by_set:
        checks["t_lt_n_scale_2_reaches_b"] = by_set["T<N S=2"]["success"]
    scales = sorted({float(name.split("S=")[1]) for name in by_set})
    if criteria.larger_scale_less_deviation_in_stiffer_direction:
        for ordering, stiffer in (("T<N", "normal"), ("N<T", "tangential")):
            values = [
                by_set[_set_name(ordering, s)][f"max_{stiffer}_deviation_m"]
                for s in scales
                if _set_name(ordering, s) in by_set
            ]
            checks[f"{ordering}: larger S, less {stiffer} deviation"] = all(
                a > b for a, b in zip(values, values[1:], strict=False)
            )
    if criteria.n_lt_t_more_normal_less_tangential_deviation:
        for s in scales:
            a, b = by_set.get(_set_name("N<T", s)), by_set.get(_set_name("T<N", s))
            if a and b:
                checks[f"S={s:g}: N<T more normal, less tangential deviation than T<N"] = (
                    a["max_normal_deviation_m"] > b["max_normal_deviation_m"]
                    and a["max_tangential_deviation_m"] < b["max_tangential_deviation_m"]
                )
    checks["transparency_position_error"] = (
        transparency_result["steady_position_error_m"] <= criteria.max_transparency_position_error_m
    )
    checks["transparency_force"] = (
        transparency_result["max_reflected_minus_slave_force_N"]
        <= criteria.max_transparency_force_error_N
        and transparency_result["steady_force_balance_N"] <= criteria.max_transparency_force_error_N
    )
    checks["no_faults"] = all(t["faults"] == 0 for t in trials)
    checks["no_chatter"] = no_chatter(trials, criteria.max_force_sign_flip_fraction)
    return checks


def sweep_table(trials: list[dict]) -> str:
    """The Table 3.1 study as Markdown."""
    lines = [
        "| parameter set | reached B | token in B | time to B (s) "
        "| max tangential dev. (mm) | max normal dev. (mm) |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for t in trials:
        if t["kind"] != "assisted":
            continue
        time_to_b = "—" if t["time_to_b_s"] is None else f"{t['time_to_b_s']:.2f}"
        lines.append(
            f"| {t['parameter_set']} | {'yes' if t['reached_b'] else 'no'} | "
            f"{'yes' if t['success'] else 'no'} | {time_to_b} | "
            f"{1000 * t['max_tangential_deviation_m']:.1f} | "
            f"{1000 * t['max_normal_deviation_m']:.1f} |"
        )
    return "\n".join(lines) + "\n"


def run_and_write(config: Ch3Config, out_dir: Path, **options) -> dict:
    """Run the experiment and write ``result.json``, ``table_3_1.md``, figures and replays."""
    from lfd_drake.experiments.ch3_pick_and_place.figures import write_figures  # matplotlib: 1 s

    result, summary = run_and_write_experiment(run, write_figures, config, out_dir, **options)
    write_atomically(out_dir / "table_3_1.md", sweep_table(result.summary["trials"]))
    return summary
