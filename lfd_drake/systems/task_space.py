"""Task-space adapters for an end-effector robot in a MultibodyPlant (docs §6).

``EndEffectorState`` reads [p; ṗ] of a frame out of the plant state, on chosen world axes
(x–y for a planar robot, x–y–z for the Phantom); ``CartesianForceToJointTorque`` maps a
task-space force on those axes to joint torque by τ = Jᵀ F. Both are scalar-convertible
(float, AutoDiffXd): a converted copy computes its kinematics on a converted copy of the plant.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Frame, JacobianWrtVariable, ModelInstanceIndex
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake.scalar import SCALARS
from lfd_drake.systems.safety import ForceLimit, is_finite

PLANE = (0, 1)


class FrameKinematics:
    """p, J and the joint velocities of ``frame``'s origin on ``axes`` at a plant state.

    The task-space adapters of one robot share one of these: each 1 kHz step evaluates
    them at the same plant state, and the last result is reused while it is unchanged (for
    float states; an AutoDiffXd plant's are computed each time).
    """

    def __init__(self, plant: MultibodyPlant, frame: Frame, axes: tuple[int, ...] = PLANE):
        if not axes or any(a not in (0, 1, 2) for a in axes) or len(set(axes)) != len(axes):
            raise ValueError(f"axes must be distinct world axes among 0, 1, 2, got {axes}")
        self.plant, self.frame, self.axes = plant, frame, tuple(axes)
        self._context = plant.CreateDefaultContext()
        self._rows, self._origin, self._world = list(axes), np.zeros(3), plant.world_frame()
        self._last_key, self._last = None, None

    def converted(self, plant) -> FrameKinematics:
        """The same frame and axes on ``plant``, a scalar-converted copy of this one's."""
        return FrameKinematics(plant, plant.get_frame(self.frame.index()), self.axes)

    def at(self, state) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(p (m,), J (m, nv), v (nv,)) at the plant ``state`` [q; v]."""
        cached = state.dtype != object
        key = state.tobytes() if cached else None
        if cached and key == self._last_key:
            return self._last
        plant, context, world, origin = self.plant, self._context, self._world, self._origin
        plant.SetPositionsAndVelocities(context, state)
        axes = self._rows
        position = plant.CalcPointsPositions(context, self.frame, origin, world)
        jacobian = plant.CalcJacobianTranslationalVelocity(
            context, JacobianWrtVariable.kV, self.frame, origin, world, world
        )[axes]
        result = (position[axes, 0], jacobian, plant.GetVelocities(context))
        if cached:
            self._last_key, self._last = key, result
        return result


def _plant_kinematics(system, plant, frame, axes, kinematics, converted_from=None):
    """Shared set-up: the plant-state input and the frame's kinematics at it. A converted
    copy (``converted_from``) gets its own kinematics on a converted copy of the plant."""
    if converted_from is not None:
        plant = converted_from._plant.ToAutoDiffXd()
        kinematics = converted_from.kinematics.converted(plant)
    elif kinematics is None:
        kinematics = FrameKinematics(plant, frame, axes)
    elif (kinematics.plant, kinematics.frame.index(), kinematics.axes) != (
        plant,
        frame.index(),
        tuple(axes),
    ):
        raise ValueError("kinematics must be of the same plant, frame and axes")
    system._plant, system._frame, system._axes = plant, kinematics.frame, tuple(axes)
    system.kinematics = kinematics  # shared with the robot's other adapters
    system.plant_state_port = system.DeclareVectorInputPort(
        "plant_state", plant.num_multibody_states()
    )


@TemplateSystem.define("EndEffectorState_", T_list=SCALARS)
def EndEffectorState_(T):
    class Impl(LeafSystem_[T]):
        """Output ``state`` = [p; ṗ] of ``frame``'s origin on ``axes`` (default x₁, x₂)."""

        def _construct(
            self,
            plant: MultibodyPlant,
            frame: Frame,
            axes: tuple[int, ...] = PLANE,
            kinematics: FrameKinematics | None = None,
            converter=None,
            _converted_from=None,
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            _plant_kinematics(self, plant, frame, axes, kinematics, _converted_from)
            self.state_port = self.DeclareVectorOutputPort(
                "state",
                2 * len(axes),
                self._calc_state,
                prerequisites_of_calc={self.plant_state_port.ticket()},
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, None, None, other._axes, None, converter, other)

        def _calc_state(self, context, output) -> None:
            position, jacobian, velocity = self.kinematics.at(self.plant_state_port.Eval(context))
            output.SetFromVector(np.concatenate([position, jacobian @ velocity]))

    return Impl


EndEffectorState = EndEffectorState_[None]


@TemplateSystem.define("CartesianForceToJointTorque_", T_list=SCALARS)
def CartesianForceToJointTorque_(T):
    class Impl(LeafSystem_[T]):
        """τ = Jᵀ F for a task-space ``force`` on ``axes`` applied at ``frame``.

        The output has every velocity of the plant (for ``applied_generalized_force``), or
        only those of ``model_instance`` (for that instance's actuation port). With a
        ``limit`` (on by default) it is a command path: the force norm is clamped and a
        non-finite force gives zero torque and ``fault`` = 1. With ``limit=None`` it maps a
        physical force (a human's).
        """

        def _construct(
            self,
            plant: MultibodyPlant,
            frame: Frame,
            limit: ForceLimit | None = ForceLimit(),
            axes: tuple[int, ...] = PLANE,
            model_instance: ModelInstanceIndex | None = None,
            kinematics: FrameKinematics | None = None,
            converter=None,
            _converted_from=None,
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            _plant_kinematics(self, plant, frame, axes, kinematics, _converted_from)
            self._limit = limit
            self._model_instance = model_instance
            plant = self._plant
            size = (
                plant.num_velocities()
                if model_instance is None
                else plant.num_velocities(model_instance)
            )
            self.force_port = self.DeclareVectorInputPort("force", len(axes))
            self.torque_port = self.DeclareVectorOutputPort(
                "torque",
                size,
                self._calc_torque,
                prerequisites_of_calc={self.force_port.ticket(), self.plant_state_port.ticket()},
            )
            self.fault_port = self.DeclareVectorOutputPort(
                "fault", 1, self._calc_fault, prerequisites_of_calc={self.force_port.ticket()}
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(
                self,
                None,
                None,
                other._limit,
                other._axes,
                other._model_instance,
                None,
                converter,
                other,
            )

        def _calc_torque(self, context, output) -> None:
            force = self.force_port.Eval(context)
            if self._limit is not None:
                if not is_finite(force):
                    output.SetFromVector(np.zeros(output.size()))
                    return
                force = self._limit.clamp(force)
            jacobian = self.kinematics.at(self.plant_state_port.Eval(context))[1]
            torque = jacobian.T @ force
            if self._model_instance is not None:
                torque = self._plant.GetVelocitiesFromArray(self._model_instance, torque)
            output.SetFromVector(torque)

        def _calc_fault(self, context, output) -> None:
            faulted = self._limit is not None and not is_finite(self.force_port.Eval(context))
            output.SetAtIndex(0, 1.0 if faulted else 0.0)

    return Impl


CartesianForceToJointTorque = CartesianForceToJointTorque_[None]
