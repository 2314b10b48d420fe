"""While a reading is implausible, the guard stands in the plant's own joint-path reading for
it (p(q), J q̇): the controllers act on that estimate as healthy, and hold their safe output
(damping kept) only while the guard is blind, with no finite estimate."""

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


def reading_after(guard, measured, fallback=None, blind=False):
    simulator = Simulator(guard)
    context = simulator.get_mutable_context()
    guard.measured_port.FixValue(context, measured)
    if fallback is not None:
        guard.fallback_port.FixValue(context, fallback)
    simulator.AdvanceTo(0.005)
    outputs = guard.reading_port.Eval(context), guard.fault_port.Eval(context)[0]
    return (*outputs, guard.blind_port.Eval(context)[0]) if blind else outputs


GOOD = [0.05, 0.02, 0.3, -0.1]


def test_with_a_finite_estimate_the_guard_is_never_blind():
    """A position out of range: the joints' p(q) stands in (before, the last plausible value
    did, and the controllers switched the potential off and froze the tank); fault is set
    for the record, blind is not. Without a finite estimate it is blind, and the position
    holds its last plausible value."""
    guard = PlausibleReading(BOUNDS, fallback=True)
    joints = [0.051, 0.019, 0.31, -0.1]
    reading, fault, blind = reading_after(guard, [np.nan, 0.02, 0.3, -0.1], joints, True)
    np.testing.assert_array_equal(reading, [0.051, 0.02, 0.3, -0.1])
    assert (fault, blind) == (1.0, 0.0)
    no_estimate = [np.nan, 0.019, 0.31, -0.1]
    reading, fault, blind = reading_after(guard, [np.nan, 0.02, 0.3, -0.1], no_estimate, True)
    assert reading[0] == 0.0 and (fault, blind) == (1.0, 1.0)  # held: nothing plausible yet
    assert reading_after(guard, GOOD, joints, True)[1:] == (0.0, 0.0)


def test_without_a_fallback_the_guard_is_blind_for_as_long_as_it_is_faulted():
    guard = PlausibleReading(BOUNDS, hold_time=0.05, period=1e-3)
    simulator = Simulator(guard)
    context = simulator.get_mutable_context()
    port = guard.measured_port.FixValue(context, GOOD)
    simulator.AdvanceTo(0.01)
    port.GetMutableData().set_value(np.array(FAST))
    simulator.AdvanceTo(0.012)
    port.GetMutableData().set_value(np.array(GOOD))
    seen = []
    for t in (0.013, 0.04, 0.07):  # in the fault's hold, still in it, after it
        simulator.AdvanceTo(t)
        seen.append((guard.fault_port.Eval(context)[0], guard.blind_port.Eval(context)[0]))
    assert seen == [(1.0, 1.0), (1.0, 1.0), (0.0, 0.0)]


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
    velocity 0.3 m/s off J q̇: both inside their ranges, both faults by consistency, and the
    joints' p(q) and J q̇ stand in for them."""
    guard = PlausibleReading(BOUNDS, fallback=True, consistency=CONSISTENCY)
    joints = [0.05, 0.02, 0.3, -0.1]
    reading, fault = reading_after(guard, [0.0, 0.0, 0.3, -0.1], joints)
    assert fault == 1.0
    np.testing.assert_array_equal(reading, joints)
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


def test_a_position_change_its_velocity_does_not_explain_is_a_fault():
    """With ``rate``: the position reading against its own velocity over the step. Moving by
    v h passes; a 3 mm step in 1 ms (3 m/s where the velocity reads 0.3) is a fault, and the
    joints' p(q) stands in; so is a reading stuck while the velocity says 0.3 m/s."""
    guard = PlausibleReading(BOUNDS, period=1e-3, fallback=True, rate=0.1)
    simulator = Simulator(guard)
    context = simulator.get_mutable_context()
    x, v = np.array([0.05, 0.02]), np.array([0.3, -0.1])
    measured = guard.measured_port.FixValue(context, [*x, *v])
    joints = guard.fallback_port.FixValue(context, [*x, *v])
    seen = []
    for step, shown in ((1, 0.0), (2, 0.0), (3, 0.003), (4, -1.0)):  # -1: stuck at the last
        simulator.AdvanceTo((step - 0.5) * 1e-3)  # the update at (step − 1) ms has run
        true = x + v * step * 1e-3
        reading = true + shown if shown >= 0.0 else seen[-1][2]
        simulator.AdvanceTo(step * 1e-3 - 1e-4)
        measured.GetMutableData().set_value(np.concatenate([reading, v]))
        joints.GetMutableData().set_value(np.concatenate([true, v]))
        seen.append(
            (
                guard.fault_port.Eval(context)[0],
                guard.reading_port.Eval(context)[:2].copy(),
                reading,
            )
        )
        if step == 3:
            np.testing.assert_allclose(seen[-1][1], true)  # p(q) stands in for the jump
    assert [fault for fault, _, _ in seen[:2]] == [0.0, 0.0]  # moving as its velocity says
    assert seen[2][0] == 1.0 and seen[3][0] == 1.0  # the jump; then stuck


def test_rate_needs_the_fallback_a_state_and_a_tolerance():
    with pytest.raises(ValueError, match="rate needs the fallback"):
        PlausibleReading(BOUNDS, rate=0.1)
    with pytest.raises(ValueError, match="rate needs the fallback"):
        PlausibleReading(BOUNDS, fallback=True, rate=0.0)
    with pytest.raises(ValueError, match="rate needs the fallback"):
        PlausibleReading(ReadingBounds.force(100.0, 3), fallback=True, rate=0.1)
