"""Demonstration logs from a user's own robot: CSV and NPZ files with named columns.

Columns (names are case-insensitive; SI units unless declared):

- ``t`` (or ``time``) — time (s), strictly increasing within a trial;
- ``x1 … xn`` (or ``x``, ``y``, ``z``) — end-effector position (m), n ≥ 2;
- ``v1 … vn`` (or ``vx``, ``vy``, ``vz``) — velocity (m/s), optional: derived from x and t
  when absent;
- ``f1 … fn`` (or ``fx``, ``fy``, ``fz``) — the demonstrator's force on the robot (N),
  optional (needed for potential fields, thesis §5.3);
- ``trial`` — optional label: several trials in one file, rows of a trial together.

A CSV file has one header line naming the columns (``,``, ``;`` or tab separated; a UTF-8
byte-order mark, blank lines and ``#`` comment lines are fine; empty columns at the end of
every line are ignored). Units are declared in the header (``x1 [mm]``, ``t (ms)``), in a
units row under it, or by the caller (``units``); values are converted to SI
(:mod:`lfd_drake.io.units`) and implausible ones refused. In a ``;``-separated file a
decimal comma (``0,25``) is read as a decimal point. An NPZ file holds the same columns as
1-D arrays named like them. A folder stands for every ``*.csv`` and ``*.npz`` in it. Every
problem is a :class:`DemonstrationFileError` that names the file, the row or column, and how
to fix it.
"""

from __future__ import annotations

import re
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from lfd_drake.io.table import is_number, read_csv, to_si
from lfd_drake.io.units import check_plausible, check_speed
from lfd_drake.learning.arc_length import Demonstration

MIN_SAMPLES = 3  # a velocity by central differences needs three samples
SUFFIXES = (".csv", ".npz")
_COLUMN = re.compile(r"^(t|trial|[xvf][1-9][0-9]*)$")


class DemonstrationFileError(ValueError):
    """A demonstration file that cannot be read; the message names the file and the problem."""


@dataclass(frozen=True)
class DemonstrationLog:
    """One demonstrated trial: ``times (N,)``, ``positions``/``velocities``/``forces (N, n)``
    (``forces`` is None when the file has no f columns)."""

    name: str
    times: NDArray[np.float64]
    positions: NDArray[np.float64]
    velocities: NDArray[np.float64]
    forces: NDArray[np.float64] | None
    velocities_derived: bool = False
    units: dict[str, str] = field(default_factory=dict)  # column → unit it was given in

    @property
    def dimension(self) -> int:
        return int(self.positions.shape[1])

    def demonstration(self) -> Demonstration:
        """As the position-indexed learner takes it (needs forces)."""
        if self.forces is None:
            raise DemonstrationFileError(f"{self.name}: no force columns (f1, f2, …)")
        return Demonstration.checked(self.positions, self.velocities, self.forces)


def read_demonstrations(paths, units: dict[str, str] | None = None) -> list[DemonstrationLog]:
    """Read every trial in ``paths`` (files, folders, or ``lasa:<Shape>`` for a LASA shape), in
    order; all must share one dimension. Nothing is returned unless every file reads cleanly.
    ``units`` ({"t": "ms", "x": "mm", …}) applies to columns whose file declares none.
    """
    from lfd_drake.io.lasa import PREFIX, read_lasa

    files: list = []
    for path in paths:
        if isinstance(path, str) and path.startswith(PREFIX):
            files.append(path)
            continue
        path = Path(path)
        if path.is_dir():
            found = sorted(p for p in path.iterdir() if p.suffix.lower() in SUFFIXES)
            if not found:
                raise DemonstrationFileError(f"{path}: folder holds no .csv or .npz files")
            files.extend(found)
        else:
            files.append(path)
    if not files:
        raise DemonstrationFileError("no demonstration files given")
    logs = []
    for path in files:
        if isinstance(path, str):
            logs.extend(read_lasa(path[len(PREFIX) :]))
        else:
            logs.extend(read_demonstration_file(path, units))
    dimension = logs[0].dimension
    for log in logs:
        if log.dimension != dimension:
            raise DemonstrationFileError(
                f"{log.name}: positions have {log.dimension} columns but {logs[0].name} has "
                f"{dimension}; all demonstrations must have the same dimension"
            )
    return logs


def read_demonstration_file(
    path: str | Path, units: dict[str, str] | None = None
) -> list[DemonstrationLog]:
    """The trials of one CSV or NPZ file (``units``: as for :func:`read_demonstrations`)."""
    path = Path(path)
    if path.suffix.lower() not in SUFFIXES:
        raise DemonstrationFileError(
            f"{path}: unsupported file type {path.suffix!r} (give .csv or .npz files or a folder)"
        )
    if not path.is_file():
        raise DemonstrationFileError(f"{path}: no such file")
    if path.suffix.lower() == ".csv":
        columns, declared = read_csv(path, _check_header, DemonstrationFileError)
    else:
        columns, declared = _read_npz(path), {}
    given = to_si(path, columns, declared, units or {}, DemonstrationFileError)
    return _trials(path, columns, given)


