"""The finished tasks of a ``lfd-drake sweep``, kept as they finish, so that a sweep stopped
before its end (killed, interrupted, the machine gone) loses only the tasks that were running.

The journal is a file beside the ``--out`` folder, ``.<name>.sweep-journal.jsonl``: a header
line naming the sweep (:func:`sweep_identity`: the experiment file's contents, the tasks in
order with their parameters and seeds, and the code that runs them: this package's source,
the experiment's own package's, and the versions of the libraries the results depend on),
then one JSON line per task that finished without an error, each flushed to disk when it
arrives. The same sweep run again into the same ``--out`` takes those rows as they are and
runs only the rest; a task that failed is run again. A journal of another sweep that holds
finished tasks is never overwritten: the sweep is refused, naming the file to remove (or the
sweep to run again). The journal is held locked while a sweep runs (a second sweep into the
same folder is refused) and removed once the results folder is written. With ``--scheduler``
the identity names the code of the process that starts the sweep; that cluster's workers must
run the same.
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
import os
from importlib import metadata
from pathlib import Path

from lfd_drake.io.output_folder import OutputFolderError, hold_lock

LIBRARIES = ("drake", "numpy", "scipy", "scikit-learn", "cvxpy", "numba")


def code_digest(packages=("lfd_drake",)) -> str:
    """SHA-256 of the Python source of ``packages`` (their files, in order of their paths)
    and of the versions of :data:`LIBRARIES`."""
    digest = hashlib.sha256()
    for package in dict.fromkeys(packages):
        spec = importlib.util.find_spec(package.split(".")[0])
        if spec is None or spec.origin is None:
            digest.update(f"{package}: not found".encode())
            continue
        root = Path(spec.origin).resolve().parent
        for path in sorted(root.rglob("*.py")):
            digest.update(path.relative_to(root).as_posix().encode())
            digest.update(path.read_bytes())
    for library in LIBRARIES:
        try:
            digest.update(f"{library} {metadata.version(library)}".encode())
        except metadata.PackageNotFoundError:
            digest.update(f"{library} absent".encode())
    return digest.hexdigest()


def sweep_identity(data: dict, tasks, packages=("lfd_drake",)) -> str:
    """What makes two sweeps the same: the file, their tasks (in order: index, parameters in
    the grid's order, seed) and the code that runs them."""
    described = json.dumps(
        {"data": data, "tasks": [[t.index, list(t.parameters.items()), t.seed] for t in tasks]},
        default=repr,
    )
    return hashlib.sha256((described + code_digest(packages)).encode()).hexdigest()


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
        self._file = None

    def __enter__(self) -> SweepJournal:
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)  # --out's folder may be new
        except OSError as error:
            raise OutputFolderError(
                f"--out {self.out_dir}: cannot create {self.path.parent} ({error.strerror})"
            ) from None
        self._file = self._locked()
        try:
            self._read()
        except BaseException:
            self._file.close()
            raise
        return self

    def __exit__(self, *exc) -> None:
        self._file.close()  # releases the lock

    def _locked(self):
        """The journal's file, open and locked; the file at the path when the lock is taken
        (one that a sweep ending meanwhile removed is opened anew)."""
        while True:
            try:
                file = open(self.path, "a+", encoding="utf-8", errors="replace")  # noqa: SIM115
            except OSError as error:
                raise OutputFolderError(
                    f"--out {self.out_dir}: cannot open its journal {self.path} ({error.strerror})"
                ) from None
            try:
                hold_lock(
                    file,
                    f"--out {self.out_dir}: another sweep into this folder is running (its "
                    f"journal {self.path} is locked); nothing was written or deleted",
                )
                if _same_file(file, self.path):
                    return file
            except BaseException:
                file.close()
                raise
            file.close()

    def _read(self) -> None:
        self._file.seek(0)
        text = self._file.read()
        complete, _, cut = text.rpartition("\n")
        if cut:  # a last line cut short by a kill: not a row, and the next one starts clean
            self._file.truncate(len(complete.encode("utf-8")) + 1 if complete else 0)
        lines = complete.splitlines() if complete else []
        if lines and _parsed(lines[0]) == {"identity": self.identity}:
            for line in lines[1:]:
                row = _parsed(line)
                if isinstance(row, dict) and isinstance(row.get("task"), int):
                    self.finished[row["task"]] = row
            return
        if len(lines) > 1:
            raise OutputFolderError(
                f"--out {self.out_dir}: {self.path} holds {len(lines) - 1} finished tasks of "
                "another sweep (another experiment file, grid, --seeds, --seed or code); run "
                "that sweep again to finish it, or remove the journal to start this one; "
                "nothing was written or deleted"
            )
        self._file.seek(0)
        self._file.truncate()
        self._write(json.dumps({"identity": self.identity}))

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


def _same_file(file, path: Path) -> bool:
    """Whether the open ``file`` is still the one at ``path``."""
    try:
        here, there = os.fstat(file.fileno()), os.stat(path)
    except FileNotFoundError:
        return False
    return (here.st_dev, here.st_ino) == (there.st_dev, there.st_ino)


def _parsed(line: str):
    try:
        return json.loads(line)
    except ValueError:
        return None
