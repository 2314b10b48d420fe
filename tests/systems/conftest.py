import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlant

from lfd_drake.robots import QuanserRehabRobot


@pytest.fixture(scope="module")
def robot_plant():
    plant = MultibodyPlant(time_step=1e-3)
    robot = QuanserRehabRobot.add_to(plant)
    plant.Finalize()
    return plant, robot


def forward_kinematics(q, base=(0.0, -0.45), lengths=(0.35, 0.35)):
    """Closed-form handle position of the planar two-link model."""
    upper, fore = lengths
    return np.array(base) + np.array(
        [
            upper * np.cos(q[0]) + fore * np.cos(q[0] + q[1]),
            upper * np.sin(q[0]) + fore * np.sin(q[0] + q[1]),
        ]
    )
