import numpy as np
import pytest

from lfd_drake.systems.humans import (
    PracticingPatient,
    SampledReference,
    TensPatient,
    Therapist,
    Tremor,
    WorstCasePatient,
)


def force_of(system, state, t=0.0):
    context = system.CreateDefaultContext()
    context.SetTime(t)
    system.end_effector_state_port.FixValue(context, np.asarray(state, float))
    return system.force_port.Eval(context)


def test_tens_patient_pulls_towards_its_goal_with_a_saturated_intent():
    patient = TensPatient(
        goal=(0.1, 0.0),
        intent_gain=60.0,
        max_intent_force=6.0,
        arm_damping=0.0,
        tremor=Tremor(amplitude=0.0),
    )
    np.testing.assert_allclose(force_of(patient, [0.0, 0.0, 0.0, 0.0]), [6.0, 0.0])  # 60·0.1 = 6
    np.testing.assert_allclose(force_of(patient, [0.09, 0.0, 0.0, 0.0]), [0.6, 0.0])


def test_tens_patient_total_force_never_exceeds_its_maximum():
    patient = TensPatient(
        goal=(1.0, 1.0),
        max_intent_force=9.0,
        arm_damping=50.0,
        tremor=Tremor(amplitude=5.0, frequency=3.0),
        max_force=10.0,
    )
    rng = np.random.default_rng(0)
    for _ in range(50):
        state = rng.normal(scale=[0.1, 0.1, 0.5, 0.5])
        assert np.linalg.norm(force_of(patient, state, t=rng.uniform(0, 5))) <= 10.0 + 1e-12


def test_a_practising_patient_adds_its_own_grip_to_the_tens_patient_within_its_limit():
    tens = {"goal": (0.1, 0.0), "arm_damping": 2.0, "tremor": Tremor(amplitude=1.0)}
    reference = SampledReference(np.array([0.0, 10.0]), np.array([[0.0, 0.05], [0.0, 0.05]]))
    rng = np.random.default_rng(1)
    for _ in range(20):
        state, t = rng.normal(scale=[0.05, 0.05, 0.2, 0.2]), rng.uniform(0.1, 5)
        alone = force_of(TensPatient(**tens), state, t)
        # Without effort it is the TENS patient, to the last digit.
        np.testing.assert_array_equal(force_of(PracticingPatient(**tens), state, t), alone)
        grip = 150.0 * (np.array([0.0, 0.05]) - state[:2]) - 10.0 * state[2:]
        grip *= min(1.0, 3.0 / np.linalg.norm(grip))
        practising = PracticingPatient(**tens, reference=reference, effort_force=3.0)
        total = alone + grip
        total *= min(1.0, 10.0 / np.linalg.norm(total))
        np.testing.assert_allclose(force_of(practising, state, t), total, rtol=1e-12)
    with pytest.raises(ValueError, match="reference"):
        PracticingPatient(**tens, effort_force=1.0)


def test_tremor_is_a_sinusoid_along_its_direction():
    tremor = Tremor(amplitude=2.0, frequency=4.0, phase=0.3, direction=(0.0, 3.0))
    t = np.linspace(0.0, 1.0, 7)
    forces = np.array([tremor.force(ti) for ti in t])
    np.testing.assert_allclose(forces[:, 0], 0.0)
    np.testing.assert_allclose(forces[:, 1], 2.0 * np.sin(2 * np.pi * 4.0 * t + 0.3))


def test_therapist_corrects_towards_the_reference_and_saturates():
    times = np.linspace(0.0, 2.0, 201)
    reference = SampledReference(times, np.column_stack([0.1 * times, np.zeros_like(times)]))
    therapist = Therapist(reference, stiffness=100.0, damping=10.0, max_force=40.0)
    # 100 N/m · (−1 cm) across, and 10 N·s/m · 0.1 m/s along (the robot is at rest).
    np.testing.assert_allclose(
        force_of(therapist, [0.15, 0.01, 0, 0], t=1.5), [1.0, -1.0], atol=1e-9
    )
    far = force_of(therapist, [5.0, 0.0, 0, 0], t=1.0)
    np.testing.assert_allclose(np.linalg.norm(far), 40.0)
    # Before and after the reference: its end points, at rest.
    position, velocity = reference(-1.0)
    np.testing.assert_array_equal(position, [0.0, 0.0])
    np.testing.assert_array_equal(velocity, [0.0, 0.0])
    np.testing.assert_allclose(reference(1.5)[1], [0.1, 0.0])


@pytest.mark.parametrize("angle", [0.0, 0.7, -2.0])
def test_worst_case_force_is_fixed_in_the_tangential_normal_frame(angle):
    patient = WorstCasePatient([7.07, -7.07])
    context = patient.CreateDefaultContext()
    patient.frame_port.FixValue(context, [np.cos(angle), np.sin(angle)])
    world = patient.force_port.Eval(context)
    rotation = np.array([[np.cos(angle), np.sin(angle)], [-np.sin(angle), np.cos(angle)]])
    np.testing.assert_allclose(rotation @ world, [7.07, -7.07], atol=1e-12)


