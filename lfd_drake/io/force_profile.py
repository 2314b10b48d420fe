"""A recorded patient-force profile: a CSV file with columns ``t, f1 … fn`` (s, N)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

MAX_ROWS = 10_000_000


def load_force_profile(
    path: str | Path, dimension: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(times (N,), forces (N, ``dimension``)) from ``path``; held between samples when used.

    The header must be ``t, f1 … fn``; times must be finite, ≥ 0 and strictly increasing,
    forces finite. Raises ValueError naming the file, row or column that is wrong."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: no such file")
    expected = ["t", *(f"f{i + 1}" for i in range(dimension))]
    with path.open(newline="") as stream:
        rows = list(csv.reader(stream))
        if len(rows) > MAX_ROWS:
            raise ValueError(f"{path}: more than {MAX_ROWS} rows")
    if not rows:
        raise ValueError(f"{path}: empty file; expected a header {', '.join(expected)}")
    header = [name.strip() for name in rows[0]]
    if header != expected:
        raise ValueError(
            f"{path}: header is {', '.join(header)}; expected {', '.join(expected)} (s, N)"
        )
    if len(rows) < 2:
        raise ValueError(f"{path}: no samples after the header")
    values = np.empty((len(rows) - 1, len(expected)))
    for i, row in enumerate(rows[1:], start=2):
        if len(row) != len(expected):
            raise ValueError(f"{path}: row {i} has {len(row)} values, expected {len(expected)}")
        try:
            values[i - 2] = [float(v) for v in row]
        except ValueError:
            raise ValueError(f"{path}: row {i} holds a value that is not a number") from None
    if not np.all(np.isfinite(values)):
        row = int(np.flatnonzero(~np.isfinite(values).all(axis=1))[0]) + 2
        raise ValueError(f"{path}: row {row} is not finite (NaN or infinity)")
    times, forces = values[:, 0], values[:, 1:]
    if times[0] < 0.0 or np.any(np.diff(times) <= 0.0):
        raise ValueError(f"{path}: column t must start at ≥ 0 s and increase strictly")
    return times, forces
