"""How an assisted trial's speed compares with the demonstration's, stretch by stretch of the
reach (thesis figs. 5.9a, 5.12–5.13: the tracking is judged in space, not in time).

The reach is the demonstrated path from A up to ``lim`` before B (within Lim of B the
velocity field is brought to zero on purpose, §5.3). It is cut into equal stretches of arc
length. For each stretch::

    speed ratio   = (time the demonstration took over it) / (time the trial took over it)
    F_vel,T       = mean of the velocity-field force along the trial's motion, ẋᵀF_vel/‖ẋ‖

A ratio below 1 is slower than demonstrated; F_vel,T > 0 assists the motion, < 0 resists
it. A trial released part-way along a stretch is compared over the part it covers (both
times from its release point's arc length on); a stretch the trial never finishes, or
starts beyond, has no ratio (``None``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from lfd_drake.learning.arc_length import arc_length

STRETCHES = 3  # thirds of the reach


def progress(path: NDArray[np.float64], points: NDArray[np.float64]) -> NDArray[np.float64]:
    """Arc length (m) along ``path (M, n)`` of the path sample nearest to each point."""
    arc = arc_length(path)
    nearest = np.argmin(np.linalg.norm(points[:, None] - path[None], axis=2), axis=1)
    return arc[nearest]


def _first_time_past(times, arc, distance) -> float | None:
    past = np.flatnonzero(arc >= distance)
    return float(times[past[0]]) if len(past) else None


def stretch_tracking(
    path: NDArray[np.float64],
    lim: float,
    demo_times: NDArray[np.float64],
    demo_positions: NDArray[np.float64],
    times: NDArray[np.float64],
    positions: NDArray[np.float64],
    velocities: NDArray[np.float64],
    velocity_force: NDArray[np.float64],
    stretches: int = STRETCHES,
) -> list[dict]:
    """Per stretch of the reach: ``{speed_ratio, tangential_velocity_force_N}`` (see the
    module's docstring)."""
    path = np.asarray(path, dtype=float)
    length = float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))
    reach = length - lim
    if not reach > 0.0:
        raise ValueError(f"the path ({length:.3f} m) must be longer than Lim ({lim} m)")
    demo_arc = progress(path, np.asarray(demo_positions, dtype=float))
    arc = progress(path, np.asarray(positions, dtype=float))
    velocities = np.asarray(velocities, dtype=float)
    speed = np.linalg.norm(velocities, axis=1)
    along = np.einsum("ni,ni->n", np.asarray(velocity_force, dtype=float), velocities)
    along = np.where(speed > 1e-6, along / np.maximum(speed, 1e-6), 0.0)
    rows = []
    released = float(arc[0])
    for k in range(stretches):
        start = max(reach * k / stretches, released)
        end = reach * (k + 1) / stretches
        if start >= end:
            rows.append({"speed_ratio": None, "tangential_velocity_force_N": None})
            continue
        enter, leave = _first_time_past(times, arc, start), _first_time_past(times, arc, end)
        demo_enter = _first_time_past(demo_times, demo_arc, start)
        demo_leave = _first_time_past(demo_times, demo_arc, end)
        if None in (enter, leave, demo_enter, demo_leave) or not leave > enter:
            rows.append({"speed_ratio": None, "tangential_velocity_force_N": None})
            continue
        inside = (times >= enter) & (times < leave)
        rows.append(
            {
                "speed_ratio": (demo_leave - demo_enter) / (leave - enter),
                "tangential_velocity_force_N": float(along[inside].mean()),
            }
        )
    return rows


def metrics(rows: list[dict]) -> dict:
    """The rows of :func:`stretch_tracking` as the flat per-trial keys of ``result.json``:
    ``speed_ratio_third_k`` and ``velocity_force_along_third_k_N``, k = 1, 2, 3."""
    keys = {}
    for k, row in enumerate(rows, start=1):
        keys[f"speed_ratio_third_{k}"] = row["speed_ratio"]
        keys[f"velocity_force_along_third_{k}_N"] = row["tangential_velocity_force_N"]
    return keys


def within(ratio: float | None, tolerance: float) -> bool:
    """Whether a speed ratio is within ``tolerance`` (a fraction) of the demonstration's."""
    return ratio is not None and abs(ratio - 1.0) <= tolerance
