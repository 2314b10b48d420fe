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


def weights_any_scalar(x, samples: NDArray[np.float64], sigma: float):
    """(w ``(M,)`` with the nearest sample's weight 1, Σ w, the squared distance to the nearest
    sample) at one ``x`` whose entries may be AutoDiffXd (scalar-converted controllers; slow,
    used to linearise)."""
    offsets = x[None, :] - samples
    squared = (offsets * offsets).sum(axis=1)
    nearest = min(squared, key=value)
    w = np.exp(-(squared - nearest) / (2.0 * sigma * sigma))
    return w, w.sum(), nearest
