"""Normalised Gaussian kernel weights over demonstration samples (thesis 5.10–5.11)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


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
    (the ‖x‖² term cancels in the normalisation). What a 1 kHz controller asks for."""

    def __init__(self, samples: NDArray[np.float64], sigma: float) -> None:
        self.samples = samples
        self._squared_norms = np.einsum("mi,mi->m", samples, samples)
        self._scale = 1.0 / (2.0 * sigma * sigma)

    def weights(self, x: NDArray[np.float64]) -> tuple[NDArray[np.float64], float]:
        """(w̃ ``(M,)``, the squared distance to the nearest sample)."""
        shifted = self._squared_norms - 2.0 * (self.samples @ x)
        nearest = shifted.min()
        w = np.exp((nearest - shifted) * self._scale)
        return w / w.sum(), max(float(nearest + x @ x), 0.0)
