import numpy as np
import pytest

from lfd_drake.learning.arc_length import resample_by_arc_length
from lfd_drake.learning.frames import tangent_normal_bases
from lfd_drake.learning.velocity_field import VelocityField
from lfd_drake.systems.controllers.velocity_field_controller import (
    TankParameters,
    VelocityFieldController,
    tank_gains,
)

LEVELS = np.linspace(-0.01, 20.01, 81)
POWERS = np.concatenate([-np.logspace(-6, 0, 30), [0.0], np.logspace(-6, 0, 30)])


@pytest.mark.parametrize("law", ["corrected", "thesis"])
def test_tank_gains_stay_in_range(law):
    parameters = TankParameters(gamma_law=law)
    for level in LEVELS:
        for z in POWERS:
            assert all(0.0 <= g <= 1.0 for g in tank_gains(level, z, parameters))


def test_corrected_gamma_never_injects_energy_and_the_printed_one_does():
    corrected, printed = TankParameters(), TankParameters(gamma_law="thesis")
    injected = {
        law: max(
            (tank_gains(s, z, p)[2] - tank_gains(s, z, p)[1]) * z for s in LEVELS for z in POWERS
        )
        for law, p in (("corrected", corrected), ("thesis", printed))
    }
    assert injected["corrected"] <= 0.0
    assert injected["thesis"] > 0.1  # (γ − β) Z > 0 with an empty tank while tracking


def test_the_tank_neither_drains_below_empty_nor_fills_above_full():
    p = TankParameters()
    for z in POWERS[POWERS >= 0]:
        assert tank_gains(0.0, z, p)[1] == 0.0  # empty and Z ≥ 0: β = 0 (5.26)
    for z in POWERS[POWERS <= -p.power_band]:
        alpha, beta, _ = tank_gains(p.capacity, z, p)
        assert alpha == 0.0 and beta == 0.0  # full and Z ≤ −band


def test_corrected_gamma_never_rises_with_z():
    """dγ/dZ ≤ 0 at every level: F_γ = γ c_T ẋ_d never grows as ẋ moves along ẋ_d, so the
    smoothed switch adds no negative damping. (With the switches' bands meeting at Z = 0, a
    full tank gave γ(0) = 0 between γ = 1 on both sides: dγ/dZ up to 1.5/band, a negative
    damping c_T‖ẋ_d‖²·dγ/dZ ≈ 750 N·s/m while |Z| < 1e-4 m²/s².)"""
    p = TankParameters()
    z = np.linspace(-3 * p.power_band, 3 * p.power_band, 601)
    for level in LEVELS:
        gamma = np.array([tank_gains(level, value, p)[2] for value in z])
        assert np.all(np.diff(gamma) <= 1e-15)
    full = np.array([tank_gains(p.capacity, value, p)[2] for value in z])
    np.testing.assert_array_equal(full, 1.0)


@pytest.fixture(scope="module")
def controller(reach):
    field = VelocityField.from_demonstrations([resample_by_arc_length(reach(), 100)], 0.02, 0.03)
    parameters = TankParameters(tangential_damping=30.0, normal_damping=10.0, initial_level=10.0)
    return field, VelocityFieldController(field, parameters)


def fixed_context(system, state, potential_force=(0.0, 0.0), fault=0.0):
    context = system.CreateDefaultContext()
    system.end_effector_state_port.FixValue(context, state)
    system.sensor_fault_port.FixValue(context, [fault])
    system.potential_port.FixValue(context, [0.0])
    system.potential_force_port.FixValue(context, potential_force)
    return context


