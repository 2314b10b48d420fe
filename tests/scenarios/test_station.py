"""The station every rig starts from: robots as data in one plant, each with its end-effector
state from the plant, and a robot that is not fully actuated refused by name."""

import re
from pathlib import Path

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.systems.framework import DiagramBuilder

from lfd_drake.robots import PHANTOM, QUANSER, RobotDescription
from lfd_drake.scenarios.station import Station

ARM = Path(__file__).resolve().parents[1] / "table_arm.urdf"  # not a shipped robot


def test_robots_share_one_plant_each_with_its_end_effector_state():
    builder = DiagramBuilder()
    arm = RobotDescription(str(ARM), "tool")
    station = Station.add_to(
        builder,
        {"child": arm, "slave": PHANTOM},
        plant_config=MultibodyPlantConfig(time_step=0.002),
        state_names={"child": "arm_state"},
    )
    assert station.time_step == 0.002 and set(station.robots) == {"child", "slave"}
    diagram = builder.Build()
    assert diagram.GetSubsystemByName("arm_state") is station.end_effector["child"]
    assert diagram.GetSubsystemByName("slave_state") is station.end_effector["slave"]
    context = diagram.CreateDefaultContext()
    plant = station.plant
    robot = station.robots["child"]
    goal = np.array([0.0, -0.05])  # in the play area, 0.45 m from the arm's base
    q = robot.joint_positions_for(goal)
    plant.SetPositions(plant.GetMyMutableContextFromRoot(context), robot.model, q)
    state = station.end_effector["child"]
    x = state.state_port.Eval(state.GetMyContextFromRoot(context))
    np.testing.assert_allclose(x[:2], goal, atol=1e-6)  # the kinematics are the plant's
    np.testing.assert_allclose(x[2:], 0.0)


def test_a_robot_without_an_actuator_per_joint_is_refused(tmp_path):
    text = ARM.read_text()
    one_motor = re.sub(
        r'<transmission type="SimpleTransmission" name="t2">.*?</transmission>',
        "",
        text,
        flags=re.S,
    )
    model = tmp_path / "one_motor.urdf"
    model.write_text(one_motor)
    with pytest.raises(ValueError, match=r"robot.model \(robot, .*one_motor.urdf\): 2 joint"):
        Station.add_to(DiagramBuilder(), {"robot": RobotDescription(str(model), "tool")})
    Station.add_to(DiagramBuilder(), {"robot": QUANSER})  # the shipped one is fully actuated
