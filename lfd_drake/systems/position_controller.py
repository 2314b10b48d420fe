"""Task-space PID position controller (thesis §3.3.2, §4.2.2: "followed by the PID controller").

Drake's ``PidController`` acts on the end-effector state [x; ẋ] against the desired state
[x_des; ẋ_des]; its force goes to the joints by τ = Jᵀ F with the force limit of
:class:`~lfd_drake.systems.safety.ForceLimit`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Frame
from pydrake.systems.controllers import PidController
from pydrake.systems.framework import Diagram, DiagramBuilder

from lfd_drake.systems.safety import ForceLimit
from lfd_drake.systems.task_space import CartesianForceToJointTorque, EndEffectorState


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
    """Inputs ``plant_state``, ``desired_state`` (4); outputs ``actuation``, ``fault``, ``force``
    (the task-space PID force before the limit)."""

    def __init__(
        self,
        plant: MultibodyPlant,
        frame: Frame,
        gains: PidGains = PidGains(),
        limit: ForceLimit = ForceLimit(),
    ) -> None:
        super().__init__()
        builder = DiagramBuilder()
        end_effector = builder.AddNamedSystem("end_effector_state", EndEffectorState(plant, frame))
        pid = builder.AddNamedSystem(
            "pid",
            PidController(
                kp=np.full(2, gains.proportional),
                ki=np.full(2, gains.integral),
                kd=np.full(2, gains.derivative),
            ),
        )
        jacobian_transpose = builder.AddNamedSystem(
            "force_to_torque", CartesianForceToJointTorque(plant, frame, limit)
        )
        builder.Connect(end_effector.state_port, pid.get_input_port_estimated_state())
        builder.Connect(pid.get_output_port_control(), jacobian_transpose.force_port)
        plant_state = builder.ExportInput(end_effector.plant_state_port, "plant_state")
        builder.ConnectInput(plant_state, jacobian_transpose.plant_state_port)
        builder.ExportInput(pid.get_input_port_desired_state(), "desired_state")
        builder.ExportOutput(jacobian_transpose.torque_port, "actuation")
        builder.ExportOutput(jacobian_transpose.fault_port, "fault")
        builder.ExportOutput(pid.get_output_port_control(), "force")
        builder.BuildInto(self)
