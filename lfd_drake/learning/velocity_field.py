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
    target so that it does not shift the potential field's equilibrium (docs §6.2).

    ``damping_scale`` (M,) in [0, 1], one per sample (1 unless given): the scale of c_T an
    adaptation law gives each sample's segment of the path; at x the controller uses
    c_T s_c(x), s_c = Σ w̃_i(x) s_i (docs/adaptation.md)."""

    def __init__(
        self, samples, velocities, sigma: float, lim: float, target, damping_scale=None
    ) -> None:
        if not sigma > 0.0:
            raise ValueError(f"sigma must be > 0, got {sigma}")
        if not lim > 0.0:
            raise ValueError(f"Lim must be > 0, got {lim}")
        self.samples = np.ascontiguousarray(samples, dtype=float)
        self.velocities = np.ascontiguousarray(velocities, dtype=float)
        self.sigma, self.lim = float(sigma), float(lim)
        self.target = np.ascontiguousarray(target, dtype=float)
        self.dimension = self.samples.shape[1]
        if damping_scale is None:
            damping_scale = np.ones(len(self.samples))
        self.damping_scale = np.ascontiguousarray(damping_scale, dtype=float)
        if self.damping_scale.shape != (len(self.samples),):
            raise ValueError(
                f"damping_scale must have one entry per sample ({len(self.samples)}), "
                f"got shape {self.damping_scale.shape}"
            )
        if not np.all((self.damping_scale >= 0.0) & (self.damping_scale <= 1.0)):
            raise ValueError("damping_scale: every scale of c_T must be in [0, 1]")
        # What the compiled kernels take after the point(s), in their order.
        self._tables = (
            self.samples,
            self.velocities,
            self.damping_scale,
            self.sigma,
            self.lim,
            self.target,
        )

    def with_damping_scale(self, damping_scale) -> VelocityField:
        """The same field with another scale of c_T per sample."""
        return VelocityField(
            self.samples, self.velocities, self.sigma, self.lim, self.target, damping_scale
        )

    @classmethod
    def from_demonstrations(cls, resampled: list[Demonstration], sigma: float, lim: float):
        """From arc-length re-sampled demonstrations ending at a common target."""
        samples = np.vstack([d.positions for d in resampled])
        velocities = np.vstack([d.velocities for d in resampled])
        target = np.mean([d.positions[-1] for d in resampled], axis=0)
        return cls(samples, velocities, sigma, lim, target)

    def desired_velocity(self, x) -> NDArray[np.float64]:
        """ẋ_d for ``x (n,)`` or ``(N, n)``; one ``x`` may hold AutoDiffXd entries."""
        n = self.dimension
        if np.ndim(x) == 1:
            return self.desired_velocity_and_damping_scale(x)[:n]
        points = np.ascontiguousarray(np.atleast_2d(np.asarray(x, dtype=float)))
        if points.shape[1] != n:
            raise ValueError(f"x must have {n} columns, got shape {points.shape}")
        return field_kernels.kernels().desired_velocity_rows(points, *self._tables)[:, :n]

    def desired_velocity_and_damping_scale(self, x) -> NDArray:
        """[ẋ_d(x)..., s_c(x)] (n + 1,) at one ``x (n,)``, whose entries may be AutoDiffXd: the
        desired velocity and the scale of c_T there, in one pass over the samples."""
        if type(x) is np.ndarray and x.dtype == float:
            # A controller's query, compiled.
            return field_kernels.kernels().desired_velocity(x, *self._tables)
        x = np.asarray(x)
        if x.dtype == object:
            return self._blended(x, *weights_any_scalar(x, self.samples, self.sigma))
        return self.desired_velocity_and_damping_scale(x.astype(float))

    def _blended(self, x, weights, total, squared):
        """[Π(dis) · taper · Σ w̃ ẋ^i, Σ w̃ s^i] from the unnormalised weights, in scalar
        arithmetic."""
        offset = x - self.target
        to_target = min(scalar.sqrt(offset @ offset) / self.lim, 1.0)
        taper = to_target * to_target * (3.0 - 2.0 * to_target)
        # Π (5.19) in scalar arithmetic
        transition_value = 0.5 - 0.5 * scalar.tanh(
            6.0 * (scalar.sqrt(squared) - 0.5 * self.lim) / self.lim
        )
        velocity = (transition_value * taper / total) * (weights @ self.velocities)
        return np.append(velocity, (weights @ self.damping_scale) / total)
