"""An experiment file's positions checked against its robot's reach when the file is loaded,
naming the dotted key, before a demonstration or a trial has run."""

from __future__ import annotations

import numpy as np

from lfd_drake.io.config_file import ConfigError


def check_reach(config, positions: dict, where: str = "") -> None:
    """Refuse the first of ``positions`` (dotted key → position) that the end effector of
    ``config.robot`` (the Quanser when absent) cannot reach within its joint limits (Drake's
    InverseKinematics on the robot's plant)."""
    if not positions:
        return
    from pydrake.multibody.plant import MultibodyPlant

    from lfd_drake.station.robots import QUANSER, EndEffectorRobot

    description = getattr(config, "robot", None) or QUANSER
    plant = MultibodyPlant(0.0)
    robot = EndEffectorRobot.add_to(plant, description)
    plant.Finalize()
    for key, position in positions.items():
        point = np.asarray(position, dtype=float)
        try:
            robot.joint_positions_for(point)
        except ValueError:
            shown = ", ".join(f"{v:g}" for v in point)
            raise ConfigError(
                f"{where}{key}: ({shown}) m is outside the reach of the robot "
                f"{description.model} (its end effector {description.end_effector_frame!r})"
            ) from None
