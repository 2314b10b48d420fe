"""The learned fields at one point, compiled (numba): what a 1 kHz controller asks for.

U(x) and F_pot(x) = −∇U(x) of the potential field (5.9, 5.16) and the desired velocity ẋ_d(x)
(5.18–5.19) with the scale of c_T there (docs/adaptation.md), in one pass over the samples
each, in float64, at one point or at each row of a batch (a grid for the bounded potential or
a figure). The same formulas as the
vectorised numpy paths in :mod:`~lfd_drake.learning.potential_field` and
:mod:`~lfd_drake.learning.velocity_field` (which also serve AutoDiffXd); the tests hold the
two within 1e-12 of each other.

The kernel weights are taken relative to the nearest sample's (w = exp(−(dᵢ² − d²_min)/2σ²),
so a query far from every sample still blends its nearest, as the log-sum-exp of
:func:`~lfd_drake.learning.kernel.normalised_weights` does), and weights below e^−37 ≈ 8.5e-17
of the nearest's are skipped: they change no sum by more than its rounding.

numba is imported at the first kernel asked for (about 0.35 s), not with this module, so the command
line's path to a configuration error never waits for it; numba compiles the kernels at their
first call (about 1.7 s in a new clone) and keeps the machine code in ``__pycache__`` (or
numba's user cache when that is not writable), from where a later process loads it in about
0.3 s.
"""

from __future__ import annotations

import functools
import math
from typing import NamedTuple

import numpy as np

SKIPPED_EXPONENT = 37.0  # weights below e^-37 of the nearest sample's are skipped

# The bodies below are inlined into the kernels. They are compiled into this module's globals
# at the first kernel asked for, so that importing this module does not import numba.
_BODIES = ("_squared_distances", "_potential_and_force", "_desired_velocity")


def _squared_distances(x, samples, squared, n):
    """‖x − xᵢ‖² into ``squared (M,)``; returns the smallest."""
    nearest = np.inf
    for i in range(samples.shape[0]):
        s = 0.0
        for a in range(n):
            d = x[a] - samples[i, a]
            s += d * d
        squared[i] = s
        nearest = min(nearest, s)
    return nearest


def _potential_and_force(x, samples, stiffness, u0, sigma, n, squared, result):
    """``result`` = [U(x), F_pot(x)...] (n + 1,) at one ``x (n,)`` (5.9, 5.16):
    U = Σ w̃ᵢ uᵢ with uᵢ = u0ᵢ + ½ (x − xᵢ)ᵀKᵢ(x − xᵢ), and
    ∇U = Σ w̃ᵢ Kᵢ(x − xᵢ) − Σ w̃ᵢ (uᵢ − U)(x − xᵢ)/σ²."""
    nearest = _squared_distances(x, samples, squared, n)
    scale = 0.5 / (sigma * sigma)
    total, weighted_u = 0.0, 0.0
    springs, moments, offsets = np.zeros(n), np.zeros(n), np.zeros(n)  # Σw K d, Σw u d, Σw d
    d = np.empty(n)
    for i in range(samples.shape[0]):
        exponent = (squared[i] - nearest) * scale
        if exponent > SKIPPED_EXPONENT:
            continue
        w = math.exp(-exponent)
        for a in range(n):
            d[a] = x[a] - samples[i, a]
        u = u0[i]
        for a in range(n):
            spring = 0.0
            for b in range(n):
                spring += stiffness[i, a, b] * d[b]
            u += 0.5 * d[a] * spring
            springs[a] += w * spring
        total += w
        weighted_u += w * u
        for a in range(n):
            moments[a] += w * u * d[a]
            offsets[a] += w * d[a]
    potential = weighted_u / total
    result[0] = potential
    for a in range(n):
        moment = moments[a] - potential * offsets[a]
        result[1 + a] = -(springs[a] - moment / (sigma * sigma)) / total


