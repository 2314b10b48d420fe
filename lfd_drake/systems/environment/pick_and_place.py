"""The chapter 3 pick-and-place game (thesis fig. 3.6(b)): pick a metal token in box A with
the slave's electromagnet, drop it in box B. Success only when the token lands in B."""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake.scalar import SCALARS, as_vector, value
from lfd_drake.systems.ports import declare_state_slice_output
from lfd_drake.systems.templates import float_system


@dataclass(frozen=True)
class Box:
    """An axis-aligned square box in the slave's play plane: centre (m), half side (m)."""

    centre: tuple[float, float]
    half_size: float = 0.015

    def __post_init__(self) -> None:
        if not self.half_size > 0.0:
            raise ValueError(f"Box.half_size must be > 0, got {self.half_size}")

    def contains(self, point) -> bool:
        return bool(np.all(np.abs(np.asarray(point) - self.centre) <= self.half_size))

    def clearance(self, points) -> float:
        """min over ``points (N, 2)`` of ‖p − centre‖∞ − half side: > 0, how far the points
        stayed outside the box; ≤ 0, how deep they entered it."""
        offsets = np.abs(np.asarray(points, dtype=float) - self.centre)
        return float(np.min(np.max(offsets, axis=1)) - self.half_size)


@TemplateSystem.define("PickAndPlaceMonitor_", T_list=SCALARS, scope=sys.modules[__name__])
def PickAndPlaceMonitor_(T):
    class Impl(LeafSystem_[T]):
        """The coil's logic at every update, from ``slave_state`` [x; ẋ] (4, play plane).

        The coil is energised (token picked) when the slave is inside A, and released when
        the slave, carrying the token, is inside B (token placed). Outputs ``coil`` (1),
        ``token_placed`` (1) and ``time_to_b`` (1, s: first entry into B; NaN before).
        Scalar-convertible: logic, so its state has no derivative.
        """

        def _construct(self, box_a: Box, box_b: Box, period: float = 1e-3, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self.box_a, self.box_b, self.period = box_a, box_b, period
            self.slave_state_port = self.DeclareVectorInputPort("slave_state", 4)
            # State: coil, token placed, time of first entry into B.
            self._state = self.DeclareDiscreteState([0.0, 0.0, np.nan])
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
            for name, index in (("coil", 0), ("token_placed", 1), ("time_to_b", 2)):
                port = declare_state_slice_output(self, name, self._state, slice(index, index + 1))
                setattr(self, f"{name}_port", port)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.box_a, other.box_b, other.period, converter)

        def _update(self, context, discrete_state) -> None:
            state = context.get_discrete_state(self._state).CopyToVector()
            coil, placed, time_to_b = (value(v) for v in state)
            position = [value(v) for v in self.slave_state_port.Eval(context)[:2]]
            in_b = self.box_b.contains(position)
            if in_b and np.isnan(time_to_b):
                time_to_b = value(context.get_time())
            if not coil and not placed and self.box_a.contains(position):
                coil = 1.0
            elif coil and in_b:
                coil, placed = 0.0, 1.0
            discrete_state.set_value(self._state, as_vector(T, [coil, placed, time_to_b]))

        def outcome(self, context) -> dict:
            """Success (token in B), whether the slave reached B, and when."""
            time_to_b = float(self.time_to_b_port.Eval(context)[0])
            reached = not np.isnan(time_to_b)
            return {
                "success": bool(self.token_placed_port.Eval(context)[0]),
                "reached_b": reached,
                "time_to_b_s": time_to_b if reached else None,
            }

    return Impl


PickAndPlaceMonitor = float_system(PickAndPlaceMonitor_)
