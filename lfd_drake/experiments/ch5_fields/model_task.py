"""Chapter 5's set-up placed on a learned model's task (:mod:`lfd_drake.experiments.model_task`)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from lfd_drake.experiments.model_task import Placement, Polyline, pair


def file_task(config) -> tuple[np.ndarray, np.ndarray]:
    """The file's start and goal (A and B of the path)."""
    return config.start, config.goal


def reached_positions(config) -> dict[str, tuple[float, ...]]:
    """Every position of the file the end effector must reach, by dotted key: the path's
    waypoints (A to B) and each trial's release point."""
    positions = {f"path_waypoints[{i}]": p for i, p in enumerate(config.path_waypoints)}
    positions |= {f"trials[{i}].start": t.start for i, t in enumerate(config.trials)}
    return positions


def fit_to_task(config, task, placement: Placement):
    """``config`` moved onto ``task``; returns it and what was moved, in words."""
    path = Polyline(task.path)
    waypoints = path.waypoints()[:-1] + (pair(task.goal),)
    patient = config.patient
    springs = tuple(replace(s, anchor=placement.point(s.anchor)) for s in patient.springs)
    tremor = replace(patient.tremor, direction=placement.direction(patient.tremor.direction))
    changed = ["the release points", "the patient's springs"]
    if tremor.active_below_x1 is not None:
        file_path = Polyline(config.path_waypoints)
        crossing = _crossing(file_path, tremor.active_below_x1)
        tremor = replace(tremor, active_below_x1=round(float(path.at(crossing)[0][0]), 6))
        changed.append("the tremor's section")
    trials = tuple(replace(t, start=placement.point(t.start)) for t in config.trials)
    fitted = replace(
        config,
        path_waypoints=waypoints,
        trials=trials,
        patient=replace(patient, springs=springs, tremor=tremor),
    )
    return fitted, changed


def _crossing(path: Polyline, x1: float) -> float:
    """The fraction of ``path`` at which it first reaches ``x1`` (its end if never)."""
    fractions = np.linspace(0.0, 1.0, 1001)
    reached = [f for f in fractions if path.at(f)[0][0] >= x1]
    return float(reached[0]) if reached else 1.0
