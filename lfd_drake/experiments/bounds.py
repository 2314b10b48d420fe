"""Physical bounds on every parameter of an experiment file.

A value that type-checks can still be meaningless for a rehabilitation robot (a negative
stiffness, a 0.5 s time step, a tank of 10¹² J) or make the simulation run for days
(``trial_duration: 1e9``). :func:`check_bounds` walks a loaded experiment configuration and
refuses the first value outside its range with the dotted key, the value and the range.
Every number must be finite (but for an injected fault's reading, which may be NaN or ∞ on
purpose); the ranges below are by key (shell patterns on the dotted path, list items as
``[]``), the first matching pattern applies; a number no pattern names need only be finite.
Units are SI.
"""

from __future__ import annotations

import dataclasses
import math
import re
from fnmatch import fnmatchcase

from pydrake.systems.analysis import GetIntegrationSchemes

from lfd_drake.io.config_file import drake_config_fields, is_drake_struct
from lfd_drake.io.model_checks import KERNEL_WIDTH, STIFFNESS

# Drake's names for SimulatorConfig, but CENIC, which integrates a continuous plant (this
# project's plants are discrete).
INTEGRATORS = tuple(s for s in GetIntegrationSchemes() if s != "cenic")
WORKSPACE = 2.0  # m: |coordinate| of any point of a rehabilitation workspace
MIN_TIME_STEP, MAX_TIME_STEP = 1e-4, 1e-2  # s: the discrete plant and controllers' step
MAX_DURATION = 600.0  # s: ten minutes per trial
MAX_FAULTS = 100  # injected faults per experiment file: a fault campaign, not a load test


@dataclasses.dataclass(frozen=True)
class Range:
    """``low < value < high`` (or ≤ with ``closed``); ``unit`` and ``what`` for the message."""

    low: float
    high: float
    unit: str = ""
    low_closed: bool = True
    high_closed: bool = True

    def holds(self, value: float) -> bool:
        above = value >= self.low if self.low_closed else value > self.low
        below = value <= self.high if self.high_closed else value < self.high
        return above and below

    def __str__(self) -> str:
        left = "[" if self.low_closed else "("
        right = "]" if self.high_closed else ")"
        unit = f" {self.unit}" if self.unit else ""
        return f"{left}{self.low:g}, {self.high:g}{right}{unit}"


def positive(high: float, unit: str = "") -> Range:
    return Range(0.0, high, unit, low_closed=False)


def non_negative(high: float, unit: str = "") -> Range:
    return Range(0.0, high, unit)


