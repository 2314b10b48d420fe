"""A recorded patient-force profile: a CSV file with columns ``t, f1 … fn`` (or ``time, fx,
fy``), read as ``lfd-drake learn`` reads a log (:mod:`lfd_drake.io.table`: separators, a
byte-order mark, comments, units in the header, in a units row or by ``--units``), converted
to SI and checked: at least two samples, times finite, from 0 s and strictly increasing,
forces finite and within :data:`~lfd_drake.io.units.MAX_FORCE`, and with a trial's
``duration`` the profile must cover it (each sample is held until the next)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from lfd_drake.io.table import read_csv, to_si
from lfd_drake.io.units import check_plausible

MAX_ROWS = 10_000_000


def _checked_header(dimension: int):
    expected = ["t", *(f"f{i + 1}" for i in range(dimension))]

    def check(path: Path, header: list[str]) -> None:
        if sorted(header) != sorted(expected) or len(header) != len(set(header)):
            raise ValueError(
                f"{path}: columns are {', '.join(header)}; a force profile has the columns "
                f"{', '.join(expected)} (or time, fx, fy), in s and N unless declared"
            )

    return check, expected


def load_force_profile(
    path: str | Path,
    dimension: int,
    units: dict[str, str] | None = None,
    duration: float | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(times (N,), forces (N, ``dimension``)) in s and N from ``path``; ``units`` as
    ``--units`` gives them ({quantity letter: unit}); ``duration`` (s), the trial the profile
    drives, which it must cover. Raises ValueError naming the file, row or column that is
    wrong and how to fix it."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: no such file")
    if path.suffix.lower() != ".csv":
        raise ValueError(f"{path}: a force profile is a .csv file, got {path.suffix or 'none'!r}")
    check, expected = _checked_header(dimension)
    columns, declared = read_csv(path, check)
    rows = len(columns["t"])
    if rows > MAX_ROWS:
        raise ValueError(f"{path}: more than {MAX_ROWS} rows")
    if rows < 2:
        raise ValueError(
            f"{path}: {rows} sample; a profile needs at least two (its force over time)"
        )
    to_si(path, columns, declared, units or {})
    for name in expected:
        bad = np.flatnonzero(~np.isfinite(columns[name]))
        if bad.size:
            raise ValueError(
                f"{path}: column {name!r} is not finite (NaN or infinity) at sample {bad[0] + 1}"
            )
    times = columns["t"]
    stalled = np.flatnonzero(np.diff(times) <= 0.0)
    if stalled.size:
        k = int(stalled[0])
        raise ValueError(
            f"{path}: column t must increase strictly; sample {k + 2} (t = {times[k + 1]:g} s) "
            f"does not come after sample {k + 1} (t = {times[k]:g} s)"
        )
    check_plausible(str(path), columns)
    if times[0] != 0.0:
        raise ValueError(
            f"{path}: the profile starts at t = {times[0]:g} s; the trial's patient force is "
            "needed from 0 s: add a first row at t = 0 (or shift the times)"
        )
    if duration is not None and times[-1] < duration:
        raise ValueError(
            f"{path}: the profile ends at t = {times[-1]:g} s and the trial lasts {duration:g} s "
            "(simulation.trial_duration): record or extend it to cover the trial"
        )
    return times, np.column_stack([columns[name] for name in expected[1:]])
