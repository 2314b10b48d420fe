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
from lfd_drake.systems.safety.limits import FORCE_RATE, force_reading_check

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


def test_the_first_sample_has_nothing_to_jump_from():
    assert force_reading_check((150.0, 0.0), None, 200.0, 20.0) == (False, [150.0, 0.0])
    assert force_reading_check((150.0, 0.0), [100.0, 0.0], 200.0, 20.0)[0] is True
    assert force_reading_check((250.0, 0.0), [240.0, 0.0], 200.0, 20.0) == (True, [240.0, 0.0])
