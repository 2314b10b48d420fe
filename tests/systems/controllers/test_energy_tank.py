"""The tank's flows over one step (systems/controllers/energy_tank.py), whatever the record
says: its own guards, not only the controller's."""

import numpy as np
import pytest

from lfd_drake.systems import TankFlows

H = 1e-3


def flows(level=1.0, room=1.0, alpha=1.0, valid=1.0, dissipative=(-5.0, 0.0), x_next=0.01):
    """Over a step of dx = (10 mm, 0): the damping harvests 0.05 J, the tracking push (10 N)
    costs 0.1 J, the potential nothing."""
    system = TankFlows(2, H)
    context = system.CreateDefaultContext()
    x_k = [0.0, 0.0]
    record = [*x_k, *dissipative, 10.0, 0.0, 0.0, 0.0, 0.3, level, alpha, valid, room]
    system.record_port.FixValue(context, record)
    system.end_effector_state_port.FixValue(context, [x_next, 0.0, 0.1, 0.0])
    system.potential_port.FixValue(context, [0.3])
    return H * np.array(system.flows_port.Eval(context))  # J over the step


def test_the_step_s_energy_flows():
    np.testing.assert_allclose(flows(), [0.05, 0.1, 0.05 - 0.1])


def test_the_tank_never_pays_more_than_it_holds():
    harvested, spent, change = flows(level=0.01, alpha=0.0)
    assert spent == pytest.approx(0.1) and change == pytest.approx(-0.01)


def test_the_tank_never_stores_more_than_its_room():
    _, _, change = flows(room=0.01, dissipative=(-50.0, 0.0))  # harvests 0.5 J, costs 0.1 J
    assert change == pytest.approx(0.01)


@pytest.mark.parametrize("case", [{"x_next": np.nan}, {"valid": 0.0}])
def test_nothing_flows_over_a_reading_that_is_not_finite_or_a_record_that_is_not_valid(case):
    np.testing.assert_array_equal(flows(**case), [0.0, 0.0, 0.0])
