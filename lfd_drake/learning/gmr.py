"""Gaussian mixture regression of position on time (thesis 3.12–3.17, 4.4; docs §2).

The last dimension of the mixture is the input (time); the others are the output.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from lfd_drake.learning.validation import as_finite_array

CovarianceMethod = Literal["exact", "thesis"]


class Gmr:
    """Condition a GMM over ``ξ = [x; t]`` on ``t`` (the last dimension).

    ``weights (K,)``, ``means (K, D)``, ``covariances (K, D, D)``; the outputs have
    ``n = D − 1`` dimensions. Every query accepts a scalar time (result ``(n,)`` or
    ``(n, n)``) or an array of times ``(N,)`` (result ``(N, n)`` or ``(N, n, n)``).
    Conditioning is plain at any t; holding end values is the trajectory's job.
    """

    def __init__(self, weights: ArrayLike, means: ArrayLike, covariances: ArrayLike) -> None:
        weights = as_finite_array(weights, "weights", ndim=1)
        means = as_finite_array(means, "means", ndim=2)
        covariances = as_finite_array(covariances, "covariances", ndim=3)
        k, d = means.shape
        if weights.shape != (k,):
            raise ValueError(f"weights must have shape ({k},) to match means {means.shape}")
        if covariances.shape != (k, d, d):
            raise ValueError(
                f"covariances must have shape ({k}, {d}, {d}), got {covariances.shape}"
            )
        if d < 2:
            raise ValueError(f"means need at least 2 columns (outputs and time), got {d}")
        if np.any(weights <= 0.0) or abs(weights.sum() - 1.0) > 1e-6:
            raise ValueError(f"weights must be positive and sum to 1, got {weights}")
        if not np.allclose(covariances, np.swapaxes(covariances, 1, 2), rtol=1e-9, atol=1e-12):
            raise ValueError("covariances must be symmetric")
        for i, covariance in enumerate(covariances):
            try:
                np.linalg.cholesky(covariance)
            except np.linalg.LinAlgError:
                raise ValueError(f"covariance {i} is not positive definite") from None

        self.weights = weights
        self.means = means
        self.covariances = covariances
        self.n_outputs = d - 1
        self._mean_t = means[:, -1]  # (K,)
        self._var_t = covariances[:, -1, -1]  # (K,)
        # Regression gain Σ_xt Σ_tt⁻¹ (3.12), (K, n).
        self._gain = covariances[:, :-1, -1] / self._var_t[:, None]
        # Conditional covariance Σ_xx − Σ_xt Σ_tt⁻¹ Σ_tx, (K, n, n); docs §2 fixes 3.13's sign.
        self._conditional_covariance = covariances[:, :-1, :-1] - np.einsum(
            "ki,kj->kij", self._gain, covariances[:, :-1, -1]
        )
        self._log_prior = np.log(weights) - 0.5 * np.log(2.0 * np.pi * self._var_t)
        # For evaluate(): μ_i(t) = m_i + o_i g_i with o_i = t − μ_t,i, so every mixture sum is a
        # (N, K) @ (K, ·) product. Means are taken about their weighted centre c so that
        # Σ h μ_i μ_iᵀ − μ̂ μ̂ᵀ loses no precision.
        n = self.n_outputs
        self._centre = weights @ means[:, :-1]
        centred = means[:, :-1] - self._centre
        self._centred_means = centred
        outer = lambda a, b: np.einsum("ki,kj->kij", a, b).reshape(k, n * n)  # noqa: E731
        self._second_moment = (
            self._conditional_covariance.reshape(k, n * n) + outer(centred, centred),
            outer(centred, self._gain) + outer(self._gain, centred),
            outer(self._gain, self._gain),
        )
        # One time t (docs §2 in closed form): with u_i = π_i N(t; μ_t,i, Σ_tt,i) unnormalised,
        # o_i = t − μ_t,i and a_i = o_i/Σ_tt,i, the sums over [h, h o, h o², ḣ, ḣ o] all follow
        # from r = [u, u o, u o²] (3K,) @ M: ḣ = h (Σ h a − a) is linear in those blocks given
        # the scalar Σ h a, so M's columns are [B | B' | Σ u | Σ u a] with
        # outputs [μ̂ − c, dμ̂/dt, E[x xᵀ] − c cᵀ] = (r_B + (Σ u a / Σ u) r_B') / Σ u.
        zero_n, zero_nn = np.zeros((k, n)), np.zeros((k, n * n))
        zeroth, first, second = self._second_moment
        inverse_var = (1.0 / self._var_t)[:, None]
        ones, none = np.ones((k, 1)), np.zeros((k, 1))
        self._one_time_product = np.block(
            [
                [centred, self._gain, zeroth, zero_n, centred, zero_nn, ones, none],
                [
                    self._gain,
                    -inverse_var * centred,
                    first,
                    zero_n,
                    self._gain,
                    zero_nn,
                    none,
                    inverse_var,
                ],
                [zero_n, -inverse_var * self._gain, second, zero_n, zero_n, zero_nn, none, none],
            ]
        )
        self._one_time_width = 2 * n + n * n
        self._half_inverse_var_t = 0.5 / self._var_t

    def _times(self, t: ArrayLike) -> tuple[NDArray[np.float64], bool]:
        times = np.asarray(t, dtype=np.float64)
        scalar = times.ndim == 0
        times = np.atleast_1d(times)
        if times.ndim != 1:
            raise ValueError(f"t must be a scalar or a 1-D array of times, got shape {times.shape}")
        if not np.all(np.isfinite(times)):
            raise ValueError("t must be finite (got NaN or inf)")
        return times, scalar

    def _responsibilities(self, times: NDArray[np.float64]):
        """h (N, K) (3.14) in log space, shifted by the max so that far-away times give no 0/0;
        and the offsets t − μ_t,i (N, K). Laid out (K, N) in memory (returned as transposed
        views), so that the sums over K run across whole rows instead of along short ones."""
        offset = times[None, :] - self._mean_t[:, None]
        log_h = self._log_prior[:, None] - self._half_inverse_var_t[:, None] * offset**2
        h = np.exp(log_h - log_h.max(axis=0))
        return (h / h.sum(axis=0)).T, offset.T

    def responsibilities(self, t: ArrayLike) -> NDArray[np.float64]:
        """h_i(t) (3.14): ``(K,)`` for a scalar t, ``(N, K)`` for an array."""
        times, scalar = self._times(t)
        h = self._responsibilities(times)[0]
        return h[0] if scalar else h

    def mean(self, t: ArrayLike) -> NDArray[np.float64]:
        """μ̂(t) = Σ h_i μ_i(t) (3.16)."""
        return self.evaluate(t)[0]

    def mean_derivative(self, t: ArrayLike) -> NDArray[np.float64]:
        """dμ̂/dt in closed form (docs §2): Σ (dh_i/dt μ_i + h_i Σ_xt,i/Σ_tt,i), with
        dh_i/dt = h_i (a_i − Σ_j h_j a_j), a_i = −(t − μ_t,i)/Σ_tt,i."""
        return self.evaluate(t)[1]

    def covariance(self, t: ArrayLike, method: CovarianceMethod = "exact") -> NDArray[np.float64]:
        """Σ̂(t): ``"exact"`` by the law of total covariance, ``"thesis"`` as Σ h_i² Σ_i (3.16)."""
        return self.evaluate(t, method)[2]

    def evaluate(
        self, t: ArrayLike, method: CovarianceMethod = "exact"
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """(μ̂, dμ̂/dt, Σ̂) at once, sharing the responsibilities: what a moving target needs."""
        if method not in ("exact", "thesis"):
            raise ValueError(f"method must be 'exact' or 'thesis', got {method!r}")
        if method == "exact" and isinstance(t, float) and math.isfinite(t):
            return self._evaluate_one(t)
        times, scalar = self._times(t)
        mean, derivative, covariance = self._evaluate_many(times, method)
        if scalar:
            return mean[0], derivative[0], covariance[0]
        return mean, derivative, covariance

    def _evaluate_many(self, times: NDArray[np.float64], method: CovarianceMethod = "exact"):
        """:meth:`evaluate` at ``times (N,)``, as (N, K) @ (K, ·) products."""
        h, offset = self._responsibilities(times)
        h_offset = h * offset
        centred_mean = h @ self._centred_means + h_offset @ self._gain
        a = -offset / self._var_t
        dh = h * (a - np.sum(h * a, axis=1, keepdims=True))
        derivative = dh @ self._centred_means + (dh * offset) @ self._gain + h @ self._gain
        n = self.n_outputs
        if method == "exact":
            zeroth, first, second = self._second_moment
            moment = h @ zeroth + h_offset @ first + (h_offset * offset) @ second
            covariance = (
                moment.reshape(-1, n, n) - centred_mean[:, :, None] * centred_mean[:, None, :]
            )
        else:
            covariance = (h * h) @ self._conditional_covariance.reshape(-1, n * n)
            covariance = covariance.reshape(-1, n, n)
        return centred_mean + self._centre, derivative, covariance

    def _evaluate_one(self, t: float):
        """:meth:`evaluate` at one time, exact covariance, as one (3K,) @ (3K, ·) product.

        Unnormalised weights are used while their sum is a normal float; a time so far from
        every component that it underflows takes the log-space path of :meth:`evaluate`.
        """
        offset = t - self._mean_t
        squared = offset * offset
        u = np.exp(self._log_prior - self._half_inverse_var_t * squared)
        r = np.concatenate((u, u * offset, u * squared)) @ self._one_time_product
        total = r[-2]
        if not 1e-250 < total < 1e250:
            mean, derivative, covariance = self._evaluate_many(np.array([t]))
            return mean[0], derivative[0], covariance[0]
        n, width = self.n_outputs, self._one_time_width
        out = (r[:width] + (r[-1] / total) * r[width : 2 * width]) * (1.0 / total)
        centred_mean = out[:n]
        covariance = out[2 * n :].reshape(n, n) - centred_mean[:, None] * centred_mean
        return centred_mean + self._centre, out[n : 2 * n], covariance

    @classmethod
    def from_gmm(cls, gmm) -> Gmr:
        """Build from a fitted :class:`~lfd_drake.learning.gmm.Gmm`."""
        return cls(gmm.weights, gmm.means, gmm.covariances)
