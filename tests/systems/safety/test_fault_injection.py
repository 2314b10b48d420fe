"""Every fault kind on every system: NaN, ±inf, huge and merely implausible readings of the
end-effector position and velocity (chapter 5 loop) and of the patient force (TNVIC and T–N
impedance). Each must be detected, give a safe output, be counted with its signal and time,
and be recovered from once readings are sane again; no NaN or inf ever reaches a state."""

from dataclasses import replace

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from lfd_drake.experiments import DIAGRAMS, load_experiment
from lfd_drake.experiments.ch4_tnvic_gaps import run as ch4
from lfd_drake.experiments.ch5_fields import run as ch5
from lfd_drake.experiments.common import injected_fault_keys
from lfd_drake.learning import TnvicParameters
from lfd_drake.systems.controllers.tangential_normal_impedance import (
    ImpedanceParameters,
    TangentialNormalImpedance,
)
from lfd_drake.systems.controllers.tnvic import Tnvic
from lfd_drake.systems.safety.fault_injection import FaultInjection, SignalFault
from lfd_drake.systems.safety.limits import ForceLimit
from lfd_drake.systems.safety.plausibility import PlausibleReading, ReadingBounds

BAD_VALUES = [np.nan, np.inf, -np.inf, 1e300, 1e5]
START, DURATION = 0.3, 0.005  # s: a 5 ms fault 0.3 s into the trial


def test_force_limit_turns_a_non_finite_force_into_zero():
    np.testing.assert_array_equal(ForceLimit(40.0).clamp(np.array([np.nan, 1.0])), [0.0, 0.0])
    np.testing.assert_array_equal(ForceLimit(40.0).clamp(np.array([np.inf, 0.0])), [0.0, 0.0])


@pytest.mark.parametrize("value", BAD_VALUES)
def test_plausible_reading_holds_safe_values_then_recovers(value):
    bounds = ReadingBounds.end_effector_state((-0.2, -0.1), (0.2, 0.1), 2.0)
    guard = PlausibleReading(bounds, hold_time=0.05, period=1e-3)
    simulator = Simulator(guard)
    context = simulator.get_mutable_context()
    good = np.array([0.05, 0.02, 0.1, -0.1])
    guard.measured_port.FixValue(context, good)
    simulator.AdvanceTo(0.01)
    bad = good.copy()
    bad[[0, 2]] = value  # a position and a velocity component
    guard.measured_port.FixValue(context, bad)
    simulator.AdvanceTo(0.012)
    np.testing.assert_array_equal(guard.reading_port.Eval(context), [0.05, 0.02, 0.0, -0.1])
    assert guard.fault_port.Eval(context)[0] == 1.0
    np.testing.assert_array_equal(guard.implausible_port.Eval(context), [1, 0, 1, 0])
    assert np.all(np.isfinite(_discrete_state(context)))
    guard.measured_port.FixValue(context, good)
    simulator.AdvanceTo(0.04)  # sane again, but within the hold time
    assert guard.fault_port.Eval(context)[0] == 1.0
    simulator.AdvanceTo(0.08)
    assert guard.fault_port.Eval(context)[0] == 0.0
    np.testing.assert_array_equal(guard.reading_port.Eval(context), good)


def test_fault_injection_replaces_only_its_window_and_components():
    fault = SignalFault("end_effector_velocity", start=0.1, duration=0.05, value=np.nan)
    system = FaultInjection(4, [(fault, slice(2, 4))])
    context = system.CreateDefaultContext()
    system.true_port.FixValue(context, [1.0, 2.0, 3.0, 4.0])
    for t, expected in ((0.05, [1, 2, 3, 4]), (0.1, [1, 2, np.nan, np.nan]), (0.16, [1, 2, 3, 4])):
        context.SetTime(t)
        np.testing.assert_array_equal(system.measured_port.Eval(context), expected)


