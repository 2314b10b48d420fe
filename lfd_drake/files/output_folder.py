"""A results folder written whole or not at all, by one run at a time.

:func:`output_folder` hands a run a fresh temporary folder beside the destination and, when
the run returns, moves it into place (the previous results are moved aside first and removed
after). A run that fails, is interrupted or is killed never leaves a half-written folder
where the results belong: the previous results stay as they were. A lock file beside the
folder (``.<name>.lock``, held with ``flock`` for the run's lifetime and released by the
system even when the process is killed) refuses a second run into the same folder.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import os
import shutil
import tempfile
from pathlib import Path


class OutputFolderError(ValueError):
    """A results folder that cannot be written; the message says why."""


def check_output_folder(out: Path) -> Path:
    """``out`` must be a folder or not exist yet, in a folder this user can write in."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise OutputFolderError(f"--out {out}: is a file, not a folder; give a folder name")
    parent = out.absolute().parent
    existing = parent
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise OutputFolderError(f"--out {out}: {existing} is a file, not a folder")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise OutputFolderError(f"--out {out}: no permission to write in {existing}")
    return out


def _lock_path(out: Path) -> Path:
    return out.parent / f".{out.name}.lock"


@contextlib.contextmanager
def output_folder(out: Path):
    """Yield a temporary folder to write the results in; on success it becomes ``out``."""
    out = check_output_folder(out).absolute()
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise OutputFolderError(
            f"--out {out}: cannot create {out.parent} ({error.strerror})"
        ) from None
    lock = open(_lock_path(out), "a")  # noqa: SIM115 — held for the whole run
    try:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as error:
            if error.errno in (errno.EAGAIN, errno.EACCES):
                raise OutputFolderError(
                    f"--out {out}: another run is writing into this folder (it holds "
                    f"{_lock_path(out).name}); wait for it or choose another folder"
                ) from None
            raise
        _recover(out)
        temporary = Path(
            tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".partial", dir=out.parent)
        )
        try:
            yield temporary
            os.chmod(temporary, 0o777 & ~_umask())
            _swap_in(temporary, out)
        finally:
            shutil.rmtree(temporary, ignore_errors=True)
    finally:
        lock.close()


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _recover(out: Path) -> None:
    """Tidy what a killed run left: its partial folder, and the previous results it had
    moved aside in the instant before moving the new ones in (put back if ``out`` is gone)."""
    for stale in out.parent.glob(f".{out.name}.*.partial"):
        shutil.rmtree(stale, ignore_errors=True)
    for aside in out.parent.glob(f".{out.name}.*.previous"):
        if not out.exists() and (aside / "previous").is_dir():
            os.replace(aside / "previous", out)
        shutil.rmtree(aside, ignore_errors=True)


def _swap_in(temporary: Path, out: Path) -> None:
    """``temporary`` becomes ``out``; the previous ``out`` is removed only after."""
    old = None
    if out.exists():
        old = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".previous", dir=out.parent))
        os.replace(out, old / "previous")
    os.replace(temporary, out)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
