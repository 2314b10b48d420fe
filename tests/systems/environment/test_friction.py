import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from lfd_drake.station.quanser_rig import QuanserRig, configured_simulator
from lfd_drake.systems.environment.friction import FrictionParameters, JointFriction

FRICTION = FrictionParameters(
    coulomb=0.1, static=0.3, stribeck_speed=0.02, smoothing_speed=0.002, viscous=2.0
)


def test_friction_only_dissipates_and_follows_the_stribeck_law():
    speeds = np.linspace(-2.0, 2.0, 4001)
    torque = FRICTION.torque(speeds)
    assert np.all(speeds * torque <= 0.0)  # q̇ τ ≤ 0 at every speed
    np.testing.assert_allclose(FRICTION.torque(-speeds), -torque)  # odd in q̇
    # Near rest (a few smoothing speeds) the static level, far from it Coulomb plus viscous.
    assert FRICTION.torque(np.array([0.01]))[0] == pytest.approx(-0.29, abs=0.02)
    assert FRICTION.torque(np.array([1.0]))[0] == pytest.approx(-(0.1 + 2.0), abs=1e-6)
    assert FRICTION.torque(np.array([0.0]))[0] == 0.0


def test_the_friction_system_reports_its_power():
    system = JointFriction(FRICTION, 2, 2)
    context = system.CreateDefaultContext()
    system.plant_state_port.FixValue(context, [0.3, 1.0, 0.5, -0.2])
    torque = system.torque_port.Eval(context)
    np.testing.assert_allclose(torque, FRICTION.torque(np.array([0.5, -0.2])))
    power = system.power_port.Eval(context)[0]
    assert power == pytest.approx(float(np.array([0.5, -0.2]) @ torque))
    assert power < 0.0


def test_the_friction_system_runs_in_cpp():
    """Its law is Drake expressions: a simulated step calls no Python."""
    from pydrake.systems.analysis import Simulator

    from lfd_drake.analysis.bench import python_callbacks

    builder = DiagramBuilder()
    friction = builder.AddSystem(JointFriction(FRICTION, 2, 2))
    state = builder.AddSystem(ConstantVectorSource([0.3, 1.0, 0.5, -0.2]))
    builder.Connect(state.get_output_port(), friction.plant_state_port)
    logger = LogVectorOutput(friction.torque_port, builder, 1e-3)
    simulator = Simulator(builder.Build())
    assert python_callbacks(lambda: simulator.AdvanceTo(0.01)) == 0
    torques = logger.FindLog(simulator.get_context()).data()
    assert torques.shape == (2, 11)
    np.testing.assert_allclose(torques[:, -1], FRICTION.torque(np.array([0.5, -0.2])))


def test_a_moving_robot_with_friction_loses_the_energy_friction_reports():
    builder = DiagramBuilder()
    rig = QuanserRig.add_to(builder, 1e-3, friction=FRICTION)
    still = builder.AddSystem(ConstantVectorSource(np.zeros(2)))
    rig.connect_human_forces(builder, still.get_output_port())
    rig.make_passive(builder)
    power = LogVectorOutput(rig.station.output("friction_power"), builder, 1e-3)
    diagram = builder.Build()
    simulator = configured_simulator(diagram, 1e-3, "explicit_euler")
    context = simulator.get_mutable_context()
    plant_context = rig.plant.GetMyMutableContextFromRoot(context)
    rig.plant.SetPositions(plant_context, rig.robot.joint_positions_for(np.array([0.0, 0.0])))
    rig.plant.SetVelocities(plant_context, [0.5, -0.5])
    start = rig.plant.CalcKineticEnergy(plant_context)
    simulator.AdvanceTo(1.0)
    end = rig.plant.CalcKineticEnergy(rig.plant.GetMyContextFromRoot(context))
    dissipated = -float(np.sum(power.FindLog(context).data())) * 1e-3
    assert end < 0.05 * start  # friction (and the joints' own damping) stop the arm
    assert np.all(power.FindLog(context).data() <= 0.0)
    # Friction takes most of what was lost; the URDF's joint damping (0.1 N m s/rad) the rest.
    assert 0.6 * (start - end) < dissipated < 1.05 * (start - end)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"coulomb": -1.0}, "coulomb must be ≥ 0"),
        ({"viscous": -1.0}, "viscous must be ≥ 0"),
        ({"stribeck_speed": 0.0}, "stribeck_speed must be > 0"),
        ({"coulomb": 0.5, "static": 0.2}, "static .* must be ≥ coulomb"),
    ],
)
def test_bad_friction_parameters_are_rejected(kwargs, message):
    with pytest.raises(ValueError, match=message):
        FrictionParameters(**kwargs)