def test_spring_array_is_passive_and_settles_at_its_equilibrium():
    from lfd_drake.systems.humans import Spring, SpringArrayPatient

    child = SpringArrayPatient(
        (Spring((0.1, 0.0), 10.0), Spring((-0.1, 0.05), 30.0), Spring((0.0, -0.2), 5.0, 0.05)),
        arm_damping=2.0,
    )
    equilibrium = child.equilibrium()
    np.testing.assert_allclose(child.force(0.0, equilibrium, np.zeros(2)), 0.0, atol=1e-9)
    # Zero-rest springs alone: the stiffness-weighted mean of the anchors.
    simple = SpringArrayPatient((Spring((0.1, 0.0), 10.0), Spring((-0.1, 0.2), 30.0)), 0.0)
    np.testing.assert_allclose(simple.equilibrium(), [-0.05, 0.15], atol=1e-12)
    np.testing.assert_allclose(
        force_of(simple, [0.0, 0.0, 0.0, 0.0]), [10 * 0.1 - 30 * 0.1, 30 * 0.2]
    )
    # The damping only ever takes energy out.
    np.testing.assert_allclose(force_of(child, [*equilibrium, 0.3, -0.1]), [-0.6, 0.2], atol=1e-9)
    with pytest.raises(ValueError, match="at least one spring"):
        SpringArrayPatient(())


def test_a_sampled_reference_interpolates_each_coordinate_as_numpy_does():
    times = np.linspace(0.0, 2.0, 2001)
    positions = np.column_stack([np.sin(times), times**2, np.cos(3 * times)])
    reference = SampledReference(times, positions)
    for t in (0.0005, 0.3337, 1.25, 1.9999):
        position, velocity = reference(t)
        assert position.tolist() == [np.interp(t, times, c) for c in positions.T]
        assert velocity.tolist() == [np.interp(t, times, c) for c in reference.velocities.T]
    start, rest = reference(-1.0)
    assert start.tolist() == positions[0].tolist() and not rest.any()
    assert reference(5.0)[0].tolist() == positions[-1].tolist()


def test_the_worst_case_force_is_computed_once_per_frame_reading_not_per_time():
    patient = WorstCasePatient([1.0, 2.0])
    context = patient.CreateDefaultContext()
    patient.frame_port.FixValue(context, [1.0, 0.0])
    patient.force_port.Eval(context)
    context.SetTime(1.0)
    assert not patient.force_port.cache_entry().is_out_of_date(context)
    patient.set_force(context, [3.0, 4.0])
    assert patient.force_port.cache_entry().is_out_of_date(context)
    assert patient.force_port.Eval(context).tolist() == [3.0, 4.0]


def test_a_practising_spring_patient_adds_its_own_effort_along_the_learned_movement(reach):
    from lfd_drake.learning.arc_length import resample_by_arc_length
    from lfd_drake.learning.velocity_field import VelocityField
    from lfd_drake.scalar import value
    from lfd_drake.systems.humans import PracticingSpringPatient, Spring, SpringArrayPatient

    springs = (Spring((-0.2, 0.0), 8.0), Spring((0.0, -0.1), 4.0, 0.02))
    intent = VelocityField.from_demonstrations([resample_by_arc_length(reach(), 80)], 0.02, 0.03)
    alone = SpringArrayPatient(springs, 2.0)
    patient = PracticingSpringPatient(springs, 2.0)
    x, v = intent.samples[30], np.array([0.01, 0.0])
    state = [*x, *v]
    # Without effort it is the spring array, to the last bit.
    np.testing.assert_array_equal(force_of(patient, state), force_of(alone, state))
    context = patient.CreateDefaultContext()
    patient.end_effector_state_port.FixValue(context, state)
    patient.set_human(context, springs, 2.0, intent, 1.5, 60.0, 300.0, 10.0)
    effort = patient.force_port.Eval(context) - force_of(alone, state)
    wanted = 60.0 * (intent.desired_velocity(x) - v)
    np.testing.assert_allclose(effort, wanted * min(1.0, 1.5 / np.linalg.norm(wanted)))
    assert np.linalg.norm(effort) <= 1.5 + 1e-12  # its effort's limit
    # Near the target, where ẋ_d fades, it holds on towards it; the total within F_P,max.
    near = intent.target + np.array([0.005, -0.003])
    patient.end_effector_state_port.FixValue(context, [*near, 0.0, 0.0])
    hold = patient.force_port.Eval(context) - force_of(alone, [*near, 0.0, 0.0])
    assert hold @ (intent.target - near) > 0.0
    # The hold's pull grows with the distance out to Lim/2, so that wherever the patient can
    # rest short of the target its own effort is a spring, not a falling force.
    pulls = []
    patient.set_human(context, springs, 2.0, intent, 50.0, 60.0, 300.0, 100.0)  # no limit
    direction = intent.target - intent.samples[-10]
    direction = direction / np.linalg.norm(direction)
    for r in (0.002, 0.006, 0.010, 0.014):
        at = intent.target - r * direction
        patient.end_effector_state_port.FixValue(context, [*at, 0.0, 0.0])
        pull = patient.force_port.Eval(context) - force_of(alone, [*at, 0.0, 0.0])
        pulls.append(pull @ direction - 60.0 * intent.desired_velocity(at) @ direction)
    assert np.all(np.diff(pulls) > 0.0), pulls
    patient.set_human(context, springs, 2.0, intent, 50.0, 60.0, 300.0, 3.0)
    patient.end_effector_state_port.FixValue(context, [0.3, 0.3, 0.5, 0.5])
    assert np.linalg.norm(patient.force_port.Eval(context)) == pytest.approx(3.0)
    # AutoDiffXd agrees with float (a loop through it is linearised by `check`).
    float_patient = PracticingSpringPatient(springs, 2.0, intent, 1.5, 60.0, 300.0, 10.0)
    ad = float_patient.ToAutoDiffXd()
    ad_context = ad.CreateDefaultContext()
    ad.end_effector_state_port.FixValue(ad_context, state)
    np.testing.assert_allclose(
        [value(f) for f in ad.force_port.Eval(ad_context)], force_of(float_patient, state)
    )
    with pytest.raises(ValueError, match="needs the movement it intends"):
        PracticingSpringPatient(springs, 2.0, None, 1.0)
