"""Passivity of the chapter 5 controller, checked by simulation (docs/passivity_and_safety.md,
"Passivity of the discrete loop").

The monitor books the work the discrete plant received, Σ τ_kᵀ(q_k+1 − q_k), against
V = kinetic energy + U + S at the same steps, and the tank pays for the energy the controller
delivered over each step: the margin is ≥ 0 to rounding (TOL = 1e-9 J) at every step size.
"""

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import PrismaticJoint, SpatialInertia, UnitInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import ConstantValueSource, ConstantVectorSource, LogVectorOutput

from lfd_drake.learning.arc_length import resample_by_arc_length
from lfd_drake.learning.potential_field import PotentialFieldParameters, learn_potential_field
from lfd_drake.learning.velocity_field import VelocityField
from lfd_drake.station.field_assistance import add_field_assistance
from lfd_drake.station.quanser_rig import QuanserRig, configured_simulator
from lfd_drake.systems.controllers.velocity_field_controller import TankParameters
from lfd_drake.systems.environment.walls import ViscousEnvironment
from lfd_drake.systems.safety.limits import ForceLimit, SafetyLimits, WorkspaceBox
from lfd_drake.systems.safety.passivity_monitor import PassivityMonitor
from lfd_drake.systems.task_space import CartesianForceToJointTorque, EndEffectorState

TOL = 1e-9


@pytest.fixture(scope="module")
def fields(reach):
    parameters = PotentialFieldParameters(samples=100)
    demo = reach()
    potential = learn_potential_field([demo], parameters)
    velocity = VelocityField.from_demonstrations([resample_by_arc_length(demo, 100)], 0.02, 0.03)
    return potential, velocity


class RandomPatient(LeafSystem):
    """A seeded patient force: four sinusoids of random amplitude (≤ ~6 N), frequency, phase."""

    def __init__(self, seed):
        super().__init__()
        rng = np.random.default_rng(seed)
        self.amplitude = rng.normal(0.0, 3.0, size=(4, 2))
        self.frequency = rng.uniform(0.2, 3.0, size=4)
        self.phase = rng.uniform(0.0, 2 * np.pi, size=4)
        self.DeclareVectorOutputPort("force", 2, self._calc)

    def _calc(self, context, output):
        wave = np.sin(2 * np.pi * self.frequency * context.get_time() + self.phase)
        output.SetFromVector(wave @ self.amplitude)


def assisted(fields, start, tank, time_step=1e-3, damping=5.0, patient=None, duration=8.0):
    potential, velocity = fields
    builder = DiagramBuilder()
    rig = QuanserRig.add_to(builder, time_step, sampled_output_ports=False)
    environment = builder.AddSystem(ViscousEnvironment(damping))
    builder.Connect(rig.state_port, environment.end_effector_state_port)
    ports = [environment.force_port] + (
        [builder.AddSystem(patient).get_output_port()] if patient else []
    )
    port = rig.connect_human_forces(builder, *ports)
    assistance = add_field_assistance(builder, rig, potential, velocity, tank, port)
    energy = LogVectorOutput(assistance.monitor.energy_port, builder, time_step)
    tank_level = LogVectorOutput(assistance.velocity.tank_level_port, builder, time_step)
    state = LogVectorOutput(rig.state_port, builder, time_step)
    simulator = rig.simulator(builder.Build(), start, "runge_kutta2")
    simulator.AdvanceTo(duration)
    context = simulator.get_context()
    return {
        "energy": energy.FindLog(context).data().T,
        "tank": tank_level.FindLog(context).data()[0],
        "state": state.FindLog(context).data().T,
    }


@pytest.mark.parametrize("seed", range(4))
def test_passive_under_seeded_random_patient_forces(fields, seed):
    tank = TankParameters(capacity=2.0, initial_level=0.5)
    run = assisted(fields, (-0.1, 0.0), tank, patient=RandomPatient(seed))
    assert run["energy"][:, 2].min() >= -TOL
    assert run["tank"].min() >= -1e-9 and run["tank"].max() <= 2.0 + 1e-9


def empty_tank_heavy_damping(fields, law, time_step):
    """The robot slowed by 40 N·s/m while the tank starts empty: tracking must be paid for."""
    tank = TankParameters(
        tangential_damping=40.0, normal_damping=5.0, initial_level=0.0, gamma_law=law
    )
    return assisted(fields, (-0.1, 0.0), tank, time_step=time_step, damping=40.0, duration=6.0)


