"""Sensor faults injected into a simulated measurement: a safety reviewer's campaign.

Each :class:`SignalFault` replaces a measured signal's reading by ``value`` (a number, NaN or
±inf) from ``start`` for ``duration`` seconds. The true signal still acts on the physics
(humans, environment, loggers); only what the controllers read is faulted.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake.scalar import SCALARS
from lfd_drake.scalar import value as value_of
from lfd_drake.systems.templates import float_system

SIGNALS = ("end_effector_position", "end_effector_velocity", "patient_force")


@dataclass(frozen=True)
class SignalFault:
    """One fault: ``signal`` (one of :data:`SIGNALS`), ``start`` and ``duration`` (s), and the
    reading ``value`` it shows meanwhile (every component)."""

    signal: str
    start: float
    duration: float
    value: float

    def __post_init__(self) -> None:
        if self.signal not in SIGNALS:
            raise ValueError(f"signal must be one of {SIGNALS}, got {self.signal!r}")
        if not (math.isfinite(self.start) and self.start >= 0.0):
            raise ValueError(f"start must be a finite time ≥ 0 s, got {self.start}")
        if not (math.isfinite(self.duration) and self.duration > 0.0):
            raise ValueError(f"duration must be a finite time > 0 s, got {self.duration}")


@TemplateSystem.define("FaultInjection_", T_list=SCALARS, scope=sys.modules[__name__])
def FaultInjection_(T):
    class Impl(LeafSystem_[T]):
        """Input ``true`` (n); output ``measured`` (n): the true signal, with each fault's
        ``components`` (a slice) replaced by its value while it lasts. Scalar-convertible."""

        def _construct(
            self, size: int, faults: list[tuple[SignalFault, slice]], converter=None
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            self._size, self._given = size, list(faults)
            self._faults = [
                (fault.start, fault.start + fault.duration, components, fault.value)
                for fault, components in faults
            ]
            self.true_port = self.DeclareVectorInputPort("true", size)
            self.measured_port = self.DeclareVectorOutputPort(
                "measured",
                size,
                self._calc,
                prerequisites_of_calc={self.true_port.ticket(), self.time_ticket()},
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._size, other._given, converter=converter)

        def _calc(self, context, output) -> None:
            values = self.true_port.Eval(context).copy()
            t = value_of(context.get_time())
            for start, end, components, value in self._faults:
                if start <= t < end:
                    values[components] = value
            output.SetFromVector(values)

    return Impl


FaultInjection = float_system(FaultInjection_)


def faulted_reading(builder, true_port, faults, components: dict[str, slice], name: str):
    """The port a controller reads: ``true_port`` itself, or, when ``faults`` hit any of the
    signals in ``components`` (signal → the slice of the port it covers), a
    :class:`FaultInjection` named ``name`` in between."""
    hits = [(fault, components[fault.signal]) for fault in faults if fault.signal in components]
    if not hits:
        return true_port
    injection = builder.AddNamedSystem(name, FaultInjection(true_port.size(), hits))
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
