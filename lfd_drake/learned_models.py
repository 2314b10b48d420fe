"""Learned models as users keep them: what was learned, from what data, with which parameters.

- :class:`GmrModel` — time-indexed (chapters 3–4): the GMM chosen by BIC, its GMR, the time
  range it covers and the samples ξ = [x; t] (4.1) it was fitted to.
- :class:`FieldModel` — position-indexed (chapter 5): the potential field (5.14–5.17) and the
  velocity field (5.18) with the demonstrations they came from.

Both are saved and loaded by :mod:`lfd_drake.files.model_file`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from lfd_drake.learning import Gmm, Gmr, fit_gmm
from lfd_drake.learning.arc_length import Demonstration, resample_by_arc_length
from lfd_drake.learning.potential_field import (
    PotentialField,
    PotentialFieldParameters,
    learn_potential_field,
)
from lfd_drake.learning.velocity_field import VelocityField

COVARIANCES = ("exact", "thesis")


@dataclass(frozen=True)
class GmrModel:
    """``time_range`` (s): the span every demonstration covers, from 0; ``data (N, n + 1)``."""

    gmm: Gmm
    time_range: tuple[float, float]
    covariance: str
    data: NDArray[np.float64]
    parameters: dict = field(default_factory=dict)

    kind = "gmr"

    @cached_property
    def gmr(self) -> Gmr:
        return Gmr.from_gmm(self.gmm)

    @property
    def dimension(self) -> int:
        return int(self.gmm.means.shape[1] - 1)


@dataclass(frozen=True)
class TimedDemonstration:
    """A demonstration with the times of its samples ``(N,)``."""

    times: NDArray[np.float64]
    demonstration: Demonstration


@dataclass(frozen=True)
class FieldModel:
    potential: PotentialField
    velocity: VelocityField
    demonstrations: tuple[TimedDemonstration, ...]
    parameters: dict = field(default_factory=dict)

    kind = "field"

    @cached_property
    def resampled(self) -> Demonstration:
        """The first demonstration, evenly re-sampled in arc length (the path to follow)."""
        first = self.demonstrations[0].demonstration
        return resample_by_arc_length(first, int(self.parameters["samples"]))

    @property
    def dimension(self) -> int:
        return int(self.potential.dimension)

    def relearned(self, min_stiffness: float, max_stiffness: float) -> FieldModel:
        """The same demonstrations learned again with other K_min, K_max (5.13)."""
        p = self.parameters
        parameters = PotentialFieldParameters(
            min_stiffness=min_stiffness,
            max_stiffness=max_stiffness,
            sigma=p["sigma"],
            samples=p["samples"],
        )
        return learn_field_model(self.demonstrations, parameters, p["lim"], p["sources"])


def time_samples(
    times: NDArray[np.float64], positions: NDArray[np.float64], period: float
) -> NDArray[np.float64]:
    """ξ = [x; t] every ``period`` s from the trial's start (t shifted to start at 0): exact
    samples when the log is evenly sampled at a divisor of ``period``, else interpolated."""
    times = np.asarray(times, dtype=float) - times[0]
    steps = np.diff(times)
    ratio = period / steps[0]
    if np.ptp(steps) <= 1e-9 * steps[0] and abs(ratio - round(ratio)) < 1e-6 and ratio >= 1:
        every = int(round(ratio))
        return np.column_stack([positions[::every], times[::every]])
    grid = np.arange(0.0, times[-1] + 1e-12, period)
    return np.column_stack([*(np.interp(grid, times, p) for p in positions.T), grid])


def learn_gmr_model(
    trials,
    k_range=range(1, 13),
    sample_period: float = 0.01,
    covariance: str = "exact",
    seed: int = 0,
    sources: list[str] | None = None,
    progress=None,
    correlation_time: float | None = None,
) -> GmrModel:
    """GMM (K by BIC) and GMR over ``trials``, a sequence of ``(times (N,), positions (N, n))``;
    ``progress(k)`` is told as each K is fitted. ``correlation_time`` (s): the time over which
    samples count as one in BIC (``lfd_drake.learning.gmm``); ``None`` estimates it."""
    if covariance not in COVARIANCES:
        raise ValueError(f"covariance must be one of {COVARIANCES}, got {covariance!r}")
    if not sample_period > 0.0:
        raise ValueError(f"sample_period must be > 0, got {sample_period}")
    trials = list(trials)
    if len(trials) < 2:
        raise ValueError(
            f"GMR needs at least two demonstrations (variability across trials), got {len(trials)}"
        )
    data = np.vstack([time_samples(t, x, sample_period) for t, x in trials])
    ks = sorted(set(k_range))
    correlation = None if correlation_time is None else max(1.0, correlation_time / sample_period)
    gmm = fit_gmm(
        data, k_range=ks, random_state=seed, progress=progress, correlation_samples=correlation
    )
    time_range = (0.0, float(min(t[-1] - t[0] for t, _ in trials)))
    parameters = {
        "k_min": ks[0],
        "k_max": ks[-1],
        "sample_period": sample_period,
        "seed": seed,
        "demonstrations": len(trials),
        "sources": list(sources or []),
    }
    return GmrModel(gmm, time_range, covariance, data, parameters)


def learn_field_model(
    trials,
    potential: PotentialFieldParameters,
    lim: float = 0.03,
    sources: list[str] | None = None,
) -> FieldModel:
    """Potential field (5.14–5.17) and velocity field (5.18) from ``trials``, a sequence of
    :class:`TimedDemonstration`, with Table 5.1's K_min, K_max, σ, Lim and M samples each."""
    trials = tuple(trials)
    demonstrations = [trial.demonstration for trial in trials]
    potential_field = learn_potential_field(demonstrations, potential)
    resampled = [resample_by_arc_length(d, potential.samples) for d in demonstrations]
    velocity = VelocityField.from_demonstrations(resampled, potential.sigma, lim)
    parameters = {
        "min_stiffness": potential.min_stiffness,
        "max_stiffness": potential.max_stiffness,
        "sigma": potential.sigma,
        "samples": potential.samples,
        "lim": lim,
        "demonstrations": len(trials),
        "sources": list(sources or []),
    }
    return FieldModel(potential_field, velocity, trials, parameters)
