"""Meshcat for a trial: the robot, the game drawn on its plane, a recording per trial and an
offline replay (``StaticHtml``). Meshcat listens on localhost only."""

from __future__ import annotations

import numpy as np
from pydrake.geometry import (
    Box,
    Cylinder,
    Meshcat,
    MeshcatParams,
    MeshcatVisualizer,
    MeshcatVisualizerParams,
    Rgba,
)
from pydrake.math import RigidTransform, RotationMatrix


def start_meshcat(port: int | None = None) -> Meshcat:
    """A Meshcat server bound to localhost (never all interfaces)."""
    return Meshcat(MeshcatParams(host="localhost", port=port))


class TrialVisualizer:
    """Adds a recording MeshcatVisualizer to each trial's Diagram and exports its replay."""

    def __init__(self, meshcat: Meshcat) -> None:
        self.meshcat = meshcat
        self._visualizer: MeshcatVisualizer | None = None

    def add_to(self, builder, scene_graph, game, wrong_goal=None) -> None:
        self.meshcat.Delete()
        self.meshcat.DeleteRecording()
        self._visualizer = MeshcatVisualizer.AddToBuilder(
            builder, scene_graph, self.meshcat, MeshcatVisualizerParams(publish_period=1 / 30)
        )
        self._draw_game(game, wrong_goal)

    def _draw_game(self, game, wrong_goal) -> None:
        wall = Rgba(0.15, 0.15, 0.15, 1.0)
        for i, (a, b) in enumerate(game.walls):
            length = float(np.linalg.norm(b - a))
            angle = float(np.arctan2(*(b - a)[::-1]))
            self.meshcat.SetObject(f"game/wall_{i}", Box(length, 0.004, 0.01), wall)
            self.meshcat.SetTransform(
                f"game/wall_{i}",
                RigidTransform(RotationMatrix.MakeZRotation(angle), [*(0.5 * (a + b)), 0.0]),
            )
        marks = {
            "A": (game.start, Rgba(0.1, 0.6, 0.1, 1)),
            "B": (game.goal, Rgba(0.1, 0.3, 0.9, 1)),
        }
        if wrong_goal is not None:
            marks["B_prime"] = (wrong_goal, Rgba(0.9, 0.2, 0.2, 1))
        for label, (point, colour) in marks.items():
            self.meshcat.SetObject(f"game/{label}", Cylinder(game.goal_radius, 0.002), colour)
            self.meshcat.SetTransform(f"game/{label}", RigidTransform([*point, 0.0]))

    def start(self) -> None:
        self._visualizer.StartRecording(set_transforms_while_recording=False)

    def finish(self, name: str) -> str:
        """Stop recording and return the self-contained replay page of this trial."""
        self._visualizer.StopRecording()
        self._visualizer.PublishRecording()
        return self.meshcat.StaticHtml()
