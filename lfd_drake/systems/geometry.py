"""Plane and space geometry the game monitors share."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray


class Segments:
    """Line segments ``starts (S, n)`` → ``ends (S, n)``, set up once for repeated distance
    queries (a monitor asks at every 1 kHz step)."""

    def __init__(self, starts: ArrayLike, ends: ArrayLike) -> None:
        self.starts = np.asarray(starts, dtype=float)
        self.direction = np.asarray(ends, dtype=float) - self.starts
        squared = np.einsum("si,si->s", self.direction, self.direction)
        self._inverse_squared_length = np.divide(
            1.0, squared, out=np.zeros_like(squared), where=squared > 0.0
        )

    def distance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Distance from each of ``points (N, n)`` (or one ``(n,)``) to the nearest segment."""
        offset = np.atleast_2d(np.asarray(points, dtype=float))[:, None, :] - self.starts
        along = np.einsum("nsi,si->ns", offset, self.direction) * self._inverse_squared_length
        gap = offset - np.clip(along, 0.0, 1.0)[..., None] * self.direction
        return np.sqrt(np.einsum("nsi,nsi->ns", gap, gap).min(axis=1))


def distance_to_segments(points, starts, ends) -> NDArray[np.float64]:
    """Distance from each of ``points (N, n)`` to the nearest of the segments
    ``starts (S, n)`` → ``ends (S, n)``."""
    return Segments(starts, ends).distance(points)
