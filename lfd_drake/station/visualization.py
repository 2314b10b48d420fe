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
    Rgba,
)
from pydrake.lcm import DrakeLcm
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.visualization import ApplyVisualizationConfig, VisualizationConfig

from lfd_drake.station.live_tuning import LiveTuning, Tunable


def default_visualization_config() -> VisualizationConfig:
    """The robots' illustration at 30 Hz, nothing else drawn (no proximity geometry, contact
    forces or inertia), and no Meshcat created when none is given."""
    return VisualizationConfig(
        publish_period=1 / 30,
        publish_proximity=False,
        publish_contacts=False,
        publish_inertia=False,
        enable_meshcat_creation=False,
    )


def check_visualization_config(config: VisualizationConfig, where: str) -> None:
    """Refuse what a trial's Meshcat cannot honour, naming the key under ``where``: it must
    draw something Meshcat can record (the illustration, the proximity geometry or the
    inertia), the Meshcat is the one ``--meshcat`` starts, its sliders are the live-tuning
    panel's, and Drake's LCM messages stay in the process."""
    if not (config.publish_illustration or config.publish_proximity or config.publish_inertia):
        raise ValueError(
            f"{where}: draws nothing in Meshcat; set {where}.publish_illustration (or "
            "publish_proximity, publish_inertia) to true"
        )
    if config.enable_alpha_sliders:
        raise ValueError(
            f"{where}.enable_alpha_sliders: Meshcat's controls are the live-tuning panel's "
            "here; leave it false"
        )
    if config.enable_meshcat_creation:
        raise ValueError(
            f"{where}.enable_meshcat_creation: the Meshcat is the one --meshcat starts; leave "
            "it false"
        )
    if config.lcm_bus != "default":
        raise ValueError(
            f"{where}.lcm_bus: Drake's visualization messages stay in this process "
            f"(memq://); only 'default' is meaningful, got {config.lcm_bus!r}"
        )


def start_meshcat(port: int | None = None) -> Meshcat:
    """A Meshcat server bound to localhost (never all interfaces)."""
    return Meshcat(MeshcatParams(host="localhost", port=port))


class TrialVisualizer:
    """Shows each trial in Meshcat as Drake's ``VisualizationConfig`` says (applied by the
    station, :meth:`apply`), runs the trial with live tuning sliders and a Stop button, and
    exports its replay.

    ``realtime_rate``: 0 runs as fast as it can; 1 paces the simulation to the wall clock,
    which is what tuning by hand needs. ``config``: an experiment's
    ``simulation.visualization_config`` (the robots' illustration at 30 Hz without one).
    """

    def __init__(
        self,
        meshcat: Meshcat,
        realtime_rate: float = 0.0,
        config: VisualizationConfig | None = None,
    ) -> None:
        if realtime_rate < 0.0:
            raise ValueError(f"realtime rate must be ≥ 0, got {realtime_rate}")
        self.meshcat = meshcat
        self.realtime_rate = realtime_rate
        self.config = config if config is not None else default_visualization_config()
        check_visualization_config(self.config, "visualization config")
        self._lcm = DrakeLcm("memq://")  # Drake's LCM publishers stay in this process
        self._visualizer: MeshcatVisualizer | None = None
        self._tuning: LiveTuning | None = None

    def apply(self, builder, plant, scene_graph) -> None:
        """Add the visualizers of :attr:`config` for ``plant`` and ``scene_graph`` (in
        ``builder``, the station's) to this trial's Diagram, after clearing the last trial's
        scene."""
        self.meshcat.Delete()
        self.meshcat.DeleteRecording()
        before = {system.get_name() for system in builder.GetSystems()}
        ApplyVisualizationConfig(
            self.config,
            builder,
            plant=plant,
            scene_graph=scene_graph,
            meshcat=self.meshcat,
            lcm=self._lcm,
        )
        added = [
            system
            for system in builder.GetSystems()
            if system.get_name() not in before and isinstance(system, MeshcatVisualizer)
        ]
        self._visualizer = added[0]  # Meshcat records every visualizer's transforms
        # Looking down on the play area from in front of the robot's base.
        self.meshcat.SetCameraPose([0.0, -0.75, 0.55], [0.0, -0.1, 0.0])
        self._tuning = None

    def draw(self, draw) -> None:
        """``draw(meshcat)`` adds the trial's game to the scene."""
        draw(self.meshcat)

    def tune(self, trial: str, tunables: list[Tunable]) -> None:
        """Show ``tunables`` as sliders (and the Stop button) for this trial."""
        self._tuning = LiveTuning(self.meshcat, trial, tunables)

    def start(self) -> None:
        self._visualizer.StartRecording(set_transforms_while_recording=False)

    def advance(self, simulator, end_time: float) -> None:
        """Run the trial to ``end_time``, polling the sliders and Stop button between chunks."""
        simulator.set_target_realtime_rate(self.realtime_rate)
        if self._tuning is None:
            simulator.AdvanceTo(end_time)
        else:
            self._tuning.advance(simulator, end_time)

    @property
    def tuning_changes(self) -> list[dict]:
        """The slider changes applied during this trial: time, parameter, value."""
        return [] if self._tuning is None else list(self._tuning.changes)

    def finish(self, name: str) -> str:
        """Stop recording and return the self-contained replay page of this trial."""
        self._visualizer.StopRecording()
        self._visualizer.PublishRecording()
        return self.meshcat.StaticHtml()


def advance(simulator, end_time: float, visualizer: TrialVisualizer | None) -> None:
    """Run to ``end_time``: through the visualizer's live controls when there is one."""
    if visualizer is None:
        simulator.AdvanceTo(end_time)
    else:
        visualizer.advance(simulator, end_time)


def draw_gap_game(meshcat: Meshcat, game, wrong_goal=None) -> None:
    """The chapter 4 board: walls, A, B and the wrong goal B'."""
    wall = Rgba(0.15, 0.15, 0.15, 1.0)
    for i, (a, b) in enumerate(game.walls):
        length = float(np.linalg.norm(b - a))
        angle = float(np.arctan2(*(b - a)[::-1]))
        meshcat.SetObject(f"game/wall_{i}", Box(length, 0.004, 0.01), wall)
        meshcat.SetTransform(
            f"game/wall_{i}",
            RigidTransform(RotationMatrix.MakeZRotation(angle), [*(0.5 * (a + b)), 0.0]),
        )
    marks = {"A": (game.start, Rgba(0.1, 0.6, 0.1, 1)), "B": (game.goal, Rgba(0.1, 0.3, 0.9, 1))}
    if wrong_goal is not None:
        marks["B_prime"] = (wrong_goal, Rgba(0.9, 0.2, 0.2, 1))
    for label, (point, colour) in marks.items():
        meshcat.SetObject(f"game/{label}", Cylinder(game.goal_radius, 0.002), colour)
        meshcat.SetTransform(f"game/{label}", RigidTransform([*point, 0.0]))


def draw_pick_and_place(meshcat: Meshcat, boxes, half_size: float, height: float) -> None:
    """The chapter 3 board in the slave's play plane: boxes A (green) and B (blue)."""
    for label, centre, colour in zip(
        ("A", "B"), boxes, (Rgba(0.1, 0.6, 0.1, 0.6), Rgba(0.1, 0.3, 0.9, 0.6)), strict=True
    ):
        meshcat.SetObject(f"game/box_{label}", Box(2 * half_size, 2 * half_size, 0.004), colour)
        meshcat.SetTransform(f"game/box_{label}", RigidTransform([*centre, height - 0.012]))
