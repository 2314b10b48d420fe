import numpy as np
import pytest

from lfd_drake.learning import hold_tangent_angle, rotation, tangent_angles


def test_rotation_maps_the_tangent_onto_the_first_axis():
    for theta in np.linspace(-np.pi, np.pi, 9):
        tangent = np.array([np.cos(theta), np.sin(theta)])
        np.testing.assert_allclose(rotation(theta) @ tangent, [1.0, 0.0], atol=1e-15)
        np.testing.assert_allclose(rotation(theta) @ rotation(theta).T, np.eye(2), atol=1e-15)
        assert np.linalg.det(rotation(theta)) == pytest.approx(1.0)  # a rotation, not a reflection
    assert rotation(np.zeros(4)).shape == (4, 2, 2)


def test_frame_is_held_where_the_path_is_at_rest():
    velocities = np.array(
        [[0.0, 0.0], [1e-9, -1e-9], [0.0, 1.0], [1.0, 1.0], [1e-12, 0.0], [0.0, 0.0], [-1.0, 0.0]]
    )
    theta = tangent_angles(velocities, rest_speed=1e-6)
    expected = [np.pi / 2, np.pi / 2, np.pi / 2, np.pi / 4, np.pi / 4, np.pi / 4, np.pi]
    np.testing.assert_allclose(theta, expected)


def test_a_path_that_never_moves_keeps_the_world_frame():
    np.testing.assert_array_equal(tangent_angles(np.zeros((3, 2)), rest_speed=0.1), np.zeros(3))


def test_online_hold_agrees_with_the_batch_function():
    rng = np.random.default_rng(1)
    velocities = rng.normal(size=(50, 2)) * (rng.uniform(size=(50, 1)) > 0.5)
    batch = tangent_angles(velocities, rest_speed=0.1)
    theta = batch[0]
    for velocity, expected in zip(velocities, batch, strict=True):
        theta = hold_tangent_angle(theta, velocity, rest_speed=0.1)
        assert theta == pytest.approx(expected)


@pytest.mark.parametrize(
    "velocities, rest_speed, message",
    [
        (np.zeros((3, 3)), 0.1, r"shape \(N, 2\)"),
        ([[0.0, np.nan]], 0.1, "non-finite"),
        (np.zeros((3, 2)), -1.0, "rest_speed"),
    ],
)
def test_bad_input_is_rejected(velocities, rest_speed, message):
    with pytest.raises(ValueError, match=message):
        tangent_angles(velocities, rest_speed)
