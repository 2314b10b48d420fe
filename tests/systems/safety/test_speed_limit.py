"""The station's speed limit: damping above a speed, within what the force limit leaves of
the command, on the plant's own velocity; it only removes energy."""

import numpy as np
import pytest

from lfd_drake.systems.safety.limits import ForceLimit, SafetyLimits, SpeedLimit
from lfd_drake.systems.task_space import CartesianForceToJointTorque, FrameKinematics

Q = np.array([0.4, 1.1])


def task_force(robot_plant, command, velocity, speed_limit=SpeedLimit(), limit=ForceLimit()):
    """(the task-space force the command path applies, its speed_limit_power, ẋ) with the
    robot at Q moving at the joint velocity that gives the end-effector ``velocity``."""
    plant, robot = robot_plant
    kinematics = FrameKinematics(plant, robot.end_effector)
    _, jacobian, _ = kinematics.evaluate(plant.CreateDefaultContext(), np.concatenate([Q, [0, 0]]))
    v = np.linalg.solve(jacobian, velocity)
    system = CartesianForceToJointTorque(
        plant, robot.end_effector, limit, kinematics=kinematics, speed_limit=speed_limit
    )
    context = system.CreateDefaultContext()
    system.plant_state_port.FixValue(context, np.concatenate([Q, v]))
    system.force_port.FixValue(context, command)
    applied = np.linalg.solve(jacobian.T, system.torque_port.Eval(context))
    return applied, system.speed_limit_power_port.Eval(context)[0], jacobian @ v


def test_below_the_speed_the_command_is_unchanged(robot_plant):
    applied, power, _ = task_force(robot_plant, [3.0, -4.0], [0.6, 0.7])  # 0.92 m/s
    np.testing.assert_allclose(applied, [3.0, -4.0], atol=1e-12)
    assert power == 0.0


def test_above_the_speed_it_damps_against_the_motion(robot_plant):
    velocity = np.array([1.2, -0.9])  # 1.5 m/s: 0.5 m/s above the 1 m/s limit
    applied, power, measured = task_force(robot_plant, [0.0, 0.0], velocity, SpeedLimit(1.0, 20.0))
    np.testing.assert_allclose(measured, velocity, atol=1e-12)
    expected = -20.0 * (1.5 - 1.0) * velocity / 1.5  # 10 N against the motion
    np.testing.assert_allclose(applied, expected, atol=1e-9)
    assert power == pytest.approx(expected @ velocity) and power < 0.0


def test_it_takes_only_what_the_force_limit_leaves(robot_plant):
    velocity = np.array([3.0, 0.0])  # 200 N s/m × 2 m/s would be 400 N
    command = np.array([0.0, 30.0])
    applied, power, _ = task_force(robot_plant, command, velocity)
    np.testing.assert_allclose(applied[1], 30.0, atol=1e-9)  # the assistance as computed
    assert applied[0] == pytest.approx(-10.0)  # the 10 N the 40 N limit leaves
    assert np.linalg.norm(applied) <= 40.0 + 1e-9
    at_the_limit, power, _ = task_force(robot_plant, [0.0, 50.0], velocity)  # clamped to 40
    np.testing.assert_allclose(at_the_limit, [0.0, 40.0], atol=1e-9)
    assert power == pytest.approx(0.0, abs=1e-9)


def test_zero_damping_turns_it_off(robot_plant):
    applied, power, _ = task_force(robot_plant, [1.0, 2.0], [2.0, 1.0], SpeedLimit(1.0, 0.0))
    np.testing.assert_allclose(applied, [1.0, 2.0], atol=1e-12)
    assert power == 0.0


def test_a_speed_limit_at_or_above_the_plausible_speed_is_refused():
    with pytest.raises(ValueError, match=r"safety.speed_limit.speed \(2.0 m/s\) must be below"):
        SafetyLimits(max_speed=2.0, speed_limit=SpeedLimit(2.0))
    with pytest.raises(ValueError, match="speed_limit.damping"):
        SpeedLimit(1.0, -1.0)
    with pytest.raises(ValueError, match="speed_limit.speed"):
        SpeedLimit(float("nan"))
