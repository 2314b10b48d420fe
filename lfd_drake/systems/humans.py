"""Simulated humans acting on the robot's end-effector (docs §7).

Each outputs ``force`` (2, world): the force the human applies to the robot.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray
from pydrake.systems.framework import BasicVector_, LeafSystem_, NumericParameterIndex
from pydrake.systems.primitives import TrajectorySource
from pydrake.systems.scalar_conversion import TemplateSystem
from pydrake.trajectories import PiecewisePolynomial

from lfd_drake import scalar
from lfd_drake.systems.context_parameters import ContextParameters, TunedSystem
from lfd_drake.systems.ports import declare_state_to_force
from lfd_drake.systems.tangential_normal import to_world
from lfd_drake.systems.templates import float_system


def _saturate(force, max_norm: float):
    if force.dtype == object:
        norm = scalar.sqrt(force[0] * force[0] + force[1] * force[1])
        return force * (max_norm / norm) if norm.value() > max_norm else force
    norm = float(np.hypot(force[0], force[1]))
    return force * (max_norm / norm) if norm > max_norm else force


def _human(name: str, law: type):
    """A scalar-convertible human ``name_`` (float, AutoDiffXd) from ``law``: a class whose
    ``__init__`` takes the human's parameters and whose ``force(t, position, velocity)``
    gives the force it applies. Input ``end_effector_state`` [x; ẋ] (4); output ``force``
    (2), a function of that state and of time (so the integrator's stages reuse it). The
    law, built from the constructor's arguments, is a parameter in the Context:
    ``set_human(context, *args, **kwargs)`` gives one Context another human of the kind;
    ``parameters`` is the default law."""

    @TemplateSystem.define(name + "_", T_list=scalar.SCALARS, scope=sys.modules[__name__])
    def template(T):
        class Impl(TunedSystem, LeafSystem_[T]):
            def _construct(self, *args, converter=None, **kwargs):
                LeafSystem_[T].__init__(self, converter)
                self._arguments = (args, kwargs)
                self._tuned = ContextParameters(self, law(*args, **kwargs))
                declare_state_to_force(self, self._calc_force, time_dependent=True)

            def _construct_copy(self, other, converter=None):
                args, kwargs = other._arguments
                Impl._construct(self, *args, converter=converter, **kwargs)

            def set_human(self, context, *args, **kwargs) -> None:
                """This human's law with other arguments, in ``context`` only."""
                self._tuned.set(context, law(*args, **kwargs))

            def _calc_force(self, context, output) -> None:
                state = self.end_effector_state_port.Eval(context)
                output.SetFromVector(
                    self._tuned.get(context).force(context.get_time(), state[:2], state[2:])
                )

        Impl.__doc__ = law.__doc__
        return Impl

    return template


@dataclass(frozen=True)
class Tremor:
    """Sinusoidal involuntary force A sin(2π f t + φ) along a fixed world direction; with
    ``active_below_x1`` only while x₁ is below it (a section of the task, thesis §5.4.2)."""

    amplitude: float = 2.0
    frequency: float = 4.0
    phase: float = 0.0
    direction: tuple[float, float] = (0.0, 1.0)
    active_below_x1: float | None = None

    @cached_property
    def _unit_direction(self) -> NDArray[np.float64]:
        direction = np.asarray(self.direction, dtype=float)
        return direction / np.linalg.norm(direction)

    def force(self, t, position=None) -> NDArray[np.float64]:
        """At time ``t`` (a function of time alone: constant to a state derivative)."""
        direction = self._unit_direction
        if self.active_below_x1 is not None and position is not None:
            if position[0] >= self.active_below_x1:
                return np.zeros_like(direction)
        phase = 2.0 * np.pi * self.frequency * scalar.value(t) + self.phase
        return self.amplitude * np.sin(phase) * direction


@TemplateSystem.define("TremorForce_", T_list=scalar.SCALARS, scope=sys.modules[__name__])
def TremorForce_(T):
    class Impl(TunedSystem, LeafSystem_[T]):
        """A tremor alone (thesis §5.4.2: TENS in section 1 of experiment 3): the
        :class:`Tremor`'s force, a parameter in the Context (its phase is drawn per trial).

        Input ``end_effector_state`` [x; ẋ] (4); output ``force`` (2). Scalar-convertible.
        """

        def _construct(self, tremor: Tremor, converter=None) -> None:
            LeafSystem_[T].__init__(self, converter)
            self._tuned = ContextParameters(self, tremor)
            declare_state_to_force(self, self._calc_force, time_dependent=True)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.parameters, converter)

        def _calc_force(self, context, output) -> None:
            position = self.end_effector_state_port.Eval(context)[:2]
            output.SetFromVector(self._tuned.get(context).force(context.get_time(), position))

    return Impl


