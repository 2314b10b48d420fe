import numpy as np
import pytest

from lfd_drake.learning.arc_length import Demonstration, resample_by_arc_length


def test_resampled_points_are_evenly_spaced_and_keep_the_ends(reach):
    demo = reach()
    resampled = resample_by_arc_length(demo, 50)
    steps = np.linalg.norm(np.diff(resampled.positions, axis=0), axis=1)
    # Evenly spaced along the arc: chords of a smooth curve agree to 1 %.
    assert steps.std() / steps.mean() < 0.01
    np.testing.assert_allclose(resampled.positions[[0, -1]], demo.positions[[0, -1]])
    assert resampled.length == pytest.approx(demo.length, rel=1e-3)


def test_resting_samples_do_not_distort_the_resampling():
    line = np.column_stack([np.linspace(0, 1, 11), np.zeros(11)])
    rest = np.vstack([np.repeat(line[:1], 50, axis=0), line, np.repeat(line[-1:], 50, axis=0)])
    values = np.zeros_like(rest)
    resampled = resample_by_arc_length(Demonstration.checked(rest, values, values), 5)
    np.testing.assert_allclose(resampled.positions[:, 0], [0, 0.25, 0.5, 0.75, 1.0])


@pytest.mark.parametrize(
    "positions, velocities, forces, message",
    [
        ([[0.0, 0.0]], [[0.0, 0.0]], [[0.0, 0.0]], "at least two samples"),
        (
            [[0.0, 0.0], [1.0, 0.0]],
            [[0.0, 0.0], [0.0, 0.0]],
            [[0.0, np.nan], [0.0, 0.0]],
            "forces contains 1 non-finite",
        ),
        ([[0.0], [1.0]], [[0.0], [0.0]], [[0.0], [0.0]], "n ≥ 2"),
        (
            [[0.0, 0.0], [1.0, 0.0]],
            [[0.0, 0.0]],
            [[0.0, 0.0], [0.0, 0.0]],
            "velocities must have the shape",
        ),
    ],
)
def test_bad_demonstrations_are_rejected(positions, velocities, forces, message):
    with pytest.raises(ValueError, match=message):
        Demonstration.checked(positions, velocities, forces)


def test_a_path_of_zero_length_is_rejected():
    still = np.zeros((10, 2))
    with pytest.raises(ValueError, match="zero length"):
        resample_by_arc_length(Demonstration.checked(still, still, still), 10)