def test_force_is_the_dissipative_field_plus_the_tank_limited_push(controller):
    field, system = controller
    x, velocity = field.samples[40], np.array([0.03, -0.02])
    context = fixed_context(system, np.concatenate([x, velocity]))
    desired = field.desired_velocity(x)
    q = tangent_normal_bases(desired[None])[0]
    damping = q @ np.diag([30.0, 10.0]) @ q.T  # D = Q C Qᵀ (5.20)
    _, _, gamma = tank_gains(10.0, velocity @ desired, system.parameters)
    expected = -damping @ velocity + gamma * 30.0 * desired  # (5.23)
    np.testing.assert_allclose(system.force_port.Eval(context), expected, atol=1e-12)
    assert system.tank_level_port.Eval(context)[0] == 10.0
    # The tank books the energy delivered over the step: record x_k, then move by Δx.
    context.SetDiscreteState(system.EvalUniquePeriodicDiscreteUpdate(context).value())
    step = 1e-3 * velocity
    system.end_effector_state_port.FixValue(context, np.concatenate([x + step, velocity]))
    stored, spent = system.tank_flows_port.Eval(context)
    assert stored == pytest.approx(velocity @ damping @ step / 1e-3)  # −F_D·Δx / h
    tracking = gamma * 30.0 * desired @ step / 1e-3
    assert spent == pytest.approx(max(tracking, 0.0))
    assert stored - spent == pytest.approx(system.tank_rate(context))


def test_a_scaled_c_t_scales_the_tangential_damping_and_the_push(controller):
    """c_T s_c(x) where the velocity field carries a damping scale (docs/adaptation.md)."""
    field, system = controller
    x, velocity = field.samples[40], np.array([0.03, -0.02])
    scaled = field.with_damping_scale(np.full(len(field.samples), 0.25))
    context = fixed_context(system, np.concatenate([x, velocity]))
    system.set_field(context, scaled)
    desired = field.desired_velocity(x)
    q = tangent_normal_bases(desired[None])[0]
    damping = q @ np.diag([0.25 * 30.0, 10.0]) @ q.T  # c_T scaled, c_N as it is
    _, _, gamma = tank_gains(10.0, velocity @ desired, system.parameters)
    expected = -damping @ velocity + gamma * 0.25 * 30.0 * desired
    np.testing.assert_allclose(system.force_port.Eval(context), expected, atol=1e-12)


def test_the_limit_is_shared_with_the_potential_force(controller):
    field, system = controller
    x = field.samples[40]
    context = fixed_context(system, np.concatenate([x, [2.0, 1.0]]), potential_force=(38.0, 0.0))
    force = system.force_port.Eval(context)
    assert np.linalg.norm(force) == pytest.approx(2.0)  # 40 N − |F_pot|
    assert np.linalg.norm(force + [38.0, 0.0]) <= 40.0


def test_a_sensor_fault_keeps_the_damping_stops_tracking_and_the_tank_books(controller):
    """While faulted: F_vel = −D ẋ (the healthy damping, no tracking push), and the tank books
    the step as delivered: it harvests −F_D·Δx (before, the tank was frozen and the damping
    was −c_N ẋ, less than D along the path)."""
    field, system = controller
    x, velocity = field.samples[40], np.array([0.03, -0.02])
    context = fixed_context(system, np.concatenate([x, velocity]), fault=1.0)
    q = tangent_normal_bases(field.desired_velocity(x)[None])[0]
    damping = -(q @ np.diag([30.0, 10.0]) @ q.T) @ velocity
    np.testing.assert_allclose(system.force_port.Eval(context), damping, atol=1e-12)
    assert system.fault_port.Eval(context)[0] == 1.0
    context.SetDiscreteState(system.EvalUniquePeriodicDiscreteUpdate(context).value())
    step = 1e-3 * velocity
    system.end_effector_state_port.FixValue(context, np.concatenate([x + step, velocity]))
    stored, spent = system.tank_flows_port.Eval(context)
    assert stored == pytest.approx(-damping @ step / 1e-3) and spent == 0.0