def measured_over_time(faults, period=1e-3, until=0.04):
    """What a FaultInjection of a ramp [t, t] (t in s) shows, sampled every ``period``."""
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import LogVectorOutput, TrajectorySource
    from pydrake.trajectories import PiecewisePolynomial

    builder = DiagramBuilder()
    ramp = builder.AddSystem(
        TrajectorySource(PiecewisePolynomial.FirstOrderHold([0.0, 1.0], [[0.0, 1.0], [0.0, 1.0]]))
    )
    injection = builder.AddSystem(FaultInjection(2, faults, period))
    builder.Connect(ramp.get_output_port(), injection.true_port)
    log = LogVectorOutput(injection.measured_port, builder, period)
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(until)
    found = log.FindLog(simulator.get_context())
    return found.sample_times(), found.data().T


def test_each_plausible_kind_alters_the_true_signal_as_stated():
    """On a ramp (the reading = t): stuck holds the value at its start, delayed shows t −
    delay, offset adds its value, jump adds it and fades to zero over the duration."""
    faults = [
        (SignalFault("patient_force", 0.010, 0.010, kind="stuck"), slice(0, 1)),
        (SignalFault("patient_force", 0.005, 0.020, 0.003, kind="delayed"), slice(1, 2)),
        (SignalFault("patient_force", 0.030, 0.004, 1.0, kind="jump"), slice(0, 1)),
        (SignalFault("patient_force", 0.030, 0.004, 1.0, kind="offset"), slice(1, 2)),
    ]
    times, shown = measured_over_time(faults)
    at = {round(t * 1e3): row for t, row in zip(times, shown, strict=True)}
    np.testing.assert_allclose(
        [at[k][0] for k in (9, 10, 15, 19, 20)], [9e-3, 0.01, 0.01, 0.01, 0.02]
    )
    np.testing.assert_allclose(
        [at[k][1] for k in (4, 5, 12, 24, 25)], [4e-3, 2e-3, 9e-3, 21e-3, 25e-3]
    )
    np.testing.assert_allclose([at[k][0] for k in (30, 32, 34)], [1.03, 0.532, 0.034])
    np.testing.assert_allclose([at[k][1] for k in (30, 33, 34)], [1.03, 1.033, 0.034])


def test_a_delay_longer_than_the_past_kept_shows_the_oldest_sample():
    times, shown = measured_over_time(
        [(SignalFault("patient_force", 0.0, 0.01, 0.005, kind="delayed"), slice(0, 2))]
    )
    np.testing.assert_allclose(shown[:3, 0], [0.0, 0.0, 0.0])  # nothing older than t = 0
    np.testing.assert_allclose(shown[5:9, 0], [0.0, 1e-3, 2e-3, 3e-3])


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"signal": "joint_angle"}, "signal"),
        ({"start": -1.0}, "start"),
        ({"duration": 0.0}, "duration"),
        ({"duration": np.inf}, "duration"),
        ({"kind": "drift"}, "kind must be one of"),
        ({"kind": "offset", "value": np.nan}, "offset's value must be finite"),
        ({"kind": "jump", "value": np.inf}, "jump's value must be finite"),
        ({"kind": "delayed", "value": 0.0}, "delay in s"),
        ({"kind": "delayed", "value": 2.0}, "delay in s"),
    ],
)
def test_bad_faults_are_rejected(kwargs, message):
    fields = {"signal": "patient_force", "start": 0.0, "duration": 0.1, "value": 0.0} | kwargs
    with pytest.raises(ValueError, match=message):
        SignalFault(**fields)


def ch5_faulted(ch5_setup, *faults):
    config, model = ch5_setup
    config = replace(config, faults=tuple(faults))
    trial = ch5.TrialConfig(name="faulted", start=(-0.09, 0.01), environment_damping=5.0)
    return ch5.simulate_assistance(config, trial, model, np.random.default_rng(0), duration=0.8)


