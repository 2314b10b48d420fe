"""The Quanser robot (or an experiment's own planar robot) set up for an experiment: the plant,
its end-effector state, the humans' force input, and the TNVIC assistance chain (GMR source →
TNVIC → task-space PID)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.primitives import ConstantVectorSource

from lfd_drake.learning import Gmr, TnvicParameters
from lfd_drake.learning.gmr import CovarianceMethod
from lfd_drake.station.robots import QUANSER, EndEffectorRobot, RobotDescription
from lfd_drake.station.station import Station, StationRig, sum_into
from lfd_drake.systems.controllers.gmr_trajectory_source import GmrTrajectorySource
from lfd_drake.systems.controllers.position_controller import PidGains, TaskSpacePositionController
from lfd_drake.systems.controllers.tangential_normal_impedance import (
    ImpedanceParameters,
    TangentialNormalImpedance,
)
from lfd_drake.systems.controllers.tnvic import Tnvic
from lfd_drake.systems.environment.friction import FrictionParameters, JointFriction
from lfd_drake.systems.safety.limits import ForceLimit, SpeedLimit, WorkspaceBox
from lfd_drake.systems.task_space import (
    CartesianForceToJointTorque,
    EndEffectorState,
    FrameKinematics,
)


@dataclass
class TnvicAssistance:
    source: GmrTrajectorySource
    tnvic: Tnvic
    controller: TaskSpacePositionController

    @property
    def impedance(self) -> Tnvic:
        """The system that sets the desired state (the TNVIC here)."""
        return self.tnvic


@dataclass
class ImpedanceAssistance:
    source: GmrTrajectorySource
    impedance: TangentialNormalImpedance
    controller: TaskSpacePositionController


@dataclass
class QuanserRig(StationRig):
    """The robot's :class:`Station` and, as attributes, what a trial connects to: the
    end-effector ``state_port`` [x; ẋ] and ``kinematics_port``, the ``plant_state_port``,
    the humans' ``human_force_port`` (task-space force in) and the ``actuation_port``."""

    station: Station
    robot: EndEffectorRobot
    end_effector: EndEffectorState
    time_step: float
    speed_limit: SpeedLimit = SpeedLimit()  # the damping every command path adds above it

    @classmethod
    def add_to(
        cls,
        builder,
        time_step: float = 1e-3,
        sampled_output_ports: bool | None = None,
        friction: FrictionParameters | None = None,
        robot: RobotDescription | None = None,
        plant_config: MultibodyPlantConfig | None = None,
        visualizer=None,
        speed_limit: SpeedLimit = SpeedLimit(),
    ) -> QuanserRig:
        """A discrete plant at ``time_step`` with the robot; humans' forces enter by τ = Jᵀ F.

        With ``sampled_output_ports=False`` (Drake's ``MultibodyPlantConfig`` option) a
        periodic update at t_k reads the plant state x_k that the step from t_k starts from,
        and the continuous states integrated over [t_k, t_k+1] see x_k+1: the phase the energy
        bookkeeping of the chapter 5 loop is written in. With ``friction``, a JointFriction
        system's torque is added to the humans' (the f(ẋ) of (5.1)); its power is the
        station's ``friction_power`` output. With ``robot``, that robot replaces the Quanser:
        a welded planar robot moving its end-effector in the world x–y plane, one actuator per
        joint. With ``plant_config`` (Drake's ``MultibodyPlantConfig``, as an experiment's
        ``simulation.plant_config`` gives it) the plant is configured by it, its ``time_step``
        in place of ``time_step``; ``sampled_output_ports``, when given, overrides its
        ``use_sampled_output_ports``. With ``visualizer`` (a ``TrialVisualizer``), the trial
        is shown in Meshcat. Every command path adds ``speed_limit``'s damping (the station's
        speed limit)."""
        station = Station.add_to(
            builder,
            {"robot": robot or QUANSER},
            time_step,
            plant_config,
            sampled_output_ports,
            state_names={"robot": "end_effector"},
            friction=friction,
            visualizer=visualizer,
        )
        return cls(
            station,
            station.robots["robot"],
            station.end_effector["robot"],
            station.time_step,
            speed_limit,
        )

    @property
    def friction(self) -> JointFriction | None:
        return self.station.friction

    @property
    def state_port(self):
        return self.station.output("robot.end_effector_state")

    @property
    def kinematics_port(self):
        return self.station.output("robot.end_effector_kinematics")

    @property
    def human_force_port(self):
        return self.station.input("robot.applied_force")

    @property
    def actuation_port(self):
        return self.station.input("robot.actuation")

    @property
    def kinematics(self) -> FrameKinematics:
        """The end-effector frame and axes every task-space adapter of this robot uses."""
        return self.end_effector.kinematics

    def connect_human_forces(self, builder, *force_ports):
        """Apply the sum of the humans' (and environment's) forces (world, N) to the
        end-effector; return the port carrying that sum."""
        return sum_into(builder, "human_forces", force_ports, self.human_force_port)

    def command_force(self, builder, force_port, limit: ForceLimit = ForceLimit()):
        """The controller's task-space force, clamped, with the station's speed-limit damping,
        as actuation (τ = Jᵀ F)."""
        command = builder.AddNamedSystem(
            "command_torque",
            CartesianForceToJointTorque(
                self.plant,
                self.robot.end_effector,
                limit,
                kinematics=self.kinematics,
                speed_limit=self.speed_limit,
            ),
        )
        builder.Connect(self.plant_state_port, command.plant_state_port)
        builder.Connect(force_port, command.force_port)
        builder.Connect(command.torque_port, self.actuation_port)
        return command

    def make_passive(self, builder) -> None:
        """No actuation: the robot is moved by the humans alone."""
        zero = builder.AddNamedSystem(
            "passive", ConstantVectorSource(np.zeros(self.plant.num_actuators()))
        )
        builder.Connect(zero.get_output_port(), self.actuation_port)

    def add_tnvic_assistance(
        self,
        builder,
        gmr: Gmr,
        time_range: tuple[float, float],
        patient_force_port,
        parameters: TnvicParameters = TnvicParameters(),
        covariance_method: CovarianceMethod = "exact",
        gains: PidGains = PidGains(),
        force_limit: ForceLimit = ForceLimit(),
        workspace: WorkspaceBox = WorkspaceBox(),
    ) -> TnvicAssistance:
        """GMR source → TNVIC (fed the measured patient force) → task-space PID → actuation."""
        source = builder.AddNamedSystem(
            "gmr_source", GmrTrajectorySource(gmr, time_range, self.time_step, covariance_method)
        )
        tnvic = builder.AddNamedSystem("tnvic", Tnvic(parameters, self.time_step, workspace))
        builder.Connect(source.GetOutputPort("covariance"), tnvic.GetInputPort("covariance"))
        controller = self._position_chain(
            builder, source, tnvic, patient_force_port, gains, force_limit
        )
        return TnvicAssistance(source, tnvic, controller)

    def add_impedance_assistance(
        self,
        builder,
        gmr: Gmr,
        time_range: tuple[float, float],
        patient_force_port,
        parameters: ImpedanceParameters,
        gains: PidGains = PidGains(),
        force_limit: ForceLimit = ForceLimit(),
        workspace: WorkspaceBox = WorkspaceBox(),
    ) -> ImpedanceAssistance:
        """GMR source → T–N impedance (3.23–3.29) → task-space PID → actuation."""
        source = builder.AddNamedSystem(
            "gmr_source", GmrTrajectorySource(gmr, time_range, self.time_step)
        )
        impedance = builder.AddNamedSystem(
            "tangential_normal_impedance",
            TangentialNormalImpedance(parameters, self.time_step, workspace),
        )
        controller = self._position_chain(
            builder, source, impedance, patient_force_port, gains, force_limit
        )
        return ImpedanceAssistance(source, impedance, controller)

    def _position_chain(self, builder, source, impedance, patient_force_port, gains, limit):
        """The measured patient force, the target and its frame into ``impedance``, its desired
        state into a task-space PID, the PID's torque as actuation."""
        builder.Connect(patient_force_port, impedance.GetInputPort("patient_force"))
        for name in ("target", "frame"):
            builder.Connect(source.GetOutputPort(name), impedance.GetInputPort(name))
        controller = builder.AddNamedSystem(
            "position_controller",
            TaskSpacePositionController(
                self.plant,
                self.robot.end_effector,
                gains,
                limit,
                kinematics=self.kinematics,
                end_effector_inputs=True,
                speed_limit=self.speed_limit,
            ),
        )
        builder.Connect(self.state_port, controller.GetInputPort("end_effector_state"))
        builder.Connect(self.plant_state_port, controller.GetInputPort("plant_state"))
        builder.Connect(
            impedance.GetOutputPort("desired_state"), controller.GetInputPort("desired_state")
        )
        builder.Connect(controller.GetOutputPort("actuation"), self.actuation_port)
        return controller

    def simulator(self, diagram, start, integrator="explicit_euler", assistance=None) -> Simulator:
        """A Simulator at rest with the handle at ``start`` (and the TNVIC starting there);
        ``integrator``: a ``SimulatorConfig`` or a scheme's name (:func:`configured_simulator`)."""
        simulator = configured_simulator(diagram, self.time_step, integrator)
        context = simulator.get_mutable_context()
        self.plant.SetPositions(
            self.plant.GetMyMutableContextFromRoot(context),
            self.robot.joint_positions_for(np.asarray(start, dtype=float)),
        )
        if assistance is not None:
            impedance = assistance.impedance
            impedance.set_initial_position(impedance.GetMyMutableContextFromRoot(context), start)
        return simulator


def configured_simulator(diagram, time_step: float, integrator="explicit_euler") -> Simulator:
    """A Simulator whose continuous states (the PIDs' integrals, the tank) are integrated as
    ``integrator`` says: Drake's ``SimulatorConfig`` applied as it is, or an integration
    scheme's name at ``time_step``, the step of the discrete plant and controllers; a
    ``Simulator_[AutoDiffXd]`` for a scalar-converted ``diagram``."""
    from pydrake.autodiffutils import AutoDiffXd
    from pydrake.systems.analysis import Simulator_
    from pydrake.systems.framework import System_

    scalar = AutoDiffXd if isinstance(diagram, System_[AutoDiffXd]) else float
    simulator = Simulator_[scalar](diagram)
    if not isinstance(integrator, SimulatorConfig):
        integrator = SimulatorConfig(
            integration_scheme=integrator, max_step_size=time_step, publish_every_time_step=False
        )
    ApplySimulatorConfig(integrator, simulator)
    return simulator
