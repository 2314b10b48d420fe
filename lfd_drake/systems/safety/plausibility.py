"""Plausible readings only: a measured signal checked against stated physical bounds
(docs/passivity_and_safety.md, "Sensor faults").

A reading outside its bounds (or not finite) is a fault: the output holds a safe value
(per component, the last plausible reading, or for a velocity or force the ``fallback``
reading when one is connected and finite — the plant's own joint path, J q̇ — and zero
otherwise), ``fault`` = 1 while any component is
implausible and for ``hold_time`` after the last implausible sample, and then the system
recovers by itself. The controllers downstream read ``fault`` and hold their safe output.
Nothing implausible ever reaches a controller's state.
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
        components are out of bounds now) and ``next`` (n + 2: the state for the next step,
        the last plausible reading and the steps since the last implausible one), which the
        Diagram holds every ``period`` and feeds back as the input ``held``. No output
        depends on time: within a step every output is a function of the inputs and the held
        state, so Drake evaluates it once for all the integrator's stages. Scalar-convertible:
        a plausible reading passes with its derivative.
        """

        def _construct(
            self,
            bounds: ReadingBounds,
            hold_time: float = 0.05,
            period: float = 1e-3,
            fallback: bool = False,
            consistency: tuple[float, ...] | None = None,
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
                (("reading", n), ("fault", 1), ("implausible", n), ("next", n + 2)),
                self._calc_outputs,
                judged,
                ("reading", "fault", "implausible"),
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
                converter,
            )

        def _plausible(self, values, others) -> list[bool]:
            # NaN fails both comparisons, ±inf fails one: no separate finiteness test is needed.
            inside = [lo <= v <= hi for v, (lo, hi, _) in zip(values, self._checks, strict=True)]
            if self.consistency is None:
                return inside
            # A reading the plant's own joints (``others``, the fallback) contradict is no
            # reading of this robot: a plausible-looking but wrong value (stuck, offset, jump).
            return [
                ok
                and not (
                    math.isfinite(scalar.value(other))
                    and abs(scalar.value(v) - scalar.value(other)) > tolerance
                )
                for ok, v, other, tolerance in zip(
                    inside, values, others, self.consistency, strict=True
                )
            ]

        def _safe(self, values, plausible, last, others) -> list[float]:
            stand_in = [0.0] * self._n
            if others is not None and not all(plausible):
                stand_in = [v if math.isfinite(scalar.value(v)) else 0.0 for v in others]
            return [
                v if ok else (other if zero else held)
                for v, ok, held, other, (_, _, zero) in zip(
                    values, plausible, last, stand_in, self._checks, strict=True
                )
            ]

        def _calc_outputs(self, context) -> list:
            """[reading, fault, implausible, next held state] from the measured values and the
            held state: one judgement per step, whatever reads it."""
            n = self._n
            values = self.measured_port.Eval(context).tolist()
            others = self.fallback_port.Eval(context).tolist() if self.fallback else None
            held = self._state.held_port.Eval(context).tolist()  # all zeros before the first step
            plausible = self._plausible(values, others)
            bad = not all(plausible)
            started = scalar.value(held[n + 1]) != 0.0
            since = scalar.value(held[n]) if started else NEVER_STEPS
            # The hold after the last implausible reading (held_fault, counted in steps).
            holds = (since + 1.0) * self.period < self.hold_time - 1e-12
            reading = self._safe(values, plausible, held[:n], others)
            return [
                *reading,
                1.0 if bad or holds else 0.0,
                *[0.0 if ok else 1.0 for ok in plausible],
                *reading,
                0.0 if bad else since + 1.0,
                1.0,
            ]

    return Impl


PlausibleReadingLaw = float_system(PlausibleReading_)


class PlausibleReading(StateOutputs):
    """The plausibility guard as a system to wire: :class:`PlausibleReading_` with its inputs
    ``measured`` (and ``fallback``) and its outputs ``reading``, ``fault`` and
    ``implausible``, split in C++ off one Python output; its state (the last plausible
    reading and the steps since the last implausible one) held by Drake's ``ZeroOrderHold``
    every ``period``."""

    def __init__(
        self,
        bounds: ReadingBounds,
        hold_time: float = 0.05,
        period: float = 1e-3,
        fallback: bool = False,
        consistency: tuple[float, ...] | None = None,
    ) -> None:
        super().__init__(PlausibleReadingLaw(bounds, hold_time, period, fallback, consistency))
        self.bounds, self.hold_time, self.period = bounds, hold_time, period
        self.fallback, self.consistency = fallback, self.law.consistency