@pytest.fixture(scope="module")
def ch5_clean(ch5_setup):
    """The same 0.8 s trial without a fault."""
    return ch5_faulted(ch5_setup)


def assert_on_the_joint_path(log, clean, fault):
    """The controllers acted on the joint path while the reading was faulted: never blind,
    the potential force on throughout (before, it was switched off), the robot no faster than
    in the fault-free trial (no tracking during the fault and its 50 ms hold leaves it 3–9 mm
    behind, measured), and the monitor's margin over the whole trial ≥ 0."""
    t = log.times
    assert np.all(log.series["blind_reading"] == 0.0)
    during = (t >= fault.start + 2e-3) & (t < fault.end)
    assert np.all(np.linalg.norm(log.series["potential_force"][during], axis=1) > 0.0)
    speed = np.linalg.norm(log.velocity, axis=1).max()
    assert speed <= np.linalg.norm(clean.velocity, axis=1).max() + 1e-3
    assert log.series["energy"][:, 2].min() >= -1e-9


@pytest.mark.slow
@pytest.mark.parametrize("signal", ["end_effector_position", "end_effector_velocity"])
@pytest.mark.parametrize("value", BAD_VALUES)
def test_chapter_5_loop_survives_each_fault(ch5_setup, ch5_clean, signal, value):
    """Out of range, NaN or ±inf: detected and counted with its signal and time; the joint
    path (p(q), J q̇) stands in for the reading, and the loop stays passive throughout."""
    fault = SignalFault(signal, START, DURATION, value)
    log = ch5_faulted(ch5_setup, fault)
    t = log.times
    assert log.faults > 0
    events = [e for e in log.outcome["fault_events"] if e["signal"] == signal]
    assert events and events[0]["start_s"] == pytest.approx(START, abs=2e-3)
    assert_on_the_joint_path(log, ch5_clean, fault)
    # Recovered: the fault flag clears after the hold time.
    after = t > START + DURATION + 0.1
    assert np.all(log.series["fault_reading"][after] == 0.0)
    for values in (log.position, log.velocity, log.series["tank"], log.series["energy"]):
        assert np.all(np.isfinite(values))


@pytest.mark.parametrize(
    "fault",
    [
        SignalFault("end_effector_position", START, 0.1, 0.0),  # at (0, 0): inside every range
        SignalFault("end_effector_velocity", START, 0.05, 0.5),  # 0.5 m/s: plausible, but wrong
        SignalFault("end_effector_position", START, 0.1, 0.01, kind="offset"),  # 10 mm off
    ],
    ids=lambda f: f"{f.signal[13:]}-{f.kind}-{f.value:g}",
)
def test_a_plausible_but_wrong_reading_is_found_by_the_plants_own_joints(
    ch5_setup, ch5_clean, fault
):
    """Before the consistency check, a position at (0, 0) went unseen: the robot sped from
    0.07 to 0.55 m/s, the loop lost 0.11 J of passivity and the result said faults: 0. Before
    the joint path stood in for a position (it did for a velocity), the potential force was
    off and the tank frozen meanwhile. Now the reading is judged against p(q) and J q̇ from its
    first sample, is a fault for as long as it lasts, and the loop acts on the joints."""
    log = ch5_faulted(ch5_setup, fault)
    (event,) = [e for e in log.outcome["fault_events"] if e["signal"] == fault.signal]
    assert event["start_s"] == pytest.approx(START, abs=2e-3)
    (reported,) = log.outcome["injected_faults"]
    assert reported["detected"] and reported["kind"] == fault.kind
    assert_on_the_joint_path(log, ch5_clean, fault)


