"""Chapter 4's set-up placed on a learned model's task (:mod:`lfd_drake.experiments.model_task`)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from lfd_drake.experiments.model_task import Placement, Polyline, covering, pair


def file_task(config) -> tuple[np.ndarray, np.ndarray]:
    """The file's start and goal (the game's)."""
    return np.asarray(config.game.start, dtype=float), np.asarray(config.game.goal, dtype=float)


def reached_positions(config) -> dict[str, tuple[float, ...]]:
    """Every position of the file the end effector must reach, by dotted key: the game's
    start, goal and path waypoints."""
    game = config.game
    positions = {"game.start": game.start, "game.goal": game.goal}
    positions |= {f"game.path_waypoints[{i}]": p for i, p in enumerate(game.path_waypoints)}
    return positions


def fit_to_task(config, task, placement: Placement):
    """``config`` moved onto ``task``; returns it and what was moved, in words."""
    game, patient = config.game, config.patient
    file_path, path = Polyline(game.path_waypoints), Polyline(task.path)
    gaps = {}
    for name, gap in game.gaps.items():
        centre, turn = file_path.moved(gap.centre, path)
        angle = (gap.wall_angle_deg + np.rad2deg(turn) + 180.0) % 360.0 - 180.0
        gaps[name] = replace(gap, centre=centre, wall_angle_deg=round(float(angle), 4))
    lower, upper = covering(
        config.controller.workspace_lower, config.controller.workspace_upper, task.path
    )
    fitted = replace(
        config,
        game=replace(
            game,
            start=pair(task.start),
            goal=pair(task.goal),
            gaps=gaps,
            path_waypoints=path.waypoints(),
        ),
        patient=replace(
            patient,
            wrong_goal=placement.point(patient.wrong_goal),
            tremor=replace(patient.tremor, direction=placement.direction(patient.tremor.direction)),
        ),
        controller=replace(config.controller, workspace_lower=lower, workspace_upper=upper),
    )
    return fitted, ["the gaps", "the patient's wrong goal and tremor"]
