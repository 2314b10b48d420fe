"""Gaussian mixture model over demonstrations, K chosen by BIC (thesis (3.6), (4.2)–(4.3);
docs §2).

The samples of a demonstration taken every 10 ms are far from independent: the hand's
velocity stays correlated for hundreds of milliseconds. Plain BIC counts every sample as
independent evidence, so its likelihood term outgrows its penalty and it keeps falling to the
top of any K range. The rule here charges BIC for the *effective* number of independent
samples, ``N_eff = N / τ``, with ``τ`` the correlation length of the demonstrated velocity::

    BIC_eff(K) = −2 (N_eff / N) log L(K) + p(K) log N_eff,   p(K) = K (1 + D + D (D + 1) / 2) − 1

``τ`` (in samples) is the first lag at which the autocorrelation of the velocity (the first
difference of each position column of each demonstration) falls below 1/e, averaged over
demonstrations and columns; demonstrations are told apart by the time column starting again.
A caller that knows the correlation time better (the experiments state theirs) gives τ.
K runs up the range and stops once ``BIC_eff`` has risen for three K in a row past its lowest
value (three or four, as K is fitted two at a time), so that the curve has its minimum
inside what was tried.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Callable, Iterable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from threadpoolctl import threadpool_limits

from lfd_drake.learning.validation import as_finite_array

# Covariance regularisation in standardised units: a floor of 0.1 % of each dimension's spread.
_REG_COVAR = 1e-6
# The search stops after this many K in a row with BIC above its lowest value.
_PATIENCE = 3


@dataclass(frozen=True)
class Gmm:
    """A fitted mixture: ``weights (K,)``, ``means (K, D)``, ``covariances (K, D, D)``.

    ``bic`` maps every K tried to its Bayesian information criterion (in the data's units,
    on ``effective_samples`` independent samples, see the module's rule); the mixture kept
    is the one with the lowest value.
    """

    weights: NDArray[np.float64]
    means: NDArray[np.float64]
    covariances: NDArray[np.float64]
    bic: dict[int, float] = field(default_factory=dict)
    effective_samples: float | None = None

    @property
    def n_components(self) -> int:
        return int(self.weights.shape[0])


Initialisation = Literal["time", "kmeans"]
SampleCount = Literal["effective", "all"]


def correlation_length(data: ArrayLike) -> float:
    """τ (in samples) of time-indexed data ``(N, D)`` (last column t): the first lag at which
    the autocorrelation of each demonstration's velocity falls below 1/e, averaged over the
    demonstrations and position columns. A demonstration ends where t goes back."""
    samples = np.asarray(data, dtype=float)
    starts = np.flatnonzero(np.diff(samples[:, -1]) < 0.0) + 1
    lags = []
    for trial in np.split(samples[:, :-1], starts):
        for velocity in np.diff(trial, axis=0).T:
            lags.append(_decorrelation_lag(velocity))
    return float(np.mean(lags)) if lags else 1.0


def _decorrelation_lag(signal: NDArray[np.float64]) -> int:
    """First lag at which the autocorrelation of ``signal`` is below 1/e (1 if it is flat)."""
    centred = signal - signal.mean()
    n = len(centred)
    if n < 2 or not np.any(centred):
        return 1
    spectrum = np.fft.rfft(centred, 2 * n)
    autocorrelation = np.fft.irfft(spectrum * np.conj(spectrum))[:n]
    below = np.flatnonzero(autocorrelation < np.exp(-1.0) * autocorrelation[0])
    return int(below[0]) if len(below) else n


def fit_gmm(
    data: ArrayLike,
    k_range: Iterable[int] = range(1, 13),
    random_state: int = 0,
    progress: Callable[[int], None] | None = None,
    init: Initialisation = "time",
    samples: SampleCount = "effective",
    correlation_samples: float | None = None,
) -> Gmm:
    """Fit full-covariance GMMs by EM for K up ``k_range``; keep the lowest BIC.

    ``data`` is ``(N, D)``, one sample ``ξ = [x; t]`` per row (4.1). The fit runs on
    standardised data so that the covariance floor is relative to each dimension's spread,
    then maps back; BIC is reported in the data's own units (the shift is the same for
    every K, so the choice does not depend on it). ``progress(k)`` is told as each K is done.

    ``samples="effective"`` charges BIC for ``N / τ`` independent samples (the module's rule,
    for time-indexed demonstrations) and stops the search once BIC has risen for three K in a
    row (K are fitted two at a time); ``"all"`` is plain BIC on all N samples over the whole
    range (independent samples, e.g. data that are not time-indexed). A warning is given
    when the K kept is the largest of the range: the minimum may lie beyond it.

    ``init="time"`` starts EM from K consecutive stretches in t of equal sample count (the last
    column), the usual start for time-indexed demonstrations: fewer EM iterations than
    ``"kmeans"`` (scikit-learn's k-means start) and no random restarts. The K are fitted on
    up to two threads, each with single-threaded BLAS (the arrays are small); every fit is
    seeded on its own and K is taken in pairs in ascending order, so the result does not
    depend on the threads.
    """
    if init not in ("time", "kmeans"):
        raise ValueError(f"init must be 'time' or 'kmeans', got {init!r}")
    if samples not in ("effective", "all"):
        raise ValueError(f"samples must be 'effective' or 'all', got {samples!r}")
    counting = samples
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
    # Log-likelihood in data units = standardised one − N Σ log s_d.
    log_scale = float(np.sum(np.log(scale)))
    if counting == "all":
        tau = 1.0
    elif correlation_samples is not None:
        if not correlation_samples >= 1.0:
            raise ValueError(f"correlation_samples must be ≥ 1, got {correlation_samples}")
        tau = float(correlation_samples)
    else:
        tau = max(1.0, correlation_length(samples))
    effective = n_samples / tau
    parameters_per_component = 1 + n_dims + n_dims * (n_dims + 1) // 2

    from sklearn.mixture import GaussianMixture  # here, not at import: 0.5 s

    def fit(k: int) -> GaussianMixture:
        start = _time_based_start(standardised, k) if init == "time" else {}
        return GaussianMixture(
            n_components=k,
            covariance_type="full",
            reg_covar=_REG_COVAR,
            random_state=random_state,
            **start,
        ).fit(standardised)

    def criterion(model: GaussianMixture, k: int) -> float:
        log_likelihood = float(model.score(standardised)) * n_samples - n_samples * log_scale
        penalty = (k * parameters_per_component - 1) * np.log(effective)
        return float(-2.0 * log_likelihood / tau + penalty)

    bic: dict[int, float] = {}
    models: dict[int, GaussianMixture] = {}
    threads = max(1, min(2, os.cpu_count() or 1, len(ks)))
    best = ks[0]
    with threadpool_limits(1), ThreadPoolExecutor(threads) as pool:
        for start in range(0, len(ks), 2):  # two K at a time, ascending
            pair = ks[start : start + 2]
            for k, model in zip(pair, pool.map(fit, pair), strict=True):
                if progress is not None:
                    progress(k)
                models[k], bic[k] = model, criterion(model, k)
                if bic[k] < bic[best]:  # a tie keeps the smaller K
                    best = k
            risen = [k for k in bic if k > best]
            if counting == "effective" and len(risen) >= _PATIENCE:
                break
    if best == ks[-1] and len(ks) > 1:
        warnings.warn(
            f"BIC is lowest at K = {best}, the top of the range {ks[0]}..{ks[-1]}: its minimum "
            "may lie beyond the range; try a larger k_max",
            stacklevel=2,
        )
    chosen = models[best]
    return Gmm(
        weights=chosen.weights_.copy(),
        means=chosen.means_ * scale + centre,
        covariances=chosen.covariances_ * np.outer(scale, scale),
        bic=bic,
        effective_samples=effective,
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
