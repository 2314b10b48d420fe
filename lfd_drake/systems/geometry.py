"""Plane and space geometry the game monitors share."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def distance_to_segments(points, starts, ends) -> NDArray[np.float64]:
    """Distance from each of ``points (N, n)`` to the nearest of the segments
    ``starts (S, n)`` → ``ends (S, n)``."""
    points = np.atleast_2d(np.asarray(points, dtype=float))
    direction = ends - starts
    offset = points[:, None, :] - starts[None]
    along = np.clip(np.sum(offset * direction, -1) / np.sum(direction * direction, -1), 0.0, 1.0)
    nearest = starts[None] + along[..., None] * direction[None]
    return np.min(np.linalg.norm(points[:, None, :] - nearest, axis=-1), axis=1)
