"""An experiment file's set-up placed on a learned model's task.

A shipped experiment file describes the thesis's geometry: its start A, goal B, the path
between them and everything set up around them (release points, the patient's springs, the
gaps of the game). A user's model (``lfd-drake learn``) was demonstrated on a task of its own.
When the two disagree, :func:`fit_to_model` moves the file's set-up onto the model's task, and
the run is judged against the model's goal:

- points set up around the start (release points, spring anchors, the wrong goal, tremor
  directions) keep their place relative to the start and the start-to-goal direction: the
  rigid motion taking the file's A to the model's start and the direction A→B to the
  model's start→goal is applied to them;
- points set up along the path (the gaps of chapter 4) keep their fraction of the path's
  length and their offset across it, and walls their angle to the path;
- the start, goal and path become the model's.

A file whose start and goal are within :data:`AGREE` of the model's is run as it is. The
changes are told through a :class:`ModelTaskWarning`.
"""

from __future__ import annotations

import warnings

import numpy as np
from numpy.typing import NDArray

from lfd_drake.learning.arc_length import arc_length

AGREE = 0.005  # m: a file and a model whose start and goal are this close agree
WAYPOINTS = 12  # points of the model's path written into the configuration
MARGIN = 0.03  # m kept between the path and a workspace limit


class ModelTaskWarning(UserWarning):
    """A file's geometry replaced by a model's task."""


class Placement:
    """The rigid motion p ↦ start′ + R (p − start) taking ``(start, goal)`` onto
    ``(start′, goal′)``'s position and direction."""

    def __init__(self, start, goal, new_start, new_goal) -> None:
        self.start = np.asarray(start, dtype=float)
        self.new_start = np.asarray(new_start, dtype=float)
        a = np.asarray(goal, dtype=float) - self.start
        b = np.asarray(new_goal, dtype=float) - self.new_start
        self.angle = float(np.arctan2(b[1], b[0]) - np.arctan2(a[1], a[0]))
        c, s = np.cos(self.angle), np.sin(self.angle)
        self.rotation = np.array([[c, -s], [s, c]])

    def point(self, p) -> tuple[float, float]:
        q = self.new_start + self.rotation @ (np.asarray(p, dtype=float) - self.start)
        return pair(q)

    def direction(self, d) -> tuple[float, float]:
        return pair(self.rotation @ np.asarray(d, dtype=float))


def pair(q) -> tuple[float, float]:
    return (round(float(q[0]), 6), round(float(q[1]), 6))


class Polyline:
    """A path by its points ``(P, 2)``, with arc length, tangent angle and normal offsets."""

    def __init__(self, points) -> None:
        points = np.asarray(points, dtype=float)
        keep = np.concatenate([[True], np.linalg.norm(np.diff(points, axis=0), axis=1) > 1e-9])
        self.points = points[keep]
        if len(self.points) < 2:
            raise ValueError("the model's path has no length: its start and goal coincide")
        self.arc = arc_length(self.points)

    @property
    def length(self) -> float:
        return float(self.arc[-1])

    def nearest(self, p) -> tuple[float, float]:
        """(fraction of the length, signed offset along the left normal) of the nearest point."""
        p = np.asarray(p, dtype=float)
        a, b = self.points[:-1], self.points[1:]
        ab = b - a
        u = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.einsum("ij,ij->i", ab, ab), 0.0, 1.0)
        foot = a + u[:, None] * ab
        k = int(np.argmin(np.linalg.norm(p - foot, axis=1)))
        tangent = ab[k] / np.linalg.norm(ab[k])
        normal = np.array([-tangent[1], tangent[0]])
        s = self.arc[k] + u[k] * np.linalg.norm(ab[k])
        return s / self.length, float((p - foot[k]) @ normal)

    def at(self, fraction: float) -> tuple[NDArray[np.float64], float]:
        """The point at ``fraction`` of the length and the tangent's angle there."""
        s = np.clip(fraction, 0.0, 1.0) * self.length
        k = min(int(np.searchsorted(self.arc, s, side="right")) - 1, len(self.points) - 2)
        ab = self.points[k + 1] - self.points[k]
        u = (s - self.arc[k]) / np.linalg.norm(ab)
        return self.points[k] + u * ab, float(np.arctan2(ab[1], ab[0]))

    def moved(self, p, onto: Polyline) -> tuple[tuple[float, float], float]:
        """``p`` at the same fraction and normal offset on ``onto``; and the change of the
        tangent's angle there (rad)."""
        fraction, offset = self.nearest(p)
        _, angle = self.at(fraction)
        point, new_angle = onto.at(fraction)
        normal = np.array([-np.sin(new_angle), np.cos(new_angle)])
        return pair(point + offset * normal), new_angle - angle

    def waypoints(self, count: int = WAYPOINTS) -> tuple[tuple[float, float], ...]:
        return tuple(pair(self.at(f)[0]) for f in np.linspace(0.0, 1.0, count))


def _point(p) -> str:
    return f"({1000 * p[0]:.0f}, {1000 * p[1]:.0f}) mm"


def fit_to_model(config, model, where: str = ""):
    """``config`` with its set-up moved onto ``model``'s task when their start or goal
    differ by more than :data:`AGREE`; warns what it changed. Other experiments unchanged."""
    task = model.task
    if task.start.shape != (2,):
        return config
    from lfd_drake.experiments import experiment_for

    experiment = experiment_for(config.experiment)
    file_task = experiment.file_task(config)
    if file_task is None:  # an experiment with no task to move
        return config
    start, goal = file_task
    if np.linalg.norm(start - task.start) <= AGREE and np.linalg.norm(goal - task.goal) <= AGREE:
        return config
    placement = Placement(start, goal, task.start, task.goal)
    fitted, changed = experiment.fit_to_task(config, task, placement)
    warnings.warn(
        ModelTaskWarning(
            f"{where}the model's task (start {_point(task.start)}, goal {_point(task.goal)}) "
            f"is not the file's (start {_point(start)}, goal {_point(goal)}); the run is "
            f"judged against the model's goal, with {', '.join(changed)} placed relative to "
            "the model's start and path"
        ),
        stacklevel=2,
    )
    return fitted


def covering(lower, upper, path: NDArray[np.float64]):
    """Workspace limits widened, if need be, to hold ``path`` with :data:`MARGIN` to spare."""
    low = np.minimum(np.asarray(lower, dtype=float), path.min(axis=0) - MARGIN)
    high = np.maximum(np.asarray(upper, dtype=float), path.max(axis=0) + MARGIN)
    return pair(low), pair(high)
