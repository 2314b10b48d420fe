"""Task-space adapters for an end-effector robot in a MultibodyPlant (docs §6).

``EndEffectorState`` reads [p; ṗ] of a frame out of the plant state, on chosen world axes
(x–y for a planar robot, x–y–z for the Phantom); ``CartesianForceToJointTorque`` maps a
task-space force on those axes to joint torque by τ = Jᵀ F. Both are scalar-convertible
(float, AutoDiffXd): a converted copy computes its kinematics on a converted copy of the plant.
"""

from __future__ import annotations

import sys

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Frame, JacobianWrtVariable, ModelInstanceIndex
from pydrake.systems.framework import LeafSystem_, ValueProducer
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake.scalar import SCALARS
from lfd_drake.systems.safety.limits import ForceLimit, is_finite
from lfd_drake.systems.templates import float_system

PLANE = (0, 1)


class FrameKinematics:
    """Which frame's origin, on which world axes: p, J and the joint velocities at a plant
    state. It keeps no result: systems evaluate it into a cache entry of their own Context
    (:class:`ContextKinematics`), so Contexts and threads never share an evaluation.
    """

    def __init__(self, plant: MultibodyPlant, frame: Frame, axes: tuple[int, ...] = PLANE):
        if not axes or any(a not in (0, 1, 2) for a in axes) or len(set(axes)) != len(axes):
            raise ValueError(f"axes must be distinct world axes among 0, 1, 2, got {axes}")
        self.plant, self.frame, self.axes = plant, frame, tuple(axes)
        self._rows, self._origin, self._world = list(axes), np.zeros(3), plant.world_frame()

    def converted(self, plant) -> FrameKinematics:
        """The same frame and axes on ``plant``, a scalar-converted copy of this one's."""
        return FrameKinematics(plant, plant.get_frame(self.frame.index()), self.axes)

    def evaluate(self, plant_context, state) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(p (m,), J (m, nv), v (nv,)) at the plant ``state`` [q; v], computed on
        ``plant_context`` (a scratch Context of this plant, which it overwrites)."""
        plant, world, origin, axes = self.plant, self._world, self._origin, self._rows
        plant.SetPositionsAndVelocities(plant_context, state)
        position = plant.CalcPointsPositions(plant_context, self.frame, origin, world)
        jacobian = plant.CalcJacobianTranslationalVelocity(
            plant_context, JacobianWrtVariable.kV, self.frame, origin, world, world
        )[axes]
        return position[axes, 0], jacobian, plant.GetVelocities(plant_context)


class _Evaluated:
    """A Context's scratch plant Context and the kinematics last computed on it."""

    def __init__(self, plant_context) -> None:
        self.plant_context, self.result = plant_context, None

    def __deepcopy__(self, memo):
        # A cloned Context gets its own scratch, and the result its cache may still hold.
        copy = _Evaluated(self.plant_context.Clone())
        copy.result = self.result
        return copy


class ContextKinematics:
    """On ``system``: the ``plant_state`` input and (p, J, v) at it, each Context computing on
    its own scratch plant Context, held where Drake caches per Context:

    - ``"entry"``: a cache entry of the system;
    - ``"output"``: the system's abstract ``kinematics`` output (an :class:`EndEffectorState`
      offers its evaluation to the robot's other adapters);
    - ``"shared"``: not computed here but read from an abstract ``kinematics`` input, to be
      connected to such an output (the robot's adapters then share one evaluation per step);
      the ``plant_state`` input is then not read, and the output connected must be of the
      same plant, frame and axes (not checked).

    ``read_state`` (context → [q; v]) replaces reading the input as it is (a monitor books
    float values).
    """

    def __init__(self, system, kinematics: FrameKinematics, mode: str, read_state=None) -> None:
        if mode not in ("entry", "output", "shared"):
            raise ValueError(f"mode must be 'entry', 'output' or 'shared', got {mode!r}")
        self.kinematics, self.mode = kinematics, mode
        plant = kinematics.plant
        self.plant_state_port = system.DeclareVectorInputPort(
            "plant_state", plant.num_multibody_states()
        )
        read = read_state or self.plant_state_port.Eval

        def allocate():
            return AbstractValue.Make(_Evaluated(plant.CreateDefaultContext()))

        def calc(context, abstract_value) -> None:
            evaluated = abstract_value.get_mutable_value()
            evaluated.result = kinematics.evaluate(evaluated.plant_context, read(context))

        needs = {self.plant_state_port.ticket()}
        if mode == "shared":
            self.port = system.DeclareAbstractInputPort("kinematics", AbstractValue.Make(None))
            self._holder = self.port
        elif mode == "output":
            self.port = system.DeclareAbstractOutputPort(
                "kinematics", allocate, calc, prerequisites_of_calc=needs
            )
            self._holder = self.port
        else:
            self.port = None
            self._holder = system.DeclareCacheEntry(
                "end-effector kinematics", ValueProducer(allocate=allocate, calc=calc), needs
            )

    def tickets(self) -> set:
        """What (p, J, v) depend on, for the prerequisites of an output computed from them."""
        if self.mode == "shared":
            return {self.port.ticket()}
        if self.mode == "output":
            return {self.port.cache_entry().ticket()}
        return {self._holder.ticket()}

    def at(self, context) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self._holder.Eval(context).result

    def scratch(self, context):
        """The scratch plant Context holding the plant state ``at`` computed at (in
        ``"shared"`` mode, the connected output's: a Context of that output's plant)."""
        return self._holder.Eval(context).plant_context