@pytest.mark.parametrize("time_step", [2e-3, 1e-3, 5e-4])
def test_the_printed_gamma_law_is_not_passive_and_the_corrected_one_is(fields, time_step):
    corrected = empty_tank_heavy_damping(fields, "corrected", time_step)
    printed = empty_tank_heavy_damping(fields, "thesis", time_step)
    assert corrected["energy"][:, 2].min() >= -TOL
    # Measured −0.0150 J at each step: with the tank empty the printed law pushes along the
    # field (γ = 1 for Z > 0) with energy the tank does not have.
    assert printed["energy"][:, 2].min() < -0.01
    assert printed["tank"].min() >= -1e-9  # the tank itself stays in [0, S̄]


@pytest.mark.parametrize(
    "start", [(-0.1, 0.0), (-0.12, 0.05), (-0.05, -0.04), (0.0, 0.1), (0.05, -0.02), (0.12, 0.03)]
)
def test_with_no_human_the_robot_converges_to_the_target(fields, start):
    run = assisted(fields, start, TankParameters(), damping=0.0, duration=10.0)
    final = run["state"][-1, :2]
    assert np.linalg.norm(final - fields[0].target) < 1e-3
    assert run["energy"][:, 2].min() >= -TOL


class PointMassRig:
    """A 3-D point mass on three prismatic joints (gravity off), with the rig interface the
    field assistance needs."""

    def __init__(self, builder, time_step=1e-3):
        plant, _ = AddMultibodyPlant(
            MultibodyPlantConfig(time_step=time_step, use_sampled_output_ports=False), builder
        )
        inertia = SpatialInertia(1.0, np.zeros(3), UnitInertia.SolidSphere(0.02))
        bodies = [plant.AddRigidBody(f"link_{i}", inertia) for i in range(3)]
        parent = plant.world_frame()
        for i, (body, axis) in enumerate(zip(bodies, np.eye(3), strict=True)):
            joint = plant.AddJoint(PrismaticJoint(f"slide_{i}", parent, body.body_frame(), axis))
            plant.AddJointActuator(f"motor_{i}", joint)
            parent = body.body_frame()
        plant.mutable_gravity_field().set_gravity_vector(np.zeros(3))
        plant.Finalize()
        self.plant, self.frame, self.time_step = plant, bodies[-1].body_frame(), time_step
        self.end_effector = builder.AddSystem(EndEffectorState(plant, self.frame, (0, 1, 2)))
        builder.Connect(plant.get_state_output_port(), self.end_effector.plant_state_port)
        self.state_port = self.end_effector.state_port
        self.plant_state_port = plant.get_state_output_port()

    def command_force(self, builder, force_port, limit: ForceLimit = ForceLimit()):
        command = builder.AddSystem(
            CartesianForceToJointTorque(self.plant, self.frame, limit, (0, 1, 2))
        )
        builder.Connect(self.plant.get_state_output_port(), command.plant_state_port)
        builder.Connect(force_port, command.force_port)
        builder.Connect(command.torque_port, self.plant.get_actuation_input_port())


@pytest.mark.parametrize("start", [(-0.1, 0.0, 0.0), (-0.05, 0.05, 0.02), (0.05, -0.02, -0.03)])
def test_a_three_dimensional_field_converges_too(reach, start):
    demo = reach(3)
    potential = learn_potential_field([demo], PotentialFieldParameters(samples=80))
    velocity = VelocityField.from_demonstrations([resample_by_arc_length(demo, 80)], 0.02, 0.03)
    builder = DiagramBuilder()
    rig = PointMassRig(builder)
    environment = builder.AddSystem(ViscousEnvironment(5.0, dimension=3))
    builder.Connect(rig.state_port, environment.end_effector_state_port)
    environment_torque = builder.AddSystem(
        CartesianForceToJointTorque(rig.plant, rig.frame, None, (0, 1, 2))
    )
    builder.Connect(environment.force_port, environment_torque.force_port)
    builder.Connect(rig.plant_state_port, environment_torque.plant_state_port)
    builder.Connect(
        environment_torque.torque_port, rig.plant.get_applied_generalized_force_input_port()
    )
    safety = SafetyLimits(workspace=WorkspaceBox((-0.25,) * 3, (0.25,) * 3))
    assistance = add_field_assistance(
        builder, rig, potential, velocity, TankParameters(), environment.force_port, safety=safety
    )
    energy = LogVectorOutput(assistance.monitor.energy_port, builder, 1e-3)
    simulator = configured_simulator(builder.Build(), 1e-3, "runge_kutta2")
    context = simulator.get_mutable_context()
    rig.plant.SetPositions(rig.plant.GetMyMutableContextFromRoot(context), np.asarray(start))
    simulator.AdvanceTo(10.0)
    final = rig.plant.GetPositions(rig.plant.GetMyContextFromRoot(context))
    assert np.linalg.norm(final - potential.target) < 1e-3
    assert energy.FindLog(context).data()[2].min() >= -TOL


