"""Even re-sampling of a demonstration in arc length (thesis §5.2; docs §1)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from lfd_drake.learning.validation import as_finite_array


@dataclass(frozen=True)
class Demonstration:
    """One demonstration: positions, velocities and therapist→patient forces, each ``(N, n)``."""

    positions: NDArray[np.float64]
    velocities: NDArray[np.float64]
    forces: NDArray[np.float64]

    @classmethod
    def checked(
        cls, positions: ArrayLike, velocities: ArrayLike, forces: ArrayLike
    ) -> Demonstration:
        positions = as_finite_array(positions, "positions", ndim=2)
        velocities = as_finite_array(velocities, "velocities", ndim=2)
        forces = as_finite_array(forces, "forces", ndim=2)
        if positions.shape[1] < 2:
            raise ValueError(f"positions need n ≥ 2 columns, got shape {positions.shape}")
        for name, array in (("velocities", velocities), ("forces", forces)):
            if array.shape != positions.shape:
                raise ValueError(
                    f"{name} must have the shape of positions {positions.shape}, got {array.shape}"
                )
        if len(positions) < 2:
            raise ValueError(f"a demonstration needs at least two samples, got {len(positions)}")
        return cls(positions, velocities, forces)

    @property
    def length(self) -> float:
        return float(np.sum(np.linalg.norm(np.diff(self.positions, axis=0), axis=1)))


def arc_length(points: ArrayLike) -> NDArray[np.float64]:
    """Cumulative arc length (m) along the polyline ``points (N, n)``, 0 at the first."""
    steps = np.linalg.norm(np.diff(np.asarray(points, dtype=float), axis=0), axis=1)
    return np.concatenate([[0.0], np.cumsum(steps)])


def resample_by_arc_length(demonstration: Demonstration, samples: int) -> Demonstration:
    """``samples`` points evenly spaced in arc length, with velocity and force interpolated.

    Raw samples bunch up where the motion is slow (and repeat where it rests); the arc length
    of those stays put, so they do not distort the re-sampling.
    """
    if samples < 2:
        raise ValueError(f"samples must be ≥ 2, got {samples}")
    steps = np.linalg.norm(np.diff(demonstration.positions, axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(steps)])
    if arc[-1] <= 0.0:
        raise ValueError("the demonstration's path has zero length (it never moves)")
    keep = np.concatenate([[True], steps > 0.0])  # strictly increasing arc length
    even = np.linspace(0.0, arc[-1], samples)

    def interpolate(values):
        return np.column_stack([np.interp(even, arc[keep], column[keep]) for column in values.T])

    return Demonstration(
        interpolate(demonstration.positions),
        interpolate(demonstration.velocities),
        interpolate(demonstration.forces),
    )
