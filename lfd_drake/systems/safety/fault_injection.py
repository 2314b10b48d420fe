"""Sensor faults injected into a simulated measurement: a safety reviewer's campaign.

Each :class:`SignalFault` changes what a measured signal reads from ``start`` for ``duration``
seconds, in one of :data:`KINDS` of ways: replaced by ``value`` (a number, NaN or ±inf; out of
range, or plausible but wrong), ``stuck`` at its reading at ``start``, an ``offset`` of
``value`` added, a ``jump`` of ``value`` that fades back to the truth over ``duration`` (a
sensor's filter recovering), or ``delayed`` by ``value`` seconds. The true signal still acts
on the physics (humans, environment, loggers); only what the controllers read is faulted.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake.scalar import SCALARS
from lfd_drake.scalar import value as value_of
from lfd_drake.systems.templates import float_system

SIGNALS = ("end_effector_position", "end_effector_velocity", "patient_force")
KINDS = ("value", "stuck", "offset", "jump", "delayed")
PLAUSIBLE_KINDS = KINDS[1:]  # faults whose reading is the robot's own, altered: inside any range
MAX_DELAY = 1.0  # s: a reading later than this is no reading of the current motion


@dataclass(frozen=True)
class SignalFault:
    """One fault: ``signal`` (one of :data:`SIGNALS`), ``start`` and ``duration`` (s), the
    ``kind`` (one of :data:`KINDS`, ``"value"`` by default) and its ``value``: the reading it
    shows (``value``), the offset or jump added (``offset``, ``jump``; m, m/s or N), the
    delay (``delayed``; s, in (0, :data:`MAX_DELAY`]); ``stuck`` does not use it."""

    signal: str
    start: float
    duration: float
    value: float = 0.0
    kind: str = "value"

    def __post_init__(self) -> None:
        if self.signal not in SIGNALS:
            raise ValueError(f"signal must be one of {SIGNALS}, got {self.signal!r}")
        if not (math.isfinite(self.start) and self.start >= 0.0):
            raise ValueError(f"start must be a finite time ≥ 0 s, got {self.start}")
        if not (math.isfinite(self.duration) and self.duration > 0.0):
            raise ValueError(f"duration must be a finite time > 0 s, got {self.duration}")
        if self.kind not in KINDS:
            raise ValueError(f"kind must be one of {KINDS}, got {self.kind!r}")
        if self.kind in ("offset", "jump") and not math.isfinite(self.value):
            raise ValueError(f"an {self.kind}'s value must be finite, got {self.value}")
        if self.kind == "delayed" and not 0.0 < self.value <= MAX_DELAY:
            raise ValueError(
                f"a delayed reading's value is its delay in s, in (0, {MAX_DELAY:g}], "
                f"got {self.value}"
            )

    @property
    def end(self) -> float:
        return self.start + self.duration


@TemplateSystem.define("FaultInjection_", T_list=SCALARS, scope=sys.modules[__name__])
def FaultInjection_(T):
    class Impl(LeafSystem_[T]):
        """Input ``true`` (n); output ``measured`` (n): the true signal, with each fault's
        ``components`` (a slice) changed while it lasts. A ``stuck`` or ``delayed`` fault needs
        the signal's past: then a periodic update every ``period`` keeps the last samples
        (newest first, as many as the longest delay needs) and each stuck fault's reading, so
        a delayed reading is late by its delay to within one sample. Scalar-convertible."""

        def _construct(
            self,
            size: int,
            faults: list[tuple[SignalFault, slice]],
            period: float = 1e-3,
            converter=None,
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            if not (math.isfinite(period) and period > 0.0):
                raise ValueError(f"period must be a finite time > 0 s, got {period}")
            self._size, self._faults, self.period = size, list(faults), period
            self._stuck = [i for i, (f, _) in enumerate(faults) if f.kind == "stuck"]
            delays = [round(f.value / period) for f, _ in faults if f.kind == "delayed"]
            self._history = max([max(d, 1) for d in delays], default=0)
            self.true_port = self.DeclareVectorInputPort("true", size)
            needs = {self.true_port.ticket(), self.time_ticket()}
            if self._history or self._stuck:
                # [samples kept, then history (newest first), then per stuck fault: whether
                # latched, and its reading]
                state = np.zeros(1 + self._history * size + len(self._stuck) * (1 + size))
                self._state = self.DeclareDiscreteState(state)
                self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
                needs.add(self.xd_ticket())
            self.measured_port = self.DeclareVectorOutputPort(
                "measured", size, self._calc, prerequisites_of_calc=needs
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._size, other._faults, other.period, converter=converter)

        def _past(self, context):
            """(samples kept, history (H, n) newest first, {fault index: (latched, reading)})."""
            n, h = self._size, self._history
            if not (h or self._stuck):
                return 0, None, {}
            state = context.get_discrete_state(self._state).get_value()
            history = np.reshape(state[1 : 1 + h * n], (h, n))
            rest = state[1 + h * n :]
            stuck = {
                i: (value_of(rest[j * (n + 1)]) != 0.0, rest[j * (n + 1) + 1 : (j + 1) * (n + 1)])
                for j, i in enumerate(self._stuck)
            }
            return int(value_of(state[0])), history, stuck

        def _update(self, context, discrete_state) -> None:
            h = self._history
            true = self.true_port.Eval(context)
            t = value_of(context.get_time())
            kept, history, stuck = self._past(context)
            values = [np.array([min(kept + 1, h)], dtype=true.dtype)]
            if h:
                values.append(np.concatenate([true, np.ravel(history[:-1])]))
            for i in self._stuck:
                latched, reading = stuck[i]
                if not latched and self._faults[i][0].start <= t:
                    latched, reading = True, true
                values.append(np.concatenate([[1.0 if latched else 0.0], reading]))
            discrete_state.set_value(self._state, np.concatenate(values))

        def _calc(self, context, output) -> None:
            true = self.true_port.Eval(context)
            values = true.copy()
            t = value_of(context.get_time())
            kept, history, stuck = (0, None, {})
            for i, (fault, components) in enumerate(self._faults):
                if not fault.start <= t < fault.end:
                    continue
                if history is None and (self._history or self._stuck):
                    kept, history, stuck = self._past(context)
                if fault.kind == "value":
                    values[components] = fault.value
                elif fault.kind == "offset":
                    values[components] = true[components] + fault.value
                elif fault.kind == "jump":
                    fade = 1.0 - (t - fault.start) / fault.duration
                    values[components] = true[components] + fault.value * fade
                elif fault.kind == "stuck":
                    latched, reading = stuck[i]
                    if latched:
                        values[components] = reading[components]
                else:  # delayed: the sample ``delay`` back, or the oldest one kept
                    back = min(round(fault.value / self.period), kept)
                    if back > 0:
                        values[components] = history[back - 1][components]
            output.SetFromVector(values)

    return Impl


FaultInjection = float_system(FaultInjection_)


def faulted_reading(
    builder, true_port, faults, components: dict[str, slice], name: str, period: float = 1e-3
):
    """The port a controller reads: ``true_port`` itself, or, when ``faults`` hit any of the
    signals in ``components`` (signal → the slice of the port it covers), a
    :class:`FaultInjection` named ``name`` (sampling every ``period``) in between."""
    hits = [(fault, components[fault.signal]) for fault in faults if fault.signal in components]
    if not hits:
        return true_port
    injection = builder.AddNamedSystem(name, FaultInjection(true_port.size(), hits, period))
    builder.Connect(true_port, injection.true_port)
    return injection.measured_port


def check_signals(faults, readable: tuple[str, ...], experiment: str) -> None:
    """Every fault must be of a signal this experiment's controllers read."""
    for i, fault in enumerate(faults):
        if fault.signal not in readable:
            raise ValueError(
                f"faults[{i}].signal: {experiment}'s controllers do not read "
                f"{fault.signal!r}; they read {', '.join(readable)}"
            )