class Push(LeafSystem):
    """A constant push (N)."""

    def __init__(self, force):
        super().__init__()
        self.DeclareVectorOutputPort("force", 2, lambda c, o: o.SetFromVector(force))


def test_the_tank_pays_for_a_clipped_potential_force(fields):
    """With the field's clamp engaged (a 10 N limit, a 15 N push away from the path), the
    storage U grows faster than the work done against the clipped force; the tank pays the
    difference, so the loop stays passive while the tank lasts."""
    potential, velocity = fields
    builder = DiagramBuilder()
    rig = QuanserRig.add_to(builder, 1e-3, sampled_output_ports=False)
    push = builder.AddSystem(Push(np.array([0.0, -15.0])))
    environment = builder.AddSystem(ViscousEnvironment(20.0))
    builder.Connect(rig.state_port, environment.end_effector_state_port)
    port = rig.connect_human_forces(builder, push.get_output_port(), environment.force_port)
    tank = TankParameters(capacity=5.0, initial_level=5.0)
    assistance = add_field_assistance(
        builder, rig, potential, velocity, tank, port, ForceLimit(10.0)
    )
    energy = LogVectorOutput(assistance.monitor.energy_port, builder, 1e-3)
    force = LogVectorOutput(assistance.potential.force_port, builder, 1e-3)
    level = LogVectorOutput(assistance.velocity.tank_level_port, builder, 1e-3)
    simulator = rig.simulator(builder.Build(), (0.0, 0.06), "runge_kutta2")
    simulator.AdvanceTo(0.8)  # the push leaves the checked workspace (a fault) at 0.82 s
    context = simulator.get_context()
    assert not assistance.reading.fault_port.Eval(assistance.reading.GetMyContextFromRoot(context))[
        0
    ]
    clipped = np.linalg.norm(force.FindLog(context).data(), axis=0) >= 10.0 - 1e-9
    tank_level = level.FindLog(context).data()[0]
    assert clipped.mean() > 0.5  # the clamp was engaged most of the time
    assert tank_level[-1] < tank_level[0] - 0.01  # and the tank paid for it
    assert energy.FindLog(context).data()[2].min() >= -TOL


class Wave(LeafSystem):
    """A force that changes at every step: 3-D sinusoids (N)."""

    def __init__(self):
        super().__init__()
        amplitude, frequency = np.array([3.0, -2.0, 1.0]), np.array([7.0, 11.0, 5.0])
        self.DeclareVectorOutputPort(
            "force", 3, lambda c, o: o.SetFromVector(amplitude * np.sin(frequency * c.get_time()))
        )


class Flat:
    """A field with U = 0 everywhere: the storage is the kinetic energy alone."""

    def potential_and_force(self, x):
        return 0.0, np.zeros(3)


def test_the_monitor_books_each_step_s_force_over_that_step():
    """On three prismatic joints (J = I, so τ = F), the work the monitor books up to step m is
    Σ_{k < m} F_kᵀ (q_k+1 − q_k) with F_k the force the plant held over step k, to rounding:
    the force of the step after (one step out of phase) is off by ≈ 1e-3 J here."""
    h = 1e-3
    builder = DiagramBuilder()
    rig = PointMassRig(builder, h)
    wave = builder.AddSystem(Wave())
    builder.Connect(wave.get_output_port(), rig.plant.get_actuation_input_port())
    monitor = builder.AddSystem(PassivityMonitor(rig.plant, rig.end_effector.kinematics, h))
    builder.Connect(rig.plant.get_state_output_port(), monitor.plant_state_port)
    builder.Connect(wave.get_output_port(), monitor.port_force_port)
    for port, source in (
        (monitor.tank_level_port, ConstantVectorSource([0.0])),
        (monitor.field_port, ConstantValueSource(AbstractValue.Make(Flat()))),
        (monitor.potential_at_port, ConstantVectorSource([np.nan] * 4)),  # never the true x
    ):
        builder.Connect(builder.AddSystem(source).get_output_port(), port)
    logs = [
        LogVectorOutput(port, builder, h)
        for port in (rig.plant.get_state_output_port(), wave.get_output_port(), monitor.energy_port)
    ]
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(0.5)
    state, force, energy = (log.FindLog(simulator.get_context()).data().T for log in logs)
    steps = np.einsum("ki,ki->k", force[:-1], np.diff(state[:, :3], axis=0))
    booked = np.concatenate([[0.0], np.cumsum(steps)])  # through q_m
    work = energy[1:, 1]  # logged at t_m+1: the update at t_m booked through q_m
    assert np.abs(work).max() > 0.1
    np.testing.assert_allclose(work, booked[:-1], rtol=0, atol=1e-12)
