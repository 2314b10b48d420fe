"""The wire-in-the-loop game (thesis §5.4, fig. 5.10): a loop of radius 1.5 cm on the
end-effector travels along a wire from A to B; the wire touching the loop is failure."""

from __future__ import annotations

import sys

import numpy as np
from numpy.typing import NDArray
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake.scalar import SCALARS, as_vector, value
from lfd_drake.systems.context_parameters import ContextParameters, TunedSystem
from lfd_drake.systems.geometry import Segments, distance_to_segments
from lfd_drake.systems.ports import declare_state_slice_output
from lfd_drake.systems.templates import float_system


def distance_to_polyline(points, polyline) -> NDArray[np.float64]:
    """Distance from ``points (N, n)`` to the polyline ``(P, n)``."""
    return distance_to_segments(points, polyline[:-1], polyline[1:])


def _checked_wire(wire) -> NDArray[np.float64]:
    wire = np.array(wire, dtype=float)
    if wire.ndim != 2 or len(wire) < 2:
        raise ValueError(f"the wire needs at least two points (P, n), got shape {wire.shape}")
    if not np.isfinite(wire).all():
        raise ValueError("the wire's points must be finite")
    wire.flags.writeable = False
    return wire


@TemplateSystem.define("WireLoopMonitor_", T_list=SCALARS, scope=sys.modules[__name__])
def WireLoopMonitor_(T):
    class Impl(TunedSystem, LeafSystem_[T]):
        """Counts touches (the wire reaching the loop's ring: distance ≥ radius) from
        ``end_effector_state``; outputs ``touches`` (1) and ``max_wire_distance`` (1, m).
        The wire (P, n) is a parameter in the Context (each trial's learned path).
        Scalar-convertible: logic, so its state carries no derivative."""

        def _construct(
            self, wire, loop_radius: float = 0.015, period: float = 1e-3, converter=None
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            wire = _checked_wire(wire)
            if not loop_radius > 0.0:
                raise ValueError(f"loop_radius must be > 0, got {loop_radius}")
            self.loop_radius, self.period = loop_radius, period
            self._tuned = ContextParameters(self, wire, derive=lambda w: Segments(w[:-1], w[1:]))
            n = wire.shape[1]
            self._n = n
            self.end_effector_state_port = self.DeclareVectorInputPort("end_effector_state", 2 * n)
            self._state = self.DeclareDiscreteState(
                [0.0, 0.0, 0.0]
            )  # touches, touching, max distance
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
            self.touches_port = declare_state_slice_output(
                self, "touches", self._state, slice(0, 1)
            )
            self.max_wire_distance_port = declare_state_slice_output(
                self, "max_wire_distance", self._state, slice(2, 3)
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(
                self, other.parameters, other.loop_radius, other.period, converter=converter
            )

        def set_wire(self, context, wire) -> None:
            """Judge touches against ``wire`` (P, n) in ``context`` from the next step on."""
            wire = _checked_wire(wire)
            if wire.shape[1] != self._n:
                raise ValueError(f"the wire is {wire.shape[1]}-D, this system is {self._n}-D")
            self._tuned.set(context, wire)

        def _update(self, context, discrete_state) -> None:
            state = context.get_discrete_state(self._state).CopyToVector()
            touches, touching, farthest = (value(v) for v in state)
            x = np.array([value(v) for v in self.end_effector_state_port.Eval(context)[: self._n]])
            distance = float(self._tuned.derived(context).distance(x)[0])
            now = distance >= self.loop_radius
            discrete_state.set_value(
                self._state,
                as_vector(
                    T, [touches + float(now and not touching), float(now), max(farthest, distance)]
                ),
            )

    return Impl


WireLoopMonitor = float_system(WireLoopMonitor_)
