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
class SpeedLimit:
    """Damping the station adds to every command above ``speed`` (m/s) of the end effector:
    F_s = −c (|ẋ| − v̄) ẋ/|ẋ| with c = ``damping`` (N s/m), taken from the plant's own state
    (no sensor fault touches it) and given what the force limit leaves of the command:
    |F + F_s| ≤ F_max with F delivered as the controller computed it, so every energy booking
    of the assistance stays exact. F_s·ẋ ≤ 0: it only removes energy. ``damping`` 0 turns it
    off. Defaults: 1 m/s, four times the fastest shipped trial (0.23 m/s) and half the 2 m/s
    at which a velocity reading stops being plausible; 200 N s/m gives the whole 40 N limit
    0.2 m/s above it."""

    speed: float = 1.0
    damping: float = 200.0

    def __post_init__(self) -> None:
        if not (np.isfinite(self.speed) and self.speed > 0.0):
            raise ValueError(f"speed_limit.speed must be a finite speed > 0 m/s, got {self.speed}")
        if not (np.isfinite(self.damping) and self.damping >= 0.0):
            raise ValueError(
                f"speed_limit.damping must be a finite number ≥ 0 N s/m, got {self.damping}"
            )

    def force_expression(self, velocity, force, limit: ForceLimit) -> NDArray[np.object_]:
        """F_s as Drake symbolic expressions of the end-effector ``velocity`` ẋ and the
        command ``force`` before ``limit``'s clamp: zero at or below the speed, and at most
        F_max − |clamped force| long."""
        squared = sum(v * v for v in velocity)
        speed = symbolic_sqrt(squared)
        # What the clamp leaves, from the command itself (a clamp inside would be a nested
        # if_then_else, whose derivative Drake evaluates as NaN); if_then_else, not min/max,
        # which Drake differentiates through |a − b| (NaN at a tie).
        force_squared = sum(f * f for f in force)
        budget = if_then_else(
            force_squared <= limit.max_norm**2,
            limit.max_norm - symbolic_sqrt(force_squared),
            if_then_else(force_squared < np.inf, 0.0, limit.max_norm),  # not finite: zero sent
        )
        wanted = self.damping * (speed - self.speed)
        magnitude = if_then_else(wanted < budget, wanted, budget)
        return np.array(
            [if_then_else(squared > self.speed**2, -magnitude * v / speed, 0.0) for v in velocity]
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


FORCE_RATE = 2e4  # N/s: 20 N per 1 ms sample, beyond any human hand's force change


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
      limit to the velocity field);
    - ``speed_limit``: the damping the station adds above a speed (:class:`SpeedLimit`), below
      ``max_speed`` so that it acts while the velocity reading is still plausible;
    - ``position_consistency`` (m) and ``velocity_consistency`` (m/s): how far the end
      effector's position and velocity readings may be from the plant's own joint readings
      (p(q), J q̇) and still be taken as readings of this robot.

    The position reading is plausible anywhere the robot can be (its reach, from the plant,
    plus ``margin``): leaving the workspace is a state of the robot, not a sensor fault.
    """

    workspace: WorkspaceBox = WorkspaceBox()
    margin: float = 0.02
    max_speed: float = 2.0
    force_sensor_range: float = 200.0
    hold_time: float = 0.05
    field_force_bound: float = 30.0
    speed_limit: SpeedLimit = SpeedLimit()
    position_consistency: float = 0.005
    velocity_consistency: float = 0.1

    def __post_init__(self) -> None:
        for name in ("margin", "hold_time"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0.0):
                raise ValueError(f"safety.{name} must be a finite number ≥ 0, got {value}")
        for name in (
            "max_speed",
            "force_sensor_range",
            "field_force_bound",
            "position_consistency",
            "velocity_consistency",
        ):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0.0):
                raise ValueError(f"safety.{name} must be a finite number > 0, got {value}")
        if not self.speed_limit.speed < self.max_speed:
            raise ValueError(
                f"safety.speed_limit.speed ({self.speed_limit.speed} m/s) must be below "
                f"safety.max_speed ({self.max_speed} m/s), where a velocity reading stops "
                "being plausible"
            )

    @property
    def checked_lower(self) -> tuple[float, ...]:
        return tuple(v - self.margin for v in self.workspace.lower)

    @property
    def checked_upper(self) -> tuple[float, ...]:
        return tuple(v + self.margin for v in self.workspace.upper)
