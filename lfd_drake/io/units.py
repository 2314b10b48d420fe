"""Units of demonstration logs: declared, converted to SI, and checked for plausibility.

A column's unit is declared in its header (``x1 [mm]``, ``t (ms)``), in a units row under the
header (``s, mm, mm, N, N``) or on the command line (``--units t=ms,x=mm``); without one the
column is taken to be in SI units (s, m, m/s, N). Values are converted to SI on reading.
Data that is implausible for a rehabilitation workspace in the units it is taken to be in —
positions over :data:`MAX_REACH`, speeds over :data:`MAX_SPEED`, trials over
:data:`MAX_DURATION`, forces over :data:`MAX_FORCE` — is refused with the column and the unit
it is likely in.
"""

from __future__ import annotations

import numpy as np

MAX_REACH = 2.0  # m: the largest coordinate span of a rehabilitation workspace
MAX_SPEED = 5.0  # m/s
MAX_DURATION = 600.0  # s: ten minutes for one trial
MAX_FORCE = 1000.0  # N

# quantity (the column's first letter) → unit → factor to SI
UNITS: dict[str, dict[str, float]] = {
    "t": {"s": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6, "min": 60.0},
    "x": {"m": 1.0, "cm": 1e-2, "mm": 1e-3},
    "v": {"m/s": 1.0, "cm/s": 1e-2, "mm/s": 1e-3},
    "f": {"n": 1.0, "mn": 1e-3, "kn": 1e3},
}
QUANTITIES = {"t": "time", "x": "position", "v": "velocity", "f": "force"}
SI = {"t": "s", "x": "m", "v": "m/s", "f": "N"}


def unit_factor(column: str, unit: str, where: str) -> float:
    """The factor taking ``column``'s values in ``unit`` to SI."""
    quantity = column[0] if column != "trial" else None
    if quantity not in UNITS:
        raise ValueError(f"{where}: column {column!r} takes no unit, got {unit!r}")
    key = unit.strip().lower().replace(" ", "").replace("sec", "s")
    if key not in UNITS[quantity]:
        known = ", ".join(u if quantity != "f" else u.replace("n", "N") for u in UNITS[quantity])
        raise ValueError(
            f"{where}: unknown unit {unit!r} for column {column!r} ({QUANTITIES[quantity]}: "
            f"one of {known})"
        )
    return UNITS[quantity][key]


def parse_units_option(text: str | None) -> dict[str, str]:
    """``--units t=ms,x=mm`` as {quantity letter: unit}; a bare ``mm`` means positions."""
    if not text:
        return {}
    units = {}
    for item in text.split(","):
        item = item.strip()
        quantity, _, unit = item.rpartition("=")
        quantity = quantity.strip().lower() or "x"
        quantity = {"time": "t", "position": "x", "velocity": "v", "force": "f"}.get(
            quantity, quantity
        )[:1]
        if quantity not in UNITS or not unit:
            raise ValueError(
                f"--units {text}: give QUANTITY=UNIT items, QUANTITY one of t, x, v, f "
                "(for example --units t=ms,x=mm)"
            )
        unit_factor(quantity + "1" if quantity != "t" else "t", unit, f"--units {text}")
        units[quantity] = unit.strip()
    return units


def _likely(column: str, span: float, limit: float) -> str:
    """The unit the values are probably in, from how far over the limit they are."""
    quantity = column[0]
    ratio = span / limit
    if quantity == "t":
        return "ms"
    if quantity == "x":
        return "mm" if ratio > 5 else "cm"
    if quantity == "v":
        return "mm/s" if ratio > 5 else "cm/s"
    return "mN"


def check_plausible(name: str, columns: dict[str, np.ndarray]) -> None:
    """Refuse SI values that no rehabilitation robot records, naming the column and the
    unit they are likely in (``name``: the trial, for the message)."""
    checks = []
    for column, values in columns.items():
        if column == "t":
            checks.append((column, float(np.ptp(values)), MAX_DURATION, "s", "long"))
        elif column[0] == "x":
            checks.append((column, float(np.ptp(values)), MAX_REACH, "m", "wide"))
        elif column[0] == "v":
            checks.append((column, float(np.max(np.abs(values))), MAX_SPEED, "m/s", "fast"))
        elif column[0] == "f":
            checks.append((column, float(np.max(np.abs(values))), MAX_FORCE, "N", "strong"))
    for column, value, limit, unit, word in checks:
        if value > limit:
            likely = _likely(column, value, limit)
            header = "t" if column == "t" else column
            raise ValueError(
                f"{name}: column {column!r} {'spans' if word in ('long', 'wide') else 'reaches'} "
                f"{value:.4g} {unit}, too {word} for a rehabilitation task (at most {limit:g} "
                f"{unit}); if it is in {likely}, declare it in the header ({header} [{likely}]) "
                f"or with --units {column[0]}={likely}"
            )


def check_speed(name: str, times: np.ndarray, positions: np.ndarray) -> None:
    """The speed from positions and times (when the log has no velocity columns)."""
    speed = np.linalg.norm(np.diff(positions, axis=0), axis=1) / np.diff(times)
    if speed.size and float(speed.max()) > MAX_SPEED:
        raise ValueError(
            f"{name}: the positions move at up to {float(speed.max()):.4g} m/s between samples, "
            f"faster than {MAX_SPEED:g} m/s; are the positions in mm (x1 [mm], --units x=mm) or "
            "the times in s while the file is in ms (t [ms], --units t=ms)?"
        )
