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
