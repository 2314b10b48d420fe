import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlant

from lfd_drake.station.resources import model_url
from lfd_drake.station.robots import (
    EndEffectorRobot,
    PhantomPremium,
    QuanserRehabRobot,
    RobotDescription,
)


@pytest.fixture(scope="module")
def plant_and_robots():
    plant = MultibodyPlant(time_step=1e-3)
    quanser, phantom = QuanserRehabRobot.add_to(plant), PhantomPremium.add_to(plant)
    plant.Finalize()
    return plant, quanser, phantom


def handle(plant, context, frame):
    return plant.CalcPointsPositions(context, frame, np.zeros(3), plant.world_frame()).ravel()


@pytest.mark.parametrize("point", [(-0.16, -0.06), (0.16, 0.04), (0.0, 0.1)])
def test_quanser_inverse_kinematics(plant_and_robots, point):
    plant, quanser, _ = plant_and_robots
    context = plant.CreateDefaultContext()
    q = quanser.joint_positions_for(np.array(point))
    plant.SetPositions(context, quanser.model, q)
    np.testing.assert_allclose(handle(plant, context, quanser.end_effector)[:2], point, atol=1e-12)
    assert q[1] > 0  # elbow on one side, inside the joint range


@pytest.mark.parametrize("point", [(0.88, -0.04, -0.1), (1.12, 0.04, -0.1), (1.0, 0.05, -0.05)])
def test_phantom_inverse_kinematics_keeps_the_elbow_up(plant_and_robots, point):
    plant, _, phantom = plant_and_robots
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, phantom.model, phantom.joint_positions_for(np.array(point)))
    np.testing.assert_allclose(handle(plant, context, phantom.end_effector), point, atol=1e-12)
    elbow = plant.CalcPointsPositions(
        context, plant.GetFrameByName("forearm", phantom.model), np.zeros(3), plant.world_frame()
    ).ravel()
    assert elbow[2] > point[2]


def test_out_of_reach_is_a_clear_error(plant_and_robots):
    _, quanser, phantom = plant_and_robots
    with pytest.raises(ValueError, match="outside the robot's reach"):
        quanser.joint_positions_for(np.array([0.0, 0.5]))
    with pytest.raises(ValueError, match="outside the robot's reach"):
        phantom.joint_positions_for(np.array([1.0, 0.5, -0.1]))


def test_a_robot_by_url_gets_its_start_pose_from_drake_inverse_kinematics(plant_and_robots):
    _, quanser, _ = plant_and_robots
    plant = MultibodyPlant(time_step=1e-3)
    url = model_url("quanser_rehab.urdf")
    robot = EndEffectorRobot.add_to(plant, RobotDescription(url, end_effector_frame="handle"))
    plant.Finalize()
    for point in [(-0.16, -0.06), (0.16, 0.04), (0.0, 0.1)]:
        q = robot.joint_positions_for(np.array(point))
        np.testing.assert_allclose(q, quanser.joint_positions_for(np.array(point)), atol=1e-12)
    with pytest.raises(ValueError, match="outside the robot's reach"):
        robot.joint_positions_for(np.array([0.0, 0.5]))


def test_the_thesis_robots_are_data_their_lengths_read_from_the_model_files():
    """No length or base is written in Python: the Quanser's handle at zero joint angles is
    where its URDF puts it (base 0.45 m behind the origin, links 0.35 m, stretched along x)."""
    plant = MultibodyPlant(time_step=1e-3)
    quanser = QuanserRehabRobot.add_to(plant)
    plant.Finalize()
    assert isinstance(quanser, EndEffectorRobot)
    np.testing.assert_allclose(
        handle(plant, plant.CreateDefaultContext(), quanser.end_effector), [0.7, -0.45, 0.0]
    )


def test_a_wrong_length_of_ik_start_is_named(plant_and_robots):
    plant = MultibodyPlant(time_step=1e-3)
    url = model_url("quanser_rehab.urdf")
    robot = EndEffectorRobot.add_to(plant, RobotDescription(url, "handle", ik_start=(0.1,)))
    plant.Finalize()
    with pytest.raises(ValueError, match="robot.ik_start: 1 values for 2 joint positions"):
        robot.joint_positions_for(np.array([0.0, 0.0]))
