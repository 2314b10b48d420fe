"""Task-space adapters for an end-effector robot in a MultibodyPlant (docs §6).

``EndEffectorState`` reads [p; ṗ] of a frame out of the plant state, on chosen world axes
(x–y for a planar robot, x–y–z for the Phantom); ``CartesianForceToJointTorque`` maps a
task-space force on those axes to joint torque by τ = Jᵀ F. Both run in Drake's C++: p(q) and
J(q) are taken once, as symbolic expressions, from the plant's own symbolic copy
(``ToSymbolic``), and evaluated by a ``SymbolicVectorSystem`` each step: no Python call, no
length written in Python, any robot the plant holds; float and AutoDiffXd. The state is one
Python call per step (a ``SymbolicVectorSystem`` output depends on time, so every Python
system downstream of it would be evaluated again at each integrator stage).
``EndEffectorKinematics`` offers (p, J, v) as an abstract output for Python systems that need
J itself (evaluated in Python, only when a system reads it).
"""

from __future__ import annotations

import sys

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Frame, JacobianWrtVariable, ModelInstanceIndex
from pydrake.symbolic import (
    Expression,
    MakeMatrixVariable,
    MakeVectorVariable,
    Variable,
    if_then_else,
)
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem_, ValueProducer
from pydrake.systems.primitives import ConstantVectorSource, Multiplexer, SymbolicVectorSystem
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake.scalar import SCALARS
from lfd_drake.systems.safety.limits import ForceLimit, SpeedLimit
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
        self._symbolic = None
        self._reach = None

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

    def reachable_box(self, samples: int = 4096) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) on ``axes``: the box around every position the frame takes over a
        grid of about ``samples`` joint positions within the plant's limits (an unlimited
        position taken over a full turn, −π to π). Where the robot can be at all: a reading
        outside it (plus a margin for the grid's spacing) is no position of this robot.
        Computed once per kinematics."""
        if self._reach is None:
            plant = self.plant
            low, high = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
            low = np.where(np.isfinite(low), low, -np.pi)
            high = np.where(np.isfinite(high), high, np.pi)
            per_joint = max(2, int(np.ceil(samples ** (1.0 / max(len(low), 1)))))
            grids = np.meshgrid(
                *[np.linspace(a, b, per_joint) for a, b in zip(low, high, strict=True)],
                indexing="ij",
            )
            context = plant.CreateDefaultContext()
            positions = []
            for q in np.stack([g.ravel() for g in grids], axis=1):
                plant.SetPositions(context, q)
                positions.append(
                    plant.CalcPointsPositions(context, self.frame, self._origin, self._world)[
                        self._rows, 0
                    ]
                )
            positions = np.array(positions)
            self._reach = (positions.min(axis=0), positions.max(axis=0))
        return self._reach

    def symbolic(self) -> tuple:
        """(plant, x, v, p(q), J(q)): the plant's symbolic copy, its state's variables
        x = [q; v] and v, and the frame's position and translational Jacobian on ``axes`` as
        Drake expressions of q (taken once, on first use)."""
        if self._symbolic is None:
            plant = self.plant.ToSymbolic()
            context = plant.CreateDefaultContext()
            q = MakeVectorVariable(plant.num_positions(), "q")
            v = MakeVectorVariable(plant.num_velocities(), "v")
            plant.SetPositions(context, q)
            plant.SetVelocities(context, v)
            frame, world = plant.get_frame(self.frame.index()), plant.world_frame()
            p = plant.CalcPointsPositions(context, frame, self._origin, world)[self._rows, 0]
            jacobian = plant.CalcJacobianTranslationalVelocity(
                context, JacobianWrtVariable.kV, frame, self._origin, world, world
            )[self._rows]
            self._symbolic = (plant, np.concatenate([q, v]), v, p, jacobian)
        return self._symbolic


def expression_product(matrix, vector) -> np.ndarray:
    """``matrix`` · ``vector`` of Drake expressions (numpy's object matmul warns)."""
    return np.array([sum(a * b for a, b in zip(row, vector, strict=True)) for row in matrix])


def expression_system(inputs, outputs) -> SymbolicVectorSystem:
    """Drake's ``SymbolicVectorSystem`` evaluating ``outputs``, expressions of the variables
    ``inputs`` (its one input port), in C++. It holds one continuous state, constant (ẋ = 0)
    and read by nothing: Drake 1.51's stateless ``SymbolicVectorSystem`` fails when a Diagram
    with continuous states asks for its derivatives (symbolic_vector_system.cc:353, "condition
    'dynamics_.size() > 0' failed"); a constant state feeds no other state, so the step map's
    loop states (:func:`~lfd_drake.analysis.stability.loop_states`) leave it out."""
    return SymbolicVectorSystem(
        state=[Variable("held")], dynamics=[Expression(0.0)], input=inputs, output=outputs
    )


def _joint_torque(symbolic_plant, jacobian, force, model_instance):
    """Jᵀ ``force``: every velocity of the plant, or those of ``model_instance`` (not None)."""
    torque = expression_product(jacobian.T, force)
    if model_instance is not None:
        torque = symbolic_plant.GetVelocitiesFromArray(model_instance, torque)
    return torque


def kinematics_for(plant, frame, axes, kinematics: FrameKinematics | None) -> FrameKinematics:
    """``kinematics`` when it is of ``plant``, ``frame`` and ``axes`` (so several systems of
    one robot share its symbolic expressions), new ones without it."""
    if kinematics is None:
        return FrameKinematics(plant, frame, axes)
    if (kinematics.plant, kinematics.frame.index(), kinematics.axes) != (
        plant,
        frame.index(),
        tuple(axes),
    ):
        raise ValueError("kinematics must be of the same plant, frame and axes")
    return kinematics


def _own_kinematics(plant, frame, axes, kinematics, converted_from):
    """(plant, kinematics) of a task-space system: ``kinematics`` of ``plant``, ``frame`` and
    ``axes`` (new ones without it), or for a scalar-converted copy (``converted_from``) the
    same frame and axes on a converted copy of that system's plant."""
    if converted_from is not None:
        plant = converted_from._plant.ToAutoDiffXd()
        return plant, converted_from.kinematics.converted(plant)
    return plant, kinematics_for(plant, frame, axes, kinematics)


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
    """On ``system``: the ``plant_state`` input and (p, J, v) at a plant state, each Context
    computing on its own scratch plant Context, held where Drake caches per Context:

    - ``"entry"``: :meth:`evaluate`, called inside the system's own callbacks (the passivity
      monitor's update, once per update) on a scratch held in a cache entry that Drake never
      invalidates: no call from Drake of its own;
    - ``"output"``: :meth:`at`, the system's abstract ``kinematics`` output at the input
      (:class:`EndEffectorKinematics`).
    """

    def __init__(self, system, kinematics: FrameKinematics, mode: str) -> None:
        if mode not in ("entry", "output"):
            raise ValueError(f"mode must be 'entry' or 'output', got {mode!r}")
        self.kinematics, self.mode = kinematics, mode
        plant = kinematics.plant
        self.plant_state_port = system.DeclareVectorInputPort(
            "plant_state", plant.num_multibody_states()
        )

        def allocate():
            return AbstractValue.Make(_Evaluated(plant.CreateDefaultContext()))

        def calc(context, abstract_value) -> None:
            evaluated = abstract_value.get_mutable_value()
            evaluated.result = kinematics.evaluate(
                evaluated.plant_context, self.plant_state_port.Eval(context)
            )

        if mode == "output":
            self.port = system.DeclareAbstractOutputPort(
                "kinematics", allocate, calc, prerequisites_of_calc={self.plant_state_port.ticket()}
            )
            self._holder = self.port
        else:
            self.port = None
            self._holder = system.DeclareCacheEntry(
                "scratch plant Context",
                ValueProducer(allocate=allocate, calc=lambda context, abstract_value: None),
                {system.nothing_ticket()},
            )

    def at(self, context) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(p, J, v) at the ``plant_state`` input ("output": Drake's cached value)."""
        return self._holder.Eval(context).result

    def evaluate(self, context, state) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(p, J, v) at the plant ``state`` [q; v], computed now on ``context``'s scratch."""
        evaluated = self._holder.Eval(context)
        evaluated.result = self.kinematics.evaluate(evaluated.plant_context, state)
        return evaluated.result

    def scratch(self, context):
        """The scratch plant Context holding the plant state last computed at."""
        return self._holder.Eval(context).plant_context


@TemplateSystem.define("EndEffectorKinematics_", T_list=SCALARS, scope=sys.modules[__name__])
def EndEffectorKinematics_(T):
    class Impl(LeafSystem_[T]):
        """Output ``kinematics`` (abstract: p, J, v of ``frame``'s origin on ``axes``) at the
        ``plant_state`` input, for Python systems that need J (a Drake cache, per Context:
        computed in Python when, and only when, a connected system reads it)."""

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
            plant, kinematics = _own_kinematics(plant, frame, axes, kinematics, _converted_from)
            self._plant, self.kinematics = plant, kinematics
            self._kinematics = ContextKinematics(self, kinematics, "output")
            self.plant_state_port = self._kinematics.plant_state_port
            self.kinematics_port = self._kinematics.port

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, None, None, other.kinematics.axes, None, converter, other)

    return Impl


EndEffectorKinematics = float_system(EndEffectorKinematics_)


@TemplateSystem.define("EndEffectorState_", T_list=SCALARS, scope=sys.modules[__name__])
def EndEffectorState_(T):
    class Impl(LeafSystem_[T]):
        """Input ``plant_state`` [q; v]; output ``state`` = [p; ṗ] of ``frame``'s origin on
        ``axes`` (default x₁, x₂), from the plant: one Python call per plant step, however
        many systems read it, and none more at an integrator's stages (it depends on the
        plant state alone, not on time). The plant Context it computes on is its own
        Context's scratch (a cache entry that is never invalidated, allocated once per
        Context), so Contexts never share an evaluation."""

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
            plant, kinematics = _own_kinematics(plant, frame, axes, kinematics, _converted_from)
            self._plant, self.kinematics = plant, kinematics
            self._frame, self._rows = kinematics.frame, list(kinematics.axes)
            self.plant_state_port = self.DeclareVectorInputPort(
                "plant_state", plant.num_multibody_states()
            )
            self._scratch = self.DeclareCacheEntry(
                "scratch plant Context",
                ValueProducer(
                    allocate=lambda: AbstractValue.Make(_Evaluated(plant.CreateDefaultContext())),
                    calc=lambda context, value: None,
                ),
                {self.nothing_ticket()},
            )
            self.state_port = self.DeclareVectorOutputPort(
                "state",
                2 * len(kinematics.axes),
                self._calc_state,
                prerequisites_of_calc={self.plant_state_port.ticket()},
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, None, None, other.kinematics.axes, None, converter, other)

        def _calc_state(self, context, output) -> None:
            scratch = self._scratch.Eval(context).plant_context
            self._plant.SetPositionsAndVelocities(scratch, self.plant_state_port.Eval(context))
            frame, rows = self._frame, self._rows
            position = frame.CalcPoseInWorld(scratch).translation()[rows]
            velocity = frame.CalcSpatialVelocityInWorld(scratch).translational()[rows]
            output.SetFromVector(np.concatenate([position, velocity]))

    return Impl


EndEffectorState = float_system(EndEffectorState_)


class CartesianForceToJointTorque(Diagram):
    """τ = Jᵀ F for a task-space ``force`` on ``axes`` applied at ``frame``, at the
    ``plant_state`` input, in C++ (the module's ``SymbolicVectorSystem``).

    The output has every velocity of the plant (for ``applied_generalized_force``), or only
    those of ``model_instance`` (for that instance's actuation port). With a ``limit`` (on by
    default) it is a command path: the force is clamped by :meth:`ForceLimit.clamp_expression`
    (a non-finite force gives zero torque), and ``fault`` = 1 while the force is not finite.
    With ``limit=None`` it maps a physical force (a human's); ``fault`` is then 0. A command
    path also carries the station's ``speed_limit`` (:class:`SpeedLimit`, on by default): its
    damping is added to the clamped force, and ``speed_limit_power`` F_s·ẋ (W, ≤ 0) is what it
    removes."""

    def __init__(
        self,
        plant: MultibodyPlant,
        frame: Frame,
        limit: ForceLimit | None = ForceLimit(),
        axes: tuple[int, ...] = PLANE,
        model_instance: ModelInstanceIndex | None = None,
        kinematics: FrameKinematics | None = None,
        speed_limit: SpeedLimit = SpeedLimit(),
    ) -> None:
        super().__init__()
        self.kinematics = kinematics_for(plant, frame, axes, kinematics)
        symbolic_plant, x, v, _, jacobian = self.kinematics.symbolic()
        force = MakeVectorVariable(len(axes), "F")
        builder = DiagramBuilder()
        if limit is None:
            # Jᵀ F uses each entry of J once: one expression of the state and the force.
            inputs = builder.AddNamedSystem("state_and_force", Multiplexer([x.size, force.size]))
            map_ = builder.AddNamedSystem(
                "J_transpose_F",
                expression_system(
                    np.concatenate([x, force]),
                    _joint_torque(symbolic_plant, jacobian, force, model_instance),
                ),
            )
            builder.Connect(inputs.get_output_port(), map_.get_input_port())
            builder.ExportInput(inputs.get_input_port(0), "plant_state")
            builder.ExportInput(inputs.get_input_port(1), "force")
            fault = builder.AddNamedSystem("no_fault", ConstantVectorSource([0.0]))
        else:
            # The clamp and the speed limit use J (through ẋ = J v) many times over: J(q) is
            # evaluated once per step by a system of its own, and the command's expressions
            # read its entries as variables (a Drake expression is evaluated, and inspected
            # for feedthrough at every Build, as a tree: shared parts again at each use).
            named = MakeMatrixVariable(*jacobian.shape, "J")
            entries = named.ravel()
            jacobian_of_q = builder.AddNamedSystem(
                "jacobian", expression_system(x, jacobian.ravel())
            )
            applied = limit.clamp_expression(force)
            velocity = expression_product(named, v)
            slowing = speed_limit.force_expression(velocity, force, limit)
            power = sum(f * w for f, w in zip(slowing, velocity, strict=True))
            torque = _joint_torque(symbolic_plant, named, applied + slowing, model_instance)
            inputs = builder.AddNamedSystem(
                "state_jacobian_and_force", Multiplexer([x.size, entries.size, force.size])
            )
            builder.Connect(jacobian_of_q.get_output_port(), inputs.get_input_port(1))
            variables = np.concatenate([x, entries, force])
            map_ = builder.AddNamedSystem("J_transpose_F", expression_system(variables, torque))
            builder.Connect(inputs.get_output_port(), map_.get_input_port())
            builder.ExportInput(inputs.get_input_port(0), "plant_state")
            builder.ConnectInput("plant_state", jacobian_of_q.get_input_port())
            norm_squared = sum(f * f for f in force)
            fault = builder.AddNamedSystem(
                "non_finite_force",
                expression_system(force, [if_then_else(norm_squared < np.inf, 0.0, 1.0)]),
            )
            builder.ExportInput(inputs.get_input_port(2), "force")
            builder.ConnectInput("force", fault.get_input_port())
            removed = builder.AddNamedSystem(
                "speed_limit_power", expression_system(variables, [power])
            )
            builder.Connect(inputs.get_output_port(), removed.get_input_port())
            builder.ExportOutput(removed.get_output_port(), "speed_limit_power")
        builder.ExportOutput(map_.get_output_port(), "torque")
        builder.ExportOutput(fault.get_output_port(), "fault")
        builder.BuildInto(self)
        if limit is not None:
            self.speed_limit_power_port = self.GetOutputPort("speed_limit_power")
        self.plant_state_port = self.GetInputPort("plant_state")
        self.force_port = self.GetInputPort("force")
        self.torque_port = self.GetOutputPort("torque")
        self.fault_port = self.GetOutputPort("fault")
