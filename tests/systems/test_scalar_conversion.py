"""Every smooth LeafSystem converts to AutoDiffXd, and its AutoDiffXd derivatives (of the
discrete update and of every output, with respect to every input and state) match central
finite differences of the float system; the float copy gives the same values."""

import numpy as np
import pytest
from fixtures.synthetic import straight_reach_gmr
from pydrake.autodiffutils import AutoDiffXd, ExtractGradient, ExtractValue, InitializeAutoDiff
from pydrake.systems.framework import PortDataType

from lfd_drake.analysis.campaign import learned_fields
from lfd_drake.learning import TnvicParameters
from lfd_drake.systems.controllers.gmr_trajectory_source import GmrTrajectorySource
from lfd_drake.systems.controllers.potential_field_force import PotentialFieldForce
from lfd_drake.systems.controllers.tangential_normal_impedance import (
    ImpedanceParameters,
    TangentialNormalImpedance,
)
from lfd_drake.systems.controllers.teleoperation import DirectForceReflection, MasterToSlave
from lfd_drake.systems.controllers.tnvic import Tnvic
from lfd_drake.systems.controllers.velocity_field_controller import (
    TankParameters,
    VelocityFieldController,
)
from lfd_drake.systems.environment.friction import FrictionParameters, JointFriction
from lfd_drake.systems.environment.pick_and_place import Box, PickAndPlaceMonitor
from lfd_drake.systems.environment.walls import StiffWall, ViscousEnvironment
from lfd_drake.systems.humans import (
    SampledReference,
    Spring,
    SpringArrayPatient,
    TensPatient,
    Therapist,
    Tremor,
    WorstCasePatient,
)
from lfd_drake.systems.safety.fault_injection import FaultInjection, SignalFault
from lfd_drake.systems.safety.limits import ForceLimit
from lfd_drake.systems.safety.plausibility import PlausibleReading, ReadingBounds
from lfd_drake.systems.task_space import CartesianForceToJointTorque, EndEffectorState


def _evaluate(system, inputs: dict, state, t, scalar=float):
    """[the discrete update of every state group (when there is one); the time derivatives (when
    there is continuous state, which then ends ``state``); every vector output]."""
    context = system.CreateDefaultContext()
    context.SetTime(t if scalar is float else AutoDiffXd(t))
    for name, value in inputs.items():
        system.GetInputPort(name).FixValue(context, value)
    parts = []
    continuous = context.num_continuous_states()
    if continuous:
        context.SetContinuousState(state[-continuous:])
        state = state[:-continuous]
    if state is not None and len(state):  # the flat state over the groups, in order
        groups, offset = context.num_discrete_state_groups(), 0
        for g in range(groups):
            size = context.get_discrete_state(g).size()
            context.SetDiscreteState(g, state[offset : offset + size])
            offset += size
        update = system.EvalUniquePeriodicDiscreteUpdate(context)
        parts += [update.get_vector(g).CopyToVector() for g in range(groups)]
    if continuous:
        parts.append(system.EvalTimeDerivatives(context).CopyToVector())
    ports = [system.get_output_port(i) for i in range(system.num_output_ports())]
    parts += [p.Eval(context) for p in ports if p.get_data_type() == PortDataType.kVectorValued]
    return np.concatenate(parts)


def _split(z, inputs: dict, state):
    out, offset = {}, 0
    for name, value in inputs.items():
        out[name] = z[offset : offset + len(value)]
        offset += len(value)
    return out, (None if state is None else z[offset:])


def check_derivatives(system, inputs: dict, state=None, t=0.0, carries=True):
    """AutoDiffXd derivatives of ``system`` against central differences of the float one."""
    inputs = {k: np.asarray(v, float) for k, v in inputs.items()}
    z = np.concatenate([*inputs.values(), *([] if state is None else [np.asarray(state, float)])])
    converted = system.ToAutoDiffXd()
    result = _evaluate(converted, *_split(InitializeAutoDiff(z), inputs, state), t, AutoDiffXd)
    values, drake = ExtractValue(result).ravel(), ExtractGradient(result)
    np.testing.assert_allclose(values, _evaluate(system, *_split(z, inputs, state), t), atol=0)
    ours = np.zeros_like(drake)
    for j in range(z.size):
        step = 1e-6 * max(1e-3, abs(z[j]))
        plus, minus = z.copy(), z.copy()
        plus[j] += step
        minus[j] -= step
        ours[:, j] = (
            _evaluate(system, *_split(plus, inputs, state), t)
            - _evaluate(system, *_split(minus, inputs, state), t)
        ) / (2.0 * step)
    np.testing.assert_allclose(drake, ours, atol=1e-6 * max(1.0, np.abs(drake).max()), rtol=1e-5)
    assert (np.abs(drake).max() > 1e-3) == carries  # derivatives that carry something
    return drake