def _desired_velocity(
    x, samples, velocities, damping_scale, sigma, lim, target, n, squared, result
):
    """``result`` = [ẋ_d(x)..., s_c(x)] (n + 1,) at one ``x (n,)``: ẋ_d = Π(dis(x)) · taper ·
    Σ w̃ᵢ ẋᵢ (5.18, 5.19 with a = 0, b = Lim), with the smoothstep taper that brings it to zero
    at the target (docs §6.2), and the scale of c_T, s_c = Σ w̃ᵢ sᵢ (docs/adaptation.md)."""
    nearest = _squared_distances(x, samples, squared, n)
    scale = 0.5 / (sigma * sigma)
    total, blended_scale = 0.0, 0.0
    for a in range(n):
        result[a] = 0.0
    for i in range(samples.shape[0]):
        exponent = (squared[i] - nearest) * scale
        if exponent > SKIPPED_EXPONENT:
            continue
        w = math.exp(-exponent)
        total += w
        blended_scale += w * damping_scale[i]
        for a in range(n):
            result[a] += w * velocities[i, a]
    to_target = 0.0
    for a in range(n):
        to_target += (x[a] - target[a]) ** 2
    to_target = min(math.sqrt(to_target) / lim, 1.0)
    taper = to_target * to_target * (3.0 - 2.0 * to_target)
    transition = 0.5 - 0.5 * math.tanh(6.0 * (math.sqrt(nearest) - 0.5 * lim) / lim)
    for a in range(n):
        result[a] *= transition * taper / total
    result[n] = blended_scale / total


class Kernels(NamedTuple):
    """The compiled queries: at one point ``x (n,)`` and at each row of ``points (N, n)``."""

    potential_and_force: object  # (x, samples, stiffness, u0, σ) → [U, F...] (n + 1,)
    potential_and_force_rows: object  # (points, …) → (N, n + 1)
    desired_velocity: object  # (x, samples, velocities, s, σ, Lim, target) → [ẋ_d, s_c] (n + 1,)
    desired_velocity_rows: object  # (points, …) → (N, n + 1)


@functools.cache
def _numba():
    """numba's ``njit`` and the kernels' signatures, imported at the first kernel asked for;
    the bodies compiled into this module's globals (where the kernels find them)."""
    from numba import njit, types

    inlined = njit(cache=True, error_model="numpy", nogil=True, inline="always")
    for name in _BODIES:
        globals()[name] = inlined(globals()[name])
    f8 = types.float64
    point, points = types.Array(f8, 1, "A", readonly=True), types.Array(f8, 2, "A", readonly=True)
    vector, table = types.Array(f8, 1, "C", readonly=True), types.Array(f8, 2, "C", readonly=True)
    stiffness = types.Array(f8, 3, "C", readonly=True)
    signatures = Kernels(
        (point, table, stiffness, vector, f8),
        (points, table, stiffness, vector, f8),
        (point, table, table, vector, f8, f8, vector),
        (points, table, table, vector, f8, f8, vector),
    )
    return njit, signatures


def _potential_and_force_at(x, samples, stiffness, u0, sigma):
    n = samples.shape[1]
    result = np.empty(n + 1)
    _potential_and_force(x, samples, stiffness, u0, sigma, n, np.empty(samples.shape[0]), result)
    return result


def _potential_and_force_rows(points, samples, stiffness, u0, sigma):
    n = samples.shape[1]
    result = np.empty((points.shape[0], n + 1))
    squared = np.empty(samples.shape[0])
    for j in range(points.shape[0]):
        _potential_and_force(points[j], samples, stiffness, u0, sigma, n, squared, result[j])
    return result


def _desired_velocity_at(x, samples, velocities, damping_scale, sigma, lim, target):
    n = samples.shape[1]
    result = np.empty(n + 1)
    squared = np.empty(samples.shape[0])
    _desired_velocity(x, samples, velocities, damping_scale, sigma, lim, target, n, squared, result)
    return result


def _desired_velocity_rows(points, samples, velocities, damping_scale, sigma, lim, target):
    n = samples.shape[1]
    result = np.empty((points.shape[0], n + 1))
    squared = np.empty(samples.shape[0])
    for j in range(points.shape[0]):
        _desired_velocity(
            points[j], samples, velocities, damping_scale, sigma, lim, target, n, squared, result[j]
        )
    return result


@functools.cache
def kernels() -> Kernels:
    """The kernels, compiled (or loaded from numba's cache) now, for float64 arrays only: a
    C-contiguous table of samples, any point or rows of points. Each has this one signature,
    so numba's cache holds one entry per kernel (its index is updated without a lock: two
    signatures compiled at once by two processes could swap their machine code)."""
    njit, signatures = _numba()
    plain = (
        _potential_and_force_at,
        _potential_and_force_rows,
        _desired_velocity_at,
        _desired_velocity_rows,
    )
    return Kernels(
        *(
            njit(signature, cache=True, error_model="numpy", nogil=True)(function)
            for function, signature in zip(plain, signatures, strict=True)
        )
    )
