"""Assistance that fades as the patient improves: a trial-to-trial scale of what was learned
(docs/adaptation.md; Emken et al. 2007, Wolbrecht et al. 2008).

Between two repetitions, each segment's scale of the learned assistance (per T–N axis for the
TNVIC's stiffness) is updated from the error the patient made there:

    s⁺ = clip(f s + g max(e/δ − 1, 0), s_min, 1)

with ``f`` the forgetting factor (f < 1: the assistance fades while the error stays within the
deadband), ``g`` the gain on the error beyond the deadband and δ the deadband, a multiple of
the demonstrated variability σ over the segment, so that the natural variability of a
movement never holds the assistance up. The scale never exceeds 1: the robot is never stiffer
than the demonstration justified. Within a repetition the scale is fixed, so every
within-trial property of the controller holds as proven for the learned field at that scale.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray


@dataclass(frozen=True)
class AdaptationLaw:
    """The law's constants: ``forgetting`` f in (0, 1], ``gain`` g ≥ 0 (scale per deadband of
    excess error), ``deadband_sigmas`` (δ = this × σ), the number of ``segments`` the learned
    movement is cut into (equal in time for a time-indexed model), and the least scale
    ``floor`` in (0, 1] (the TNVIC's deviation F/(s k) needs s > 0)."""

    forgetting: float = 0.9
    gain: float = 0.5
    deadband_sigmas: float = 2.0
    segments: int = 6
    floor: float = 0.05

    def __post_init__(self) -> None:
        if not (math.isfinite(self.forgetting) and 0.0 < self.forgetting <= 1.0):
            raise ValueError(f"forgetting must be in (0, 1], got {self.forgetting}")
        if not (math.isfinite(self.gain) and self.gain >= 0.0):
            raise ValueError(f"gain must be finite and ≥ 0, got {self.gain}")
        if not (math.isfinite(self.deadband_sigmas) and self.deadband_sigmas > 0.0):
            raise ValueError(f"deadband_sigmas must be finite and > 0, got {self.deadband_sigmas}")
        if isinstance(self.segments, bool) or not isinstance(self.segments, int):
            raise ValueError(f"segments must be a whole number ≥ 1, got {self.segments!r}")
        if not 1 <= self.segments <= 1000:
            raise ValueError(f"segments must be in [1, 1000], got {self.segments}")
        if not (math.isfinite(self.floor) and 0.0 < self.floor <= 1.0):
            raise ValueError(f"floor must be in (0, 1], got {self.floor}")

    def initial(self, axes: int = 2) -> NDArray[np.float64]:
        """The first repetition's scales: the learned assistance, 1 everywhere."""
        return np.ones((self.segments, axes))

    def deadband(self, sigma: ArrayLike) -> NDArray[np.float64]:
        """δ = ``deadband_sigmas`` × σ, σ the demonstrated variability per segment and axis."""
        return self.deadband_sigmas * np.asarray(sigma, dtype=float)

    def update(
        self, scale: ArrayLike, error: ArrayLike, deadband: ArrayLike
    ) -> NDArray[np.float64]:
        """The next repetition's scales from this one's ``scale``, the ``error`` made in each
        segment (same shape; ≥ 0, e.g. an RMS deviation) and the ``deadband`` δ (> 0).

        A segment whose error is not finite (no sample in it, a fault) gets scale 1: with
        nothing measured, the robot gives what was learned."""
        scale, error = np.asarray(scale, dtype=float), np.asarray(error, dtype=float)
        deadband = np.broadcast_to(np.asarray(deadband, dtype=float), scale.shape)
        if error.shape != scale.shape:
            raise ValueError(f"error has shape {error.shape}, the scales {scale.shape}")
        if not np.all(np.isfinite(deadband) & (deadband > 0.0)):
            raise ValueError("every deadband must be finite and > 0 (a segment without σ?)")
        if np.any(error < 0.0):
            raise ValueError("errors must be ≥ 0 (a deviation's size)")
        excess = np.maximum(error / deadband - 1.0, 0.0)
        new = np.clip(self.forgetting * scale + self.gain * excess, self.floor, 1.0)
        return np.where(np.isfinite(error), new, 1.0)


def segment_of(times: ArrayLike, time_range: tuple[float, float], segments: int) -> NDArray:
    """The segment (0 … ``segments`` − 1) of each time: equal parts of ``time_range``; times
    before it are in the first, times after it in the last."""
    start, end = time_range
    fraction = (np.asarray(times, dtype=float) - start) / (end - start)
    return np.clip(np.floor(fraction * segments), 0, segments - 1).astype(int)


def segment_means(values: ArrayLike, segment: ArrayLike, segments: int, rms: bool = False):
    """Per segment the mean (or root mean square) of ``values (N, m)`` over the samples in
    it; NaN for a segment with no sample."""
    values = np.asarray(values, dtype=float)
    segment = np.asarray(segment)
    out = np.full((segments, values.shape[1]), np.nan)
    for j in range(segments):
        inside = values[segment == j]
        if len(inside):
            out[j] = np.sqrt(np.mean(inside**2, axis=0)) if rms else np.mean(inside, axis=0)
    return out


@dataclass(frozen=True)
class ScaleSchedule:
    """Per-segment scales over a time-indexed movement: ``times`` (S,), each segment's
    mid-time, increasing, and ``scales`` (S, 2), [s_T, s_N] there; s(t) is geometric between
    mid-times (ln s linear) and held before the first and after the last, so it stays within
    the scales' range and |d ln s/dt| ≤ ln(1/floor) / (mid-time spacing): the bound the TNVIC's
    storage needs (docs/adaptation.md). No times: unscaled (1, 1)."""

    times: tuple[float, ...] = ()
    scales: tuple[tuple[float, float], ...] = ()

    def __post_init__(self) -> None:
        times = np.asarray(self.times, dtype=float)
        scales = np.asarray(self.scales, dtype=float).reshape(-1, 2) if self.scales else None
        if scales is None or len(scales) != len(times):
            if len(times) or self.scales:
                raise ValueError("ScaleSchedule: give one [s_T, s_N] per time")
            return
        if not (np.all(np.isfinite(times)) and np.all(np.diff(times) > 0.0)):
            raise ValueError("ScaleSchedule: times must be finite and increasing")
        if not np.all((scales > 0.0) & (scales <= 1.0)):
            raise ValueError("ScaleSchedule: every scale must be in (0, 1]")

    @classmethod
    def over(cls, time_range: tuple[float, float], scales: ArrayLike) -> ScaleSchedule:
        """``scales`` (S, 2) of S equal segments of ``time_range``, at their mid-times."""
        scales = np.asarray(scales, dtype=float)
        start, end = time_range
        width = (end - start) / len(scales)
        times = start + width * (np.arange(len(scales)) + 0.5)
        return cls(tuple(times.tolist()), tuple(map(tuple, scales.tolist())))

    def at(self, t: float) -> tuple[float, float]:
        """[s_T, s_N] at time ``t`` (a float)."""
        times, scales = self.times, self.scales
        if not times:
            return 1.0, 1.0
        j = bisect.bisect_right(times, t)
        if j == 0:
            return scales[0]
        if j == len(times):
            return scales[-1]
        w = (t - times[j - 1]) / (times[j] - times[j - 1])
        (a0, a1), (b0, b1) = scales[j - 1], scales[j]
        return a0 ** (1.0 - w) * b0**w, a1 ** (1.0 - w) * b1**w

    def log_rate(self) -> float:
        """The largest |d ln s/dt| (1/s) of the schedule, on either axis."""
        if len(self.times) < 2:
            return 0.0
        logs = np.log(np.asarray(self.scales, dtype=float))
        return float(np.max(np.abs(np.diff(logs, axis=0)) / np.diff(self.times)[:, None]))
