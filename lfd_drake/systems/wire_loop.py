"""The wire-in-the-loop game (thesis §5.4, fig. 5.10): a loop of radius 1.5 cm on the
end-effector travels along a wire from A to B; the wire touching the loop is failure."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake.scalar import SCALARS, as_vector, value
from lfd_drake.systems.geometry import Segments, distance_to_segments
from lfd_drake.systems.ports import declare_state_slice_output


def distance_to_polyline(points, polyline) -> NDArray[np.float64]:
    """Distance from ``points (N, n)`` to the polyline ``(P, n)``."""
    return distance_to_segments(points, polyline[:-1], polyline[1:])


@TemplateSystem.define("WireLoopMonitor_", T_list=SCALARS)
def WireLoopMonitor_(T):
    class Impl(LeafSystem_[T]):
        """Counts touches (the wire reaching the loop's ring: distance ≥ radius) from
        ``end_effector_state``; outputs ``touches`` (1) and ``max_wire_distance`` (1, m).
        Scalar-convertible: logic, so its state carries no derivative."""

        def _construct(
            self, wire, loop_radius: float = 0.015, period: float = 1e-3, converter=None
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            self.wire = np.asarray(wire, dtype=float)
            if self.wire.ndim != 2 or len(self.wire) < 2:
                raise ValueError("the wire needs at least two points")
            if not loop_radius > 0.0:
                raise ValueError(f"loop_radius must be > 0, got {loop_radius}")
            self.loop_radius, self.period = loop_radius, period
            self._segments = Segments(self.wire[:-1], self.wire[1:])
            n = self.wire.shape[1]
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
            Impl._construct(self, other.wire, other.loop_radius, other.period, converter=converter)

        def _update(self, context, discrete_state) -> None:
            state = context.get_discrete_state(self._state).CopyToVector()
            touches, touching, farthest = (value(v) for v in state)
            x = np.array([value(v) for v in self.end_effector_state_port.Eval(context)[: self._n]])
            distance = float(self._segments.distance(x)[0])
            now = distance >= self.loop_radius
            discrete_state.set_value(
                self._state,
                as_vector(
                    T, [touches + float(now and not touching), float(now), max(farthest, distance)]
                ),
            )

    return Impl


WireLoopMonitor = WireLoopMonitor_[None]
