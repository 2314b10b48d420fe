import numpy as np

from lfd_drake.learning.kernel import KernelAtOnePoint, normalised_weights


def test_one_point_weights_match_the_batch_weights_and_follow_x():
    rng = np.random.default_rng(0)
    samples = rng.uniform(-0.1, 0.1, (50, 2))
    kernel = KernelAtOnePoint.shared(samples, 0.02)
    points = np.vstack([rng.uniform(-0.2, 0.2, (30, 2)), [[50.0, -50.0]], samples[:3]])
    batch, squared = normalised_weights(points, samples, 0.02)
    for point, weights, distances in zip(points, batch, squared, strict=True):
        one, nearest = kernel.weights(point)
        np.testing.assert_allclose(one, weights, atol=1e-12)
        np.testing.assert_allclose(nearest, distances.min(), rtol=1e-9, atol=1e-15)


def test_fields_over_the_same_samples_share_one_kernel():
    samples = np.random.default_rng(1).uniform(-0.1, 0.1, (20, 2))
    assert KernelAtOnePoint.shared(samples, 0.02) is KernelAtOnePoint.shared(samples.copy(), 0.02)
    assert KernelAtOnePoint.shared(samples, 0.02) is not KernelAtOnePoint.shared(samples, 0.03)
    assert KernelAtOnePoint.shared(samples, 0.02) is not KernelAtOnePoint.shared(samples[:-1], 0.02)
