"""The chapter 4 gap game (thesis fig. 4.7): from A to B through gaps C and D without touching.

The game is drawn on a screen under the end-effector, so its walls are not physical: the
monitor counts contacts (the cursor disc overlapping a wall) and records success.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydrake.systems.framework import LeafSystem

from lfd_drake.systems.geometry import Segments
from lfd_drake.systems.ports import declare_state_slice_output


@dataclass(frozen=True)
class Gap:
    """An opening of ``width`` (m) at ``centre`` in a straight wall along ``wall_angle`` (rad),
    the wall reaching ``wall_length`` (m) beyond each edge of the opening."""

    centre: tuple[float, float]
    wall_angle: float
    width: float
    wall_length: float = 0.06

    def __post_init__(self) -> None:
        if not (self.width > 0.0 and self.wall_length > 0.0):
            raise ValueError(
                f"Gap width and wall_length must be > 0, got {self.width}, {self.wall_length}"
            )

    def walls(self) -> NDArray[np.float64]:
        """The two wall segments, ``(2, 2, 2)``: [segment, end, xy]."""
        centre = np.asarray(self.centre, dtype=float)
        along = np.array([np.cos(self.wall_angle), np.sin(self.wall_angle)])
        inner, outer = self.width / 2.0, self.width / 2.0 + self.wall_length
        return np.array(
            [
                [centre + inner * along, centre + outer * along],
                [centre - inner * along, centre - outer * along],
            ]
        )


@dataclass(frozen=True)
class GapGame:
    """Start A, goal B (reached within ``goal_radius``), gaps, and the cursor's radius."""

    start: tuple[float, float]
    goal: tuple[float, float]
    gaps: tuple[Gap, ...]
    goal_radius: float = 0.01
    cursor_radius: float = 0.005

    @cached_property
    def walls(self) -> NDArray[np.float64]:
        """All wall segments, ``(S, 2, 2)``."""
        return np.concatenate([gap.walls() for gap in self.gaps])

    @cached_property
    def _wall_segments(self) -> Segments:
        return Segments(self.walls[:, 0], self.walls[:, 1])

    def clearance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Distance (m) from the cursor's edge to the nearest wall, ``points (N, 2)`` → ``(N,)``;
        negative is contact."""
        return self._wall_segments.distance(points) - self.cursor_radius

    def count_contacts(self, points: ArrayLike) -> int:
        """Separate contacts along a sampled path ``(N, 2)`` (entries into a wall)."""
        touching = self.clearance(points) < 0.0
        return int(touching[0]) + int(np.sum(touching[1:] & ~touching[:-1]))

    def reached_goal(self, position: ArrayLike) -> bool:
        return (
            float(np.linalg.norm(np.asarray(position) - np.asarray(self.goal))) <= self.goal_radius
        )

    def outcome(self, path: ArrayLike) -> dict:
        """Wall contacts along a sampled ``path (N, 2)``, whether its end reached B, success
        (both) and the least clearance: what :class:`GapGameMonitor` reports, from a log."""
        path = np.asarray(path, dtype=float)
        contacts, reached = self.count_contacts(path), self.reached_goal(path[-1])
        return _outcome(contacts, reached, float(self.clearance(path).min()))


def _outcome(contacts: int, reached: bool, min_clearance: float) -> dict:
    return {
        "wall_contacts": contacts,
        "reached_goal": reached,
        "success": reached and contacts == 0,
        "min_clearance_m": min_clearance,
    }


class GapGameMonitor(LeafSystem):
    """Counts wall contacts at every update from ``end_effector_state``: for a live display
    or a robot; a simulated trial judges its logged path with :meth:`GapGame.outcome`.

    Outputs ``wall_contacts`` (1), ``touching`` (1) and ``min_clearance`` (1, m).
    """

    def __init__(self, game: GapGame, period: float = 1e-3) -> None:
        super().__init__()
        self.game = game
        self.end_effector_state_port = self.DeclareVectorInputPort("end_effector_state", 4)
        # State: contacts, touching, min clearance.
        self._state = self.DeclareDiscreteState([0.0, 0.0, np.inf])
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        for name, index in (("wall_contacts", 0), ("touching", 1), ("min_clearance", 2)):
            port = declare_state_slice_output(self, name, self._state, slice(index, index + 1))
            setattr(self, f"{name}_port", port)

    def _update(self, context, discrete_state) -> None:
        contacts, touching, min_clearance = context.get_discrete_state(self._state).CopyToVector()
        clearance = float(self.game.clearance(self.end_effector_state_port.Eval(context)[:2])[0])
        now_touching = clearance < 0.0
        contacts += float(now_touching and not touching)
        discrete_state.set_value(
            self._state, [contacts, float(now_touching), min(min_clearance, clearance)]
        )

    def outcome(self, context, final_position) -> dict:
        """Wall contacts, whether B was reached at the end, and success (both)."""
        return _outcome(
            int(self.wall_contacts_port.Eval(context)[0]),
            self.game.reached_goal(final_position),
            float(self.min_clearance_port.Eval(context)[0]),
        )
