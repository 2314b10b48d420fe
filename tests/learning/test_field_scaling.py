import numpy as np
import pytest

from lfd_drake.learning.arc_length import resample_by_arc_length
from lfd_drake.learning.field_scaling import (
    sample_scales,
    sample_segments,
    scaled_fields,
    scaled_potential,
    scaled_velocity_field,
)
from lfd_drake.learning.frames import tangent_normal_bases
from lfd_drake.learning.learned_models import FieldModel
from lfd_drake.learning.potential_field import PotentialFieldParameters, learn_potential_field
from lfd_drake.learning.velocity_field import VelocityField

M = 60


@pytest.fixture(scope="module")
def two_demonstrations(reach):
    a = reach()
    bend = np.outer(np.sin(np.linspace(0, np.pi, len(a.positions))), [0.0, 0.01])
    b = type(a).checked(a.positions + bend, a.velocities, a.forces)
    field = learn_potential_field([a, b], PotentialFieldParameters(samples=M))
    return [resample_by_arc_length(d, M) for d in (a, b)], field


def _tangents(path):
    return tangent_normal_bases(np.gradient(path, axis=0))[:, :, 0]


def test_segments_are_equal_parts_of_each_demonstration_in_order():
    assert sample_segments(6, 2, 3).tolist() == [0, 0, 1, 1, 2, 2] * 2
    assert sample_segments(5, 1, 2).tolist() == [0, 0, 0, 1, 1]
    with pytest.raises(ValueError, match="≥ 1"):
        sample_segments(5, 1, 0)


def test_a_segments_scale_holds_at_its_middle_and_is_geometric_between():
    s = sample_scales([1.0, 0.25], 8, 2)
    # middles at samples 1.5 and 5.5: held outside them, ln s linear between
    np.testing.assert_allclose(s[:8], [1, 1, 2**-0.25, 2**-0.75, 2**-1.25, 2**-1.75, 0.25, 0.25])
    np.testing.assert_array_equal(s[8:], s[:8])
    assert sample_scales([1.0], 5, 1).tolist() == [1.0] * 5


def test_scale_one_is_the_learned_field_itself(two_demonstrations):
    _, field = two_demonstrations
    assert scaled_potential(field, np.ones(4), M) is field


@pytest.mark.parametrize("segments", [1, 5])
@pytest.mark.parametrize("s", [0.05, 0.4, 0.9])
def test_one_scale_everywhere_scales_the_force_exactly(two_demonstrations, s, segments):
    _, field = two_demonstrations
    scaled = scaled_potential(field, np.full(segments, s), M)
    points = np.random.default_rng(3).normal(field.samples.mean(axis=0), 0.05, size=(50, 2))
    points = np.vstack([points, field.samples, field.target + 0.002])  # the ends of the path too
    np.testing.assert_allclose(scaled.force(points), s * field.force(points), rtol=1e-12)


def test_segment_scales_keep_a_potential_whose_force_is_its_gradient(two_demonstrations):
    _, field = two_demonstrations
    scaled = scaled_potential(field, [1.0, 0.1, 0.6, 0.05], M)
    points = field.samples[::5] + np.random.default_rng(1).normal(0, 0.004, (24, 2))
    step = 1e-7
    numeric = np.stack(
        [
            (scaled.potential(points + step * e) - scaled.potential(points - step * e)) / (2 * step)
            for e in np.eye(2)
        ],
        axis=1,
    )
    np.testing.assert_allclose(scaled.force(points), -numeric, rtol=1e-5, atol=1e-6)


