"""Task-space PID position controller (thesis §3.3.2, §4.2.2: "followed by the PID controller").

Drake's ``PidController`` acts on the end-effector state [p; ṗ] against the desired state
[p_des; ṗ_des]; its force goes to the joints by τ = Jᵀ F with the force limit of
:class:`~lfd_drake.systems.safety.limits.ForceLimit`. For an arm that gravity acts on (the Phantom),
Drake's ``InverseDynamics`` in gravity-compensation mode is added to the torque.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Frame, ModelInstanceIndex
from pydrake.systems.controllers import InverseDynamics, PidController
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, MatrixGain

from lfd_drake.systems.safety.limits import ForceLimit, SpeedLimit
from lfd_drake.systems.task_space import (
    PLANE,
    CartesianForceToJointTorque,
    EndEffectorState,
    FrameKinematics,
)


@dataclass(frozen=True)
class PidGains:
    """Per-axis task-space gains: N/m, N/(m·s), N·s/m."""

    proportional: float = 4000.0
    integral: float = 20000.0
    derivative: float = 120.0

    def __post_init__(self) -> None:
        for name in ("proportional", "integral", "derivative"):
            if not getattr(self, name) >= 0.0:
                raise ValueError(f"PidGains.{name} must be ≥ 0, got {getattr(self, name)}")


class TaskSpacePositionController(Diagram):
    """Inputs ``plant_state``, ``desired_state`` [p_des; ṗ_des]; outputs ``actuation`` (the
    joints of ``model_instance``, or all), ``fault`` and ``force`` (the PID force before the
    limit). With ``end_effector_inputs``, the input ``end_effector_state`` (the robot's
    :class:`EndEffectorState` output, evaluated once for all its systems) is the PID's
    estimated state; ``plant_state`` then feeds only the Jacobian (and gravity compensation).
    The command carries ``speed_limit``'s damping (:class:`SpeedLimit`). Everything inside is
    Drake's C++."""

    def __init__(
        self,
        plant: MultibodyPlant,
        frame: Frame,
        gains: PidGains = PidGains(),
        limit: ForceLimit = ForceLimit(),
        axes: tuple[int, ...] = PLANE,
        model_instance: ModelInstanceIndex | None = None,
        gravity_compensation: bool = False,
        kinematics: FrameKinematics | None = None,
        end_effector_inputs: bool = False,
        speed_limit: SpeedLimit = SpeedLimit(),
    ) -> None:
        super().__init__()
        builder = DiagramBuilder()
        n = len(axes)
        pid = builder.AddNamedSystem(
            "pid",
            PidController(
                kp=np.full(n, gains.proportional),
                ki=np.full(n, gains.integral),
                kd=np.full(n, gains.derivative),
            ),
        )
        jacobian_transpose = builder.AddNamedSystem(
            "force_to_torque",
            CartesianForceToJointTorque(
                plant, frame, limit, axes, model_instance, kinematics, speed_limit
            ),
        )
        builder.Connect(pid.get_output_port_control(), jacobian_transpose.force_port)
        plant_state = builder.ExportInput(jacobian_transpose.plant_state_port, "plant_state")
        if end_effector_inputs:  # the robot's own EndEffectorState, evaluated once for all
            builder.ExportInput(pid.get_input_port_estimated_state(), "end_effector_state")
        else:
            end_effector = builder.AddNamedSystem(
                "end_effector_state",
                EndEffectorState(plant, frame, axes, jacobian_transpose.kinematics),
            )
            builder.ConnectInput(plant_state, end_effector.plant_state_port)
            builder.Connect(end_effector.state_port, pid.get_input_port_estimated_state())
        builder.ExportInput(pid.get_input_port_desired_state(), "desired_state")
        actuation = jacobian_transpose.torque_port
        if gravity_compensation:
            gravity = builder.AddNamedSystem(
                "gravity_compensation",
                InverseDynamics(plant, InverseDynamics.InverseDynamicsMode.kGravityCompensation),
            )
            builder.ConnectInput(plant_state, gravity.get_input_port_estimated_state())
            nv = plant.num_velocities()
            selection = (
                np.eye(nv)
                if model_instance is None
                else np.column_stack(
                    [plant.GetVelocitiesFromArray(model_instance, e) for e in np.eye(nv)]
                )
            )
            select = builder.AddNamedSystem("select_joints", MatrixGain(selection))
            builder.Connect(gravity.get_output_port_generalized_force(), select.get_input_port())
            total = builder.AddNamedSystem("actuation_sum", Adder(2, selection.shape[0]))
            builder.Connect(actuation, total.get_input_port(0))
            builder.Connect(select.get_output_port(), total.get_input_port(1))
            actuation = total.get_output_port()
        builder.ExportOutput(actuation, "actuation")
        builder.ExportOutput(jacobian_transpose.fault_port, "fault")
        builder.ExportOutput(pid.get_output_port_control(), "force")
        builder.BuildInto(self)
