"""The therapist's corrective path for a game: a smooth curve through waypoints, walked with a
speed that drops where accuracy is needed, and offset trial to trial by a variability that is
small there (thesis §4.3.2: more variability where less assistance is needed).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline

from lfd_drake.learning.arc_length import arc_length

_SAMPLES = 4001


@dataclass(frozen=True)
class SmoothPath:
    """A C² curve through ``waypoints (W, 2)``, re-sampled evenly in arc length."""

    arc_length: NDArray[np.float64]  # (S,)
    points: NDArray[np.float64]  # (S, 2)
    tangents: NDArray[np.float64]  # (S, 2), unit

    @classmethod
    def through(cls, waypoints) -> SmoothPath:
        waypoints = np.asarray(waypoints, dtype=float)
        if waypoints.ndim != 2 or waypoints.shape[1] != 2 or len(waypoints) < 2:
            raise ValueError(f"waypoints must be (W ≥ 2, 2), got shape {waypoints.shape}")
        chord = arc_length(waypoints)
        if np.any(np.diff(chord) <= 0.0):
            raise ValueError("waypoints must not repeat")
        spline = CubicSpline(chord, waypoints, bc_type="natural")
        fine = np.linspace(0.0, chord[-1], _SAMPLES)
        dense = spline(fine)
        length = arc_length(dense)
        even = np.linspace(0.0, length[-1], _SAMPLES)
        points = np.column_stack([np.interp(even, length, dense[:, i]) for i in range(2)])
        tangents = np.gradient(points, even, axis=0)
        tangents /= np.linalg.norm(tangents, axis=1, keepdims=True)
        return cls(even, points, tangents)

    @property
    def length(self) -> float:
        return float(self.arc_length[-1])

    def nearest_arc_length(self, point) -> float:
        return float(self.arc_length[np.argmin(np.linalg.norm(self.points - point, axis=1))])

    def at(self, s: NDArray[np.float64], normal_offset: NDArray[np.float64]) -> NDArray[np.float64]:
        """Points at arc lengths ``s`` shifted by ``normal_offset`` along the left normal."""
        point = np.column_stack(
            [np.interp(s, self.arc_length, self.points[:, i]) for i in range(2)]
        )
        tangent = np.column_stack(
            [np.interp(s, self.arc_length, self.tangents[:, i]) for i in range(2)]
        )
        normal = np.column_stack([-tangent[:, 1], tangent[:, 0]])
        normal /= np.linalg.norm(normal, axis=1, keepdims=True)
        return point + normal_offset[:, None] * normal


def bump(s: NDArray[np.float64], centres, width: float) -> NDArray[np.float64]:
    """max over centres of a Gaussian bump exp(−(s − c)² / 2w²): 1 at a centre, 0 far away."""
    if len(centres) == 0:
        return np.zeros_like(s)
    return np.max([np.exp(-0.5 * ((s - c) / width) ** 2) for c in centres], axis=0)


def walk(
    path_length: float,
    speed: callable,
    period: float,
    ramp_time: float = 0.5,
    stop_distance: float = 0.02,
    max_time: float = 60.0,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Arc length against time for ds/dt = speed(s)·(smooth start)·(soft stop), sampled at
    ``period``: the walker starts and ends at rest."""
    times, s = [0.0], [0.0]
    while s[-1] < path_length and times[-1] < max_time:
        t = times[-1]
        start = np.sin(0.5 * np.pi * min(t / ramp_time, 1.0)) ** 2 if ramp_time > 0 else 1.0
        stop = min(1.0, np.sqrt(max(path_length - s[-1], 0.0) / stop_distance))
        rate = max(speed(s[-1]) * start * stop, 1e-4 if t > ramp_time else 0.0)
        s.append(min(s[-1] + rate * period, path_length))
        times.append(t + period)
    return np.asarray(times), np.asarray(s)