# Plausible faults (the robot's own reading, altered), with whether the guard finds them:
# against the joints (5 mm, 0.1 m/s) or by rate (a position change that its velocity does
# not explain, to 0.1 m/s). Measured on this 0.8 s trial (0.15 m/s peak). Every position
# fault is found, as it appears: a 3 mm offset too (within 5 mm of the joints, it moves the
# reading 3 mm in one step). A velocity fault within 0.1 m/s of J q̇ is not; it cannot
# unbalance the booking, which uses positions and forces only.
PLAUSIBLE = [
    ("end_effector_position", "stuck", 0.0, 0.1, True),
    ("end_effector_position", "offset", 0.003, 0.1, True),
    ("end_effector_position", "jump", 0.004, 0.05, True),
    ("end_effector_position", "delayed", 0.02, 0.3, True),  # 3 mm behind at 0.15 m/s
    ("end_effector_velocity", "stuck", 0.0, 0.1, False),  # the robot slows: within 0.1 m/s
    ("end_effector_velocity", "stuck", 0.0, 0.3, True),
    ("end_effector_velocity", "offset", 0.05, 0.1, False),
    ("end_effector_velocity", "offset", 0.3, 0.1, True),
    ("end_effector_velocity", "jump", 0.08, 0.05, False),
    ("end_effector_velocity", "jump", 0.3, 0.05, True),
    ("end_effector_velocity", "delayed", 0.02, 0.3, False),
    ("end_effector_velocity", "delayed", 0.2, 0.3, True),
]


@pytest.mark.slow
@pytest.mark.parametrize(
    "signal, kind, value, duration, found",
    PLAUSIBLE,
    ids=[f"{s[13:]}-{k}-{v:g}x{1e3 * d:g}ms" for s, k, v, d, _ in PLAUSIBLE],
)
def test_a_plausible_fault_is_found_beyond_the_tolerance_and_reported_either_way(
    ch5_setup, signal, kind, value, duration, found
):
    """Stuck, offset, jump or delayed: found when it takes the reading past the consistency
    tolerance, and in the result either way (``detected``, its effect); found or not, the
    loop stays passive over the whole trial and the robot slow."""
    fault = SignalFault(signal, START, duration, value, kind)
    log = ch5_faulted(ch5_setup, fault)
    (reported,) = log.outcome["injected_faults"]
    assert reported["kind"] == kind and reported["detected"] is found
    if found:
        events = [e for e in log.outcome["fault_events"] if e["signal"] == signal]
        assert events and START <= events[0]["start_s"] < START + duration
    assert reported["peak_speed_mps"] < 0.25 and reported["worst_margin_J"] >= 0.0
    assert np.all(log.series["blind_reading"] == 0.0)
    assert log.series["energy"][:, 2].min() >= -1e-9


def test_chapter_5_rejects_a_fault_of_a_signal_its_controllers_do_not_read(ch5_setup):
    config, _ = ch5_setup
    with pytest.raises(ValueError, match="patient_force"):
        replace(config, faults=(SignalFault("patient_force", 0.1, 0.1, 0.0),))


def patient_force_system(kind):
    if kind == "tnvic":
        system = Tnvic(TnvicParameters())
        context = system.CreateDefaultContext()
        system.covariance_port.FixValue(context, [1e-4, 0.0, 0.0, 1e-4])
    else:
        system = TangentialNormalImpedance(ImpedanceParameters.table_3_1("T<N", 1))
        context = system.CreateDefaultContext()
    system.target_port.FixValue(context, [0.0, 0.0])
    system.frame_port.FixValue(context, [1.0, 0.0])
    system.set_initial_position(context, [0.0, 0.0])
    return system, context


