import numpy as np
import pytest

from lfd_drake.learning.arc_length import resample_by_arc_length
from lfd_drake.learning.velocity_field import VelocityField, transition


def test_transition_function_5_19():
    lim = 0.03
    assert transition(0.0, lim) == pytest.approx(0.5 - 0.5 * np.tanh(-3.0))
    assert transition(lim / 2, lim) == pytest.approx(0.5)
    assert transition(lim, lim) == pytest.approx(0.5 - 0.5 * np.tanh(3.0))


@pytest.fixture(scope="module")
def field(reach):
    return VelocityField.from_demonstrations([resample_by_arc_length(reach(), 100)], 0.02, 0.03)


def test_on_the_path_it_is_the_demonstrated_velocity(field):
    i = 40  # mid-path, far from the target
    np.testing.assert_allclose(
        field.desired_velocity(field.samples[i]), field.velocities[i], atol=0.005
    )


def test_it_is_zero_at_the_target_and_far_from_the_path(field):
    np.testing.assert_array_equal(field.desired_velocity(field.target), np.zeros(2))
    far = field.desired_velocity(np.array([[0.0, 1.0], [1e3, 1e3]]))
    assert np.all(np.isfinite(far)) and np.all(np.linalg.norm(far, axis=1) < 1e-6)


@pytest.mark.parametrize("kwargs, message", [({"sigma": 0.0}, "sigma"), ({"lim": -1.0}, "Lim")])
def test_bad_parameters_are_rejected(kwargs, message):
    arguments = {
        "samples": np.zeros((2, 2)),
        "velocities": np.zeros((2, 2)),
        "sigma": 0.02,
        "lim": 0.03,
        "target": np.zeros(2),
    } | kwargs
    with pytest.raises(ValueError, match=message):
        VelocityField(**arguments)


def test_one_point_path_matches_the_batch_path(field):
    rng = np.random.default_rng(3)
    points = np.vstack(
        [
            rng.uniform([-0.15, -0.05], [0.15, 0.1], (200, 2)),
            rng.uniform(-5.0, 5.0, (20, 2)),
            field.samples[::10],
            field.target[None],
        ]
    )
    batch = field.desired_velocity(points)
    one = np.array([field.desired_velocity(point) for point in points])
    np.testing.assert_allclose(one, batch, atol=1e-9)
