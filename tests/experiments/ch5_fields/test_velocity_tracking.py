"""Speed against the demonstration's, stretch by stretch of the reach."""

import numpy as np
import pytest

from lfd_drake.experiments.ch5_fields.run import Ch5Config, slower_then_faster
from lfd_drake.experiments.ch5_fields.velocity_tracking import metrics, stretch_tracking, within

PATH = np.column_stack([np.linspace(0.0, 0.33, 331), np.zeros(331)])  # 1 mm samples
LIM = 0.03  # the reach is 0.30 m: thirds of 0.10 m


def walk(speeds, dt=1e-3):
    """Times, positions and velocities of a point moving along PATH at ``speeds(x)``."""
    times, x = [0.0], [0.0]
    while x[-1] < 0.33 and times[-1] < 60.0:
        x.append(x[-1] + speeds(x[-1]) * dt)
        times.append(times[-1] + dt)
    x = np.minimum(np.asarray(x), 0.33)
    positions = np.column_stack([x, np.zeros_like(x)])
    return np.asarray(times), positions, np.gradient(positions, dt, axis=0)


def test_half_speed_is_a_ratio_of_one_half_and_the_force_along_the_motion_is_signed():
    demo_t, demo_x, _ = walk(lambda x: 0.05)
    t, x, v = walk(lambda x: 0.025)
    force = np.tile([0.3, 5.0], (len(t), 1))  # 0.3 N along the motion; the normal part drops
    rows = stretch_tracking(PATH, LIM, demo_t, demo_x, t, x, v, force)
    assert [r["speed_ratio"] for r in rows] == pytest.approx([0.5, 0.5, 0.5], abs=0.01)
    assert [r["tangential_velocity_force_N"] for r in rows] == pytest.approx([0.3] * 3)
    resisting = stretch_tracking(PATH, LIM, demo_t, demo_x, t, x, v, -force)
    assert all(r["tangential_velocity_force_N"] < 0 for r in resisting)


def test_slower_first_then_faster_is_seen_per_third():
    demo_t, demo_x, _ = walk(lambda x: 0.05)
    t, x, v = walk(lambda x: 0.04 if x < 0.1 else 0.06)
    ratios = [r["speed_ratio"] for r in stretch_tracking(PATH, LIM, demo_t, demo_x, t, x, v, v)]
    assert ratios == pytest.approx([0.8, 1.2, 1.2], abs=0.02)


def test_a_stretch_never_finished_has_no_ratio():
    demo_t, demo_x, _ = walk(lambda x: 0.05)
    t, x, v = walk(lambda x: 0.05 if x < 0.15 else 0.0)  # stalls in the middle third
    rows = stretch_tracking(PATH, LIM, demo_t, demo_x, t, x, v, v)
    assert rows[0]["speed_ratio"] == pytest.approx(1.0, abs=0.01)
    assert rows[1]["speed_ratio"] is None and rows[2]["speed_ratio"] is None
    assert not within(rows[2]["speed_ratio"], 0.2)
    keys = metrics(rows)
    assert keys["speed_ratio_third_1"] == rows[0]["speed_ratio"]
    assert keys["velocity_force_along_third_3_N"] is None


def test_a_trial_released_part_way_is_compared_over_what_it_covers():
    demo_t, demo_x, _ = walk(lambda x: 0.05)
    t, x, v = walk(lambda x: 0.05)
    later = slice(np.searchsorted(x[:, 0], 0.04), None)  # released 4 cm along, as fast
    rows = stretch_tracking(
        PATH, LIM, demo_t, demo_x, t[later] - t[later][0], x[later], v[later], v[later]
    )
    assert [r["speed_ratio"] for r in rows] == pytest.approx([1.0, 1.0, 1.0], abs=0.02)
    beyond = slice(np.searchsorted(x[:, 0], 0.15), None)  # released in the middle third
    rows = stretch_tracking(PATH, LIM, demo_t, demo_x, t[beyond], x[beyond], v[beyond], v[beyond])
    assert rows[0]["speed_ratio"] is None and rows[1]["speed_ratio"] == pytest.approx(1.0, abs=0.02)


def test_within_is_a_band_on_both_sides():
    assert within(0.81, 0.2) and within(1.19, 0.2)
    assert not within(0.79, 0.2) and not within(1.21, 0.2)


def test_a_path_no_longer_than_lim_is_an_error():
    demo_t, demo_x, v = walk(lambda x: 0.05)
    with pytest.raises(ValueError, match="longer than Lim"):
        stretch_tracking(PATH, 0.4, demo_t, demo_x, demo_t, demo_x, v, v)


def _trial(ratios, forces):
    return {
        **{f"speed_ratio_third_{k}": r for k, r in enumerate(ratios, 1)},
        **{f"velocity_force_along_third_{k}_N": f for k, f in enumerate(forces, 1)},
    }


def test_slower_then_faster_needs_both_phases_with_their_force_signs():
    from lfd_drake.experiments import load_experiment

    config, _ = load_experiment("ch5_exp2_wire_loop")  # c_T = 0, 10, 20, 40
    assert isinstance(config, Ch5Config)
    good = _trial([0.8, 1.1, 1.0], [0.2, -0.1, 0.0])
    undamped = _trial([1.5, 1.0, 1.0], [0.0, 0.0, 0.0])  # c_T = 0: F_vel is zero, not judged
    assert slower_then_faster(config, [undamped, good, good, good])
    faster_first = _trial([1.2, 0.98, 0.98], [-0.1, 0.0, 0.0])
    resisting_while_slow = _trial([0.8, 1.1, 1.0], [-0.2, -0.1, 0.0])
    never_faster = _trial([0.8, 0.9, 0.95], [0.2, 0.1, 0.05])
    stalled = _trial([0.8, 1.1, None], [0.2, -0.1, None])
    for bad in (faster_first, resisting_while_slow, never_faster, stalled):
        assert not slower_then_faster(config, [undamped, good, good, bad])
