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


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"signal": "joint_angle"}, "signal"),
        ({"start": -1.0}, "start"),
        ({"duration": 0.0}, "duration"),
        ({"duration": np.inf}, "duration"),
    ],
)
def test_bad_faults_are_rejected(kwargs, message):
    fields = {"signal": "patient_force", "start": 0.0, "duration": 0.1, "value": 0.0} | kwargs
    with pytest.raises(ValueError, match=message):
        SignalFault(**fields)


def ch5_faulted(ch5_setup, signal, value):
    config, model = ch5_setup
    config = replace(config, faults=(SignalFault(signal, START, DURATION, value),))
    trial = ch5.TrialConfig(name="faulted", start=(-0.09, 0.01), environment_damping=5.0)
    return ch5.simulate_assistance(config, trial, model, np.random.default_rng(0), duration=0.8)


@pytest.mark.slow
@pytest.mark.parametrize("signal", ["end_effector_position", "end_effector_velocity"])
@pytest.mark.parametrize("value", BAD_VALUES)
def test_chapter_5_loop_survives_each_fault(ch5_setup, signal, value):
    log = ch5_faulted(ch5_setup, signal, value)
    t = log.times
    during = (t >= START) & (t < START + DURATION)
    # Detected and counted, with the signal that faulted and when.
    assert log.faults > 0
    events = [e for e in log.outcome["fault_events"] if e["signal"] == signal]
    assert events and events[0]["start_s"] == pytest.approx(START, abs=2e-3)
    # Safe output: no potential force, no tank flow while the reading is bad or held.
    assert np.all(log.series["potential_force"][during] == 0.0)
    tank = log.series["tank"][:, 0]
    held = (t >= START) & (t < START + DURATION + 0.04)
    assert np.ptp(tank[held]) == 0.0
    # Recovered: the fault flags clear after the hold time and the assistance resumes.
    after = t > START + DURATION + 0.1
    assert np.all(log.series["fault_reading"][after] == 0.0)
    assert np.any(log.series["potential_force"][after] != 0.0)
    # Nothing non-finite anywhere, and the robot stayed slow.
    for values in (log.position, log.velocity, tank, log.series["energy"]):
        assert np.all(np.isfinite(values))
    assert np.max(np.linalg.norm(log.velocity, axis=1)) < 0.5


@pytest.mark.parametrize(
    "signal, value, duration",
    [
        ("end_effector_position", 0.0, 0.1),  # stuck at (0, 0) for 100 ms: inside every range
        ("end_effector_velocity", 0.5, 0.05),  # 0.5 m/s in each axis: plausible, but wrong
    ],
)
def test_a_plausible_but_wrong_reading_is_found_by_the_plants_own_joints(
    ch5_setup, signal, value, duration
):
    """Before the consistency check, the stuck position went unseen: the robot sped from
    0.07 to 0.55 m/s, the loop lost 0.11 J of passivity and the result said faults: 0. Now
    the reading is judged against p(q) and J q̇: a fault for as long as it lasts (and the
    hold after), with no potential force and a frozen tank meanwhile."""
    config, model = ch5_setup
    config = replace(config, faults=(SignalFault(signal, START, duration, value),))
    trial = ch5.TrialConfig(name="stuck", start=(-0.09, 0.01), environment_damping=5.0)
    log = ch5.simulate_assistance(config, trial, model, np.random.default_rng(0), duration=0.8)
    t = log.times
    during = (t >= START + 2e-3) & (t < START + duration)
    assert log.faults > 0
    (event,) = [e for e in log.outcome["fault_events"] if e["signal"] == signal]
    assert event["start_s"] == pytest.approx(START, abs=2e-3)
    assert np.all(log.series["potential_force"][during] == 0.0)
    assert np.ptp(log.series["tank"][during, 0]) == 0.0
    assert np.max(np.linalg.norm(log.velocity, axis=1)) < 0.2
    assert log.series["energy"][:, 2].min() > -1e-4  # no energy made over the whole trial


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