COORDINATE = Range(-WORKSPACE, WORKSPACE, "m")
# Drake's target_realtime_rate: 0 runs as fast as it can; a pace is a tenth to ten times real
# time (below a tenth a 20 s trial takes over three minutes of waiting; 1e-6 would never end).
REALTIME_RATE = Range(0.1, 10.0, "× real time")
FINITE = Range(-math.inf, math.inf)
ANY = None  # a value taken as it is (a fault's reading may be NaN or ∞ on purpose)
RULES: tuple[tuple[str, Range | None], ...] = (
    ("faults[].value", ANY),
    ("faults[].start", non_negative(MAX_DURATION, "s")),
    ("faults[].duration", positive(MAX_DURATION, "s")),
    ("safety.margin", non_negative(0.5, "m")),
    ("safety.max_speed", positive(10.0, "m/s")),
    ("safety.force_sensor_range", positive(1e4, "N")),
    ("safety.hold_time", non_negative(10.0, "s")),
    ("safety.field_force_bound", positive(1e3, "N")),
    ("safety.speed_limit.speed", positive(10.0, "m/s")),
    ("safety.speed_limit.damping", non_negative(1e4, "N s/m")),
    ("safety.position_consistency", positive(0.5, "m")),
    ("safety.velocity_consistency", positive(10.0, "m/s")),
    ("seed", Range(0, 2**32 - 1)),
    ("simulation.plant_config.time_step", Range(MIN_TIME_STEP, MAX_TIME_STEP, "s")),
    ("simulation.plant_config.*", ANY),  # Drake checks the contact parameters it uses
    ("simulation.simulator_config.max_step_size", Range(1e-6, 1.0, "s")),
    ("simulation.simulator_config.accuracy", positive(1.0)),
    ("simulation.simulator_config.start_time", Range(0.0, 0.0, "s")),  # trials start at 0
    ("simulation.simulator_config.target_realtime_rate", ANY),  # 0 or REALTIME_RATE (below)
    ("simulation.visualization_config.publish_period", Range(1e-3, 10.0, "s")),
    ("simulation.visualization_config.initial_proximity_alpha", Range(0.0, 1.0)),
    ("simulation.trial_duration", positive(MAX_DURATION, "s")),
    ("transparency.duration", positive(MAX_DURATION, "s")),
    ("demonstrations", Range(1, 50)),
    ("assisted_trials", Range(1, 50)),
    ("learning.sample_period", Range(1e-4, 1.0, "s")),
    ("learning.k_min", Range(1, 50)),
    ("learning.k_max", Range(1, 50)),
    ("criteria.max_k", Range(1, 50)),
    ("learning.samples", Range(2, 10_000)),
    ("learning.sigma", Range(*KERNEL_WIDTH, "m")),  # as a model file's (io/model_checks.py)
    ("learning.lim", Range(*KERNEL_WIDTH, "m")),
    ("learning.*_stiffness", Range(*STIFFNESS, "N/m")),
    ("*muscle_stiffness", non_negative(1e5, "N/m")),
    ("*stiffness_scale", positive(100.0)),
    ("*stiffness", positive(1e5, "N/m")),
    ("*damping", non_negative(1e4, "N·s/m")),
    ("*.proportional", non_negative(1e6)),
    ("*.integral", non_negative(1e6)),
    ("*.derivative", non_negative(1e5)),
    ("*max_force", positive(1e3, "N")),
    ("*_force", non_negative(1e3, "N")),
    ("*cruise_speed", positive(1.0, "m/s")),
    ("*gap_speed_ratio", positive(1.0)),
    ("*variability.timing", non_negative(0.5)),
    ("*variability.gap_width", positive(0.5, "m")),
    ("*variability.*", non_negative(0.1, "m")),
    ("*goal_radius", positive(0.5, "m")),
    ("*cursor_radius", positive(0.1, "m")),
    ("*box_half_size", positive(0.2, "m")),
    ("*wire_loop_radius", positive(0.5, "m")),
    ("*gaps.*.width", positive(0.5, "m")),
    ("*gaps.*.wall_length", positive(1.0, "m")),
    ("*wall_angle_deg", Range(-360.0, 360.0, "°")),
    ("*rest_length", non_negative(WORKSPACE, "m")),
    ("*tremor.amplitude", non_negative(100.0, "N")),
    ("*tremor.frequency", positive(50.0, "Hz")),
    ("*tremor.frequency_spread", non_negative(1.0)),
    ("*tremor.direction[]", Range(-1e3, 1e3)),
    ("*intent_gain", non_negative(1e4, "N/m")),
    ("tnvic.time_constant", positive(10.0, "s")),
    ("tank.capacity", positive(1e3, "J")),
    ("tank.initial_level", non_negative(1e3, "J")),
    ("tank.*_band", positive(1e3)),
    ("table_3_1.scales[]", positive(100.0)),
    ("criteria.*_J", non_negative(1e3, "J")),
    ("criteria.*_m", non_negative(WORKSPACE, "m")),
    ("criteria.*_N", non_negative(1e3, "N")),
    ("criteria.*", Range(0, 1e6)),
    ("teleoperation.slave_offset[]", Range(-5.0, 5.0, "m")),
    ("transparency.wall_x", Range(-5.0, 5.0, "m")),
    ("*plane_height", COORDINATE),
    ("*active_below_x1", COORDINATE),
    ("*[]", COORDINATE),  # the components of points: starts, goals, anchors, waypoints, …
    ("*", FINITE),
)


def rule(path: str) -> Range | None:
    """The range of the value at dotted ``path`` (None: taken as it is)."""
    generic = re.sub(r"\[\d+\]", "[]", path)
    return next(rule for pattern, rule in RULES if fnmatchcase(generic, pattern))


