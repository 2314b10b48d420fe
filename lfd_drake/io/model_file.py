"""Saving and loading learned models: one NPZ file per model, with a format version.

Every file holds ``format`` (``"lfd_drake model"``), ``format_version`` (an integer),
``kind`` (``"gmr"``, or ``"field"`` for what the command line calls a ``potential`` model),
``parameters`` (JSON: what it was learned with and from, and its task) and the model's
arrays. Files are written to a temporary file and renamed, so a crash never leaves half a
model; loading never unpickles, checks the sizes before decompressing and every array
before use (:mod:`lfd_drake.io.model_checks`). Every problem is a
:class:`ModelFileError` naming the file.
"""

from __future__ import annotations

import io
import json
import tempfile
import zipfile
from pathlib import Path

import numpy as np

from lfd_drake.io.atomic import write_bytes_atomically
from lfd_drake.io.model_checks import (
    check_archive,
    check_field_arrays,
    check_gmr_arrays,
    format_version,
)
from lfd_drake.learning import Gmm
from lfd_drake.learning.arc_length import Demonstration
from lfd_drake.learning.learned_models import (
    KIND_NAMES,
    FieldModel,
    GmrModel,
    TimedDemonstration,
    kind_name,
)
from lfd_drake.learning.potential_field import PotentialField
from lfd_drake.learning.velocity_field import VelocityField

FORMAT = "lfd_drake model"
FORMAT_VERSION = 1
KINDS = {"gmr": GmrModel, "field": FieldModel}


class ModelFileError(ValueError):
    """A model file that cannot be used; the message names the file and the problem."""


def check_model_path(path: str | Path) -> Path:
    """Where a model can be saved: a ``.npz`` name in an existing folder."""
    path = Path(path)
    if path.is_dir():
        raise ModelFileError(f"{path}: is a folder; give a file name ending in .npz")
    if path.suffix != ".npz":
        raise ModelFileError(f"{path}: a model file must end in .npz")
    if not path.parent.is_dir():
        raise ModelFileError(f"{path}: folder {path.parent} does not exist")
    try:  # before a long learning run: can a file be written there at all?
        with tempfile.TemporaryFile(dir=path.parent):
            pass
    except OSError as error:
        raise ModelFileError(f"{path}: cannot write in {path.parent} ({error.strerror})") from None
    return path


def save_model(model: GmrModel | FieldModel, path: str | Path) -> Path:
    """Write ``model`` to ``path`` (``.npz``) atomically; return the path."""
    path = check_model_path(path)
    arrays = {
        "format": np.array(FORMAT),
        "format_version": np.array(FORMAT_VERSION),
        "kind": np.array(model.kind),
        "parameters": np.array(json.dumps(model.parameters)),
        **(_gmr_arrays(model) if isinstance(model, GmrModel) else _field_arrays(model)),
    }
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    write_bytes_atomically(path, buffer.getvalue())
    return path


def load_model(path: str | Path, kind: str | None = None) -> GmrModel | FieldModel:
    """Read a model saved by :func:`save_model`; with ``kind``, insist on that kind."""
    path = Path(path)
    if not path.is_file():
        raise ModelFileError(f"{path}: no such model file")
    try:
        check_archive(path)
    except ValueError as error:  # zipfile.BadZipFile is caught below, with np.load's errors
        if not isinstance(error, zipfile.BadZipFile):
            raise ModelFileError(f"{path}: {error}") from None
    except (zipfile.BadZipFile, OSError, EOFError) as error:
        raise ModelFileError(
            f"{path}: not a readable model file (truncated or another format: {error})"
        ) from None
    try:
        with np.load(path, allow_pickle=False) as archive:
            arrays = {name: archive[name] for name in archive.files}
    except (zipfile.BadZipFile, OSError, EOFError, ValueError) as error:
        raise ModelFileError(
            f"{path}: not a readable model file (truncated or another format: {error})"
        ) from None
    if "format" not in arrays or str(arrays["format"]) != FORMAT:
        raise ModelFileError(f"{path}: not an lfd_drake model file (no format marker)")
    try:
        version = format_version(arrays.get("format_version", -1))
    except ValueError as error:
        raise ModelFileError(f"{path}: {error}") from None
    if version != FORMAT_VERSION:
        raise ModelFileError(
            f"{path}: model format version {version}; this lfd_drake reads version "
            f"{FORMAT_VERSION} (re-learn the model with `lfd-drake learn`)"
        )
    found = str(arrays.get("kind", ""))
    if found not in KINDS:
        raise ModelFileError(
            f"{path}: unknown model kind {found!r} (known: "
            f"{', '.join(map(repr, KIND_NAMES.values()))})"
        )
    if kind is not None and found != kind:
        raise ModelFileError(
            f"{path}: this is a {kind_name(found)!r} model, a {kind_name(kind)!r} model is "
            "needed here"
        )
    name = kind_name(found)
    try:
        parameters = json.loads(str(arrays["parameters"]))
        if not isinstance(parameters, dict):
            raise ValueError("parameters must be a JSON object")
        (check_gmr_arrays if found == "gmr" else check_field_arrays)(arrays)
        return (_gmr_model if found == "gmr" else _field_model)(arrays, parameters)
    except KeyError as error:
        raise ModelFileError(f"{path}: incomplete {name} model, missing {error}") from None
    except (ValueError, TypeError, np.linalg.LinAlgError) as error:
        raise ModelFileError(f"{path}: inconsistent {name} model: {error}") from None
    except RecursionError:
        raise ModelFileError(f"{path}: its parameters are nested too deeply") from None


