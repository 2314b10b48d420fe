import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from lfd_drake.systems.environment.pick_and_place import Box, PickAndPlaceMonitor


def run_path(path, period=1e-3):
    monitor = PickAndPlaceMonitor(Box((0.0, 0.0), 0.01), Box((0.1, 0.0), 0.01), period)
    context = monitor.CreateDefaultContext()
    simulator = Simulator(monitor, context)
    coil = []
    for i, point in enumerate(path):
        monitor.slave_state_port.FixValue(context, [*point, 0.0, 0.0])
        simulator.AdvanceTo((i + 1) * period)
        coil.append(monitor.coil_port.Eval(context)[0])
    return monitor.outcome(context), coil


def test_token_is_picked_in_a_and_placed_in_b():
    path = [[0.0, 0.0], [0.05, 0.0], [0.1, 0.005], [0.12, 0.0]]
    outcome, coil = run_path(path)
    assert coil == [1.0, 1.0, 0.0, 0.0]
    assert outcome["success"] and outcome["reached_b"]
    assert outcome["time_to_b_s"] == pytest.approx(2e-3)


def test_stopping_short_of_b_fails():
    outcome, coil = run_path([[0.0, 0.0], [0.05, 0.0], [0.088, 0.0]])
    assert coil[-1] == 1.0 and not outcome["success"] and not outcome["reached_b"]
    assert outcome["time_to_b_s"] is None


def test_reaching_b_without_the_token_places_nothing():
    outcome, _ = run_path([[0.05, 0.05], [0.1, 0.0], [0.0, 0.0]])
    assert outcome["reached_b"] and not outcome["success"]


def test_box_contains_and_rejects_bad_size():
    assert Box((0.0, 0.0), 0.01).contains([0.01, -0.01])
    assert not Box((0.0, 0.0), 0.01).contains([0.0101, 0.0])
    with pytest.raises(ValueError, match="half_size"):
        Box((0.0, 0.0), 0.0)
    assert np.isfinite(Box((0.0, 0.0)).half_size)


def test_clearance_is_how_far_outside_or_how_deep_inside_the_box():
    box = Box((1.0, 0.0), 0.015)
    assert box.clearance([[1.05, 0.0], [1.0, 0.02]]) == pytest.approx(0.005)  # 5 mm outside
    assert box.clearance([[1.05, 0.0], [1.005, -0.002]]) == pytest.approx(-0.010)  # 10 mm in
