import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from lfd_drake.systems.environment.gap_game import Gap, GapGame, GapGameMonitor


@pytest.fixture
def game():
    # One vertical wall at x = 0 with a 4 cm opening centred on the origin.
    return GapGame(
        start=(-0.1, 0.0),
        goal=(0.1, 0.0),
        gaps=(Gap((0.0, 0.0), np.pi / 2, 0.04, 0.05),),
        goal_radius=0.01,
        cursor_radius=0.005,
    )


def test_clearance_is_the_distance_from_the_cursor_edge_to_the_nearest_wall(game):
    points = [[0.0, 0.0], [0.0, 0.03], [0.01, 0.05], [-0.02, 0.1]]
    np.testing.assert_allclose(
        game.clearance(points), [0.015, -0.005, 0.005, np.hypot(0.02, 0.03) - 0.005]
    )


def test_contacts_count_separate_entries_into_walls(game):
    y = np.concatenate([np.zeros(5), np.full(3, 0.03), np.zeros(4), np.full(2, -0.03), np.zeros(2)])
    assert game.count_contacts(np.column_stack([np.zeros_like(y), y])) == 2
    assert game.count_contacts(np.column_stack([np.linspace(-0.1, 0.1, 50), np.zeros(50)])) == 0


def test_goal_is_reached_within_its_radius(game):
    assert game.reached_goal([0.105, 0.005]) and not game.reached_goal([0.1, 0.012])


def test_monitor_counts_the_same_contacts_as_the_path_function(game):
    monitor = GapGameMonitor(game)
    context = monitor.CreateDefaultContext()
    simulator = Simulator(monitor, context)
    path = [[0.0, 0.0], [0.0, 0.03], [0.0, 0.031], [0.0, 0.0], [0.0, -0.03], [0.1, 0.0]]
    for i, point in enumerate(path):
        monitor.end_effector_state_port.FixValue(context, [*point, 0.0, 0.0])
        simulator.AdvanceTo((i + 1) * 1e-3)
    outcome = monitor.outcome(context, path[-1])
    assert outcome == game.outcome(path)
    assert outcome["wall_contacts"] == game.count_contacts(path) == 2
    assert outcome["reached_goal"] and not outcome["success"]
    assert outcome["min_clearance_m"] == pytest.approx(-0.005)  # the cursor centre on a wall


def test_bad_gap_is_rejected():
    with pytest.raises(ValueError, match="width"):
        Gap((0.0, 0.0), 0.0, width=0.0)