TNVIC_INPUTS = {
    "patient_force": [3.0, -2.0],
    "target": [0.02, 0.01],
    "frame": [0.6, 0.8],
    "covariance": [2e-5, 3e-6, 3e-6, 1e-5],
}


# The patient force's plausibility in each T–N law's state: the last reading (2), steps since the
# last implausible one, started; the last reading within range (near this one, (3, −2)), and 1.
FORCE_PLAUSIBILITY = [2.99, -2.01, 100.0, 1.0, 2.99, -2.01, 1.0]


def tnvic_state(start: bool = False):
    state = np.zeros(12)
    state[:6] = [0.004, -0.002, 0.025, 0.012, 0.1, -0.05]
    state[11] = float(start)
    return np.concatenate([state, FORCE_PLAUSIBILITY])


@pytest.mark.parametrize("start", [False, True])
def test_tnvic(start):
    drake = check_derivatives(Tnvic(TnvicParameters(), 1e-3), TNVIC_INPUTS, tnvic_state(start))
    # The patient force moves the deviation (row 0, column 0): (1 − a)/k, a = exp(−h/τ).
    assert abs(drake[0, 0]) > 1e-7


def test_tangential_normal_impedance():
    state = np.zeros(10)
    state[:8] = [0.01, 0.005, -0.02, 0.03, 0.03, 0.02, 0.1, -0.05]  # x̃_TN, ẋ̃_TN, x_des, ẋ_des
    state = np.concatenate([state, FORCE_PLAUSIBILITY])
    inputs = {k: TNVIC_INPUTS[k] for k in ("patient_force", "target", "frame")}
    check_derivatives(
        TangentialNormalImpedance(ImpedanceParameters.table_3_1("N<T", 2.0)), inputs, state
    )


@pytest.mark.parametrize("t", [3.0, 3.0004, 20.0])
def test_gmr_source(t):
    """Inside the time range (at an update time and between), and past it where the frame
    is held: then the held angle's derivative carries on."""
    source = GmrTrajectorySource(straight_reach_gmr(), (0.0, 11.0))
    context = source.CreateDefaultContext()
    groups = range(context.num_discrete_state_groups())
    state = np.concatenate([context.get_discrete_state(g).CopyToVector() for g in groups])
    state[8:11] = [0.3, np.cos(0.3), np.sin(0.3)]
    drake = check_derivatives(source, {}, state, t)
    moving = t < 11.0
    assert drake[8, 8] == (0.0 if moving else 1.0)


def test_end_effector_state(robot_plant):
    plant, robot = robot_plant
    check_derivatives(
        EndEffectorState(plant, robot.end_effector), {"plant_state": [0.3, 1.2, 0.1, -0.2]}
    )


@pytest.mark.parametrize("force", [[3.0, -5.0], [60.0, 20.0]])  # below and over the limit
@pytest.mark.parametrize("v", [[0.1, -0.2], [5.0, -4.0]])  # below and over the speed limit
def test_force_to_joint_torque(robot_plant, force, v):
    plant, robot = robot_plant
    check_derivatives(
        CartesianForceToJointTorque(plant, robot.end_effector, ForceLimit(40.0)),
        {"plant_state": [0.3, 1.2, *v], "force": force},
        state=[0.0] * 4,  # the Jacobian's, torque's, fault flag's and speed limit's constant states
    )


STATE = [0.02, -0.01, 0.05, 0.03]


def test_tens_patient():
    patient = TensPatient(goal=(0.1, 0.02), arm_damping=8.0, muscle_stiffness=30.0)
    check_derivatives(patient, {"end_effector_state": STATE}, t=0.4)


def test_tens_patient_at_its_force_limit():
    patient = TensPatient(goal=(1.0, 0.0), max_intent_force=9.0, max_force=5.0, tremor=Tremor())
    check_derivatives(patient, {"end_effector_state": STATE}, t=0.3)


def test_therapist():
    times = np.linspace(0.0, 2.0, 201)
    reference = SampledReference(times, np.column_stack([0.1 * times, 0.02 * times**2]))
    therapist = Therapist(reference, stiffness=600.0, damping=15.0, max_force=40.0)
    check_derivatives(therapist, {"end_effector_state": STATE}, t=0.7)


def test_spring_array_patient():
    child = SpringArrayPatient((Spring((0.098, -0.0244), 14.0), Spring((-0.1, -0.12), 9.0, 0.01)))
    check_derivatives(child, {"end_effector_state": STATE})


def test_worst_case_patient():
    check_derivatives(WorstCasePatient([7.07, -7.07]), {"frame": [0.6, 0.8]})


def test_master_to_slave():
    check_derivatives(MasterToSlave([0.1, -0.2], 0.05), {"master_state": STATE})


def test_direct_force_reflection():
    check_derivatives(DirectForceReflection(ForceLimit(40.0), 1.5), {"slave_force": [30.0, 20.0]})