def _gmr_arrays(model: GmrModel) -> dict:
    return {
        "weights": model.gmm.weights,
        "means": model.gmm.means,
        "covariances": model.gmm.covariances,
        "bic_k": np.array(list(model.gmm.bic), dtype=int),
        "bic_value": np.array(list(model.gmm.bic.values()), dtype=float),
        "time_range": np.array(model.time_range, dtype=float),
        "covariance": np.array(model.covariance),
        "data": model.data,
    }


def _gmr_model(arrays: dict, parameters: dict) -> GmrModel:
    gmm = Gmm(
        arrays["weights"],
        arrays["means"],
        arrays["covariances"],
        dict(zip(arrays["bic_k"].tolist(), arrays["bic_value"].tolist(), strict=True)),
    )
    time_range = tuple(float(t) for t in arrays["time_range"])
    if len(time_range) != 2 or not time_range[0] < time_range[1]:
        raise ValueError(f"time_range must be (start, end) with start < end, got {time_range}")
    model = GmrModel(gmm, time_range, str(arrays["covariance"]), arrays["data"], parameters)
    model.gmr  # noqa: B018 — builds the GMR now, which checks the arrays' shapes
    return model


def _field_arrays(model: FieldModel) -> dict:
    p, v = model.potential, model.velocity
    arrays = {
        "potential_samples": p.samples,
        "potential_stiffness": p.stiffness,
        "potential_u0": p.u0,
        "potential_sigma": np.array(p.sigma),
        "potential_target": p.target,
        "velocity_samples": v.samples,
        "velocity_velocities": v.velocities,
        "velocity_sigma": np.array(v.sigma),
        "velocity_lim": np.array(v.lim),
        "velocity_target": v.target,
        "demonstrations": np.array(len(model.demonstrations)),
    }
    for k, trial in enumerate(model.demonstrations):
        d = trial.demonstration
        arrays |= {
            f"demonstration_{k}_times": trial.times,
            f"demonstration_{k}_positions": d.positions,
            f"demonstration_{k}_velocities": d.velocities,
            f"demonstration_{k}_forces": d.forces,
        }
    return arrays


def _field_model(arrays: dict, parameters: dict) -> FieldModel:
    potential = PotentialField(
        arrays["potential_samples"],
        arrays["potential_stiffness"],
        arrays["potential_u0"],
        float(arrays["potential_sigma"]),
        arrays["potential_target"],
    )
    velocity = VelocityField(
        arrays["velocity_samples"],
        arrays["velocity_velocities"],
        float(arrays["velocity_sigma"]),
        float(arrays["velocity_lim"]),
        arrays["velocity_target"],
    )
    demonstrations = tuple(
        TimedDemonstration(
            arrays[f"demonstration_{k}_times"],
            Demonstration.checked(
                arrays[f"demonstration_{k}_positions"],
                arrays[f"demonstration_{k}_velocities"],
                arrays[f"demonstration_{k}_forces"],
            ),
        )
        for k in range(int(arrays["demonstrations"]))
    )
    if not demonstrations:
        raise ValueError("it holds no demonstrations")
    return FieldModel(potential, velocity, demonstrations, parameters)
