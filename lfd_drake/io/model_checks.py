"""Checks on a model file's contents before anything is built from them.

A model file is a user's file: it may be truncated, edited by hand, from another program or
made to exhaust memory. :func:`check_archive` looks at the sizes in the zip directory and in
every array's header before anything is decompressed; :func:`check_gmr_arrays` and
:func:`check_field_arrays` then check every array's shape, dtype and values (finite numbers,
weights that sum to one, σ > 0, symmetric positive-definite covariances and stiffness
matrices) and that they are physical for a rehabilitation robot, with the bounds a log or an
experiment file is held to (positions within ``MAX_REACH`` of the origin, speeds, forces and
durations as :mod:`lfd_drake.io.units`; σ and Lim, stiffness as the experiment files'
``learning`` block). Each raises ValueError with the array's name and what is wrong.
"""

from __future__ import annotations

import zipfile

import numpy as np
from numpy.lib import format as npy_format

from lfd_drake.io.units import MAX_DURATION, MAX_FORCE, MAX_REACH, MAX_SPEED

MAX_ARRAY_BYTES = 256 * 2**20  # one array, decompressed
MAX_TOTAL_BYTES = 512 * 2**20  # the whole file, decompressed
MAX_ARRAYS = 10_000
MAX_DIMENSION = 10  # positions with more coordinates are not a rehabilitation robot's
KERNEL_WIDTH = (1e-4, 1.0)  # m: σ and Lim (below 0.1 mm a kernel resolves nothing)
STIFFNESS = (1e-3, 1e5)  # N/m: a learned stiffness's eigenvalues
# J: |u0| no larger than the largest stiffness stores over the largest reach
MAX_POTENTIAL = STIFFNESS[1] * MAX_REACH**2


def check_archive(path) -> None:
    """Sizes from the zip directory and the ``.npy`` headers, nothing decompressed whole."""
    with zipfile.ZipFile(path) as archive:
        members = archive.infolist()
        if len(members) > MAX_ARRAYS:
            raise ValueError(f"{len(members)} arrays; a model file holds at most {MAX_ARRAYS}")
        total = sum(member.file_size for member in members)
        if total > MAX_TOTAL_BYTES:
            raise ValueError(
                f"it decompresses to {total / 2**20:.0f} MiB; a model file is at most "
                f"{MAX_TOTAL_BYTES / 2**20:.0f} MiB"
            )
        for member in members:
            name = member.filename.removesuffix(".npy")
            if member.file_size > MAX_ARRAY_BYTES:
                raise ValueError(f"array {name!r} is {member.file_size / 2**20:.0f} MiB, too large")
            with archive.open(member) as stream:
                try:
                    version = npy_format.read_magic(stream)
                    read = (
                        npy_format.read_array_header_1_0
                        if version == (1, 0)
                        else npy_format.read_array_header_2_0
                    )
                    shape, _, dtype = read(stream)
                except ValueError as error:
                    raise ValueError(f"array {name!r}: not a NumPy array ({error})") from None
            if dtype.hasobject:
                raise ValueError(f"array {name!r} holds Python objects; model files never do")
            nbytes = int(np.prod(shape, dtype=np.float64)) * dtype.itemsize
            if nbytes > MAX_ARRAY_BYTES or nbytes > member.file_size + 1024:
                raise ValueError(
                    f"array {name!r} claims shape {shape} ({nbytes / 2**20:.0f} MiB) in "
                    f"{member.file_size} bytes; the file is damaged"
                )


def format_version(value) -> int:
    """The file's format version: an integer scalar, never a float read as one."""
    array = np.asarray(value)
    if array.ndim != 0 or not np.issubdtype(array.dtype, np.integer):
        raise ValueError(
            f"format_version must be an integer, got {_show(array)} ({array.dtype}, shape "
            f"{array.shape})"
        )
    return int(array)


def _show(array) -> str:
    return str(array.item()) if array.size == 1 else f"{array.size} values"


def numbers(arrays: dict, name: str, shape: tuple) -> np.ndarray:
    """``arrays[name]`` as a finite float array of ``shape`` (``None`` = any length there)."""
    array = np.asarray(arrays[name])
    if not (np.issubdtype(array.dtype, np.number) or array.dtype == bool):
        raise ValueError(f"{name} must be numbers, got dtype {array.dtype}")
    if array.ndim != len(shape) or any(
        want is not None and got != want for want, got in zip(shape, array.shape, strict=True)
    ):
        wanted = "(" + ", ".join("·" if s is None else str(s) for s in shape) + ")"
        raise ValueError(f"{name} must have shape {wanted}, got {array.shape}")
    array = array.astype(float)
    bad = np.flatnonzero(~np.isfinite(array.ravel()))
    if bad.size:
        raise ValueError(f"{name} has {bad.size} NaN or infinite value(s)")
    return array


def positive_scalar(arrays: dict, name: str) -> float:
    value = float(numbers(arrays, name, ()))
    if not value > 0.0:
        raise ValueError(f"{name} must be > 0, got {value:g}")
    return value


def within(values: np.ndarray, name: str, low: float, high: float, unit: str) -> None:
    """Every value in [``low``, ``high``] (``unit``), or the worst one named."""
    values = np.asarray(values, dtype=float)
    if values.size == 0:
        return
    worst = values.flat[int(np.argmax(np.maximum(low - values, values - high).ravel()))]
    if not low <= worst <= high:
        raise ValueError(f"{name}: {worst:g} {unit} is outside [{low:g}, {high:g}] {unit}")


