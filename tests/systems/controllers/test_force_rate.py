"""A patient-force reading is checked for rate as well as range (issue 26, item 3): a jump no
hand makes within one sample is a fault of the TNVIC and of the T–N impedance, held and then
recovered from; a fast but human change is not."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from lfd_drake.systems.controllers.tangential_normal_impedance import (
    ImpedanceParameters,
    TangentialNormalImpedance,
)
from lfd_drake.systems.controllers.tnvic import Tnvic, TnvicParameters
from lfd_drake.systems.safety.limits import FORCE_RATE
from lfd_drake.systems.safety.plausibility import patient_force_plausibility

H = 1e-3


def controllers():
    yield Tnvic(TnvicParameters(), H), {"covariance": [2e-5, 3e-6, 3e-6, 1e-5]}
    yield TangentialNormalImpedance(ImpedanceParameters.table_3_1("N<T", 1.0), H), {}


def run(system, extra, forces):
    """The fault flag after each step, the patient force ``forces[k]`` read at step k."""
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    force = system.patient_force_port.FixValue(context, forces[0])
    system.target_port.FixValue(context, [0.0, 0.0])
    system.frame_port.FixValue(context, [1.0, 0.0])
    for name, value in extra.items():
        system.GetInputPort(name).FixValue(context, value)
    faults, desired = [], []
    for k, f in enumerate(forces):
        force.GetMutableData().set_value(np.asarray(f, float))
        simulator.AdvanceTo((k + 1) * H)  # the update at t = k h reads forces[k]
        faults.append(system.fault_port.Eval(context)[0])
        desired.append(system.desired_position_port.Eval(context).copy())
    return np.array(faults), np.array(desired)


@pytest.mark.parametrize("index", [0, 1], ids=["tnvic", "tn_impedance"])
def test_a_jump_no_hand_makes_is_a_held_fault_and_a_fast_push_is_not(index):
    system, extra = list(controllers())[index]
    step = 0.5 * FORCE_RATE * H  # 10 N per sample: fast for a hand, but a hand
    ramp = [(min(step * k, 150.0), 0.0) for k in range(40)]
    faults, _ = run(system, extra, ramp)
    assert not faults.any()
    jump = [(2.0, 0.0)] * 10 + [(2.0 + 3.0 * step, 0.0)] * 90  # +30 N within one sample
    faults, desired = run(system, extra, jump)
    assert not faults[:10].any() and faults[10] == 1.0
    held = np.flatnonzero(faults)
    assert held.tolist() == list(range(10, 60))  # the fault and its 50 ms hold, then recovered
    np.testing.assert_array_equal(desired[10:60], np.repeat(desired[9:10], 50, axis=0))


def faults_of(readings, hold_time=0.0):
    """The T–N controllers' patient-force rule (±200 N, 20 N per sample): its fault at each
    of ``readings``, one per step."""
    rule = patient_force_plausibility(200.0, hold_time, H, 20.0 / H)
    held, faults = [0.0] * rule.held_size, []
    for reading in readings:
        judged = rule.judge(list(reading), None, held)
        faults.append(judged.fault)
        held = judged.held
    return faults


def test_the_first_sample_has_nothing_to_jump_from():
    assert faults_of([(150.0, 0.0), (151.0, 0.0)]) == [False, False]
    assert faults_of([(100.0, 0.0), (150.0, 0.0), (151.0, 0.0)]) == [False, True, False]


def test_a_reading_out_of_range_is_not_what_the_next_one_is_judged_against():
    """Out of range (250 N) is a fault that keeps the last reading within range (190 N) as the
    one to compare with: 195 N after it is plausible, 160 N is a jump from 190 N."""
    assert faults_of([(190.0, 0.0), (250.0, 0.0), (195.0, 0.0)]) == [False, True, False]
    assert faults_of([(190.0, 0.0), (250.0, 0.0), (160.0, 0.0)]) == [False, True, True]


def test_the_rule_refuses_a_rate_that_is_not_a_finite_positive_number():
    for rate in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="force_rate must be a finite rate"):
            patient_force_plausibility(200.0, 0.05, H, rate)


def test_after_a_fault_the_rule_comes_to_rest_once_its_hold_is_over():
    """The count of steps since the last bad reading stops at the hold (50 steps of 1 ms): a
    law that has recovered is at rest again (an equilibrium, as linearisation needs)."""
    rule = patient_force_plausibility(200.0, 0.05, H, FORCE_RATE)
    held = [0.0] * rule.held_size
    for reading in [(1.0, 0.0)] * 5 + [(float("nan"), 0.0)] + [(1.0, 0.0)] * 80:
        judged = rule.judge(list(reading), None, held)
        held = judged.held
    assert not judged.fault and held[2] == 50.0
    assert rule.judge([1.0, 0.0], None, held).held == held
