import numpy as np

from lfd_drake.learning.kernel import KernelAtOnePoint, normalised_weights


def test_one_point_weights_match_the_batch_weights_and_follow_x():
    rng = np.random.default_rng(0)
    samples = rng.uniform(-0.1, 0.1, (50, 2))
    kernel = KernelAtOnePoint(samples, 0.02)
    points = np.vstack([rng.uniform(-0.2, 0.2, (30, 2)), [[50.0, -50.0]], samples[:3]])
    batch, squared = normalised_weights(points, samples, 0.02)
    for point, weights, distances in zip(points, batch, squared, strict=True):
        one, nearest = kernel.weights(point)
        np.testing.assert_allclose(one, weights, atol=1e-12)
        np.testing.assert_allclose(nearest, distances.min(), rtol=1e-9, atol=1e-15)


def test_the_kernel_keeps_nothing_between_calls():
    """Asked at x, then y, then x again (as two Contexts stepped alternately would), it gives
    x's weights each time: no last value is kept."""
    samples = np.random.default_rng(1).uniform(-0.1, 0.1, (20, 2))
    kernel = KernelAtOnePoint(samples, 0.02)
    x, y = np.array([0.01, 0.02]), np.array([-0.05, 0.0])
    first = kernel.weights(x)[0].copy()
    kernel.weights(y)
    np.testing.assert_array_equal(kernel.weights(x)[0], first)
    assert vars(kernel).keys() == {"samples", "_scale", "_scaled_norms", "_scaled_samples"}
