"""While a velocity reading is implausible, the damping stays on: the guard stands in the
plant's own joint-path reading for it (zero only when that is not finite either)."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from lfd_drake.learning.arc_length import resample_by_arc_length
from lfd_drake.learning.velocity_field import VelocityField
from lfd_drake.systems.controllers.velocity_field_controller import (
    TankParameters,
    VelocityFieldController,
)
from lfd_drake.systems.safety.limits import ForceLimit
from lfd_drake.systems.safety.plausibility import PlausibleReading, ReadingBounds

BOUNDS = ReadingBounds.end_effector_state((-0.3, -0.2), (0.3, 0.2), 2.0)
FAST = [0.05, 0.02, 2.4, -1.0]  # 2.4 m/s along x1: past the 2 m/s bound, a real push


def reading_after(guard, measured, fallback=None):
    simulator = Simulator(guard)
    context = simulator.get_mutable_context()
    guard.measured_port.FixValue(context, measured)
    if fallback is not None:
        guard.fallback_port.FixValue(context, fallback)
    simulator.AdvanceTo(0.005)
    return guard.reading_port.Eval(context), guard.fault_port.Eval(context)[0]


def test_without_a_fallback_an_implausible_velocity_reads_zero():
    reading, fault = reading_after(PlausibleReading(BOUNDS), FAST)
    np.testing.assert_array_equal(reading, [0.05, 0.02, 0.0, -1.0])
    assert fault == 1.0


def test_with_a_fallback_the_joint_path_stands_in_for_the_implausible_velocity():
    guard = PlausibleReading(BOUNDS, fallback=True)
    joints = [0.051, 0.019, 2.39, -0.99]
    reading, fault = reading_after(guard, FAST, joints)
    np.testing.assert_array_equal(reading, [0.05, 0.02, 2.39, -1.0])  # only the bad component
    assert fault == 1.0
    reading, _ = reading_after(guard, [0.05, 0.02, np.nan, -1.0], [0.05, 0.02, np.nan, -1.0])
    np.testing.assert_array_equal(reading, [0.05, 0.02, 0.0, -1.0])  # no finite stand-in: zero
    plausible = [0.05, 0.02, 0.3, -0.1]
    reading, fault = reading_after(guard, plausible, joints)
    np.testing.assert_array_equal(reading, plausible)  # a plausible reading passes as it is
    assert fault == 0.0


@pytest.fixture(scope="module")
def guarded_controller(reach):
    field = VelocityField.from_demonstrations([resample_by_arc_length(reach(), 100)], 0.02, 0.03)
    builder = DiagramBuilder()
    guard = builder.AddSystem(PlausibleReading(BOUNDS, fallback=True))
    controller = builder.AddSystem(VelocityFieldController(field, TankParameters()))
    builder.Connect(guard.reading_port, controller.end_effector_state_port)
    builder.Connect(guard.fault_port, controller.sensor_fault_port)
    for port in (guard.measured_port, guard.fallback_port):
        builder.ExportInput(port, port.get_name())
    for port in (controller.potential_port, controller.potential_force_port):
        builder.ExportInput(port, port.get_name())
    builder.ExportOutput(controller.force_port, "force")
    builder.ExportOutput(controller.fault_port, "fault")
    return builder.Build()


def test_the_controller_keeps_damping_a_robot_pushed_past_the_speed_bound(guarded_controller):
    diagram = guarded_controller
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    for name, value in (
        ("measured", FAST),
        ("fallback", FAST),
        ("potential", [0.0]),
        ("potential_force", [0.0, 0.0]),
    ):
        diagram.GetInputPort(name).FixValue(context, value)
    simulator.AdvanceTo(0.005)
    force = diagram.GetOutputPort("force").Eval(context)
    assert diagram.GetOutputPort("fault").Eval(context)[0] == 1.0
    damping = -TankParameters().normal_damping * np.array(FAST[2:])  # −c_N ẋ on the real speed
    limit = ForceLimit().max_norm
    np.testing.assert_allclose(force, damping * min(1.0, limit / np.linalg.norm(damping)))
    assert force @ np.array(FAST[2:]) < -0.99 * limit * np.linalg.norm(FAST[2:])  # dissipates


def test_the_hold_lasts_hold_time_after_the_last_bad_reading_and_not_a_step_more():
    """One bad sample at t = 0 s, then plausible ones: at every plant step (the event times
    the next updates read the fault at) the fault is held for 50 ms, to the step."""
    guard = PlausibleReading(BOUNDS, hold_time=0.05, period=1e-3)
    simulator = Simulator(guard)
    context = simulator.get_mutable_context()
    port = guard.measured_port.FixValue(context, FAST)
    simulator.AdvanceTo(1e-4)  # the step at t = 0 s reads the bad sample
    port.GetMutableData().set_value(np.array([0.05, 0.02, 0.3, -0.1]))  # plausible from now
    faults = []
    for step in range(1, 60):
        simulator.AdvanceTo(step * 1e-3)
        faults.append(guard.fault_port.Eval(context)[0])
    assert faults == [1.0] * 49 + [0.0] * 10  # t = 1 … 49 ms held, released at 50 ms


def test_within_a_step_the_fault_does_not_depend_on_time():
    """The fault over a step is the state's (judged at the step's end, as the next updates see
    it), so Drake evaluates it once for all of an integrator's stages: the step from 49 ms,
    the hold's last, reads the same at every time in it (a time-dependent fault read 1 at its
    start and 0 at its end)."""
    guard = PlausibleReading(BOUNDS, hold_time=0.05, period=1e-3)
    simulator = Simulator(guard)
    context = simulator.get_mutable_context()
    port = guard.measured_port.FixValue(context, FAST)
    simulator.Initialize()
    port.GetMutableData().set_value(np.array([0.05, 0.02, 0.3, -0.1]))
    simulator.AdvanceTo(0.0495)  # the update at 49 ms has run
    within = []
    for t in (0.049, 0.0495, 0.05):
        context.SetTime(t)
        within.append(guard.fault_port.Eval(context)[0])
    assert within == [0.0, 0.0, 0.0]


CONSISTENCY = (0.005, 0.005, 0.1, 0.1)  # m, m, m/s, m/s: SafetyLimits' defaults


def test_a_reading_the_joints_contradict_is_a_fault_even_inside_its_bounds():
    """A position stuck at (0, 0) while the joints put the robot at (0.05, 0.02), and a
    velocity 0.3 m/s off J q̇: both inside their ranges, both faults by consistency. The
    position holds its last plausible value (here the start's), the velocity takes J q̇."""
    guard = PlausibleReading(BOUNDS, fallback=True, consistency=CONSISTENCY)
    joints = [0.05, 0.02, 0.3, -0.1]
    reading, fault = reading_after(guard, [0.0, 0.0, 0.3, -0.1], joints)
    assert fault == 1.0
    np.testing.assert_array_equal(reading[2:], [0.3, -0.1])
    reading, fault = reading_after(guard, [0.05, 0.02, 0.6, -0.1], joints)
    assert fault == 1.0 and reading[2] == 0.3  # J q̇ stands in
    within = [0.053, 0.018, 0.35, -0.05]  # 3 mm and 0.07 m/s from the joints: the same robot
    reading, fault = reading_after(guard, within, joints)
    assert fault == 0.0
    np.testing.assert_array_equal(reading, within)
    unchecked = PlausibleReading(BOUNDS, fallback=True)  # without consistency: not seen
    assert reading_after(unchecked, [0.0, 0.0, 0.3, -0.1], joints)[1] == 0.0


def test_consistency_needs_the_fallback_and_a_tolerance_per_component():
    with pytest.raises(ValueError, match="consistency needs the fallback"):
        PlausibleReading(BOUNDS, consistency=CONSISTENCY)
    with pytest.raises(ValueError, match="consistency needs the fallback"):
        PlausibleReading(BOUNDS, fallback=True, consistency=(0.01,))
    with pytest.raises(ValueError, match="finite and > 0"):
        PlausibleReading(BOUNDS, fallback=True, consistency=(0.0, 0.01, 0.1, 0.1))
