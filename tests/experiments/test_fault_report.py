"""Every injected fault is in the result: detected or not, with its effect (issue 26, item 3)."""

import numpy as np

from lfd_drake.experiments.common import (
    AFTER_FAULT_S,
    TrialLog,
    injected_fault_keys,
    injected_fault_report,
)
from lfd_drake.systems.safety.fault_injection import SignalFault

TIMES = np.arange(0.0, 1.0, 1e-3)
SPEED = np.where((TIMES > 0.45) & (TIMES < 0.5), 0.8, 0.1)  # a burst right after the fault
MARGIN = np.where(TIMES > 0.47, -0.02, 0.0)


def report(events, margin=MARGIN):
    fault = SignalFault("end_effector_position", 0.4, 0.05, 0.0)  # 0.40–0.45 s
    return injected_fault_report(TIMES, [fault], events, SPEED, margin)[0]


def test_a_fault_no_stage_flags_is_reported_undetected_with_its_effect():
    (found,) = [report([{"signal": "velocity_field", "start_s": 0.1, "end_s": 0.2}])]
    assert found["detected"] is False
    assert found["peak_speed_mps"] == 0.8  # the burst inside the 100 ms after it
    assert found["worst_margin_J"] == -0.02
    assert (found["start_s"], found["end_s"]) == (0.4, 0.45)


def test_a_flag_during_the_fault_or_just_after_it_detects_it():
    during = {"signal": "end_effector_position", "start_s": 0.41, "end_s": 0.5}
    after = {
        "signal": "end_effector_velocity",
        "start_s": 0.45 + AFTER_FAULT_S - 0.01,
        "end_s": 0.6,
    }
    late = {"signal": "end_effector_velocity", "start_s": 0.45 + AFTER_FAULT_S + 0.01, "end_s": 0.7}
    assert report([during])["detected"] and report([after])["detected"]
    assert not report([late])["detected"]


def test_the_effect_is_looked_for_only_near_the_fault():
    fault = SignalFault("end_effector_position", 0.1, 0.01, 0.0)  # long before the burst
    (found,) = injected_fault_report(TIMES, [fault], [], SPEED, None)
    assert found["peak_speed_mps"] == 0.1 and found["worst_margin_J"] is None


def test_the_trial_counts_its_undetected_faults():
    injected = [report([]), report([{"signal": "x", "start_s": 0.4, "end_s": 0.41}])]
    log = TrialLog("t", "assisted", TIMES, TIMES, TIMES, TIMES, {"injected_faults": injected})
    assert injected_fault_keys(log) == {"injected_faults": injected, "undetected_faults": 1}
