"""A results folder written whole or not at all, by one run at a time, that never deletes
what this program did not write.

:func:`output_folder` hands a run a fresh temporary folder beside the destination and, when
the run returns, moves it into place (the previous results are moved aside first and removed
after). A run that fails, is interrupted or is killed never leaves a half-written folder
where the results belong: the previous results stay as they were. A lock file beside the
folder (``.<name>.lock``, held with ``flock`` for the run's lifetime and released by the
system even when the process is killed) refuses a second run into the same folder.

Every folder this program writes holds a manifest (``.lfd-drake.json``: the command and
experiment that wrote it, and every file written into it since, by ``check`` and ``report``
too). An existing ``--out`` is replaced only when it is empty, or when its manifest says it is
a result of the same command and experiment and it holds no file the manifest does not list;
anything else (a project folder, a folder of several runs, results from another experiment, a
result the user added notes to) is refused before any work starts, and nothing is deleted.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import json
import os
import shutil
import tempfile
from pathlib import Path

MANIFEST = ".lfd-drake.json"


class OutputFolderError(ValueError):
    """A results folder that cannot be written; the message says why."""


def read_manifest(folder: Path) -> dict | None:
    """The manifest of a folder this program wrote, or None (absent or not one of ours)."""
    try:
        data = json.loads((Path(folder) / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    ok = isinstance(data, dict) and isinstance(data.get("files"), list)
    return data if ok and all(isinstance(name, str) for name in data["files"]) else None


def _contents(folder: Path) -> list[str]:
    """Every file and folder inside ``folder``, as paths relative to it (folders end in /)."""
    names = []
    for path in sorted(folder.rglob("*")):
        relative = path.relative_to(folder).as_posix()
        if relative != MANIFEST:
            names.append(relative + "/" if path.is_dir() and not path.is_symlink() else relative)
    return names


def _foreign(folder: Path, manifest: dict) -> list[str]:
    """What ``folder`` holds that its manifest does not list (folders of listed files are ours)."""
    listed = set(manifest["files"])
    parents = {name.rsplit("/", 1)[0] + "/" for name in listed if "/" in name}
    return [name for name in _contents(folder) if name not in listed and name not in parents]


def _refusal(out: Path, reason: str) -> OutputFolderError:
    return OutputFolderError(
        f"--out {out}: {reason}; nothing was written or deleted (give a new folder name, "
        "or move those files away yourself)"
    )


def _listing(names: list[str]) -> str:
    shown = ", ".join(names[:3])
    return shown + (f" and {len(names) - 3} more" if len(names) > 3 else "")


def check_output_folder(out: Path, command: str = "run", experiment: str | None = None) -> Path:
    """``out`` must be new, empty, or a previous result of the same ``command`` and
    ``experiment`` holding only files this program wrote, in a folder this user can write in."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise OutputFolderError(f"--out {out}: is a file, not a folder; give a folder name")
    here = Path.cwd().resolve()
    if out.exists() and (out.resolve() == here or out.resolve() in here.parents):
        raise _refusal(
            out, "is the current folder (or holds it); results go into a folder of their own"
        )
    if out.is_dir() and any(out.iterdir()):
        manifest = read_manifest(out)
        if manifest is None:
            raise _refusal(
                out, f"holds files this program did not write ({_listing(_contents(out))})"
            )
        wrote = (manifest.get("command"), manifest.get("experiment"))
        if wrote != (command, experiment):
            raise _refusal(
                out,
                f"holds the results of `{wrote[0]}` of {wrote[1]}, not of `{command}` of "
                f"{experiment}",
            )
        foreign = _foreign(out, manifest)
        if foreign:
            raise _refusal(out, f"holds files this program did not write ({_listing(foreign)})")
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


def _write_manifest(folder: Path, manifest: dict) -> None:
    from lfd_drake.io.atomic import write_json

    write_json(folder / MANIFEST, manifest)


def hold_lock(file, refusal: str) -> None:
    """Take ``file``'s ``flock`` (released when it is closed, or the process dies), or raise
    :class:`OutputFolderError` with ``refusal`` when another process holds it."""
    try:
        fcntl.flock(file, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as error:
        if error.errno in (errno.EAGAIN, errno.EACCES):
            raise OutputFolderError(refusal) from None
        raise


@contextlib.contextmanager
def output_folder(out: Path, command: str = "run", experiment: str | None = None):
    """Yield a temporary folder to write the results in; on success it becomes ``out``."""
    out = check_output_folder(out, command, experiment).absolute()
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise OutputFolderError(
            f"--out {out}: cannot create {out.parent} ({error.strerror})"
        ) from None
    lock = open(_lock_path(out), "a")  # noqa: SIM115 — held for the whole run
    try:
        hold_lock(
            lock,
            f"--out {out}: another run is writing into this folder (it holds "
            f"{_lock_path(out).name}); wait for it or choose another folder",
        )
        _recover(out)
        check_output_folder(out, command, experiment)  # again: under the lock, after recovery
        temporary = Path(
            tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".partial", dir=out.parent)
        )
        try:
            yield temporary
            files = [name for name in _contents(temporary) if not name.endswith("/")]
            manifest = {"command": command, "experiment": experiment, "files": files}
            _write_manifest(temporary, manifest)
            os.chmod(temporary, 0o777 & ~_umask())
            _swap_in(temporary, out)
        finally:
            shutil.rmtree(temporary, ignore_errors=True)
    finally:
        lock.close()


def check_result_folder(folder: Path, names: list[str]) -> dict:
    """``names`` can be added to ``folder``: a result this program wrote (returns its
    manifest) or a new or empty folder, and none of ``names`` a file this program did not
    write. Called before long work, and again when writing."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise OutputFolderError(f"--out {folder}: is a file, not a folder; give a folder name")
    manifest = read_manifest(folder) if folder.is_dir() else None
    if manifest is None:
        if folder.is_dir() and any(folder.iterdir()):
            raise _refusal(
                folder, "is not a results folder of this program (give a run's --out folder)"
            )
        return {"command": None, "experiment": None, "files": []}
    clobbered = [
        name for name in names if (folder / name).exists() and name not in manifest["files"]
    ]
    if clobbered:
        raise _refusal(folder, f"holds files this program did not write ({_listing(clobbered)})")
    return manifest


def write_into_result(folder: Path, files: dict[str, bytes]) -> None:
    """Add ``files`` (name → content) to a folder :func:`check_result_folder` accepts; its
    manifest then lists them."""
    from lfd_drake.io.atomic import write_bytes_atomically

    folder = Path(folder)
    manifest = check_result_folder(folder, list(files))
    folder.mkdir(parents=True, exist_ok=True)
    for name, data in files.items():
        write_bytes_atomically(folder / name, data)
    manifest["files"] = list(dict.fromkeys([*manifest["files"], *files]))
    _write_manifest(folder, manifest)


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