def test_each_segment_gets_its_own_share_and_never_more_than_learned(two_demonstrations):
    resampled, field = two_demonstrations
    path = resampled[0].positions
    learned = np.sum(field.force(path) * _tangents(path), axis=1)
    grid = np.random.default_rng(5).uniform(path.min(0) - 0.05, path.max(0) + 0.05, (400, 2))
    for scales in ([1.0, 0.25], [1, 0.05] * 3, [0.05, 1] * 3, [0.3, 0.7, 1.0]):
        scaled = scaled_potential(field, scales, M)
        got = np.sum(scaled.force(path) * _tangents(path), axis=1)
        # At each segment's middle sample F_T is that segment's scale × the learned (where
        # the scale changes slowly: the level is the demonstrations' mean, not this path's).
        if max(scales) / min(scales) < 5.0:
            middles = ((np.arange(len(scales)) + 0.5) * M / len(scales) - 0.5).round()
            middles = middles.astype(int)
            np.testing.assert_allclose(
                got[middles], np.asarray(scales) * learned[middles], rtol=0.1, atol=1e-3
            )
        # Nowhere, on the path or off it, is the force larger than the learned one, nor does
        # it turn: F_s = φ'(U) F_pot with 0 < φ' ≤ 1.
        for points in (path, grid):
            ratio = np.linalg.norm(scaled.force(points), axis=1) / np.linalg.norm(
                field.force(points), axis=1
            )
            assert ratio.max() <= 1.0 + 1e-12 and ratio.min() >= min(scales) - 1e-12
            a, b = scaled.force(points), field.force(points)
            cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
            assert np.max(np.abs(cross)) <= 1e-9


def test_the_target_stays_the_equilibrium(two_demonstrations):
    _, field = two_demonstrations
    scaled = scaled_potential(field, [0.05, 1.0, 0.05, 1.0], M)
    learned = np.linalg.norm(field.force(field.target))
    assert np.linalg.norm(scaled.force(field.target)) <= learned


def test_scales_outside_zero_one_or_of_the_wrong_shape_are_refused(two_demonstrations):
    _, field = two_demonstrations
    for bad in ([1.0, 1.2], [0.0, 1.0], [np.nan]):
        with pytest.raises(ValueError, match=r"in \(0, 1\]"):
            scaled_potential(field, bad, M)
    with pytest.raises(ValueError, match="one scale per segment"):
        scaled_potential(field, [[1.0]], M)
    with pytest.raises(ValueError, match="not demonstrations of 7"):
        scaled_potential(field, [1.0], 7)


def test_a_potential_that_does_not_fall_along_the_path_is_refused(two_demonstrations):
    _, field = two_demonstrations
    rising = np.tile(np.linspace(0.0, 1.0, M), 2)
    wrong = type(field)(field.samples, field.stiffness, rising, field.sigma, field.target)
    with pytest.raises(ValueError, match="falls through every segment"):
        scaled_potential(wrong, [1.0, 0.5], M)


def test_the_damping_scale_is_blended_by_the_kernel_weights(two_demonstrations):
    resampled, field = two_demonstrations
    velocity = VelocityField.from_demonstrations(resampled, field.sigma, 0.03)
    scaled = scaled_velocity_field(velocity, [1.0, 0.2], M)
    np.testing.assert_array_equal(scaled.damping_scale, sample_scales([1.0, 0.2], M, 2))
    start, end = resampled[0].positions[2], resampled[0].positions[-3]
    assert scaled.desired_velocity_and_damping_scale(start)[-1] == pytest.approx(1.0, abs=1e-3)
    assert scaled.desired_velocity_and_damping_scale(end)[-1] == pytest.approx(0.2, abs=1e-3)
    # The desired velocity itself is unchanged, and unscaled c_T blends to exactly 1.
    np.testing.assert_array_equal(scaled.desired_velocity(start), velocity.desired_velocity(start))
    assert velocity.desired_velocity_and_damping_scale(start)[-1] == 1.0
    with pytest.raises(ValueError, match="one entry per sample"):
        velocity.with_damping_scale(np.ones(3))
    with pytest.raises(ValueError, match=r"in \[0, 1\]"):
        velocity.with_damping_scale(np.full(2 * M, -0.1))


def test_a_models_fields_at_a_two_column_scale(two_demonstrations):
    resampled, field = two_demonstrations
    velocity = VelocityField.from_demonstrations(resampled, field.sigma, 0.03)
    model = FieldModel(field, velocity, (), {"samples": M})
    potential, damped = scaled_fields(model, [[0.5, 0.2], [0.5, 0.2]])
    x = resampled[0].positions[20]
    np.testing.assert_allclose(potential.force(x), 0.5 * field.force(x), rtol=1e-12)
    assert damped.desired_velocity_and_damping_scale(x)[-1] == pytest.approx(0.2)
    with pytest.raises(ValueError, match=r"\(segments, 2\)"):
        scaled_fields(model, [0.5, 0.2])