TremorForce = float_system(TremorForce_)


class _TensPatientLaw:
    """A patient with poor coordination and tremor (thesis §4.3.1, TENS-induced symptoms).

    Intent force towards ``goal`` (a wrong goal B' models poor coordination), saturated at
    ``max_intent_force``, plus the arm's viscosity ``−b ẋ``, muscle stiffness towards
    ``rest_position`` and a tremor; the total is limited to ``max_force`` (F_P,max).
    Scalar-convertible (float, AutoDiffXd).
    """

    def __init__(
        self,
        goal,
        intent_gain: float = 60.0,
        max_intent_force: float = 6.0,
        arm_damping: float = 8.0,
        muscle_stiffness: float = 0.0,
        rest_position=(0.0, 0.0),
        tremor: Tremor = Tremor(),
        max_force: float = 10.0,
    ) -> None:
        self.goal = np.asarray(goal, dtype=float)
        self.rest_position = np.asarray(rest_position, dtype=float)
        self.intent_gain = intent_gain
        self.max_intent_force = max_intent_force
        self.arm_damping = arm_damping
        self.muscle_stiffness = muscle_stiffness
        self.tremor = tremor
        self.max_force = max_force

    def force(self, t, position, velocity):
        intent = _saturate(self.intent_gain * (self.goal - position), self.max_intent_force)
        total = (
            intent
            - self.arm_damping * velocity
            + self.muscle_stiffness * (self.rest_position - position)
            + self.tremor.force(t, position)
        )
        return _saturate(total, self.max_force)


TensPatient_ = _human("TensPatient", _TensPatientLaw)
TensPatient = float_system(TensPatient_)


class _TherapistLaw:
    """A therapist guiding the robot along a corrective reference ``p_ref(t)``, ``ṗ_ref(t)``.

    Force = K (p_ref − x) + D (ṗ_ref − ẋ), saturated at ``max_force``; the trial-to-trial
    variability lives in the reference the therapist is given (see the scenario).
    Scalar-convertible (float, AutoDiffXd); the reference is a function of time alone.
    """

    def __init__(
        self,
        reference: Callable[[float], tuple[NDArray[np.float64], NDArray[np.float64]]],
        stiffness: float = 1500.0,
        damping: float = 80.0,
        max_force: float = 40.0,
    ) -> None:
        self.reference = reference
        self.stiffness = stiffness
        self.damping = damping
        self.max_force = max_force

    def force(self, t, position, velocity):
        reference_position, reference_velocity = self.reference(scalar.value(t))
        correction = self.stiffness * (reference_position - position) + self.damping * (
            reference_velocity - velocity
        )
        return _saturate(correction, self.max_force)


Therapist_ = _human("Therapist", _TherapistLaw)
Therapist = float_system(Therapist_)


class _PracticingPatientLaw(_TensPatientLaw):
    """A TENS patient (§4.3.1) who practises the task across repetitions (docs/adaptation.md):
    its wrong intent and tremor as given (scaled by the caller to its impairment), and its
    own voluntary effort, a grip of ``grip_stiffness``, ``grip_damping`` towards the learned
    movement ``reference(t)``, limited to ``effort_force``; the total limited to
    ``max_force`` (F_P,max). Without effort it is the TENS patient. Scalar-convertible."""

    def __init__(
        self,
        goal,
        reference=None,
        effort_force: float = 0.0,
        grip_stiffness: float = 150.0,
        grip_damping: float = 10.0,
        **tens,
    ) -> None:
        super().__init__(goal, **tens)
        self.effort_force = effort_force
        self.grip = None
        if effort_force > 0.0:
            if reference is None:
                raise ValueError("a patient with effort needs the reference it moves along")
            self.grip = _TherapistLaw(reference, grip_stiffness, grip_damping, effort_force)

    def force(self, t, position, velocity):
        total = super().force(t, position, velocity)
        if self.grip is None:
            return total
        return _saturate(total + self.grip.force(t, position, velocity), self.max_force)


PracticingPatient_ = _human("PracticingPatient", _PracticingPatientLaw)
PracticingPatient = float_system(PracticingPatient_)


def _finite_pair(force) -> NDArray[np.float64]:
    force = np.asarray(force, dtype=float)
    if force.shape != (2,) or not np.isfinite(force).all():
        raise ValueError(f"the T–N force must be two finite numbers (N), got {force.tolist()}")
    return force


