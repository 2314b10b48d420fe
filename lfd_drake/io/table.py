"""Tables of named columns in CSV files, read with the habits of spreadsheets and lab
software: the reader both the demonstration logs and the recorded force profiles use.

A CSV file has one header line naming the columns (``,``, ``;`` or tab separated; a UTF-8
byte-order mark, blank lines and ``#`` comment lines are fine; empty columns at the end of
every line are ignored). Names are case-insensitive, with aliases (``time`` for ``t``, ``x``,
``y``, ``z`` for ``x1 … x3``, ``fx`` for ``f1`` …). Units are declared in the header
(``x1 [mm]``, ``t (ms)``), in a units row under it, or by the caller; :func:`to_si` converts
the values (:mod:`lfd_drake.io.units`). In a ``;``-separated file a decimal comma (``0,25``)
is read as a decimal point. Every problem is an ``error`` (the caller's ValueError class)
naming the file, the line or column, and how to fix it.
"""

from __future__ import annotations

import csv
import io
import re
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from lfd_drake.io.units import unit_factor

MAX_BYTES = 1 << 30  # 1 GiB: far above any log a session records (10 million rows ≈ 300 MB)
_HEADER = re.compile(r"^(?P<name>[^\[\(]*?)\s*(?:[\[\(](?P<unit>[^\]\)]*)[\]\)])?$")
ALIASES = {"time": "t", "x": "x1", "y": "x2", "z": "x3"} | {
    f"{prefix}{axis}": f"{prefix}{k}"
    for prefix in ("v", "f")
    for k, axis in enumerate("xyz", start=1)
}
_DECIMAL_COMMA = re.compile(r"^[+-]?\d*,\d+(?:[eE][+-]?\d+)?$")


def to_si(
    path: Path, columns: dict[str, NDArray], declared: dict, given: dict, error=ValueError
) -> dict:
    """Convert every column to SI in place: its declared unit, else the caller's; return
    the units the columns were in (those given)."""
    if declared.get("trial"):
        raise error(f"{path}: column 'trial' takes no unit, got {declared['trial']!r}; remove it")
    used = {}
    for name in columns:
        if name == "trial":
            continue
        unit = declared.get(name) or given.get(name[0])
        if unit:
            try:
                factor = unit_factor(name, unit, str(path))
            except ValueError as unknown:
                raise error(str(unknown)) from None
            columns[name] = columns[name] * factor
            used[name] = unit
    return used


def read_csv(
    path: Path, check_header, error=ValueError
) -> tuple[dict[str, NDArray], dict[str, str]]:
    """The columns of a CSV file and the units it declares for them; ``check_header(path,
    names)`` refuses the columns the caller cannot use (raising ``error``)."""
    if path.stat().st_size > MAX_BYTES:
        raise error(f"{path}: larger than {MAX_BYTES >> 20} MiB; no log of one session is")
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as decoding:
        raise error(
            f"{path}: not a UTF-8 text file ({decoding.reason}); save it as UTF-8 CSV"
        ) from None
    lines = [
        (number, line)
        for number, line in enumerate(text.splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if not lines:
        raise error(
            f"{path}: the file is empty; a header line (t,x1,x2,…) and one row per sample needed"
        )
    header_line = lines[0][1]
    delimiter = max((",", ";", "\t"), key=header_line.count)
    rows = list(csv.reader(io.StringIO("\n".join(line for _, line in lines)), delimiter=delimiter))
    header, declared = _parse_header(path, rows[0], error)
    width = len(header)
    rows = [_without_trailing_empty(row, width) for row in rows]
    check_header(path, header)
    body = list(zip(lines[1:], rows[1:], strict=True))
    if body and _is_units_row(header, body[0][1]):
        for name, cell in zip(header, body[0][1], strict=False):
            unit = cell.strip().strip("[]()").strip()
            if unit and name != "trial":
                if declared.get(name, unit).lower() != unit.lower():
                    raise error(
                        f"{path}: column {name!r} is declared in {declared[name]!r} in the header "
                        f"and in {unit!r} in the units row; keep one"
                    )
                declared[name] = unit
        body = body[1:]
    if not body:
        raise error(
            f"{path}: no data rows under the header; add one row per sample "
            f"({delimiter.join(header)})"
        )
    cells: dict[str, list[str]] = {name: [] for name in header}
    for (number, _), row in body:
        if len(row) != width:
            raise error(
                f"{path}: line {number} has {len(row)} fields, the header has {width}; every "
                "row needs one value per column"
            )
        for name, cell in zip(header, row, strict=True):
            cell = cell.strip()
            if delimiter == ";" and _DECIMAL_COMMA.match(cell):
                cell = cell.replace(",", ".")
            cells[name].append(cell)
    columns: dict[str, NDArray] = {}
    for name, values in cells.items():
        if name == "trial":
            columns[name] = np.asarray(values, dtype=str)
            continue
        try:
            columns[name] = np.asarray([float(v) for v in values], dtype=float)
        except ValueError:
            row = next(i for i, v in enumerate(values) if not is_number(v))
            hint = (
                "; with decimal commas, separate the columns with ';'"
                if _DECIMAL_COMMA.match(values[row]) or "," in values[row]
                else ""
            )
            raise error(
                f"{path}: line {body[row][0][0]}, column {name!r}: "
                f"{values[row]!r} is not a number{hint}"
            ) from None
    return columns, declared


def _parse_header(path: Path, cells: list[str], error) -> tuple[list[str], dict[str, str]]:
    """Column names (aliases resolved) and the units in brackets after them."""
    while cells and not cells[-1].strip():
        cells = cells[:-1]  # empty columns at the end, as spreadsheets export them
    names, units = [], {}
    for cell in cells:
        match = _HEADER.match(cell.strip())
        name = (match.group("name") if match else cell).strip().lower()
        name = ALIASES.get(name, name)
        names.append(name)
        if match and match.group("unit") and match.group("unit").strip():
            units[name] = match.group("unit").strip()
    if not names:
        raise error(f"{path}: the header line names no columns (t, x1, x2, …)")
    return names, units


def _without_trailing_empty(row: list[str], width: int) -> list[str]:
    while len(row) > width and not row[-1].strip():
        row = row[:-1]
    return row


def _is_units_row(header: list[str], row: list[str]) -> bool:
    """A row under the header with no number in it but a unit: ``s, mm, mm, N, N``."""
    cells = [c.strip() for name, c in zip(header, row, strict=False) if name != "trial"]
    return any(cells) and not any(is_number(c.replace(",", ".")) for c in cells if c)


def is_number(text: str) -> bool:
    """Whether ``text`` reads as a float."""
    try:
        float(text)
    except ValueError:
        return False
    return True