def _values(value, path: str):
    """Every (dotted path, leaf value) of a configuration."""
    if dataclasses.is_dataclass(value):
        for f in dataclasses.fields(value):
            yield from _values(getattr(value, f.name), f"{path}.{f.name}" if path else f.name)
    elif is_drake_struct(type(value)):
        for name, item in drake_config_fields(value).items():
            yield from _values(item, f"{path}.{name}")
    elif isinstance(value, tuple | list):
        for i, item in enumerate(value):
            yield from _values(item, f"{path}[{i}]")
    elif isinstance(value, dict):
        for key, item in value.items():
            yield from _values(item, f"{path}.{key}")
    else:
        yield path, value


def check_bounds(config) -> None:
    """Raise ValueError naming the first value of ``config`` outside its physical range, a
    name used twice in one list (trials), or an inconsistent pair (k_min > k_max …)."""
    for path, value in _values(config, ""):
        if path.endswith("integration_scheme") and value not in INTEGRATORS:
            raise ValueError(
                f"{path}: unknown integrator {value!r} (one of {', '.join(INTEGRATORS)})"
            )
        if isinstance(value, bool) or not isinstance(value, int | float):
            continue
        if path.endswith("target_realtime_rate") and not (
            value == 0.0 or REALTIME_RATE.holds(value)
        ):
            raise ValueError(
                f"{path}: {value:g} is neither 0 (as fast as it can) nor in {REALTIME_RATE}"
            )
        bound = rule(path)
        if bound is ANY:
            continue
        if not math.isfinite(value):
            raise ValueError(f"{path}: {value} is not a finite number")
        if not bound.holds(value):
            raise ValueError(f"{path}: {value:g} is outside the allowed range {bound}")
    _check_names(config, "")
    _check_pairs(config)
    _check_faults(config)


def _check_names(value, path: str) -> None:
    if dataclasses.is_dataclass(value):
        for f in dataclasses.fields(value):
            _check_names(getattr(value, f.name), f"{path}.{f.name}" if path else f.name)
    elif isinstance(value, tuple) and value and dataclasses.is_dataclass(value[0]):
        names = [getattr(item, "name", None) for item in value]
        for i, name in enumerate(names):
            if name is not None and name in names[:i]:
                raise ValueError(
                    f"{path}[{i}].name: {name!r} is used twice (item {names.index(name)} "
                    "has it too); every name must be unique, results are kept by name"
                )
        for i, item in enumerate(value):
            _check_names(item, f"{path}[{i}]")


def _check_faults(config) -> None:
    """An injected fault must start inside the trial (one after its end never fires), and a
    file may inject at most :data:`MAX_FAULTS`."""
    faults = getattr(config, "faults", ())
    if len(faults) > MAX_FAULTS:
        raise ValueError(f"faults: {len(faults)} faults; a file may inject at most {MAX_FAULTS}")
    simulation = getattr(config, "simulation", None)
    end = getattr(simulation, "trial_duration", None)
    for i, fault in enumerate(faults):
        if end is not None and fault.start >= end:
            raise ValueError(
                f"faults[{i}].start: {fault.start:g} s is not inside the trial "
                f"(simulation.trial_duration: {end:g} s); it would never fire"
            )


def _check_pairs(config) -> None:
    learning = getattr(config, "learning", None)
    pairs = (("k_min", "k_max"), ("min_stiffness", "max_stiffness"))
    for low, high in pairs:
        if hasattr(learning, low) and getattr(learning, low) > getattr(learning, high):
            raise ValueError(
                f"learning.{low}: {getattr(learning, low):g} is above learning.{high} "
                f"({getattr(learning, high):g})"
            )
    for where in ("patient.tremor", "child.tremor"):
        tremor = config
        for part in where.split("."):
            tremor = getattr(tremor, part, None)
        direction = getattr(tremor, "direction", None)
        if direction is not None and math.hypot(*direction) == 0.0:
            raise ValueError(f"{where}.direction: must not be the zero vector (it is normalised)")
    for where in ("patient", "child"):
        springs = getattr(getattr(config, where, None), "springs", None)
        if springs is not None and not springs:
            raise ValueError(f"{where}.springs: give at least one spring (anchor, stiffness)")
    waypoints = _find(config, "path_waypoints")
    if waypoints is not None and len(waypoints) < 2:
        raise ValueError("path_waypoints: give at least two points (start and goal)")


def _find(config, name: str):
    if hasattr(config, name):
        return getattr(config, name)
    game = getattr(config, "game", None)
    return getattr(game, name, None)
