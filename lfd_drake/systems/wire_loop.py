"""The wire-in-the-loop game (thesis §5.4, fig. 5.10): a loop of radius 1.5 cm on the
end-effector travels along a wire from A to B; the wire touching the loop is failure."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from pydrake.systems.framework import LeafSystem

from lfd_drake.systems.geometry import Segments, distance_to_segments
from lfd_drake.systems.ports import declare_state_slice_output


def distance_to_polyline(points, polyline) -> NDArray[np.float64]:
    """Distance from ``points (N, n)`` to the polyline ``(P, n)``."""
    return distance_to_segments(points, polyline[:-1], polyline[1:])


class WireLoopMonitor(LeafSystem):
    """Counts touches (the wire reaching the loop's ring: distance ≥ radius) from
    ``end_effector_state``; outputs ``touches`` (1) and ``max_wire_distance`` (1, m)."""

    def __init__(self, wire, loop_radius: float = 0.015, period: float = 1e-3) -> None:
        super().__init__()
        self.wire = np.asarray(wire, dtype=float)
        if self.wire.ndim != 2 or len(self.wire) < 2:
            raise ValueError("the wire needs at least two points")
        if not loop_radius > 0.0:
            raise ValueError(f"loop_radius must be > 0, got {loop_radius}")
        self.loop_radius = loop_radius
        self._segments = Segments(self.wire[:-1], self.wire[1:])
        n = self.wire.shape[1]
        self._n = n
        self.end_effector_state_port = self.DeclareVectorInputPort("end_effector_state", 2 * n)
        self._state = self.DeclareDiscreteState([0.0, 0.0, 0.0])  # touches, touching, max distance
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.touches_port = declare_state_slice_output(self, "touches", self._state, slice(0, 1))
        self.max_wire_distance_port = declare_state_slice_output(
            self, "max_wire_distance", self._state, slice(2, 3)
        )

    def _update(self, context, discrete_state) -> None:
        touches, touching, farthest = context.get_discrete_state(self._state).CopyToVector()
        x = self.end_effector_state_port.Eval(context)[: self._n]
        distance = float(self._segments.distance(x)[0])
        now = distance >= self.loop_radius
        discrete_state.set_value(
            self._state,
            [touches + float(now and not touching), float(now), max(farthest, distance)],
        )
