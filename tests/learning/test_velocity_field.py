import numpy as np
import pytest

from lfd_drake.learning.arc_length import resample_by_arc_length
from lfd_drake.learning.velocity_field import VelocityField


@pytest.mark.parametrize("batch", [False, True])
def test_the_field_fades_with_the_distance_to_the_path_as_5_19(batch):
    """One sample far from the target: ẋ_d = Π(dis) ẋ¹ with Π(d) = ½ − ½ tanh(6 (d − Lim/2)/Lim),
    at distances 0, Lim/2 and Lim from the sample, one point at a time and in a batch."""
    lim = 0.03
    field = VelocityField(np.zeros((1, 2)), np.array([[0.2, 0.0]]), 0.02, lim, np.array([5.0, 0.0]))
    distances = np.array([0.0, lim / 2, lim])
    points = np.column_stack([np.zeros(3), distances])
    got = field.desired_velocity(points) if batch else [field.desired_velocity(p) for p in points]
    expected = 0.5 - 0.5 * np.tanh(6.0 * (distances - lim / 2) / lim)
    np.testing.assert_allclose(np.asarray(got)[:, 0], 0.2 * expected, rtol=1e-14)
    np.testing.assert_array_equal(np.asarray(got)[:, 1], 0.0)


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
