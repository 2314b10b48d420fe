"""Gaussian mixture model over demonstrations, K chosen by BIC (thesis 4.2–4.3, docs §2)."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from sklearn.mixture import GaussianMixture
from threadpoolctl import threadpool_limits

from lfd_drake.learning.validation import as_finite_array

# Covariance regularisation in standardised units: a floor of 0.1 % of each dimension's spread.
_REG_COVAR = 1e-6


@dataclass(frozen=True)
class Gmm:
    """A fitted mixture: ``weights (K,)``, ``means (K, D)``, ``covariances (K, D, D)``.

    ``bic`` maps every K tried to its Bayesian information criterion (in the data's units);
    the mixture kept is the one with the lowest value.
    """

    weights: NDArray[np.float64]
    means: NDArray[np.float64]
    covariances: NDArray[np.float64]
    bic: dict[int, float] = field(default_factory=dict)

    @property
    def n_components(self) -> int:
        return int(self.weights.shape[0])


Initialisation = Literal["time", "kmeans"]


def fit_gmm(
    data: ArrayLike,
    k_range: Iterable[int] = range(1, 13),
    random_state: int = 0,
    progress: Callable[[int], None] | None = None,
    init: Initialisation = "time",
) -> Gmm:
    """Fit full-covariance GMMs by EM for every K in ``k_range``; keep the lowest BIC.

    ``data`` is ``(N, D)``, one sample ``ξ = [x; t]`` per row (4.1). The fit runs on
    standardised data so that the covariance floor is relative to each dimension's spread,
    then maps back; BIC is reported in the data's own units (the shift is the same for
    every K, so the choice does not depend on it). ``progress(k)`` is told as each K is done.

    ``init="time"`` starts EM from K consecutive stretches in t of equal sample count (the last
    column), the usual start for time-indexed demonstrations: fewer EM iterations than
    ``"kmeans"`` (scikit-learn's k-means start) and no random restarts. The K are fitted on
    up to two threads, each with single-threaded BLAS (the arrays are small); every fit is
    seeded on its own, so the result does not depend on the threads.
    """
    if init not in ("time", "kmeans"):
        raise ValueError(f"init must be 'time' or 'kmeans', got {init!r}")
    samples = as_finite_array(data, "data", ndim=2)
    n_samples, n_dims = samples.shape
    ks = sorted(set(int(k) for k in k_range))
    if not ks or ks[0] < 1:
        raise ValueError(f"k_range must hold positive component counts, got {ks}")
    if n_samples < ks[-1]:
        raise ValueError(
            f"data has {n_samples} samples but k_range asks for up to {ks[-1]} components; "
            "give more samples or a smaller k_range"
        )
    scale = samples.std(axis=0)
    if np.any(scale == 0.0):
        constant = [int(d) for d in np.flatnonzero(scale == 0.0)]
        raise ValueError(f"data column(s) {constant} are constant; a GMM cannot be fitted to them")
    centre = samples.mean(axis=0)
    standardised = (samples - centre) / scale
    # Log-likelihood in data units = standardised one − N Σ log s_d; BIC = −2 logL + p log N.
    bic_shift = 2.0 * n_samples * float(np.sum(np.log(scale)))

    def fit(k: int) -> GaussianMixture:
        start = _time_based_start(standardised, k) if init == "time" else {}
        return GaussianMixture(
            n_components=k,
            covariance_type="full",
            reg_covar=_REG_COVAR,
            random_state=random_state,
            **start,
        ).fit(standardised)

    best: GaussianMixture | None = None
    bic: dict[int, float] = {}
    threads = max(1, min(2, os.cpu_count() or 1, len(ks)))
    models: dict[int, GaussianMixture] = {}
    with threadpool_limits(1), ThreadPoolExecutor(threads) as pool:
        # The largest K first (they take longest), so that the two threads end together.
        running = {pool.submit(fit, k): k for k in reversed(ks)}
        for done in as_completed(running):
            models[running[done]] = done.result()
            if progress is not None:
                progress(running[done])
    for k in ks:  # ascending, so that a tie keeps the smaller K
        bic[k] = float(models[k].bic(standardised)) + bic_shift
        if best is None or bic[k] < bic[best.n_components]:
            best = models[k]
    assert best is not None
    return Gmm(
        weights=best.weights_.copy(),
        means=best.means_ * scale + centre,
        covariances=best.covariances_ * np.outer(scale, scale),
        bic=bic,
    )


def _time_based_start(samples: NDArray[np.float64], k: int) -> dict:
    """EM's start from K stretches of equal sample count in t (the last column): their
    weights, means and covariances (floored so that a stretch at rest stays invertible)."""
    stretches = np.array_split(np.argsort(samples[:, -1], kind="stable"), k)
    floor = 1e-3 * np.eye(samples.shape[1])
    covariances = np.array([np.cov(samples[i].T, bias=True) + floor for i in stretches])
    return {
        "weights_init": np.array([len(i) for i in stretches], dtype=float) / len(samples),
        "means_init": np.array([samples[i].mean(axis=0) for i in stretches]),
        "precisions_init": np.linalg.inv(covariances),
        "init_params": "random",  # the start above replaces it
    }
