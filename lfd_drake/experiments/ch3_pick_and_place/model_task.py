"""Chapter 3's set-up placed on a learned model's task (:mod:`lfd_drake.experiments.model_task`)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from lfd_drake.experiments.model_task import Placement, Polyline, covering, pair


def file_task(config) -> tuple[np.ndarray, np.ndarray]:
    """The file's start and goal: the centres of boxes A and B, on the master."""
    return config.master_point(config.game.box_a), config.master_point(config.game.box_b)


def fit_to_task(config, task, placement: Placement):
    """``config`` moved onto ``task``; returns it and what was moved, in words."""
    offset = np.asarray(config.teleoperation.slave_offset, dtype=float)
    path = Polyline(task.path)
    child = config.child
    lower, upper = covering(
        config.teleoperation.workspace_lower, config.teleoperation.workspace_upper, task.path
    )
    fitted = replace(
        config,
        game=replace(
            config.game,
            box_a=pair(task.start + offset),
            box_b=pair(task.goal + offset),
            path_waypoints=tuple(pair(np.asarray(p) + offset) for p in path.waypoints()),
        ),
        child=replace(
            child,
            springs=tuple(replace(s, anchor=placement.point(s.anchor)) for s in child.springs),
        ),
        teleoperation=replace(config.teleoperation, workspace_lower=lower, workspace_upper=upper),
    )
    return fitted, ["the boxes", "the child's springs"]
