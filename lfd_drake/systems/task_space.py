"""Task-space adapters for a planar end-effector robot in a MultibodyPlant.

``EndEffectorState`` reads [p; ṗ] (x–y) of a frame out of the plant state;
``CartesianForceToJointTorque`` maps a task-space force to joint torque by τ = Jᵀ F (SPEC §6).
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Frame, JacobianWrtVariable
from pydrake.systems.framework import BasicVector, LeafSystem

from lfd_drake.systems.safety import ForceLimit, is_finite

_PLANE = slice(0, 2)


class _PlantKinematics(LeafSystem):
    """Shared set-up: a private plant context kept at the input plant state."""

    def __init__(self, plant: MultibodyPlant, frame: Frame) -> None:
        super().__init__()
        self._plant = plant
        self._frame = frame
        self._plant_context = plant.CreateDefaultContext()
        self._world = plant.world_frame()
        self.plant_state_port = self.DeclareVectorInputPort(
            "plant_state", plant.num_multibody_states()
        )

    def _position_and_jacobian(self, context):
        self._plant.SetPositionsAndVelocities(
            self._plant_context, self.plant_state_port.Eval(context)
        )
        position = self._plant.CalcPointsPositions(
            self._plant_context, self._frame, np.zeros(3), self._world
        )[_PLANE, 0]
        jacobian = self._plant.CalcJacobianTranslationalVelocity(
            self._plant_context,
            JacobianWrtVariable.kV,
            self._frame,
            np.zeros(3),
            self._world,
            self._world,
        )[_PLANE]
        return position, jacobian


class EndEffectorState(_PlantKinematics):
    """Output ``state`` = [x₁, x₂, ẋ₁, ẋ₂] of ``frame``'s origin in the world x–y plane."""

    def __init__(self, plant: MultibodyPlant, frame: Frame) -> None:
        super().__init__(plant, frame)
        self.state_port = self.DeclareVectorOutputPort("state", 4, self._calc_state)

    def _calc_state(self, context, output: BasicVector) -> None:
        position, jacobian = self._position_and_jacobian(context)
        velocity = jacobian @ self._plant.GetVelocities(self._plant_context)
        output.SetFromVector(np.concatenate([position, velocity]))


class CartesianForceToJointTorque(_PlantKinematics):
    """τ = Jᵀ F for a task-space ``force`` (2) applied at ``frame``.

    With a ``limit`` (on by default) it is a command path: the force norm is clamped and a
    non-finite force gives zero torque and ``fault`` = 1. With ``limit=None`` it maps a
    physical force (a human's) unchanged.
    """

    def __init__(
        self, plant: MultibodyPlant, frame: Frame, limit: ForceLimit | None = ForceLimit()
    ) -> None:
        super().__init__(plant, frame)
        self._limit = limit
        self.force_port = self.DeclareVectorInputPort("force", 2)
        self.torque_port = self.DeclareVectorOutputPort(
            "torque", plant.num_velocities(), self._calc_torque
        )
        self.fault_port = self.DeclareVectorOutputPort(
            "fault", 1, self._calc_fault, prerequisites_of_calc={self.force_port.ticket()}
        )

    def _calc_torque(self, context, output: BasicVector) -> None:
        force = self.force_port.Eval(context)
        if self._limit is not None:
            if not is_finite(force):
                output.SetFromVector(np.zeros(output.size()))
                return
            force = self._limit.clamp(force)
        _, jacobian = self._position_and_jacobian(context)
        output.SetFromVector(jacobian.T @ force)

    def _calc_fault(self, context, output: BasicVector) -> None:
        faulted = self._limit is not None and not is_finite(self.force_port.Eval(context))
        output.SetAtIndex(0, 1.0 if faulted else 0.0)