@pytest.mark.parametrize("kind", ["tnvic", "impedance"])
@pytest.mark.parametrize("value", BAD_VALUES[:4] + [250.0])
def test_a_patient_force_reading_out_of_range_holds_the_desired_position(kind, value):
    system, context = patient_force_system(kind)
    simulator = Simulator(system, context)
    system.patient_force_port.FixValue(context, [5.0, 2.0])
    simulator.AdvanceTo(0.2)
    held = system.desired_position_port.Eval(context).copy()
    system.patient_force_port.FixValue(context, [value, 2.0])
    simulator.AdvanceTo(0.205)
    assert system.fault_port.Eval(context)[0] == 1.0
    np.testing.assert_array_equal(system.desired_position_port.Eval(context), held)
    np.testing.assert_array_equal(system.desired_state_port.Eval(context)[2:], [0.0, 0.0])
    assert np.all(np.isfinite(_discrete_state(context)))
    system.patient_force_port.FixValue(context, [5.0, 2.0])
    simulator.AdvanceTo(0.24)  # sane, within the 50 ms hold
    assert system.fault_port.Eval(context)[0] == 1.0
    simulator.AdvanceTo(0.4)
    assert system.fault_port.Eval(context)[0] == 0.0
    assert not np.array_equal(system.desired_position_port.Eval(context), held)


@pytest.fixture(scope="module")
def ch4_setup():
    from lfd_drake.experiments.reference_path import SmoothPath, walk
    from lfd_drake.learning.learned_models import learn_gmr_model

    config, _ = load_experiment(DIAGRAMS / "ch4_tnvic_gaps.yaml")
    config = replace(config, simulation=replace(config.simulation, trial_duration=1.0))
    path = SmoothPath.through(config.game.path_waypoints)
    times, s = walk(path.length, lambda _: 0.06, 0.01)
    rng = np.random.default_rng(0)
    trials = [(times, path.at(s, 0.004 * rng.standard_normal() * np.sin(s))) for _ in range(3)]
    model = learn_gmr_model(trials, range(1, 4))
    return config, (model.gmr, model.time_range)


@pytest.mark.slow
@pytest.mark.parametrize("value", BAD_VALUES[:4])
def test_tnvic_loop_survives_a_patient_force_fault(ch4_setup, value):
    config, source = ch4_setup
    config = replace(config, faults=(SignalFault("patient_force", START, DURATION, value),))
    log = ch4.simulate_trial(
        config, "faulted", "assisted", np.random.default_rng(1), gmr_source=source
    )
    t = log.times
    assert log.faults > 0
    events = [e for e in log.outcome["fault_events"] if e["signal"] == "tnvic"]
    assert events and events[0]["start_s"] == pytest.approx(START, abs=2e-3)
    assert events[0]["end_s"] < START + DURATION + 0.06  # recovered after the hold time
    desired = log.series["desired"]
    during = (t > START + 2e-3) & (t < START + DURATION)
    assert np.ptp(desired[during], axis=0).max() < 1e-12  # the desired position is held
    assert np.all(np.isfinite(log.position)) and np.all(np.isfinite(desired))
    assert np.max(np.linalg.norm(log.velocity, axis=1)) < 0.5


def _discrete_state(context) -> np.ndarray:
    """Every discrete state group of ``context``, in order."""
    groups = range(context.num_discrete_state_groups())
    return np.concatenate([context.get_discrete_state(g).CopyToVector() for g in groups])


@pytest.mark.slow
def test_a_plausible_patient_force_fault_the_tnvic_cannot_see_is_reported_as_unseen(ch4_setup):
    """No second force sensor: a force reading 20 ms late (the hand's own force, late) is
    inside every bound and changes by no more than a hand does, so no stage detects it. The
    result says so, with its effect: the trial's ``undetected_faults`` counts it."""
    config, source = ch4_setup
    fault = SignalFault("patient_force", START, 0.3, 0.02, kind="delayed")
    config = replace(config, faults=(fault,))
    log = ch4.simulate_trial(
        config, "faulted", "assisted", np.random.default_rng(1), gmr_source=source
    )
    (reported,) = log.outcome["injected_faults"]
    assert reported["kind"] == "delayed" and reported["detected"] is False
    assert 0.0 < reported["peak_speed_mps"] < 0.5
    assert log.faults == 0
    assert injected_fault_keys(log)["undetected_faults"] == 1
