import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from lfd_drake.station.teleoperation_rig import TeleoperationRig
from lfd_drake.systems.controllers.position_controller import PidGains
from lfd_drake.systems.controllers.teleoperation import DirectForceReflection, MasterToSlave
from lfd_drake.systems.environment.walls import StiffWall
from lfd_drake.systems.safety.limits import ForceLimit

OFFSET, PLANE = (1.0, 0.0), -0.10


def test_slave_desired_state_is_the_master_state_in_the_play_plane():
    link = MasterToSlave(OFFSET, PLANE)
    context = link.CreateDefaultContext()
    link.master_state_port.FixValue(context, [0.02, -0.03, 0.1, 0.2])
    np.testing.assert_allclose(
        link.slave_desired_state_port.Eval(context), [1.02, -0.03, PLANE, 0.1, 0.2, 0.0]
    )
    np.testing.assert_allclose(link.to_master([1.02, -0.03]), [0.02, -0.03])


def test_reflection_passes_the_slave_force_clamps_it_and_faults_on_nan():
    reflection = DirectForceReflection(ForceLimit(max_norm=10.0))
    context = reflection.CreateDefaultContext()
    reflection.slave_force_port.FixValue(context, [3.0, -4.0])
    np.testing.assert_allclose(reflection.master_force_port.Eval(context), [3.0, -4.0])
    reflection.slave_force_port.FixValue(context, [30.0, 40.0])
    np.testing.assert_allclose(reflection.master_force_port.Eval(context), [6.0, 8.0])
    assert reflection.fault_port.Eval(context)[0] == 0.0
    reflection.slave_force_port.FixValue(context, [np.nan, 0.0])
    np.testing.assert_array_equal(reflection.master_force_port.Eval(context), [0.0, 0.0])
    assert reflection.fault_port.Eval(context)[0] == 1.0


def test_stiff_wall_pushes_back_only_when_penetrated():
    wall = StiffWall((1.0, 0.0), offset=1.0, stiffness=1000.0, damping=10.0)
    context = wall.CreateDefaultContext()
    wall.end_effector_state_port.FixValue(context, [0.99, 0.0, 0.5, 0.0])
    np.testing.assert_array_equal(wall.force_port.Eval(context), [0.0, 0.0])
    wall.end_effector_state_port.FixValue(context, [1.002, 0.0, 0.1, 0.0])
    np.testing.assert_allclose(wall.force_port.Eval(context), [-(1000 * 0.002 + 10 * 0.1), 0.0])
    wall.end_effector_state_port.FixValue(context, [1.0001, 0.0, -1.0, 0.0])  # leaving fast
    np.testing.assert_array_equal(wall.force_port.Eval(context), [0.0, 0.0])  # never pulls


def test_slave_holds_its_play_plane_against_gravity_while_the_master_rests():
    builder = DiagramBuilder()
    rig = TeleoperationRig.add_to(builder, OFFSET, PLANE, PidGains(2000.0, 10000.0, 40.0))
    still = builder.AddSystem(ConstantVectorSource([0.0, 0.0]))
    rig.child_acts_on_master(builder, still.get_output_port())
    rig.finish_human_forces(builder)
    rig.master_passive(builder)
    diagram = builder.Build()
    simulator = rig.simulator(diagram, (0.02, -0.01))
    simulator.AdvanceTo(2.0)
    plant_context = rig.plant.GetMyContextFromRoot(simulator.get_context())
    stylus = rig.plant.CalcPointsPositions(
        plant_context, rig.slave.end_effector, np.zeros(3), rig.plant.world_frame()
    ).ravel()
    np.testing.assert_allclose(stylus, [1.02, -0.01, PLANE], atol=1e-5)


@pytest.fixture(scope="module")
def wall_contact():
    """DFR: a 5 N push on the master drives the slave into a stiff wall at x = 1.03."""
    builder = DiagramBuilder()
    rig = TeleoperationRig.add_to(builder, OFFSET, PLANE, PidGains(2000.0, 10000.0, 40.0))
    push = builder.AddSystem(ConstantVectorSource([5.0, 0.0]))
    rig.child_acts_on_master(builder, push.get_output_port())
    wall = builder.AddSystem(StiffWall((1.0, 0.0), 1.03, 5000.0, 20.0))
    builder.Connect(rig.slave_state_port, wall.end_effector_state_port)
    rig.acts_on_slave(builder, wall.force_port)
    rig.finish_human_forces(builder)
    reflection = rig.reflect_to_master(builder, wall.force_port)
    logs = [
        LogVectorOutput(port, builder, 1e-3)
        for port in (
            rig.master_state_port,
            rig.slave_state_port,
            wall.force_port,
            reflection.master_force_port,
        )
    ]
    simulator = rig.simulator(builder.Build(), (0.0, 0.0))
    simulator.AdvanceTo(4.0)
    return [log.FindLog(simulator.get_context()).data().T for log in logs]


def test_dfr_is_transparent_in_a_stiff_contact(wall_contact):
    master, slave, wall, reflected = wall_contact
    # The slave stops at the wall: 5 N / 5000 N/m = 1 mm in, and the master stops with it.
    np.testing.assert_allclose(slave[-1, 0], 1.031, atol=1e-5)
    error = np.linalg.norm(master[-500:, :2] + OFFSET - slave[-500:, :2], axis=1)
    assert error.max() < 1e-6
    # The child feels the wall: the reflected force equals the force at the slave and
    # balances the push.
    np.testing.assert_allclose(reflected, wall, atol=1e-12)
    np.testing.assert_allclose(reflected[-1], [-5.0, 0.0], atol=1e-3)


def _recomputed_when(port, context, change) -> bool:
    """Whether ``port``'s cached value is out of date after ``change(context)``."""
    port.Eval(context)
    change(context)
    return port.cache_entry().is_out_of_date(context)


def test_the_link_and_the_reflection_are_computed_once_per_reading_not_per_time():
    # An output declared on all sources is computed again at each change of time: twice per
    # step in a closed loop (the integrator's stage and the discrete update).
    link = MasterToSlave(OFFSET, PLANE)
    reflection = DirectForceReflection(ForceLimit(max_norm=10.0))
    for system, port_name, value in (
        (link, "slave_desired_state", [0.1, 0.0, 0.2, 0.0]),
        (reflection, "master_force", [1.0, 2.0]),
        (reflection, "fault", [1.0, 2.0]),
    ):
        context = system.CreateDefaultContext()
        port = system.GetOutputPort(port_name)
        system.get_input_port(0).FixValue(context, value)
        assert not _recomputed_when(port, context, lambda c: c.SetTime(c.get_time() + 1e-3))
        reading = system.get_input_port(0)
        again = [v + 0.01 for v in value]
        assert _recomputed_when(port, context, lambda c, r=reading, a=again: r.FixValue(c, a))