@pytest.mark.parametrize("state", [[0.02, 0.011, 0.05, 0.03], [0.02, 0.011, 0.05, -3.0]])
def test_stiff_wall(state):
    """Penetrating and pushing; penetrating but leaving fast enough that it does not pull."""
    wall = StiffWall([0.0, 1.0], 0.01)
    drake = check_derivatives(wall, {"end_effector_state": state}, carries=state[3] > 0)
    assert np.all(drake == 0.0) == (state[3] < 0)


@pytest.mark.parametrize("section_2", [None, (0.01, 30.0), (0.03, 30.0)])  # x₁ = 0.02
def test_viscous_environment(section_2):
    environment = ViscousEnvironment(8.0, 2, section_2)
    check_derivatives(environment, {"end_effector_state": STATE}, state=[0.0])  # its constant


def test_pick_and_place_monitor_is_logic():
    """Converts; the AutoDiffXd copy picks the token as the float one does, and its logic
    state carries no derivative."""
    monitor = PickAndPlaceMonitor(Box((0.02, -0.01), 0.015), Box((0.1, 0.0)))
    z = np.concatenate([STATE, [0.0, 0.0, np.nan]])
    inputs = {"slave_state": STATE}
    result = _evaluate(
        monitor.ToAutoDiffXd(), *_split(InitializeAutoDiff(z), inputs, z[4:]), 0.2, AutoDiffXd
    )
    expected = _evaluate(monitor, *_split(z, inputs, z[4:]), 0.2)
    np.testing.assert_array_equal(ExtractValue(result).ravel(), expected)
    assert expected[0] == 1.0  # the coil is energised in A
    update = ExtractGradient(result)[:3]  # the next state; the outputs copy the current one
    assert np.all(update[np.isfinite(update)] == 0.0)


@pytest.fixture(scope="module")
def fields():
    return learned_fields()


def _near_the_path(potential, velocity_along=(0.03, 0.01)):
    x = potential.samples[30] + np.array([0.003, -0.002])
    return np.concatenate([x, velocity_along])


def test_potential_field_force(fields):
    """F_b = ψ'(U) F_pot of the learned, bounded field; its derivative is −∇²U_b."""
    potential, _ = fields
    system = PotentialFieldForce(potential)
    state = _near_the_path(potential)
    drake = check_derivatives(system, {"end_effector_state": state, "sensor_fault": [0.0]})
    force_rows = drake[0:2, :2]  # ∂F/∂x (the force comes first)
    np.testing.assert_allclose(force_rows, force_rows.T, rtol=1e-6, atol=1e-9)  # a Hessian


@pytest.mark.parametrize("level", [19.98, 10.0, 0.02])  # nearly full, half, nearly empty
def test_velocity_field_controller(fields, level):
    """F_vel, the per-step record (held: S̄ − S_k ends it) and the tank's rate (the
    Integrator's continuous state), against finite
    differences, with the tank in its full switch band, half full and in its empty band."""
    potential, velocity = fields
    tank = TankParameters(capacity=20.0, initial_level=min(level, 20.0))
    system = VelocityFieldController(velocity, tank)
    state = _near_the_path(potential)
    x_k = state[:2] - 1e-3 * state[2:]
    record = np.concatenate(
        [x_k, [-0.6, -0.2], [0.5, 0.1], [1.0, -2.0], [0.01, level, 1.0, 1.0, 20.0 - level]]
    )
    inputs = {
        "end_effector_state": state,
        "sensor_fault": [0.0],
        "potential": [0.0105],
        "potential_force": [1.0, -2.0],
    }
    check_derivatives(system, inputs, np.concatenate([record, [level]]))


def test_plausible_reading_passes_a_plausible_reading_with_its_derivative():
    guard = PlausibleReading(ReadingBounds.end_effector_state((-0.3, -0.2), (0.3, 0.2), 2.0))
    drake = check_derivatives(guard, {"measured": STATE}, [*STATE, 100.0, 1.0])  # not holding
    np.testing.assert_array_equal(drake[:4, :4], np.eye(4))  # the held reading is this one


def test_fault_injection_replaces_the_faulted_components():
    fault = SignalFault("end_effector_velocity", 0.1, 0.2, 5.0)
    injection = FaultInjection(4, [(fault, slice(2, 4))])
    drake = check_derivatives(injection, {"true": STATE}, t=0.15)
    np.testing.assert_array_equal(drake, np.diag([1.0, 1.0, 0.0, 0.0]))


def test_joint_friction():
    """Stribeck, Coulomb (smoothed) and viscous friction, near and away from rest."""
    parameters = FrictionParameters(coulomb=0.1, static=0.3, viscous=2.0)
    friction = JointFriction(parameters, 2, 2)
    check_derivatives(friction, {"plant_state": [0.3, 1.2, 0.01, -0.05]}, state=[0.0])  # constant
