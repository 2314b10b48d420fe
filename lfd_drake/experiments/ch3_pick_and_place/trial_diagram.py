"""The chapter 3 trials' Diagrams, one per trial kind, built once and run per trial by Context
(:mod:`~lfd_drake.experiments.kept_diagrams`).

Kinds: ``child_alone`` (unilateral, passive master), ``demonstration`` (therapist on the
slave, DFR) and ``assisted`` (T–N impedance on the master, unilateral). Each trial writes
into a fresh Context what is its own: the therapist's reference, the learned GMR target, the
Table 3.1 impedance set and the start. What shapes a Diagram — the kind, the master robot,
the step, the teleoperation set-up, the child's spring array, the game, the covariance
method and frame rest fraction, the injected faults — is its key (:func:`kind_of`).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from lfd_drake.experiments.common import therapist_arguments
from lfd_drake.experiments.kept_diagrams import KeptDiagrams, kind_key, trial_kind
from lfd_drake.station.teleoperation_rig import TeleoperationRig
from lfd_drake.station.visualization import draw_pick_and_place
from lfd_drake.systems.controllers.gmr_trajectory_source import GmrTrajectorySource
from lfd_drake.systems.controllers.tangential_normal_impedance import TangentialNormalImpedance
from lfd_drake.systems.environment.pick_and_place import Box, PickAndPlaceMonitor
from lfd_drake.systems.humans import SpringArrayPatient, Therapist
from lfd_drake.systems.safety.fault_injection import faulted_reading
from lfd_drake.systems.safety.limits import ForceLimit, WorkspaceBox


class PickAndPlaceKind(StrEnum):
    """What a chapter 3 trial is: it shapes the trial's Diagram."""

    CHILD_ALONE = "child_alone"  # the child on the passive master, the slave following
    DEMONSTRATION = "demonstration"  # the therapist on the slave, force reflected (DFR)
    ASSISTED = "assisted"  # the T–N impedance on the master


KINDS = tuple(PickAndPlaceKind)
KEPT = KeptDiagrams()  # per process


def teleoperation_rig(builder, config, limit: ForceLimit, visualizer=None) -> TeleoperationRig:
    """The master (the experiment's robot, or the Quanser) and the Phantom in one plant
    (shown by ``visualizer`` when given)."""
    teleop = config.teleoperation
    return TeleoperationRig.add_to(
        builder,
        teleop.slave_offset,
        teleop.plane_height,
        teleop.slave_pid,
        limit,
        config.simulation.time_step,
        master=config.robot,
        plant_config=config.simulation.plant_config,
        visualizer=visualizer,
    )


