import pytest
from pydrake.multibody.plant import MultibodyPlant

from lfd_drake.station.robots import QuanserRehabRobot


@pytest.fixture(scope="module")
def robot_plant():
    plant = MultibodyPlant(time_step=1e-3)
    robot = QuanserRehabRobot.add_to(plant)
    plant.Finalize()
    return plant, robot
