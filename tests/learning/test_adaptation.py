import numpy as np
import pytest

from lfd_drake.learning.adaptation import (
    AdaptationLaw,
    ScaleSchedule,
    segment_means,
    segment_of,
)


def test_within_the_deadband_the_scale_fades_by_the_forgetting_factor_to_the_floor():
    law = AdaptationLaw(forgetting=0.8, gain=0.5, segments=3, floor=0.05)
    scale, deadband = law.initial(), np.full((3, 2), 0.01)
    error = np.full((3, 2), 0.0099)  # just inside
    seen = [scale]
    for _ in range(30):
        scale = law.update(scale, error, deadband)
        seen.append(scale)
    assert np.allclose(seen[1], 0.8) and np.allclose(seen[2], 0.64)
    assert np.allclose(seen[-1], 0.05)  # held at the floor, never below
    assert min(s.min() for s in seen) >= 0.05


def test_error_beyond_the_deadband_raises_the_scale_and_never_above_one():
    law = AdaptationLaw(forgetting=0.9, gain=0.5, segments=2)
    scale = np.array([[0.2, 0.2], [0.2, 0.2]])
    deadband = np.full((2, 2), 0.01)
    error = np.array([[0.01, 0.02], [0.03, 1.0]])  # 0, 1, 2 and 99 deadbands beyond
    new = law.update(scale, error, deadband)
    assert new == pytest.approx(np.array([[0.18, 0.68], [1.0, 1.0]]))
    # Only the segment and axis with the error rise: the others keep fading.
    assert new[0, 0] < scale[0, 0]


def test_a_segment_without_a_finite_error_gets_the_learned_assistance():
    law = AdaptationLaw(segments=2)
    new = law.update(np.full((2, 2), 0.3), np.array([[np.nan, 0.0], [0.0, np.inf]]), 0.01)
    assert new[0, 0] == 1.0 and new[1, 1] == 1.0 and new[0, 1] < 0.3


@pytest.mark.parametrize("seed", range(5))
def test_any_errors_keep_every_scale_within_floor_and_one(seed):
    rng = np.random.default_rng(seed)
    law = AdaptationLaw(forgetting=rng.uniform(0.1, 1.0), gain=rng.uniform(0, 5), segments=4)
    scale = law.initial()
    for _ in range(50):
        scale = law.update(scale, rng.exponential(0.02, (4, 2)), rng.uniform(1e-3, 0.05, (4, 2)))
        assert np.all((scale >= law.floor) & (scale <= 1.0))


@pytest.mark.parametrize(
    "changes, named",
    [
        ({"forgetting": 0.0}, "forgetting"),
        ({"forgetting": 1.2}, "forgetting"),
        ({"gain": -1.0}, "gain"),
        ({"gain": np.nan}, "gain"),
        ({"deadband_sigmas": 0.0}, "deadband_sigmas"),
        ({"segments": 0}, "segments"),
        ({"segments": True}, "segments"),
        ({"segments": 2.5}, "segments"),
        ({"floor": 0.0}, "floor"),
        ({"floor": 1.5}, "floor"),
    ],
)
def test_a_law_out_of_range_is_refused_by_name(changes, named):
    with pytest.raises(ValueError, match=named):
        AdaptationLaw(**changes)


def test_bad_errors_and_deadbands_are_refused():
    law = AdaptationLaw(segments=2)
    with pytest.raises(ValueError, match="shape"):
        law.update(law.initial(), np.zeros((3, 2)), 0.01)
    with pytest.raises(ValueError, match="deadband"):
        law.update(law.initial(), np.zeros((2, 2)), 0.0)
    with pytest.raises(ValueError, match="≥ 0"):
        law.update(law.initial(), -np.ones((2, 2)), 0.01)


def test_segments_cut_the_time_range_equally_and_hold_outside_it():
    segment = segment_of([-1.0, 0.0, 0.99, 1.0, 2.5, 2.99, 3.0, 9.0], (0.0, 3.0), 3)
    assert segment.tolist() == [0, 0, 0, 1, 2, 2, 2, 2]
    values = np.array([[1.0, -2.0], [3.0, 2.0], [4.0, 0.0]])
    means = segment_means(values, [0, 0, 2], 3)
    assert means[0] == pytest.approx([2.0, 0.0]) and np.all(np.isnan(means[1]))
    rms = segment_means(values, [0, 0, 2], 3, rms=True)
    assert rms[0] == pytest.approx([np.sqrt(5.0), 2.0]) and rms[2] == pytest.approx([4.0, 0.0])


def test_a_schedule_is_linear_between_mid_times_and_held_outside():
    schedule = ScaleSchedule.over((0.0, 4.0), [[1.0, 0.5], [0.5, 1.0]])
    assert schedule.times == (1.0, 3.0)
    assert schedule.at(0.0) == (1.0, 0.5) and schedule.at(10.0) == (0.5, 1.0)
    assert schedule.at(2.0) == pytest.approx((np.sqrt(0.5), np.sqrt(0.5)))  # geometric
    assert schedule.at(1.5) == pytest.approx((0.5**0.25, 0.5**0.75))
    assert ScaleSchedule().at(5.0) == (1.0, 1.0)
    # ln s is linear between mid-times: its rate is ln 2 over the 2 s between them.
    assert schedule.log_rate() == pytest.approx(np.log(2.0) / 2.0)
    rates = np.diff(np.log([schedule.at(t)[0] for t in np.linspace(1.0, 3.0, 9)])) / 0.25
    assert rates == pytest.approx(-np.log(2.0) / 2.0)


@pytest.mark.parametrize(
    "times, scales, named",
    [
        ((1.0, 2.0), ((1.0, 1.0),), "one"),
        ((2.0, 1.0), ((1.0, 1.0), (1.0, 1.0)), "increasing"),
        ((1.0,), ((0.0, 1.0),), r"\(0, 1\]"),
        ((1.0,), ((1.0, 1.5),), r"\(0, 1\]"),
        ((np.nan,), ((1.0, 1.0),), "finite"),
    ],
)
def test_a_bad_schedule_is_refused(times, scales, named):
    with pytest.raises(ValueError, match=named):
        ScaleSchedule(times, scales)
