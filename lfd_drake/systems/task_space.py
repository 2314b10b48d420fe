"""Task-space adapters for an end-effector robot in a MultibodyPlant (SPEC §6).

``EndEffectorState`` reads [p; ṗ] of a frame out of the plant state, on chosen world axes
(x–y for a planar robot, x–y–z for the Phantom); ``CartesianForceToJointTorque`` maps a
task-space force on those axes to joint torque by τ = Jᵀ F.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Frame, JacobianWrtVariable, ModelInstanceIndex
from pydrake.systems.framework import BasicVector, LeafSystem

from lfd_drake.systems.safety import ForceLimit, is_finite

PLANE = (0, 1)


class _PlantKinematics(LeafSystem):
    """Shared set-up: a private plant context kept at the input plant state."""

    def __init__(self, plant: MultibodyPlant, frame: Frame, axes: tuple[int, ...]) -> None:
        super().__init__()
        if not axes or any(a not in (0, 1, 2) for a in axes) or len(set(axes)) != len(axes):
            raise ValueError(f"axes must be distinct world axes among 0, 1, 2, got {axes}")
        self._plant = plant
        self._frame = frame
        self._axes = list(axes)
        self._plant_context = plant.CreateDefaultContext()
        self._world = plant.world_frame()
        self.plant_state_port = self.DeclareVectorInputPort(
            "plant_state", plant.num_multibody_states()
        )

    def _position_and_jacobian(self, context):
        plant, plant_context, world = self._plant, self._plant_context, self._world
        plant.SetPositionsAndVelocities(plant_context, self.plant_state_port.Eval(context))
        position = plant.CalcPointsPositions(plant_context, self._frame, np.zeros(3), world)
        jacobian = plant.CalcJacobianTranslationalVelocity(
            plant_context, JacobianWrtVariable.kV, self._frame, np.zeros(3), world, world
        )
        return position[self._axes, 0], jacobian[self._axes]


class EndEffectorState(_PlantKinematics):
    """Output ``state`` = [p; ṗ] of ``frame``'s origin on ``axes`` (default x₁, x₂)."""

    def __init__(self, plant: MultibodyPlant, frame: Frame, axes: tuple[int, ...] = PLANE) -> None:
        super().__init__(plant, frame, axes)
        self.state_port = self.DeclareVectorOutputPort("state", 2 * len(axes), self._calc_state)

    def _calc_state(self, context, output: BasicVector) -> None:
        position, jacobian = self._position_and_jacobian(context)
        velocity = jacobian @ self._plant.GetVelocities(self._plant_context)
        output.SetFromVector(np.concatenate([position, velocity]))


class CartesianForceToJointTorque(_PlantKinematics):
    """τ = Jᵀ F for a task-space ``force`` on ``axes`` applied at ``frame``.

    The output has every velocity of the plant (for ``applied_generalized_force``), or only
    those of ``model_instance`` (for that instance's actuation port). With a ``limit`` (on by
    default) it is a command path: the force norm is clamped and a non-finite force gives
    zero torque and ``fault`` = 1. With ``limit=None`` it maps a physical force (a human's).
    """

    def __init__(
        self,
        plant: MultibodyPlant,
        frame: Frame,
        limit: ForceLimit | None = ForceLimit(),
        axes: tuple[int, ...] = PLANE,
        model_instance: ModelInstanceIndex | None = None,
    ) -> None:
        super().__init__(plant, frame, axes)
        self._limit = limit
        self._model_instance = model_instance
        size = (
            plant.num_velocities()
            if model_instance is None
            else plant.num_velocities(model_instance)
        )
        self.force_port = self.DeclareVectorInputPort("force", len(axes))
        self.torque_port = self.DeclareVectorOutputPort("torque", size, self._calc_torque)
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
        torque = jacobian.T @ force
        if self._model_instance is not None:
            torque = self._plant.GetVelocitiesFromArray(self._model_instance, torque)
        output.SetFromVector(torque)

    def _calc_fault(self, context, output: BasicVector) -> None:
        faulted = self._limit is not None and not is_finite(self.force_port.Eval(context))
        output.SetAtIndex(0, 1.0 if faulted else 0.0)