@dataclass
class PickAndPlaceDiagram:
    """A chapter 3 trial's Diagram and the systems a trial writes into or reads from."""

    kind: PickAndPlaceKind
    diagram: object
    rig: TeleoperationRig
    therapist: Therapist | None
    source: GmrTrajectorySource | None
    impedance: TangentialNormalImpedance | None
    monitor: PickAndPlaceMonitor
    loggers: dict

    @classmethod
    def build(
        cls,
        config,
        kind: PickAndPlaceKind | str,
        reference=None,
        gmr_source=None,
        impedance=None,
        visualizer=None,
    ) -> PickAndPlaceDiagram:
        """Build the Diagram of ``kind`` (its defaults from these arguments; every trial
        sets its own)."""
        kind = trial_kind(PickAndPlaceKind, kind)
        sim, teleop = config.simulation, config.teleoperation
        limit = ForceLimit(teleop.max_force)
        builder = DiagramBuilder()
        rig = teleoperation_rig(builder, config, limit, visualizer)
        child = builder.AddNamedSystem(
            "child", SpringArrayPatient(config.child.springs, config.child.arm_damping)
        )
        builder.Connect(rig.master_state_port, child.end_effector_state_port)
        rig.child_acts_on_master(builder, child.force_port)
        loggers = {
            "master": LogVectorOutput(rig.master_state_port, builder, sim.time_step),
            "slave": LogVectorOutput(rig.slave_state_port, builder, sim.time_step),
            "child_force": LogVectorOutput(child.force_port, builder, sim.time_step),
        }
        therapist = source = impedance_system = None
        if kind == PickAndPlaceKind.DEMONSTRATION:
            therapist = builder.AddNamedSystem(
                "therapist", Therapist(*therapist_arguments(config.therapist, reference))
            )
            builder.Connect(rig.slave_state_port, therapist.end_effector_state_port)
            rig.acts_on_slave(builder, therapist.force_port)
            reflection = rig.reflect_to_master(builder, therapist.force_port, limit)
            loggers["therapist_force"] = LogVectorOutput(
                therapist.force_port, builder, sim.time_step
            )
            loggers["commanded_force"] = LogVectorOutput(
                reflection.master_force_port, builder, sim.time_step
            )
            loggers["fault"] = LogVectorOutput(reflection.fault_port, builder, sim.time_step)
        elif kind == PickAndPlaceKind.ASSISTED:
            gmr, time_range = gmr_source
            source = builder.AddNamedSystem(
                "gmr_source",
                GmrTrajectorySource(
                    gmr,
                    time_range,
                    sim.time_step,
                    config.learning.covariance,
                    rest_fraction=config.table_3_1.frame_rest_fraction,
                ),
            )
            impedance_system = builder.AddNamedSystem(
                "tangential_normal_impedance",
                TangentialNormalImpedance(
                    impedance,
                    sim.time_step,
                    WorkspaceBox(teleop.workspace_lower, teleop.workspace_upper),
                ),
            )
            measured_force = faulted_reading(
                builder,
                child.force_port,
                config.faults,
                {"patient_force": slice(0, 2)},
                "faults",
                sim.time_step,
            )
            builder.Connect(measured_force, impedance_system.patient_force_port)
            builder.Connect(source.GetOutputPort("target"), impedance_system.target_port)
            builder.Connect(source.GetOutputPort("frame"), impedance_system.frame_port)
            controller = rig.master_position_control(
                builder, impedance_system.desired_state_port, teleop.master_pid, limit
            )
            for key, port in (
                ("deviation", impedance_system.deviation_port),
                ("fault", impedance_system.fault_port),
                ("controller_fault", controller.GetOutputPort("fault")),
                ("commanded_force", controller.GetOutputPort("force")),
            ):
                loggers[key] = LogVectorOutput(port, builder, sim.time_step)
        else:
            rig.master_passive(builder)
        rig.finish_human_forces(builder)
        game = config.game
        monitor = builder.AddNamedSystem(
            "pick_and_place",
            PickAndPlaceMonitor(
                Box(game.box_a, game.box_half_size),
                Box(game.box_b, game.box_half_size),
                sim.time_step,
            ),
        )
        builder.Connect(rig.slave_state_port, monitor.slave_state_port)
        if visualizer is not None:
            visualizer.draw(
                lambda meshcat: draw_pick_and_place(
                    meshcat, (game.box_a, game.box_b), game.box_half_size, teleop.plane_height
                ),
            )
        diagram = builder.Build()
        return cls(kind, diagram, rig, therapist, source, impedance_system, monitor, loggers)

    def simulator(self, config, reference=None, gmr_source=None, impedance=None):
        """A Simulator on a fresh Context, at rest at the trial's start (an assisted trial
        where the learned target starts, inside box A; the others at box A), with this
        trial's therapist reference, GMR target and impedance set written into the Context."""
        master_start = (
            gmr_source[0].mean(gmr_source[1][0])
            if self.kind == PickAndPlaceKind.ASSISTED
            else config.master_point(config.game.box_a)
        )
        simulator = self.rig.simulator(
            self.diagram, master_start, config.simulation.simulator_config
        )
        root = simulator.get_mutable_context()

        def own(system):
            return system.GetMyMutableContextFromRoot(root)

        if self.therapist is not None:
            self.therapist.set_human(
                own(self.therapist), *therapist_arguments(config.therapist, reference)
            )
        if self.source is not None:
            self.source.set_target(own(self.source), *gmr_source)
            self.impedance.set_parameters(own(self.impedance), impedance)
            self.impedance.set_initial_position(own(self.impedance), master_start)
        return simulator


def kind_of(config, kind: PickAndPlaceKind | str) -> str:
    """What shapes a chapter 3 trial's Diagram (everything else is in its Context)."""
    kind = trial_kind(PickAndPlaceKind, kind)
    return kind_key(
        config,
        kind.value,
        config.teleoperation,
        config.child,
        config.game,
        config.learning.covariance,
        config.table_3_1.frame_rest_fraction,
        injected_faults(config, kind),
    )


def injected_faults(config, kind: PickAndPlaceKind | str) -> tuple:
    """The faults a trial of ``kind`` injects: the file's, in the assisted trials."""
    return config.faults if trial_kind(PickAndPlaceKind, kind) == PickAndPlaceKind.ASSISTED else ()


def pick_and_place_diagram(config, kind: PickAndPlaceKind | str, **defaults) -> PickAndPlaceDiagram:
    """The Diagram of ``kind`` for ``config``, built on first use (with ``defaults``: see
    :meth:`PickAndPlaceDiagram.build`) and kept."""
    return KEPT.get(
        kind_of(config, kind), lambda: PickAndPlaceDiagram.build(config, kind, **defaults)
    )
