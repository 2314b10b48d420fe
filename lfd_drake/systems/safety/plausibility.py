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


@TemplateSystem.define("PlausibleReading_", T_list=SCALARS, scope=sys.modules[__name__])
def PlausibleReading_(T):
    class Impl(LeafSystem_[T]):
        """Input ``measured`` (n), and with ``fallback=True`` the input ``fallback`` (n: an
        independent reading of the same signal); one output ``outputs`` whose parts are ``reading``
        (n, the measured value or its safe value), ``fault`` (1), ``implausible`` (n: which
        components are out of bounds now), ``blind`` (1: faulted without an estimate) and
        ``next`` (n + 2: the state for the next step,
        the last plausible reading and the steps since the last implausible one), which the
        Diagram holds every ``period`` and feeds back as the input ``held``. No output
        depends on time: within a step every output is a function of the inputs and the held
        state, so Drake evaluates it once for all the integrator's stages. Scalar-convertible:
        a plausible reading passes with its derivative.

        With ``consistency`` (n tolerances) a reading further than its tolerance from the
        fallback is implausible; with ``rate`` (m/s, for a state [x; ẋ]) so is a position
        that moved since the last reading by more than its velocity explains, to ``rate``.
        Both need the fallback.
        """

        def _construct(
            self,
            bounds: ReadingBounds,
            hold_time: float = 0.05,
            period: float = 1e-3,
            fallback: bool = False,
            consistency: tuple[float, ...] | None = None,
            rate: float | None = None,
            converter=None,
        ):
            LeafSystem_[T].__init__(self, converter)
            if not (math.isfinite(hold_time) and hold_time >= 0.0):
                raise ValueError(f"hold_time must be a finite number ≥ 0 s, got {hold_time}")
            self.bounds, self.hold_time, self.period = bounds, float(hold_time), period
            self.fallback = fallback
            n = len(bounds.lower)
            self._n = n
            if consistency is not None:
                if not fallback or len(consistency) != n:
                    raise ValueError(
                        f"consistency needs the fallback reading and {n} tolerances, got "
                        f"{consistency!r} (fallback={fallback})"
                    )
                if not all(math.isfinite(c) and c > 0.0 for c in consistency):
                    raise ValueError(
                        f"consistency tolerances must be finite and > 0: {consistency}"
                    )
            self.consistency = None if consistency is None else tuple(map(float, consistency))
            if rate is not None and not (
                fallback and n % 2 == 0 and math.isfinite(rate) and rate > 0.0
            ):
                raise ValueError(
                    "rate needs the fallback reading, a state [x; ẋ] and a tolerance that is "
                    f"finite and > 0 m/s, got {rate!r} (fallback={fallback}, size {n})"
                )
            self.rate = None if rate is None else float(rate)
            self._checks = list(
                zip(bounds.lower, bounds.upper, bounds.zero_when_implausible, strict=True)
            )
            self.measured_port = self.DeclareVectorInputPort("measured", n)
            # Where a zero safe value would switch damping off exactly when it matters (a
            # robot pushed past the speed bound), the independent reading stands in.
            self.fallback_port = self.DeclareVectorInputPort("fallback", n) if fallback else None
            # Held (C++, by the Diagram): the last plausible reading (n), the steps since the
            # last implausible one, and 1 once started; all zeros before the first step.
            judged = {self.measured_port.ticket()}
            if fallback:
                judged.add(self.fallback_port.ticket())
            self._state = OutputGroups(
                self,
                (
                    ("reading", n),
                    ("fault", 1),
                    ("implausible", n),
                    ("blind", 1),
                    ("next", n + 2),
                ),
                self._calc_outputs,
                judged,
                ("reading", "fault", "implausible", "blind"),
                held="next",
                period=period,
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(
                self,
                other.bounds,
                other.hold_time,
                other.period,
                other.fallback,
                other.consistency,
                other.rate,
                converter,
            )

        def _plausible(self, values, others, last) -> list[bool]:
            # NaN fails both comparisons, ±inf fails one: no separate finiteness test is needed.
            plausible = [lo <= v <= hi for v, (lo, hi, _) in zip(values, self._checks, strict=True)]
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
            half = self._n // 2
            for i in range(half):
                j = i + half
                velocity = scalar.value(values[j] if plausible[j] else others[j])
                moved = (scalar.value(values[i]) - scalar.value(last[i])) / self.period
                if math.isfinite(velocity) and not abs(moved - velocity) <= self.rate:
                    plausible[i] = False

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

        def _calc_outputs(self, context) -> list:
            """[reading, fault, implausible, next held state] from the measured values and the
            held state: one judgement per step, whatever reads it."""
            n = self._n
            values = self.measured_port.Eval(context).tolist()
            others = self.fallback_port.Eval(context).tolist() if self.fallback else None
            held = self._state.held_port.Eval(context).tolist()  # all zeros before the first step
            started = scalar.value(held[n + 1]) != 0.0
            plausible = self._plausible(values, others, held[:n] if started else None)
            bad = not all(plausible)
            since = scalar.value(held[n]) if started else NEVER_STEPS
            # The hold after the last implausible reading (held_fault, counted in steps).
            holds = (since + 1.0) * self.period < self.hold_time - 1e-12
            reading, estimated = self._safe(values, plausible, held[:n], others)
            fault = bad or holds
            # With a fallback, a step is blind only while a component has no estimate; without
            # one, for as long as the fault (and its hold) lasts.
            blind = (bad and not estimated) if self.fallback else fault
            return [
                *reading,
                1.0 if fault else 0.0,
                *[0.0 if ok else 1.0 for ok in plausible],
                1.0 if blind else 0.0,
                *reading,
                0.0 if bad else since + 1.0,
                1.0,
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
        super().__init__(
            PlausibleReadingLaw(bounds, hold_time, period, fallback, consistency, rate)
        )
        self.bounds, self.hold_time, self.period = bounds, hold_time, period
        self.fallback, self.consistency, self.rate = fallback, self.law.consistency, rate