@TemplateSystem.define("WorstCasePatient_", T_list=scalar.SCALARS, scope=sys.modules[__name__])
def WorstCasePatient_(T):
    class Impl(LeafSystem_[T]):
        """A constant force fixed in the moving T–N frame (thesis fig. 4.10).

        Input ``frame`` [cos θ, sin θ]; output ``force`` = Rᵀ F_TN. F_TN is a numeric
        parameter in the Context (:meth:`set_force`). Scalar-convertible.
        """

        def _construct(self, force_tangential_normal, converter=None) -> None:
            LeafSystem_[T].__init__(self, converter)
            self.force_tangential_normal = _finite_pair(force_tangential_normal)
            self._force = self.DeclareNumericParameter(
                BasicVector_[T](scalar.as_vector(T, self.force_tangential_normal.tolist()))
            )
            self.frame_port = self.DeclareVectorInputPort("frame", 2)
            self.force_port = self.DeclareVectorOutputPort(
                "force",
                2,
                self._calc_force,
                prerequisites_of_calc={
                    self.frame_port.ticket(),
                    self.numeric_parameter_ticket(NumericParameterIndex(self._force)),
                },
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.force_tangential_normal, converter)

        def set_force(self, context, force_tangential_normal) -> None:
            """F_TN (N) in ``context`` only."""
            force = _finite_pair(force_tangential_normal).tolist()
            context.get_mutable_numeric_parameter(self._force).SetFromVector(
                scalar.as_vector(T, force)
            )

        def _calc_force(self, context, output) -> None:
            cos, sin = self.frame_port.Eval(context)
            force = context.get_numeric_parameter(self._force).CopyToVector()
            output.SetFromVector(np.asarray(to_world(force, cos, sin)))

    return Impl


WorstCasePatient = float_system(WorstCasePatient_)