def _read_npz(path: Path) -> dict[str, NDArray]:
    try:
        with np.load(path, allow_pickle=False) as archive:
            columns = {name.strip().lower(): archive[name] for name in archive.files}
    except (zipfile.BadZipFile, OSError, EOFError, ValueError) as error:
        raise DemonstrationFileError(
            f"{path}: not a readable NPZ file (truncated or another format: {error})"
        ) from None
    if not columns:
        raise DemonstrationFileError(f"{path}: the file is empty")
    _check_header(path, list(columns))
    for name, array in columns.items():
        if array.ndim != 1:
            raise DemonstrationFileError(
                f"{path}: array {name!r} must be 1-D (one value per sample), got shape "
                f"{array.shape}"
            )
        if name != "trial" and not np.issubdtype(array.dtype, np.number):
            raise DemonstrationFileError(f"{path}: array {name!r} is not numeric ({array.dtype})")
    lengths = {name: len(array) for name, array in columns.items()}
    if len(set(lengths.values())) > 1:
        raise DemonstrationFileError(
            f"{path}: arrays have unequal lengths {lengths}; every column needs one value per "
            "sample"
        )
    return {
        name: (array.astype(str) if name == "trial" else array.astype(float))
        for name, array in columns.items()
    }


def _check_header(path: Path, header: list[str]) -> None:
    if is_number(header[0]):
        raise DemonstrationFileError(
            f"{path}: the first line must name the columns (t, x1, x2, …), got {header[0]!r}; "
            "add a header line"
        )
    for name in header:
        if not name:
            raise DemonstrationFileError(
                f"{path}: a column has no name in the header; name it or remove it"
            )
        if not _COLUMN.match(name):
            raise DemonstrationFileError(
                f"{path}: unknown column {name!r} (expected t, x1…xn, v1…vn, f1…fn, trial, "
                "or time, x, y, z, vx…, fx…); rename it in the header"
            )
    duplicates = sorted({name for name in header if header.count(name) > 1})
    if duplicates:
        raise DemonstrationFileError(f"{path}: column(s) {duplicates} appear more than once")
    if "t" not in header:
        raise DemonstrationFileError(f"{path}: missing column 't' (time, s)")
    dimension = _group_size(path, header, "x", None)
    if dimension < 2:
        raise DemonstrationFileError(
            f"{path}: positions need at least columns x1 and x2, got "
            f"{[n for n in header if n.startswith('x')] or 'none'}"
        )
    for prefix in ("v", "f"):
        _group_size(path, header, prefix, dimension)


def _group_size(path: Path, header: list[str], prefix: str, dimension: int | None) -> int:
    """How many ``prefix1 … prefixn`` columns there are; they must be numbered 1…n."""
    numbers = sorted(int(name[1:]) for name in header if name[0] == prefix)
    if numbers != list(range(1, len(numbers) + 1)):
        missing = sorted(set(range(1, max(numbers) + 1)) - set(numbers))
        raise DemonstrationFileError(
            f"{path}: missing column(s) {[f'{prefix}{k}' for k in missing]} "
            f"(columns {prefix}1…{prefix}{max(numbers)} must all be there)"
        )
    if dimension is not None and numbers and len(numbers) != dimension:
        raise DemonstrationFileError(
            f"{path}: {len(numbers)} {prefix} column(s) for {dimension} position columns; give "
            f"{prefix}1…{prefix}{dimension} or none"
        )
    return len(numbers)


def _trials(
    path: Path, columns: dict[str, NDArray], units: dict[str, str] | None = None
) -> list[DemonstrationLog]:
    n = sum(1 for name in columns if name.startswith("x"))
    labels = columns.get("trial")
    if labels is None:
        groups = {"": np.arange(len(columns["t"]))}
    else:
        if np.any(np.char.strip(labels) == ""):
            row = int(np.flatnonzero(np.char.strip(labels) == "")[0])
            raise DemonstrationFileError(f"{path}: sample {row + 1} has an empty trial label")
        order = list(dict.fromkeys(labels.tolist()))
        groups = {label: np.flatnonzero(labels == label) for label in order}
    logs = []
    for label, rows in groups.items():
        name = f"{path}" + (f" trial {label!r}" if label else "")
        if np.any(np.diff(rows) != 1):
            raise DemonstrationFileError(f"{name}: the trial's rows must be together in the file")
        if len(rows) < MIN_SAMPLES:
            raise DemonstrationFileError(
                f"{name}: {len(rows)} sample(s); a demonstration needs at least {MIN_SAMPLES}"
            )
        values = {key: array[rows] for key, array in columns.items() if key != "trial"}
        for key, array in values.items():
            bad = np.flatnonzero(~np.isfinite(array))
            if bad.size:
                raise DemonstrationFileError(
                    f"{name}: column {key!r} has {bad.size} NaN or infinite value(s), first at "
                    f"sample {bad[0] + 1}"
                )
        times = values["t"]
        stalled = np.flatnonzero(np.diff(times) <= 0.0)
        if stalled.size:
            k = int(stalled[0])
            hint = (
                "; if the file holds several trials one after another, add a 'trial' column "
                "naming each trial's rows"
                if labels is None and times[k + 1] < times[k]
                else ""
            )
            raise DemonstrationFileError(
                f"{name}: time must increase; sample {k + 2} (t = {times[k + 1]:g} s) does not "
                f"come after sample {k + 1} (t = {times[k]:g} s){hint}"
            )
        try:
            check_plausible(name, values)
            if "v1" not in values:
                check_speed(name, times, _stack(values, "x", n))
        except ValueError as error:
            raise DemonstrationFileError(str(error)) from None
        positions = _stack(values, "x", n)
        derived = "v1" not in values
        velocities = np.gradient(positions, times, axis=0) if derived else _stack(values, "v", n)
        forces = _stack(values, "f", n) if "f1" in values else None
        logs.append(
            DemonstrationLog(name, times, positions, velocities, forces, derived, dict(units or {}))
        )
    return logs


def _stack(values: dict[str, NDArray], prefix: str, n: int) -> NDArray[np.float64]:
    return np.column_stack([values[f"{prefix}{k}"] for k in range(1, n + 1)])