def test_while_faulted_the_damping_comes_first_in_the_limit(controller):
    """At 3 m/s the damping wants 40 N (the limit) and gets it: F_vel takes back the whole
    potential force, and the tank books none of F_pot as delivered. At 0.5 m/s it wants
    less, and the potential keeps what is left."""
    field, system = controller
    x, potential, v = field.samples[40], np.array([0.0, 30.0]), np.array([3.0, 1.0])
    fast = fixed_context(system, np.concatenate([x, v]), tuple(potential), fault=1.0)
    total = system.force_port.Eval(fast) + potential
    q = tangent_normal_bases(field.desired_velocity(x)[None])[0]
    wanted = -(q @ np.diag([30.0, 10.0]) @ q.T) @ v
    np.testing.assert_allclose(total, 40.0 * wanted / np.linalg.norm(wanted), atol=1e-12)
    fast.SetDiscreteState(system.EvalUniquePeriodicDiscreteUpdate(fast).value())
    system.end_effector_state_port.FixValue(fast, np.concatenate([x + 1e-3 * v, v]))
    stored, spent = system.tank_flows_port.Eval(fast)
    assert stored == pytest.approx(-total @ v) and spent == 0.0  # F_pot·Δx = 30 mJ, not booked
    slow = fixed_context(system, np.concatenate([x, [0.5, 0.0]]), tuple(potential), fault=1.0)
    force = system.force_port.Eval(slow)
    damping = -(q @ np.diag([30.0, 10.0]) @ q.T) @ [0.5, 0.0]
    budget = 40.0 - np.linalg.norm(damping)
    kept = min(1.0, budget / 30.0)
    np.testing.assert_allclose(force, damping + (kept - 1.0) * potential, atol=1e-12)
    assert np.linalg.norm(force + potential) <= 40.0 + 1e-9


def test_non_finite_state_is_a_fault_with_zero_force(controller):
    _, system = controller
    context = fixed_context(system, [np.nan, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(system.force_port.Eval(context), [0.0, 0.0])
    assert system.fault_port.Eval(context)[0] == 1.0


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"capacity": 0.0}, "capacity"),
        ({"initial_level": 30.0}, "initial_level"),
        ({"gamma_law": "other"}, "gamma_law"),
        ({"tangential_damping": -1.0}, "damping"),
    ],
)
def test_bad_tank_parameters_are_rejected(kwargs, message):
    with pytest.raises(ValueError, match=message):
        TankParameters(**kwargs)


def test_potential_field_force_is_clamped_and_nan_safe(reach):
    from lfd_drake.learning.potential_field import PotentialField
    from lfd_drake.systems.controllers.potential_field_force import PotentialFieldForce
    from lfd_drake.systems.safety.limits import ForceLimit

    field = PotentialField(
        [[0.0, 0.0], [0.1, 0.0]], [np.eye(2) * 500] * 2, [1.0, 0.0], 0.02, [0.1, 0.0]
    )
    system = PotentialFieldForce(field, ForceLimit(max_norm=5.0))
    context = system.CreateDefaultContext()
    system.sensor_fault_port.FixValue(context, [0.0])
    system.end_effector_state_port.FixValue(context, [0.05, 0.1, 0.0, 0.0])  # far: strong pull
    assert np.linalg.norm(system.force_port.Eval(context)) == pytest.approx(5.0)
    assert system.potential_port.Eval(context)[0] == pytest.approx(field.potential([0.05, 0.1]))
    system.end_effector_state_port.FixValue(context, [np.nan, 0.1, 0.0, 0.0])
    np.testing.assert_array_equal(system.force_port.Eval(context), [0.0, 0.0])
    assert system.fault_port.Eval(context)[0] == 1.0


@pytest.mark.parametrize("level", [0.0, 1e-6, 10.0, 20.0 - 1e-6, 20.0])
@pytest.mark.parametrize("speed", [0.01, 1.0, 100.0, 1e5])
def test_the_tank_stays_within_its_bounds_whatever_the_speed(reach, level, speed):
    field = VelocityField.from_demonstrations([resample_by_arc_length(reach(), 100)], 0.02, 0.03)
    system = VelocityFieldController(field, TankParameters(initial_level=level))
    x, direction = field.samples[40], np.array([0.6, -0.8])
    for sign in (1.0, -1.0):  # with and against the field
        velocity = sign * speed * direction
        context = fixed_context(system, np.concatenate([x, velocity]))
        context.SetDiscreteState(system.EvalUniquePeriodicDiscreteUpdate(context).value())
        moved = np.concatenate([x + 1e-3 * velocity, velocity])
        system.end_effector_state_port.FixValue(context, moved)
        change = 1e-3 * system.tank_rate(context)
        assert -1e-12 <= level + change <= 20.0 + 1e-12