def _plant_kinematics(system, plant, frame, axes, kinematics, converted_from, mode):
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
    system.kinematics = kinematics  # which frame and axes (it holds no values)
    system._kinematics = ContextKinematics(system, kinematics, mode)
    system.plant_state_port = system._kinematics.plant_state_port
    if mode != "entry":
        system.kinematics_port = system._kinematics.port


@TemplateSystem.define("EndEffectorState_", T_list=SCALARS, scope=sys.modules[__name__])
def EndEffectorState_(T):
    class Impl(LeafSystem_[T]):
        """Output ``state`` = [p; ṗ] of ``frame``'s origin on ``axes`` (default x₁, x₂), and
        ``kinematics`` (abstract: p, J, v) for the adapters of the same robot to share."""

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
            # (p, J, v) as the abstract output ``kinematics``, for the robot's other adapters.
            _plant_kinematics(self, plant, frame, axes, kinematics, _converted_from, "output")
            self.state_port = self.DeclareVectorOutputPort(
                "state",
                2 * len(axes),
                self._calc_state,
                prerequisites_of_calc=self._kinematics.tickets(),
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, None, None, other._axes, None, converter, other)

        def _calc_state(self, context, output) -> None:
            position, jacobian, velocity = self._kinematics.at(context)
            output.SetFromVector(np.concatenate([position, jacobian @ velocity]))

    return Impl


EndEffectorState = float_system(EndEffectorState_)


@TemplateSystem.define("CartesianForceToJointTorque_", T_list=SCALARS, scope=sys.modules[__name__])
def CartesianForceToJointTorque_(T):
    class Impl(LeafSystem_[T]):
        """τ = Jᵀ F for a task-space ``force`` on ``axes`` applied at ``frame``.

        The output has every velocity of the plant (for ``applied_generalized_force``), or
        only those of ``model_instance`` (for that instance's actuation port). With a
        ``limit`` (on by default) it is a command path: the force norm is clamped and a
        non-finite force gives zero torque and ``fault`` = 1. With ``limit=None`` it maps a
        physical force (a human's). With ``shared_kinematics``, J comes from its
        ``kinematics`` input, to be connected to the robot's :class:`EndEffectorState` output
        of that name (one evaluation per step for the robot; ``plant_state`` is then not
        read); otherwise from ``plant_state``.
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
            *,
            shared_kinematics: bool = False,
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            mode = "shared" if shared_kinematics else "entry"
            _plant_kinematics(self, plant, frame, axes, kinematics, _converted_from, mode)
            self._shared = shared_kinematics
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
                prerequisites_of_calc={self.force_port.ticket(), *self._kinematics.tickets()},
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
                shared_kinematics=other._shared,
            )

        def _calc_torque(self, context, output) -> None:
            force = self.force_port.Eval(context)
            if self._limit is not None:
                if not is_finite(force):
                    output.SetFromVector(np.zeros(output.size()))
                    return
                force = self._limit.clamp(force)
            jacobian = self._kinematics.at(context)[1]
            torque = jacobian.T @ force
            if self._model_instance is not None:
                torque = self._plant.GetVelocitiesFromArray(self._model_instance, torque)
            output.SetFromVector(torque)

        def _calc_fault(self, context, output) -> None:
            faulted = self._limit is not None and not is_finite(self.force_port.Eval(context))
            output.SetAtIndex(0, 1.0 if faulted else 0.0)

    return Impl


CartesianForceToJointTorque = float_system(CartesianForceToJointTorque_)
