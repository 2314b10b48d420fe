import numpy as np
import pytest
from fixtures.kinematics import forward_kinematics

from lfd_drake.systems.safety.limits import ForceLimit
from lfd_drake.systems.task_space import CartesianForceToJointTorque, EndEffectorState


@pytest.mark.parametrize("q, v", [([0.3, 1.2], [0.5, -0.2]), ([1.4, 0.7], [-1.0, 0.3])])
def test_end_effector_state_matches_kinematics(robot_plant, q, v):
    plant, robot = robot_plant
    system = EndEffectorState(plant, robot.end_effector)
    context = system.CreateDefaultContext()
    system.plant_state_port.FixValue(context, np.concatenate([q, v]))
    state = system.state_port.Eval(context)
    np.testing.assert_allclose(state[:2], forward_kinematics(q), atol=1e-12)
    step = 1e-7
    numeric = (
        forward_kinematics(np.add(q, step * np.array(v)))
        - forward_kinematics(np.subtract(q, step * np.array(v)))
    ) / (2 * step)
    np.testing.assert_allclose(state[2:], numeric, atol=1e-7)


def test_joint_torque_is_the_virtual_work_of_the_force(robot_plant):
    plant, robot = robot_plant
    system = CartesianForceToJointTorque(plant, robot.end_effector, limit=None)
    context = system.CreateDefaultContext()
    q = np.array([0.4, 1.1])
    force = np.array([3.0, -2.0])
    system.plant_state_port.FixValue(context, np.concatenate([q, np.zeros(2)]))
    system.force_port.FixValue(context, force)
    step = 1e-7
    expected = [
        force @ (forward_kinematics(q + step * e) - forward_kinematics(q - step * e)) / (2 * step)
        for e in np.eye(2)
    ]
    np.testing.assert_allclose(system.torque_port.Eval(context), expected, atol=1e-7)
    assert system.fault_port.Eval(context)[0] == 0.0


def test_command_force_is_clamped_and_nan_is_a_fault(robot_plant):
    plant, robot = robot_plant
    limited = CartesianForceToJointTorque(plant, robot.end_effector, ForceLimit(max_norm=5.0))
    free = CartesianForceToJointTorque(plant, robot.end_effector, limit=None)
    contexts = [s.CreateDefaultContext() for s in (limited, free)]
    for system, context in zip((limited, free), contexts, strict=True):
        system.plant_state_port.FixValue(context, [0.4, 1.1, 0.0, 0.0])
    limited.force_port.FixValue(contexts[0], [30.0, 40.0])  # |F| = 50 N → 5 N
    free.force_port.FixValue(contexts[1], [3.0, 4.0])
    np.testing.assert_allclose(
        limited.torque_port.Eval(contexts[0]), free.torque_port.Eval(contexts[1])
    )
    limited.force_port.FixValue(contexts[0], [np.nan, 1.0])
    np.testing.assert_array_equal(limited.torque_port.Eval(contexts[0]), [0.0, 0.0])
    assert limited.fault_port.Eval(contexts[0])[0] == 1.0


def test_force_limit_must_be_positive():
    with pytest.raises(ValueError, match="max_norm"):
        ForceLimit(max_norm=0.0)


@pytest.mark.parametrize(
    "force",
    [[3.0, 4.0], [30.0, 40.0], [-1e3, 2.0], [np.inf, 0.0], [1e200, 1e200], [np.nan, 1.0]],
)
def test_the_cpp_clamp_is_the_force_limits_clamp(robot_plant, force):
    """The command path's C++ clamp (ForceLimit.clamp_expression) gives what ForceLimit.clamp
    gives: unchanged within the limit, scaled onto it beyond, zero when not finite (fault)."""
    plant, robot = robot_plant
    limit = ForceLimit(max_norm=5.0)
    limited = CartesianForceToJointTorque(plant, robot.end_effector, limit)
    free = CartesianForceToJointTorque(plant, robot.end_effector, limit=None)
    contexts = [s.CreateDefaultContext() for s in (limited, free)]
    for system, context in zip((limited, free), contexts, strict=True):
        system.plant_state_port.FixValue(context, [0.4, 1.1, 0.0, 0.0])
    limited.force_port.FixValue(contexts[0], force)
    with np.errstate(over="ignore"):  # 1e200² overflows: a norm that is not finite
        free.force_port.FixValue(contexts[1], limit.clamp(np.array(force)))
        finite = bool(np.isfinite(np.sqrt(np.dot(force, force))))
    np.testing.assert_allclose(
        limited.torque_port.Eval(contexts[0]), free.torque_port.Eval(contexts[1]), rtol=1e-15
    )
    assert limited.fault_port.Eval(contexts[0])[0] == (0.0 if finite else 1.0)


def test_the_reachable_box_is_where_the_quanser_can_be(robot_plant):
    """The box every position of the end effector falls in, over the joints' limits: it holds
    the workspace and the far reach of the arms (docs/passivity_and_safety.md gives it)."""
    from lfd_drake.systems.safety.limits import SafetyLimits
    from lfd_drake.systems.task_space import FrameKinematics

    plant, robot = robot_plant
    lower, upper = FrameKinematics(plant, robot.end_effector).reachable_box()
    np.testing.assert_allclose(lower, [-0.70, -1.15], atol=5e-3)
    np.testing.assert_allclose(upper, [0.70, 0.25], atol=5e-3)
    safety = SafetyLimits()
    assert np.all(lower < safety.checked_lower) and np.all(safety.checked_upper < upper)
    context = plant.CreateDefaultContext()
    rng = np.random.default_rng(0)
    low, high = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
    for q in rng.uniform(low, high, size=(200, 2)):  # any pose, off the grid, is inside
        plant.SetPositions(context, q)
        p = plant.CalcPointsPositions(context, robot.end_effector, np.zeros(3), plant.world_frame())
        assert np.all(lower - safety.margin <= p[:2, 0]) and np.all(
            p[:2, 0] <= upper + safety.margin
        )
