"""Gaussian mixture model over demonstrations, K chosen by BIC (thesis 4.2–4.3, SPEC §2)."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray
from sklearn.mixture import GaussianMixture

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


def fit_gmm(
    data: ArrayLike,
    k_range: Iterable[int] = range(1, 13),
    random_state: int = 0,
    progress: Callable[[int], None] | None = None,
) -> Gmm:
    """Fit full-covariance GMMs by EM for every K in ``k_range``; keep the lowest BIC.

    ``data`` is ``(N, D)``, one sample ``ξ = [x; t]`` per row (4.1). The fit runs on
    standardised data so that the covariance floor is relative to each dimension's spread,
    then maps back; BIC is reported in the data's own units (the shift is the same for
    every K, so the choice does not depend on it). ``progress(k)`` is told as each K is done.
    """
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

    best: GaussianMixture | None = None
    bic: dict[int, float] = {}
    for k in ks:
        model = GaussianMixture(
            n_components=k,
            covariance_type="full",
            reg_covar=_REG_COVAR,
            random_state=random_state,
        ).fit(standardised)
        bic[k] = float(model.bic(standardised)) + bic_shift
        if best is None or bic[k] < bic[best.n_components]:
            best = model
        if progress is not None:
            progress(k)
    assert best is not None
    return Gmm(
        weights=best.weights_.copy(),
        means=best.means_ * scale + centre,
        covariances=best.covariances_ * np.outer(scale, scale),
        bic=bic,
    )
