"""The desired velocity field learned from demonstration (thesis 5.18–5.19; docs §6.2)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from lfd_drake import scalar
from lfd_drake.learning import field_kernels
from lfd_drake.learning.arc_length import Demonstration
from lfd_drake.learning.kernel import weights_any_scalar


class VelocityField:
    """ẋ_d(x) = Π(dis(x)) Σ w̃_i(x) ẋ^i (5.18), brought smoothly to zero within ``lim`` of the
    target so that it does not shift the potential field's equilibrium (docs §6.2)."""

    def __init__(self, samples, velocities, sigma: float, lim: float, target) -> None:
        if not sigma > 0.0:
            raise ValueError(f"sigma must be > 0, got {sigma}")
        if not lim > 0.0:
            raise ValueError(f"Lim must be > 0, got {lim}")
        self.samples = np.ascontiguousarray(samples, dtype=float)
        self.velocities = np.ascontiguousarray(velocities, dtype=float)
        self.sigma, self.lim = float(sigma), float(lim)
        self.target = np.ascontiguousarray(target, dtype=float)
        self.dimension = self.samples.shape[1]

    @classmethod
    def from_demonstrations(cls, resampled: list[Demonstration], sigma: float, lim: float):
        """From arc-length re-sampled demonstrations ending at a common target."""
        samples = np.vstack([d.positions for d in resampled])
        velocities = np.vstack([d.velocities for d in resampled])
        target = np.mean([d.positions[-1] for d in resampled], axis=0)
        return cls(samples, velocities, sigma, lim, target)

    def desired_velocity(self, x) -> NDArray[np.float64]:
        """ẋ_d for ``x (n,)`` or ``(N, n)``; one ``x`` may hold AutoDiffXd entries."""
        if type(x) is np.ndarray and x.ndim == 1 and x.dtype == float:
            return self._at_one_point(x)  # a controller's query, as fast as it goes
        if np.ndim(x) == 1 and np.asarray(x).dtype == object:
            return self._at_one_point_any_scalar(np.asarray(x))
        if np.ndim(x) == 1:
            return self._at_one_point(np.asarray(x, dtype=float))
        points = np.ascontiguousarray(np.atleast_2d(np.asarray(x, dtype=float)))
        if points.shape[1] != self.dimension:
            raise ValueError(f"x must have {self.dimension} columns, got shape {points.shape}")
        velocity = field_kernels.kernels().desired_velocity_rows(
            points, self.samples, self.velocities, self.sigma, self.lim, self.target
        )
        return velocity[0] if np.asarray(x).ndim == 1 else velocity

    def _at_one_point(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        """The same at one float ``x``, compiled (:mod:`~lfd_drake.learning.field_kernels`)."""
        return field_kernels.kernels().desired_velocity(
            x, self.samples, self.velocities, self.sigma, self.lim, self.target
        )

    def _at_one_point_any_scalar(self, x):
        """The same in any scalar (AutoDiffXd for a scalar-converted controller)."""
        return self._blended(x, *weights_any_scalar(x, self.samples, self.sigma))

    def _blended(self, x, weights, total, squared):
        """Π(dis) · taper · Σ w̃ ẋ^i from the unnormalised weights, in scalar arithmetic."""
        offset = x - self.target
        to_target = min(scalar.sqrt(offset @ offset) / self.lim, 1.0)
        taper = to_target * to_target * (3.0 - 2.0 * to_target)
        # Π (5.19) in scalar arithmetic
        transition_value = 0.5 - 0.5 * scalar.tanh(
            6.0 * (scalar.sqrt(squared) - 0.5 * self.lim) / self.lim
        )
        return (transition_value * taper / total) * (weights @ self.velocities)
