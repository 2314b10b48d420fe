import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from lfd_drake.systems.environment.wire_loop import WireLoopMonitor, distance_to_polyline


def test_wire_distance_uses_the_same_segment_geometry():
    wire = np.array([[0.0, 0.0], [0.1, 0.0], [0.1, 0.1]])
    points = [[0.05, 0.02], [0.12, 0.05], [-0.03, -0.04], [0.2, 0.2]]
    np.testing.assert_allclose(
        distance_to_polyline(points, wire), [0.02, 0.02, 0.05, np.hypot(0.1, 0.1)]
    )


def test_monitor_counts_touches_and_the_largest_distance():
    monitor = WireLoopMonitor([[0.0, 0.0], [0.2, 0.0]], loop_radius=0.015)
    context = monitor.CreateDefaultContext()
    simulator = Simulator(monitor, context)
    for i, y in enumerate([0.0, 0.01, 0.016, 0.02, 0.0, -0.015, 0.0]):
        monitor.end_effector_state_port.FixValue(context, [0.1, y, 0.0, 0.0])
        simulator.AdvanceTo((i + 1) * 1e-3)
    assert monitor.touches_port.Eval(context)[0] == 2
    assert monitor.max_wire_distance_port.Eval(context)[0] == pytest.approx(0.02)


def test_bad_wire_is_rejected():
    with pytest.raises(ValueError, match="two points"):
        WireLoopMonitor([[0.0, 0.0]])
    with pytest.raises(ValueError, match="loop_radius"):
        WireLoopMonitor([[0.0, 0.0], [1.0, 0.0]], loop_radius=0.0)