def _kernel_width(arrays: dict, name: str) -> None:
    within(positive_scalar(arrays, name), name, *KERNEL_WIDTH, "m")


def _positions(values: np.ndarray, name: str) -> None:
    within(values, name, -MAX_REACH, MAX_REACH, "m")


def _speeds(values: np.ndarray, name: str) -> None:
    within(np.linalg.norm(values, axis=-1), f"{name} (speed)", 0.0, MAX_SPEED, "m/s")


def positive_definite(matrices: np.ndarray, name: str) -> None:
    """Every ``(n, n)`` matrix of ``matrices (K, n, n)`` symmetric and positive definite."""
    for k, matrix in enumerate(matrices):
        scale = max(float(np.abs(matrix).max()), 1e-300)
        if not np.allclose(matrix, matrix.T, rtol=1e-6, atol=1e-9 * scale):
            raise ValueError(f"{name}[{k}] is not symmetric")
        if np.linalg.eigvalsh(matrix).min() <= 0.0:
            raise ValueError(f"{name}[{k}] is not positive definite")


def check_gmr_arrays(arrays: dict) -> None:
    weights = numbers(arrays, "weights", (None,))
    k = len(weights)
    if k < 1:
        raise ValueError("weights is empty: the mixture has no component")
    means = numbers(arrays, "means", (k, None))
    d = means.shape[1]
    if not 3 <= d <= MAX_DIMENSION + 1:
        raise ValueError(f"means must have n + 1 columns (positions and time), got {d}")
    if np.any(weights < 0.0) or abs(weights.sum() - 1.0) > 1e-6:
        raise ValueError(f"weights must be ≥ 0 and sum to 1, got sum {weights.sum():.6g}")
    covariances = numbers(arrays, "covariances", (k, d, d))
    positive_definite(covariances, "covariances")
    bic_k = numbers(arrays, "bic_k", (None,))
    numbers(arrays, "bic_value", (len(bic_k),))
    time_range = numbers(arrays, "time_range", (2,))
    within(np.diff(time_range).clip(0.0), "time_range (its span)", 0.0, MAX_DURATION, "s")
    data = numbers(arrays, "data", (None, d))
    _positions(means[:, :-1], "means")
    _positions(data[:, :-1], "data")
    spread = np.sqrt(np.diagonal(covariances, axis1=1, axis2=2))
    within(spread[:, :-1], "covariances (position spread)", 0.0, MAX_REACH, "m")
    within(spread[:, -1], "covariances (time spread)", 0.0, MAX_DURATION, "s")
    if str(arrays["covariance"]) not in ("exact", "thesis"):
        raise ValueError(
            f"covariance must be 'exact' or 'thesis', got {str(arrays['covariance'])!r}"
        )


def check_field_arrays(arrays: dict) -> None:
    samples = numbers(arrays, "potential_samples", (None, None))
    m, n = samples.shape
    if m < 2 or not 2 <= n <= MAX_DIMENSION:
        raise ValueError(
            f"potential_samples must be (M ≥ 2, 2 ≤ n ≤ {MAX_DIMENSION}), got {samples.shape}"
        )
    _positions(samples, "potential_samples")
    stiffness = numbers(arrays, "potential_stiffness", (m, n, n))
    positive_definite(stiffness, "potential_stiffness")
    within(np.linalg.eigvalsh(stiffness), "potential_stiffness", *STIFFNESS, "N/m")
    u0 = numbers(arrays, "potential_u0", (m,))
    within(u0, "potential_u0", -MAX_POTENTIAL, MAX_POTENTIAL, "J")
    _kernel_width(arrays, "potential_sigma")
    _positions(numbers(arrays, "potential_target", (n,)), "potential_target")
    velocity_samples = numbers(arrays, "velocity_samples", (None, n))
    _positions(velocity_samples, "velocity_samples")
    _speeds(numbers(arrays, "velocity_velocities", velocity_samples.shape), "velocity_velocities")
    _kernel_width(arrays, "velocity_sigma")
    _kernel_width(arrays, "velocity_lim")
    _positions(numbers(arrays, "velocity_target", (n,)), "velocity_target")
    count = np.asarray(arrays["demonstrations"])
    if count.ndim != 0 or not np.issubdtype(count.dtype, np.integer) or not 1 <= int(count):
        raise ValueError(f"demonstrations must be a count ≥ 1, got {_show(count)}")
    for k in range(int(count)):
        times = numbers(arrays, f"demonstration_{k}_times", (None,))
        if np.any(np.diff(times) <= 0.0):
            raise ValueError(f"demonstration_{k}_times must increase")
        within(np.ptp(times), f"demonstration_{k}_times (its span)", 0.0, MAX_DURATION, "s")
        name = f"demonstration_{k}"
        _positions(numbers(arrays, f"{name}_positions", (len(times), n)), f"{name}_positions")
        _speeds(numbers(arrays, f"{name}_velocities", (len(times), n)), f"{name}_velocities")
        forces = np.linalg.norm(numbers(arrays, f"{name}_forces", (len(times), n)), axis=-1)
        within(forces, f"{name}_forces (magnitude)", 0.0, MAX_FORCE, "N")
