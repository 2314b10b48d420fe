"""Learned models as users keep them: what was learned, from what data, with which parameters.

- :class:`GmrModel` — time-indexed (chapters 3–4): the GMM chosen by BIC, its GMR, the time
  range it covers and the samples ξ = [x; t] (4.1) it was fitted to.
- :class:`FieldModel` — position-indexed (chapter 5): the potential field (5.14–5.17) and the
  velocity field (5.18) with the demonstrations they came from.

Each carries its :class:`Task`: where the demonstrations start and end, the path they take,
the time range they cover and the units they were recorded in, so that a run with a user's
model is judged against the user's task rather than an experiment file's geometry.

Both are saved and loaded by :mod:`lfd_drake.io.model_file`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from lfd_drake.learning import Gmm, Gmr, fit_gmm
from lfd_drake.learning.arc_length import Demonstration, arc_length, resample_by_arc_length
from lfd_drake.learning.potential_field import (
    PotentialField,
    PotentialFieldParameters,
    learn_potential_field,
)
from lfd_drake.learning.velocity_field import VelocityField

COVARIANCES = ("exact", "thesis")
TIME_SPANS = ("all", "shortest")
MAX_EM_SAMPLES = 200_000  # EM over more takes minutes per K
SI_UNITS = {"time": "s", "position": "m", "velocity": "m/s", "force": "N"}
KIND_NAMES = {"gmr": "gmr", "field": "potential"}  # as files store them → as users name them


def kind_name(kind: str) -> str:
    """The name users know a model kind by (``lfd-drake learn potential`` makes a field)."""
    return KIND_NAMES.get(kind, kind)


@dataclass(frozen=True)
class Task:
    """What was demonstrated: ``start``/``goal (n,)`` (m, the mean first and last positions),
    ``path (P, n)`` (the learned path from start to goal), ``time_range`` (s) and the units
    the logs were given in (they are stored converted to SI)."""

    start: NDArray[np.float64]
    goal: NDArray[np.float64]
    path: NDArray[np.float64]
    time_range: tuple[float, float]
    units: dict

    def as_json(self) -> dict:
        return {
            "start": [float(v) for v in self.start],
            "goal": [float(v) for v in self.goal],
            "time_range": [float(t) for t in self.time_range],
            "units": dict(self.units),
        }


def _stated_units(parameters: dict) -> dict:
    return dict(parameters.get("task", {}).get("units", {"stored": SI_UNITS}))


@dataclass(frozen=True)
class GmrModel:
    """``time_range`` (s): from 0 to the end of the longest demonstration (shorter ones are
    held at their last position; ``parameters["time_span"]``) or, with ``time_span =
    "shortest"``, the span every demonstration covers; ``data (N, n + 1)``."""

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

    @cached_property
    def task(self) -> Task:
        """Start and goal: the mean demonstrated position at the two ends of the time range
        (where the GMR mean, the path, may fall a few mm short with few components)."""
        path = self.gmr.mean(np.linspace(*self.time_range, 400))
        times, half = self.data[:, -1], 0.5 * float(self.parameters.get("sample_period", 0.01))

        def mean_at(t: float, fallback):
            rows = np.abs(times - t) <= half
            return self.data[rows, :-1].mean(axis=0) if rows.any() else fallback

        start, goal = mean_at(self.time_range[0], path[0]), mean_at(self.time_range[1], path[-1])
        return Task(start, goal, path, self.time_range, _stated_units(self.parameters))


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

    def demonstrated_force_near_start(self) -> float:
        """The largest demonstrated force (N) over the first σ of the first demonstration's
        path: what the field would reproduce where the robot is released at A (docs §6.1,
        the pull at the path's start)."""
        first = self.demonstrations[0].demonstration
        near = arc_length(first.positions) <= self.potential.sigma
        return float(np.max(np.linalg.norm(first.forces[near], axis=1)))

    @cached_property
    def task(self) -> Task:
        """Start: the mean first position; goal: the field's target; path: the first
        demonstration re-sampled in arc length, ending at the target."""
        start = np.mean([d.demonstration.positions[0] for d in self.demonstrations], axis=0)
        path = np.vstack([self.resampled.positions, self.potential.target])
        longest = max(float(d.times[-1] - d.times[0]) for d in self.demonstrations)
        return Task(
            start,
            self.potential.target.copy(),
            path,
            (0.0, longest),
            _stated_units(self.parameters),
        )

    def relearned(self, min_stiffness: float, max_stiffness: float) -> FieldModel:
        """The same demonstrations learned again with other K_min, K_max (5.13)."""
        p = self.parameters
        parameters = PotentialFieldParameters(
            min_stiffness=min_stiffness,
            max_stiffness=max_stiffness,
            sigma=p["sigma"],
            samples=p["samples"],
        )
        units = p.get("task", {}).get("units")
        return learn_field_model(self.demonstrations, parameters, p["lim"], p["sources"], units)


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
    time_span: str = "all",
    units: dict | None = None,
    correlation_time: float | None = None,
) -> GmrModel:
    """GMM (K by BIC) and GMR over ``trials``, a sequence of ``(times (N,), positions (N, n))``;
    ``progress(k)`` is told as each K is fitted. ``time_span="all"``: the model covers the
    longest trial, the shorter ones held at their last position after they end;
    ``"shortest"``: only the span every trial covers. ``units``: as the logs gave them.
    ``correlation_time`` (s): the time over which samples count as one in BIC
    (``lfd_drake.learning.gmm``); ``None`` estimates it."""
    if time_span not in TIME_SPANS:
        raise ValueError(f"time_span must be one of {TIME_SPANS}, got {time_span!r}")
    if covariance not in COVARIANCES:
        raise ValueError(f"covariance must be one of {COVARIANCES}, got {covariance!r}")
    if not sample_period > 0.0:
        raise ValueError(f"sample_period must be > 0, got {sample_period}")
    trials = list(trials)
    if len(trials) < 2:
        raise ValueError(
            f"GMR needs at least two demonstrations (variability across trials), got {len(trials)}"
        )
    durations = [float(t[-1] - t[0]) for t, _ in trials]
    end = max(durations) if time_span == "all" else min(durations)
    if time_span == "all":
        trials = [_held_until(t, x, end, sample_period) for t, x in trials]
    samples = sum(int((t[-1] - t[0]) / sample_period) + 1 for t, _ in trials)
    if samples > MAX_EM_SAMPLES:
        raise ValueError(
            f"{samples} samples of ξ = [x; t] at {sample_period:g} s over {sum(durations):.4g} s "
            f"of demonstrations; EM is bounded to {MAX_EM_SAMPLES} (a larger sample period, "
            "or check the times are in s)"
        )
    data = np.vstack([time_samples(t, x, sample_period) for t, x in trials])
    ks = sorted(set(k_range))
    correlation = None if correlation_time is None else max(1.0, correlation_time / sample_period)
    gmm = fit_gmm(
        data, k_range=ks, random_state=seed, progress=progress, correlation_samples=correlation
    )
    time_range = (0.0, end)
    parameters = {
        "k_min": ks[0],
        "k_max": ks[-1],
        "sample_period": sample_period,
        "seed": seed,
        "demonstrations": len(trials),
        "sources": list(sources or []),
        "time_span": time_span,
        "durations_s": durations,
    }
    model = GmrModel(gmm, time_range, covariance, data, parameters)
    parameters["task"] = model.task.as_json() | {"units": dict(units or {"stored": SI_UNITS})}
    return model


def _held_until(times, positions, end: float, period: float):
    """A trial that ends before ``end`` held at its last position until then."""
    times, positions = np.asarray(times, dtype=float), np.asarray(positions, dtype=float)
    extra = np.arange(times[-1] - times[0] + period, end - times[0] + 0.5 * period, period)
    if not extra.size:
        return times, positions
    held = np.repeat(positions[-1:], len(extra), axis=0)
    return np.concatenate([times, times[0] + extra]), np.vstack([positions, held])


def learn_field_model(
    trials,
    potential: PotentialFieldParameters,
    lim: float = 0.03,
    sources: list[str] | None = None,
    units: dict | None = None,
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
    model = FieldModel(potential_field, velocity, trials, parameters)
    parameters["task"] = model.task.as_json() | {"units": dict(units or {"stored": SI_UNITS})}
    return model
