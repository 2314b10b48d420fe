"""The station every rig starts from: robots as data in one plant, each with its end-effector
state from the plant, and a robot that is not fully actuated refused by name."""

import re
from pathlib import Path

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from lfd_drake.station.robots import PHANTOM, QUANSER, RobotDescription
from lfd_drake.station.station import Station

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
    inside = diagram.GetSubsystemByName("station")
    assert inside is station.diagram
    assert inside.GetSubsystemByName("arm_state") is station.end_effector["child"]
    assert inside.GetSubsystemByName("slave_state") is station.end_effector["slave"]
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


def test_the_station_exports_named_ports_that_act_on_the_plant():
    """An applied force in and actuation in move the robot by τ = Jᵀ F; the exported states
    are the plant's."""
    builder = DiagramBuilder()
    arm = RobotDescription(str(ARM), "tool")
    station = Station.add_to(builder, {"child": arm})
    force = np.array([3.0, -2.0])
    source = builder.AddSystem(ConstantVectorSource(force))
    builder.Connect(source.get_output_port(), station.input("child.applied_force"))
    zero = builder.AddSystem(ConstantVectorSource(np.zeros(2)))
    builder.Connect(zero.get_output_port(), station.input("child.actuation"))
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant, robot = station.plant, station.robots["child"]
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetPositions(plant_context, robot.joint_positions_for(np.array([0.0, -0.05])))
    own = station.diagram.GetMyContextFromRoot(context)
    p, jacobian, _ = station.output("child.end_effector_kinematics").Eval(own).result
    # the C++ state and the Python kinematics are the same plant's, to rounding
    np.testing.assert_allclose(
        station.output("child.end_effector_state").Eval(own)[:2], p, rtol=0, atol=1e-15
    )
    np.testing.assert_allclose(p, [0.0, -0.05], atol=1e-6)
    applied = plant.get_applied_generalized_force_input_port().Eval(plant_context)
    np.testing.assert_allclose(applied, jacobian.T @ force, atol=1e-12)
    np.testing.assert_allclose(
        station.output("child.joint_state").Eval(own),
        plant.GetPositionsAndVelocities(plant_context),
    )
    with pytest.raises(KeyError, match="no port 'child.force'.*child.applied_force"):
        station.input("child.force")


def test_a_robot_on_its_own_axes_gives_its_plane_state_split_off_the_same_evaluation():
    builder = DiagramBuilder()
    station = Station.add_to(builder, {"slave": PHANTOM}, axes={"slave": (2, 0, 1)})
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant, robot = station.plant, station.robots["slave"]
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetPositions(plant_context, robot.model, [0.2, -0.4, 1.3])
    plant.SetVelocities(plant_context, robot.model, [0.5, -0.3, 0.2])
    whole = station.output("slave.end_effector_state_on_axes").Eval(
        station.diagram.GetMyContextFromRoot(context)
    )
    plane = station.output("slave.end_effector_state").Eval(
        station.diagram.GetMyContextFromRoot(context)
    )
    assert whole.shape == (6,) and np.abs(whole[3:]).max() > 0.01
    assert plane.tolist() == [whole[1], whole[2], whole[4], whole[5]]  # x, y; ẋ, ẏ
    frame = robot.end_effector
    p = frame.CalcPoseInWorld(plant_context).translation()
    np.testing.assert_allclose(whole[:3], [p[2], p[0], p[1]], atol=1e-12)


def test_a_robot_on_axes_without_the_plane_is_refused():
    with pytest.raises(ValueError, match=r"axes\['slave'\] must hold the plane's axes"):
        Station.add_to(DiagramBuilder(), {"slave": PHANTOM}, axes={"slave": (0, 2)})
