"""Normalised Gaussian kernel weights over demonstration samples (thesis 5.10–5.11)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from lfd_drake.scalar import value


def normalised_weights(
    points: NDArray[np.float64], samples: NDArray[np.float64], sigma: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """w̃_i(x) = w_i / Σ_j w_j with w_i = exp(−‖x − x^i‖² / 2σ²), for ``points (N, n)`` against
    ``samples (M, n)``; returns (w̃ ``(N, M)``, squared distances ``(N, M)``).

    Shifted by the largest log-weight (log-sum-exp), so far from every sample the nearest
    still gets weight ≈ 1 instead of 0/0.
    """
    offsets = points[:, None, :] - samples[None, :, :]
    squared = np.einsum("nmi,nmi->nm", offsets, offsets)
    log_w = -squared / (2.0 * sigma * sigma)
    w = np.exp(log_w - log_w.max(axis=1, keepdims=True))
    return w / w.sum(axis=1, keepdims=True), squared


class KernelAtOnePoint:
    """w̃(x) for one ``x (n,)`` against fixed ``samples (M, n)``: the same weights as
    :func:`normalised_weights`, by ‖x − xᵢ‖² = ‖xᵢ‖² − 2 xᵢ·x + ‖x‖² with ‖xᵢ‖² set up once
    (the ‖x‖² term cancels in the normalisation). What a 1 kHz controller asks for. It holds
    only what it is built with: nothing is kept between calls, so any number of Contexts or
    threads may share it.
    """

    def __init__(self, samples: NDArray[np.float64], sigma: float) -> None:
        self.samples = samples
        self._scale = 1.0 / (2.0 * sigma * sigma)
        # −‖xᵢ − x‖²/2σ² + ‖x‖²/2σ² = −‖xᵢ‖²/2σ² + xᵢ·x/σ²: one (M, n) @ (n,) product.
        self._scaled_norms = -self._scale * np.einsum("mi,mi->m", samples, samples)
        self._scaled_samples = 2.0 * self._scale * samples

    def weights(self, x: NDArray[np.float64]) -> tuple[NDArray[np.float64], float]:
        """(w̃ ``(M,)``, the squared distance to the nearest sample)."""
        w, total, nearest = self.unnormalised(x)
        return w / total, nearest

    def unnormalised(self, x: NDArray[np.float64]) -> tuple[NDArray[np.float64], float, float]:
        """(w ``(M,)`` with the nearest sample's weight 1, Σ w, the squared distance to the
        nearest sample): w̃ = w / Σ w, left to the caller to apply to its (few) sums.
        """
        log_w = self._scaled_norms + self._scaled_samples @ x
        largest = log_w.max()
        w = np.exp(log_w - largest)
        nearest = max(float(x @ x) - float(largest) / self._scale, 0.0)
        return w, float(w.sum()), nearest


def weights_any_scalar(x, samples: NDArray[np.float64], sigma: float):
    """(w ``(M,)`` with the nearest sample's weight 1, Σ w, the squared distance to the nearest
    sample) at one ``x`` whose entries may be AutoDiffXd (scalar-converted controllers; slow,
    used to linearise)."""
    offsets = x[None, :] - samples
    squared = (offsets * offsets).sum(axis=1)
    nearest = min(squared, key=value)
    w = np.exp(-(squared - nearest) / (2.0 * sigma * sigma))
    return w, w.sum(), nearest
