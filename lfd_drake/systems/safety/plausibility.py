"""Plausible readings only: a measured signal checked against stated physical bounds
(docs/passivity_and_safety.md, "Sensor faults").

A reading outside its bounds (or not finite) is a fault: the output holds a safe value, per
component the ``fallback`` reading when one is connected and finite (an estimate of the same
signal: in the station, the plant's own joint path p(q), J q̇), else the last plausible
reading (a position) or zero (a velocity or force). ``fault`` = 1 while any component is
implausible and for ``hold_time`` after the last implausible sample, and then the system
recovers by itself. A reading may also be judged against the fallback (``consistency``) and,
for a state [x; ẋ], its position's change against its velocity (``rate``): a stuck, offset,
jumping or late reading within range. ``blind`` = 1 while ``fault`` is set and the reading
is not an estimate of the robot (no fallback, or a fallback that is not finite where it is
needed). Downstream, a controller that needs the reading to be the robot's (the potential
field) holds its safe output while ``blind``; the velocity field damps first while
``fault``. Nothing implausible ever reaches a controller's state.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake import scalar
from lfd_drake.scalar import SCALARS
from lfd_drake.systems.ports import OutputGroups, StateOutputs
from lfd_drake.systems.templates import float_system


@dataclass(frozen=True)
class ReadingBounds:
    """Per component: ``lower`` ≤ reading ≤ ``upper``; ``zero_when_implausible`` selects the
    components whose safe value is 0 (a velocity or a force) instead of the last plausible
    reading (a position)."""

    lower: tuple[float, ...]
    upper: tuple[float, ...]
    zero_when_implausible: tuple[bool, ...]

    def __post_init__(self) -> None:
        lower, upper = np.asarray(self.lower, float), np.asarray(self.upper, float)
        if not (lower.shape == upper.shape == (len(self.zero_when_implausible),)):
            raise ValueError("ReadingBounds: lower, upper and zero_when_implausible differ in size")
        if not (
            np.all(np.isfinite(lower)) and np.all(np.isfinite(upper)) and np.all(lower < upper)
        ):
            raise ValueError(f"ReadingBounds needs finite lower < upper, got {lower}, {upper}")

    @classmethod
    def end_effector_state(cls, lower, upper, max_speed: float) -> ReadingBounds:
        """[x; ẋ]: the position in the box [lower, upper] (m), each velocity component within
        ±``max_speed`` (m/s)."""
        n = len(lower)
        return cls(
            tuple(lower) + (-max_speed,) * n,
            tuple(upper) + (max_speed,) * n,
            (False,) * n + (True,) * n,
        )

    @classmethod
    def force(cls, sensor_range: float, dimension: int = 2) -> ReadingBounds:
        """A force sensor reading within ±``sensor_range`` (N) per axis."""
        return cls((-sensor_range,) * dimension, (sensor_range,) * dimension, (True,) * dimension)


NEVER_STEPS = 1e9  # steps since the last implausible reading, of a guard that has seen none


class Judgement(NamedTuple):
    """One step's judgement of a reading: ``reading`` (the measured value or its safe value),
    ``fault``, ``implausible`` (per component), ``blind`` (faulted without an estimate) and
    ``held``, the state for the next step. (A tuple: made at every step of a 1 kHz loop.)"""

    reading: list
    fault: bool
    implausible: list[bool]
    blind: bool
    held: list


@dataclass(frozen=True)
class Plausibility:
    """The plausibility rule of the module docstring for a reading of ``bounds``' size n, judged
    every ``period`` (s), a fault held ``hold_time`` (s) after the last implausible reading.

    With ``fallback`` (an independent reading of the same signal, passed to :meth:`judge`) an
    implausible component takes its value when finite. With ``consistency`` (n tolerances) a
    reading further than its tolerance from the fallback is implausible; with ``rate`` (m/s,
    for a state [x; ẋ]) so is a position that moved since the last reading by more than its
    velocity explains, to ``rate``: both need the fallback. With ``max_change`` so is a
    component that changed by more than that since the last reading within bounds (a force no
    hand makes in one sample; each later reading is compared with the one before it, so a
    true step is one fault and its hold).

    The state it keeps (:meth:`judge`'s ``held``, all zeros before the first step): the last
    reading passed on (n), the steps since the last implausible one, 1 once started, and with
    ``max_change`` the last reading within bounds (n) and 1 once there is one."""

    bounds: ReadingBounds
    hold_time: float = 0.05
    period: float = 1e-3
    fallback: bool = False
    consistency: tuple[float, ...] | None = None
    rate: float | None = None
    max_change: float | None = None

    def __post_init__(self) -> None:
        if not (math.isfinite(self.hold_time) and self.hold_time >= 0.0):
            raise ValueError(f"hold_time must be a finite number ≥ 0 s, got {self.hold_time}")
        if not (math.isfinite(self.period) and self.period > 0.0):
            raise ValueError(f"period must be a finite number > 0 s, got {self.period}")
        n = len(self.bounds.lower)
        if self.consistency is not None:
            if not self.fallback or len(self.consistency) != n:
                raise ValueError(
                    f"consistency needs the fallback reading and {n} tolerances, got "
                    f"{self.consistency!r} (fallback={self.fallback})"
                )
            if not all(math.isfinite(c) and c > 0.0 for c in self.consistency):
                raise ValueError(
                    f"consistency tolerances must be finite and > 0: {self.consistency}"
                )
            object.__setattr__(self, "consistency", tuple(map(float, self.consistency)))
        rate = self.rate
        if rate is not None and not (
            self.fallback and n % 2 == 0 and math.isfinite(rate) and rate > 0.0
        ):
            raise ValueError(
                "rate needs the fallback reading, a state [x; ẋ] and a tolerance that is "
                f"finite and > 0 m/s, got {rate!r} (fallback={self.fallback}, size {n})"
            )
        change = self.max_change
        if change is not None and not (math.isfinite(change) and change > 0.0):
            raise ValueError(f"max_change must be a finite change > 0, got {change!r}")
        object.__setattr__(self, "hold_time", float(self.hold_time))
        # A count from which on the hold is over ((s + 1) h ≥ hold): where judge stops it.
        object.__setattr__(self, "_hold_steps", float(math.ceil(self.hold_time / self.period)))
        object.__setattr__(
            self,
            "_checks",
            list(
                zip(
                    self.bounds.lower,
                    self.bounds.upper,
                    self.bounds.zero_when_implausible,
                    strict=True,
                )
            ),
        )

    @property
    def size(self) -> int:
        return len(self.bounds.lower)

    @property
    def held_size(self) -> int:
        return held_size(self.size, self.max_change is not None)

    def judge(self, values, others, held, signals_finite: bool = True) -> Judgement:
        """The judgement of ``values`` (n) with the ``others`` (the fallback, n, or None) and
        the ``held`` state; ``signals_finite`` False (a learned model's output the consumer
        also reads is not finite) is a fault too. Float or AutoDiffXd values (a plausible
        reading passes with its derivative)."""
        n = self.size
        started = scalar.value(held[n + 1]) != 0.0
        last = held[:n]
        in_bounds = [lo <= v <= hi for v, (lo, hi, _) in zip(values, self._checks, strict=True)]
        plausible = self._plausible(in_bounds, values, others, last if started else None)
        within = self._judge_change(values, held, in_bounds, plausible) if self.max_change else []
        bad = not (all(plausible) and signals_finite)
        since = scalar.value(held[n]) if started else NEVER_STEPS
        # The hold after the last implausible reading, counted in steps.
        holds = (since + 1.0) * self.period < self.hold_time - 1e-12
        reading, estimated = self._safe(values, plausible, last, others)
        fault = bad or holds
        # With a fallback, a step is blind only while a component has no estimate; without
        # one, for as long as the fault (and its hold) lasts.
        blind = (bad and not estimated) if self.fallback else fault
        # The count stops once the hold is over: a healthy guard is at rest.
        count = 0.0 if bad else min(since + 1.0, self._hold_steps)
        next_held = [*reading, count, 1.0, *within]
        return Judgement(reading, fault, [not ok for ok in plausible], blind, next_held)

    def _plausible(self, in_bounds, values, others, last) -> list[bool]:
        # NaN fails both comparisons, ±inf fails one: no separate finiteness test is needed.
        plausible = list(in_bounds)
        if self.consistency is not None:
            # A reading the plant's own joints (``others``, the fallback) contradict is no
            # reading of this robot: a plausible-looking but wrong value (stuck, offset).
            plausible = [
                ok
                and not (
                    math.isfinite(scalar.value(other))
                    and abs(scalar.value(v) - scalar.value(other)) > tolerance
                )
                for ok, v, other, tolerance in zip(
                    plausible, values, others, self.consistency, strict=True
                )
            ]
        if self.rate is not None and last is not None:
            self._judge_rate(values, others, last, plausible)
        return plausible

    def _judge_rate(self, values, others, last, plausible) -> None:
        """A position that moved since the last reading (``last``) by more than its
        velocity explains (the velocity's reading, or its stand-in when that is faulted):
        a jump no motion makes. Marks such components implausible in ``plausible``."""
        half = self.size // 2
        for i in range(half):
            j = i + half
            velocity = scalar.value(values[j] if plausible[j] else others[j])
            moved = (scalar.value(values[i]) - scalar.value(last[i])) / self.period
            if math.isfinite(velocity) and not abs(moved - velocity) <= self.rate:
                plausible[i] = False

    def _judge_change(self, values, held, in_bounds, plausible) -> list:
        """Marks in ``plausible`` each component that changed by more than ``max_change``
        since the last reading within bounds; returns the held part for the next step: this
        reading when every component is within bounds (``in_bounds``), else that last one."""
        n = self.size
        previous, has = held[n + 2 : 2 * n + 2], scalar.value(held[2 * n + 2]) != 0.0
        if has:
            for i, (v, p) in enumerate(zip(values, previous, strict=True)):
                if abs(scalar.value(v) - scalar.value(p)) > self.max_change:
                    plausible[i] = False
        return [*values, 1.0] if all(in_bounds) else [*previous, held[2 * n + 2]]

    def _safe(self, values, plausible, last, others) -> tuple[list, bool]:
        """The reading with each implausible component replaced by its safe value, and
        whether every replaced component is an estimate (a finite fallback)."""
        reading, estimated = [], True
        for i, (v, ok, (_, _, zero)) in enumerate(
            zip(values, plausible, self._checks, strict=True)
        ):
            if ok:
                reading.append(v)
            elif others is not None and math.isfinite(scalar.value(others[i])):
                reading.append(others[i])
            else:
                reading.append(0.0 if zero else last[i])
                estimated = False
        return reading, estimated


def held_size(n: int, max_change: bool) -> int:
    """The size of a :class:`Plausibility` rule's state for a reading of size ``n``."""
    return n + 2 + (n + 1 if max_change else 0)


PATIENT_FORCE_HELD = held_size(2, True)  # the T–N controllers' patient-force rule's state


def patient_force_plausibility(
    force_range: float, hold_time: float, period: float, force_rate: float
) -> Plausibility:
    """The T–N controllers' rule for their patient-force reading (2): within ±``force_range``
    (N per axis) and changed by at most ``force_rate`` (N/s) over a sample, a fault held
    ``hold_time`` (s). The controllers judge it in their own update (one Python call per step
    for the element and its guard) and hold the desired position while it is faulted."""
    if not (math.isfinite(force_range) and force_range > 0.0):
        raise ValueError(f"force_range must be a finite range > 0 N, got {force_range}")
    if not (math.isfinite(force_rate) and force_rate > 0.0):
        raise ValueError(f"force_rate must be a finite rate > 0 N/s, got {force_rate}")
    return Plausibility(
        ReadingBounds.force(force_range), hold_time, period, max_change=force_rate * period
    )


@TemplateSystem.define("PlausibleReading_", T_list=SCALARS, scope=sys.modules[__name__])
def PlausibleReading_(T):
    class Impl(LeafSystem_[T]):
        """A :class:`Plausibility` rule as a LeafSystem. Input ``measured`` (n), and with a
        fallback the input ``fallback`` (n: an independent reading of the same signal); one
        output ``outputs`` whose parts are ``reading`` (n, the measured value or its safe
        value), ``fault`` (1), ``implausible`` (n: which components are implausible now),
        ``blind`` (1: faulted without an estimate) and ``next`` (the rule's state for the next
        step), which the Diagram holds every ``period`` and feeds back as the input ``held``.
        No output depends on time: within a step every output is a function of the inputs and
        the held state, so Drake evaluates it once for all the integrator's stages.
        Scalar-convertible: a plausible reading passes with its derivative.
        """

        def _construct(self, rule: Plausibility, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self.rule = rule
            n = rule.size
            self.measured_port = self.DeclareVectorInputPort("measured", n)
            # Where a zero safe value would switch damping off exactly when it matters (a
            # robot pushed past the speed bound), the independent reading stands in.
            self.fallback_port = (
                self.DeclareVectorInputPort("fallback", n) if rule.fallback else None
            )
            judged = {self.measured_port.ticket()}
            if rule.fallback:
                judged.add(self.fallback_port.ticket())
            self._state = OutputGroups(
                self,
                (
                    ("reading", n),
                    ("fault", 1),
                    ("implausible", n),
                    ("blind", 1),
                    ("next", rule.held_size),
                ),
                self._calc_outputs,
                judged,
                ("reading", "fault", "implausible", "blind"),
                held="next",
                period=rule.period,
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.rule, converter)

        def _calc_outputs(self, context) -> list:
            """[reading, fault, implausible, blind, next held state] from the measured values
            and the held state: one judgement per step, whatever reads it."""
            values = self.measured_port.Eval(context).tolist()
            others = self.fallback_port.Eval(context).tolist() if self.rule.fallback else None
            held = self._state.held_port.Eval(context).tolist()  # all zeros before the first step
            judged = self.rule.judge(values, others, held)
            return [
                *judged.reading,
                1.0 if judged.fault else 0.0,
                *[1.0 if bad else 0.0 for bad in judged.implausible],
                1.0 if judged.blind else 0.0,
                *judged.held,
            ]

    return Impl


PlausibleReadingLaw = float_system(PlausibleReading_)


class PlausibleReading(StateOutputs):
    """The plausibility guard as a system to wire: :class:`PlausibleReading_` with its inputs
    ``measured`` (and ``fallback``) and its outputs ``reading``, ``fault``, ``implausible``
    and ``blind``, split in C++ off one Python output; its state (the last plausible
    reading and the steps since the last implausible one) held by Drake's ``ZeroOrderHold``
    every ``period``."""

    def __init__(
        self,
        bounds: ReadingBounds,
        hold_time: float = 0.05,
        period: float = 1e-3,
        fallback: bool = False,
        consistency: tuple[float, ...] | None = None,
        rate: float | None = None,
    ) -> None:
        rule = Plausibility(bounds, hold_time, period, fallback, consistency, rate)
        super().__init__(PlausibleReadingLaw(rule))
        self.rule = rule
        self.bounds, self.hold_time, self.period = bounds, rule.hold_time, period
        self.fallback, self.consistency, self.rate = fallback, rule.consistency, rate
