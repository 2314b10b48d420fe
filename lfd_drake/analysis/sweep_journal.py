"""The finished tasks of a ``lfd-drake sweep``, kept as they finish, so that a sweep stopped
before its end (killed, interrupted, the machine gone) loses only the tasks that were running.

The journal is a file beside the ``--out`` folder, ``.<name>.sweep-journal.jsonl``: a header
line naming the sweep (:func:`sweep_identity`: the experiment file's contents, the grid, the
seeds, the sweep's seed and this package's code), then one JSON line per task that finished
without an error, each flushed to disk when it arrives. The same sweep run again into the same
``--out`` takes those rows as they are and runs only the rest; any other sweep (another file,
grid or seed count, other code) starts a new journal. A task that failed is run again. The
journal is held locked while a sweep runs (a second sweep into the same folder is refused) and
removed once the results folder is written.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import lfd_drake
from lfd_drake.io.output_folder import OutputFolderError, hold_lock


def code_digest() -> str:
    """SHA-256 of this package's Python source (its files, in order of their paths)."""
    root = Path(lfd_drake.__file__).resolve().parent
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def sweep_identity(data: dict, grid: dict, seeds: int, sweep_seed: int) -> str:
    """What makes two sweeps the same: their tasks and the code that runs them."""
    described = json.dumps(
        {"data": data, "grid": grid, "seeds": seeds, "sweep_seed": sweep_seed},
        sort_keys=True,
        default=repr,
    )
    return hashlib.sha256((described + code_digest()).encode()).hexdigest()


def journal_path(out_dir: Path) -> Path:
    out_dir = Path(out_dir)
    return out_dir.parent / f".{out_dir.name}.sweep-journal.jsonl"


class SweepJournal:
    """Open with ``with``: :attr:`finished` holds the rows an earlier run of the same sweep
    kept (by task index); :meth:`record` keeps a row; :meth:`remove` ends the journal."""

    def __init__(self, out_dir: Path, identity: str) -> None:
        self.out_dir, self.identity = Path(out_dir), identity
        self.path = journal_path(out_dir)
        self.finished: dict[int, dict] = {}
        self.discarded = 0  # rows of another sweep found in the file and not used
        self._file = None

    def __enter__(self) -> SweepJournal:
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)  # --out's folder may be new
        except OSError as error:
            raise OutputFolderError(
                f"--out {self.out_dir}: cannot create {self.path.parent} ({error.strerror})"
            ) from None
        self._file = open(self.path, "a+", encoding="utf-8")  # noqa: SIM115 (held while open)
        try:
            hold_lock(
                self._file,
                f"--out {self.out_dir}: another sweep into this folder is running (its journal "
                f"{self.path} is locked); nothing was written or deleted",
            )
        except BaseException:
            self._file.close()  # not ours: another sweep holds it
            raise
        self._file.seek(0)
        lines = self._file.read().splitlines()
        if lines and _parsed(lines[0]) == {"identity": self.identity}:
            for line in lines[1:]:
                row = _parsed(line)  # a line cut short by a kill is not a row
                if isinstance(row, dict) and isinstance(row.get("task"), int):
                    self.finished[row["task"]] = row
        else:
            self.discarded = max(len(lines) - 1, 0)
            self._file.seek(0)
            self._file.truncate()
            self._write(json.dumps({"identity": self.identity}))
        return self

    def __exit__(self, *exc) -> None:
        self._file.close()  # releases the lock

    def record(self, row: dict) -> None:
        """Keep ``row``, a finished task's, on disk now (a failed task's is not kept)."""
        if row.get("error"):
            return
        try:
            line = json.dumps(row)
        except (TypeError, ValueError):
            return  # not representable: the task is run again if the sweep is resumed
        self._write(line)
        self.finished[row["task"]] = row

    def remove(self) -> None:
        self.path.unlink(missing_ok=True)

    def _write(self, line: str) -> None:
        self._file.write(line + "\n")
        self._file.flush()
        os.fsync(self._file.fileno())


def _parsed(line: str):
    try:
        return json.loads(line)
    except ValueError:
        return None
