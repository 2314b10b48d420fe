"""Tangential–normal frames of a 2-D path (thesis 3.18–3.19, 4.7–4.8; docs §3).

``R(θ) = [[cos θ, sin θ], [−sin θ, cos θ]]`` maps world vectors to T–N: ``v_TN = R v``.
Where the path is at rest the tangent is undefined, so the last well-defined frame is kept.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from lfd_drake.learning.validation import as_finite_array


def rotation(theta: ArrayLike) -> NDArray[np.float64]:
    """R(θ) (3.19): ``(2, 2)`` for a scalar θ, ``(N, 2, 2)`` for an array."""
    theta = np.asarray(theta, dtype=np.float64)
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([np.stack([c, s], -1), np.stack([-s, c], -1)], -2)


def tangent_angles(velocities: ArrayLike, rest_speed: float) -> NDArray[np.float64]:
    """θ_i = atan2(v₂, v₁) along a path ``(N, 2)``; where ``‖v‖ ≤ rest_speed`` the last frame holds.

    Samples at rest before the first moving one take that first frame; a path that never
    moves gets θ = 0 (T along x₁).
    """
    velocities = as_finite_array(velocities, "velocities", ndim=2)
    if velocities.shape[1] != 2:
        raise ValueError(f"velocities must have shape (N, 2), got {velocities.shape}")
    if not rest_speed >= 0.0:
        raise ValueError(f"rest_speed must be ≥ 0, got {rest_speed}")
    moving = np.linalg.norm(velocities, axis=1) > rest_speed
    theta = np.arctan2(velocities[:, 1], velocities[:, 0])
    if not moving.any():
        return np.zeros(len(velocities))
    # Index of the last moving sample at or before i (the first moving one for leading rest).
    last_moving = np.maximum.accumulate(np.where(moving, np.arange(len(moving)), -1))
    last_moving[last_moving < 0] = int(np.argmax(moving))
    return theta[last_moving]


def hold_tangent_angle(previous: float, velocity: NDArray[np.float64], rest_speed: float) -> float:
    """One step of :func:`tangent_angles` for on-line use: a new θ only while the path moves."""
    if velocity[0] * velocity[0] + velocity[1] * velocity[1] > rest_speed * rest_speed:
        return math.atan2(velocity[1], velocity[0])
    return previous


def tangent_normal_bases(tangents: ArrayLike) -> NDArray[np.float64]:
    """Orthonormal bases ``(M, n, n)`` whose first column is the unit tangent (docs §3, n-D).

    The normals complete the tangent by a Householder reflection (any orthonormal completion
    serves; the thesis's Euler-angle product (5.4) is one). Rows of ``tangents (M, n)`` must
    be non-zero.
    """
    tangents = as_finite_array(tangents, "tangents", ndim=2)
    norms = np.linalg.norm(tangents, axis=1, keepdims=True)
    if np.any(norms == 0.0):
        raise ValueError("tangents must be non-zero (hold the frame where the path rests)")
    unit = tangents / norms
    n = unit.shape[1]
    first = np.zeros(n)
    first[0] = 1.0
    # H = I − 2 v vᵀ/‖v‖² with v = e₁ − t̂ maps e₁ to t̂; for t̂ ≈ e₁ use v = e₁ + t̂ and flip.
    flip = unit[:, 0] > 0.0
    v = np.where(flip[:, None], first + unit, first - unit)
    householder = (
        np.eye(n) - 2.0 * np.einsum("mi,mj->mij", v, v) / np.sum(v * v, axis=1)[:, None, None]
    )
    householder[flip] *= -1.0  # −H maps e₁ to t̂
    return householder