class SampledReference:
    """A reference path sampled on a uniform time grid: ``(t) -> (position, velocity)``.

    Before the first and after the last sample it holds the end positions at rest.
    """

    def __init__(self, times: NDArray[np.float64], positions: NDArray[np.float64]) -> None:
        self.times = np.asarray(times, dtype=float)
        self.positions = np.asarray(positions, dtype=float)
        self.velocities = np.gradient(self.positions, self.times, axis=0)
        self.velocities[[0, -1]] = 0.0
        # Each coordinate's samples contiguous: np.interp copies a strided column whole, at
        # every call (a 16 s reference at 1 ms: 16 000 samples, four times per step).
        self._columns = [np.ascontiguousarray(c) for c in (*self.positions.T, *self.velocities.T)]

    def __call__(self, t: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        if t <= self.times[0] or t >= self.times[-1]:
            index = 0 if t <= self.times[0] else -1
            return self.positions[index], np.zeros(self.positions.shape[1])
        values = np.array([np.interp(t, self.times, column) for column in self._columns])
        n = self.positions.shape[1]
        return values[:n], values[n:]


@dataclass(frozen=True)
class Spring:
    """A linear spring from a fixed ``anchor`` (m) to the end-effector: N/m, rest length m."""

    anchor: tuple[float, float]
    stiffness: float
    rest_length: float = 0.0


def spring_array_force(springs, arm_damping: float, position, velocity):
    """Σ k_i (‖a_i − x‖ − l_i) (a_i − x)/‖a_i − x‖ − b ẋ (thesis §3.4): ``springs`` as
    ((a_x, a_y), k, l) tuples; in scalar arithmetic for floats, in numpy for AutoDiffXd."""
    if np.asarray(position).dtype == object:
        total = -arm_damping * np.asarray(velocity)
        for (ax, ay), k, rest in springs:
            d = np.array([ax, ay]) - np.asarray(position)
            length = np.sqrt(d[0] * d[0] + d[1] * d[1])
            if scalar.value(length) > 0.0:
                total = total + (k * (length - rest) / length) * d
        return total
    x, y = float(position[0]), float(position[1])
    fx = -arm_damping * float(velocity[0])
    fy = -arm_damping * float(velocity[1])
    for (ax, ay), k, rest in springs:
        dx, dy = ax - x, ay - y
        length = math.hypot(dx, dy)
        if length > 0.0:
            pull = k * (length - rest) / length
            fx, fy = fx + pull * dx, fy + pull * dy
    return np.array([fx, fy])


def _spring_tuples(springs) -> list[tuple[tuple[float, float], float, float]]:
    return [
        ((float(s.anchor[0]), float(s.anchor[1])), float(s.stiffness), float(s.rest_length))
        for s in springs
    ]


@TemplateSystem.define("SpringArrayPatient_", T_list=scalar.SCALARS, scope=sys.modules[__name__])
def SpringArrayPatient_(T):
    class Impl(LeafSystem_[T]):
        """A child with muscle stiffness and poor coordination as a passive spring array
        (thesis §3.4, fig. 3.6(c); docs §7), plus viscous arm damping ``−b ẋ``.

        Input ``end_effector_state`` [x; ẋ] (4); output ``force`` (2). Scalar-convertible
        (float, AutoDiffXd): a closed loop through it can be linearised by Drake."""

        def _construct(self, springs: tuple[Spring, ...], arm_damping: float = 5.0, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if not springs:
                raise ValueError("a spring array needs at least one spring")
            self.springs = tuple(springs)
            self.anchors = np.array([s.anchor for s in springs], dtype=float)
            self.stiffness = np.array([s.stiffness for s in springs], dtype=float)
            self.rest_length = np.array([s.rest_length for s in springs], dtype=float)
            self.arm_damping = arm_damping
            self._springs = _spring_tuples(self.springs)
            declare_state_to_force(self, self._calc_force)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.springs, other.arm_damping, converter)

        def _calc_force(self, context, output) -> None:
            state = self.end_effector_state_port.Eval(context)
            output.SetFromVector(self.force(None, state[:2], state[2:]))

        def force(self, t, position, velocity):
            return spring_array_force(self._springs, self.arm_damping, position, velocity)

        def equilibrium(self) -> NDArray[np.float64]:
            """Where the springs balance (solved from the weighted mean of the anchors)."""
            guess = self.stiffness @ self.anchors / self.stiffness.sum()
            from scipy.optimize import fsolve  # here, not at import: 0.2 s

            return fsolve(lambda x: self.force(0.0, x, np.zeros(2)), guess, xtol=1e-12)

    return Impl


SpringArrayPatient = float_system(SpringArrayPatient_)


class _PracticingSpringPatientLaw:
    """A spring-array patient (§3.4) who practises a position-indexed task across repetitions
    (docs/adaptation.md): its ``springs`` (their stiffness scaled by the caller to its
    impairment) and arm damping, and its own voluntary effort towards the movement it was
    shown, the learned velocity field ``intent`` (ẋ_d(x), 5.18): ``intent_damping`` (ẋ_d(x) − ẋ)
    and, near the field's target x* (where ẋ_d fades), ``hold_stiffness`` w (x* − x), w = 1
    within Lim/2 of x* and falling smoothly to 0 at Lim (so the hold's force rises with the
    distance wherever the patient can rest short of x*), the sum limited to ``effort_force``;
    the total limited to ``max_force`` (F_P,max). Scalar-convertible."""

    def __init__(
        self,
        springs: tuple[Spring, ...],
        arm_damping: float = 5.0,
        intent=None,
        effort_force: float = 0.0,
        intent_damping: float = 60.0,
        hold_stiffness: float = 300.0,
        max_force: float = 10.0,
    ) -> None:
        if not springs:
            raise ValueError("a spring array needs at least one spring")
        if not (math.isfinite(max_force) and max_force > 0.0):
            raise ValueError(f"max_force must be a finite force > 0 N, got {max_force}")
        if effort_force > 0.0 and intent is None:
            raise ValueError("a patient with effort needs the movement it intends (ẋ_d(x))")
        self._springs, self.arm_damping = _spring_tuples(springs), arm_damping
        self.intent, self.effort_force, self.intent_damping = intent, effort_force, intent_damping
        self.hold_stiffness, self.max_force = hold_stiffness, max_force

    def force(self, t, position, velocity):
        total = spring_array_force(self._springs, self.arm_damping, position, velocity)
        if self.effort_force > 0.0:
            x = np.asarray(position)
            effort = self.intent_damping * (self.intent.desired_velocity(x) - np.asarray(velocity))
            to_target = self.intent.target - x
            fade = 2.0 * scalar.sqrt(to_target @ to_target) / self.intent.lim - 1.0  # 0 at Lim/2
            if scalar.value(fade) < 1.0:
                u = fade if scalar.value(fade) > 0.0 else 0.0
                weight = 1.0 - u * u * (3.0 - 2.0 * u)
                effort = effort + (self.hold_stiffness * weight) * to_target
            total = total + _saturate(effort, self.effort_force)
        return _saturate(total, self.max_force)


PracticingSpringPatient_ = _human("PracticingSpringPatient", _PracticingSpringPatientLaw)
PracticingSpringPatient = float_system(PracticingSpringPatient_)


def recorded_patient(times, forces) -> TrajectorySource:
    """A recorded patient's force (N, world) as a Drake ``TrajectorySource``: sample ``forces
    (N, n)`` at ``times (N,)`` held until the next sample, the last one for good."""
    times, forces = np.asarray(times, dtype=float), np.asarray(forces, dtype=float)
    held = PiecewisePolynomial.ZeroOrderHold(
        np.append(times, times[-1] + 1.0), np.vstack([forces, forces[-1:]]).T
    )
    return TrajectorySource(held)
