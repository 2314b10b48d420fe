"""Command limits shared by every system that commands the robot.

A command (a force, or a desired position) is clamped to configurable limits that are on by
default; a non-finite input is a fault: the system outputs its safe value and raises its
``fault`` output instead of passing NaN on to the plant.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from pydrake.symbolic import if_then_else
from pydrake.symbolic import sqrt as symbolic_sqrt

from lfd_drake.scalar import sqrt, value


@dataclass(frozen=True)
class ForceLimit:
    """Largest norm (N) of a task-space force command."""

    max_norm: float = 40.0

    def __post_init__(self) -> None:
        if not self.max_norm > 0.0:
            raise ValueError(f"ForceLimit.max_norm must be > 0, got {self.max_norm}")

    def clamp(self, force: NDArray[np.float64]) -> NDArray[np.float64]:
        """``force`` scaled onto the limit when longer; a non-finite force gives zero. Works
        for float and AutoDiffXd arrays."""
        if force.dtype == object:
            norm = sqrt(sum(f * f for f in force))
            if not np.isfinite(norm.value()):
                return np.zeros_like(force)
            return force * (self.max_norm / norm) if norm.value() > self.max_norm else force
        norm = float(np.sqrt(force @ force))
        if not np.isfinite(norm):
            return np.zeros_like(force)
        return force * (self.max_norm / norm) if norm > self.max_norm else force

    def clamp_expression(self, force: NDArray[np.object_]) -> NDArray[np.object_]:
        """:meth:`clamp` as Drake symbolic expressions of ``force`` (variables), for a C++
        system: kept within the limit, scaled onto it when longer, zero when not finite
        (NaN fails both comparisons; an infinite norm fails the second)."""
        squared = sum(f * f for f in force)
        onto = self.max_norm / symbolic_sqrt(squared)
        return np.array(
            [
                if_then_else(
                    squared <= self.max_norm**2,
                    f,
                    if_then_else(squared < np.inf, f * onto, 0.0),  # not f · 0: NaN · 0 is NaN
                )
                for f in force
            ]
        )


@dataclass(frozen=True)
class WorkspaceBox:
    """Axis-aligned box (m) that a desired position is clamped into."""

    lower: tuple[float, ...] = (-0.25, -0.15)
    upper: tuple[float, ...] = (0.25, 0.15)

    def __post_init__(self) -> None:
        lower, upper = np.asarray(self.lower, float), np.asarray(self.upper, float)
        if lower.shape != upper.shape or not np.all(lower < upper):
            raise ValueError(
                f"WorkspaceBox needs lower < upper per axis, got {self.lower}, {self.upper}"
            )

    def clamp(self, position):
        """Clamp element-wise; works for float and AutoDiffXd arrays (away from the faces)."""
        return np.array(
            [
                min(max(p, lo), hi)
                for p, lo, hi in zip(position, self.lower, self.upper, strict=True)
            ]
        )


NEVER = -1e9  # s: "the last implausible reading" of a system that has not seen one yet


def held_fault(bad: bool, now: float, last_bad: float, hold_time: float) -> tuple[bool, float]:
    """(faulted, time of the last bad reading) after a step at ``now``: a fault lasts while
    readings are bad and ``hold_time`` after the last bad one, then the system recovers."""
    if bad:
        return True, now
    return now - last_bad < hold_time - 1e-12, last_bad


def is_finite(values) -> bool:
    """True when every entry is finite; AutoDiffXd entries are judged by their value."""
    if isinstance(values, np.ndarray) and values.dtype != object:
        return bool(np.isfinite(values).all())
    return all(np.isfinite(value(v)) for v in values)


@dataclass(frozen=True)
class SafetyLimits:
    """The physical bounds every measured input is checked against, stated (assumed values
    for the Quanser robot and an ATI Gamma force sensor; docs/passivity_and_safety.md,
    "Sensor faults"):

    - ``workspace`` plus ``margin`` (m) for the end-effector position;
    - ``max_speed`` (m/s) per velocity component;
    - ``force_sensor_range`` (N) per axis for a measured patient force;
    - ``hold_time`` (s): how long a system keeps its safe output after the last bad reading;
    - ``field_force_bound`` (N): the learned potential is reshaped so that its force stays
      within this over the checked workspace (≤ the force limit, which leaves the rest of the
      limit to the velocity field).
    """

    workspace: WorkspaceBox = WorkspaceBox()
    margin: float = 0.02
    max_speed: float = 2.0
    force_sensor_range: float = 200.0
    hold_time: float = 0.05
    field_force_bound: float = 30.0

    def __post_init__(self) -> None:
        for name in ("margin", "hold_time"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0.0):
                raise ValueError(f"safety.{name} must be a finite number ≥ 0, got {value}")
        for name in ("max_speed", "force_sensor_range", "field_force_bound"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0.0):
                raise ValueError(f"safety.{name} must be a finite number > 0, got {value}")

    @property
    def checked_lower(self) -> tuple[float, ...]:
        return tuple(v - self.margin for v in self.workspace.lower)

    @property
    def checked_upper(self) -> tuple[float, ...]:
        return tuple(v + self.margin for v in self.workspace.upper)
