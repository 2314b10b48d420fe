import numpy as np
import pytest
from gmr import GMM

from lfd_drake.learning import Gmr


def random_model(rng, k, d):
    weights = rng.dirichlet(np.ones(k))
    means = rng.normal(size=(k, d))
    means[:, -1] = rng.uniform(0.0, 5.0, size=k)
    factors = rng.normal(size=(k, d, d))
    covariances = factors @ np.swapaxes(factors, 1, 2) + 0.1 * np.eye(d)
    return weights, means, covariances


@pytest.mark.parametrize("seed", range(5))
def test_matches_gmr_package_mean_and_exact_covariance(seed):
    rng = np.random.default_rng(seed)
    k, d = int(rng.integers(1, 8)), int(rng.integers(2, 5))
    weights, means, covariances = random_model(rng, k, d)
    ours = Gmr(weights, means, covariances)
    peer = GMM(n_components=k, priors=weights, means=means, covariances=covariances)
    for t in rng.uniform(-1.0, 6.0, size=7):
        reference = peer.condition([d - 1], [t]).to_mvn()
        np.testing.assert_allclose(ours.mean(t), reference.mean, rtol=0, atol=1e-9)
        np.testing.assert_allclose(ours.covariance(t), reference.covariance, rtol=0, atol=1e-9)


def test_array_queries_match_scalar_queries():
    weights, means, covariances = random_model(np.random.default_rng(7), 4, 3)
    model = Gmr(weights, means, covariances)
    times = np.linspace(-1, 6, 11)
    assert model.mean(times).shape == (11, 2)
    assert model.covariance(times).shape == (11, 2, 2)
    for i, t in enumerate(times):
        np.testing.assert_allclose(model.mean(times)[i], model.mean(t), atol=1e-14)
        np.testing.assert_allclose(
            model.covariance(times, "thesis")[i], model.covariance(t, "thesis")
        )
        np.testing.assert_allclose(model.mean_derivative(times)[i], model.mean_derivative(t))


@pytest.mark.parametrize("d", [2, 3, 4])
def test_one_time_path_matches_the_batch_path(d):
    model = Gmr(*random_model(np.random.default_rng(d), 6, d))
    times = np.concatenate([np.linspace(-50.0, 60.0, 301), model.means[:, -1]])
    batch = model.evaluate(times)
    for i, t in enumerate(times):
        for one, many in zip(model.evaluate(float(t)), batch, strict=True):
            np.testing.assert_allclose(one, many[i], rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("seed", range(3))
def test_derivative_agrees_with_central_difference(seed):
    model = Gmr(*random_model(np.random.default_rng(seed), 5, 3))
    times = np.linspace(-0.5, 5.5, 25)
    step = 1e-6
    numeric = (model.mean(times + step) - model.mean(times - step)) / (2 * step)
    np.testing.assert_allclose(model.mean_derivative(times), numeric, rtol=1e-6, atol=1e-7)


def test_thesis_covariance_matches_hand_worked_case():
    # Two components, x scalar; at t = 1 both responsibilities are 1/2 (equal distance, equal
    # variance). Σ_1 = 2 − 0.5²/1 = 1.75, Σ_2 = 1; μ_1 = 0.5, μ_2 = 1.
    model = Gmr(
        [0.5, 0.5],
        [[0.0, 0.0], [1.0, 2.0]],
        [[[2.0, 0.5], [0.5, 1.0]], [[1.0, 0.0], [0.0, 1.0]]],
    )
    np.testing.assert_allclose(model.responsibilities(1.0), [0.5, 0.5])
    np.testing.assert_allclose(model.mean(1.0), [0.75])
    # (3.16): Σ h_i² Σ_i = 0.25·1.75 + 0.25·1.
    np.testing.assert_allclose(model.covariance(1.0, method="thesis"), [[0.6875]])
    # Law of total covariance: ½(1.75 + 1) + ½(0.25² + 0.25²).
    np.testing.assert_allclose(model.covariance(1.0, method="exact"), [[1.4375]])


def test_far_from_data_times_do_not_underflow():
    model = Gmr(*random_model(np.random.default_rng(3), 3, 3))
    for t in (-1e6, 1e6):
        h = model.responsibilities(t)
        assert np.all(np.isfinite(h)) and abs(h.sum() - 1.0) < 1e-12
        assert np.all(np.isfinite(model.mean(t)))
        assert np.all(np.isfinite(model.mean_derivative(t)))
        assert np.all(np.isfinite(model.covariance(t)))


@pytest.mark.parametrize(
    "weights, means, covariances, message",
    [
        ([1.0], [[0.0, np.nan]], [np.eye(2)], "means contains 1 non-finite"),
        ([0.5, 0.5], [[0.0, 0.0]], [np.eye(2)], "weights must have shape"),
        ([1.0], [[0.0, 0.0]], [np.eye(3)], "covariances must have shape"),
        ([1.0], [[0.0]], [[[1.0]]], "at least 2 columns"),
        ([0.7], [[0.0, 0.0]], [np.eye(2)], "sum to 1"),
        ([1.0], [[0.0, 0.0]], [[[1.0, 2.0], [2.0, 1.0]]], "not positive definite"),
        ([1.0], [[0.0, 0.0]], [[[1.0, 0.2], [0.0, 1.0]]], "symmetric"),
    ],
)
def test_bad_models_are_rejected(weights, means, covariances, message):
    with pytest.raises(ValueError, match=message):
        Gmr(weights, means, covariances)


@pytest.mark.parametrize("t", [np.nan, np.inf, [0.0, np.nan]])
def test_non_finite_time_is_rejected(t):
    model = Gmr([1.0], [[0.0, 0.0]], [np.eye(2)])
    with pytest.raises(ValueError, match="t must be finite"):
        model.mean(t)


def test_unknown_covariance_method_is_rejected():
    with pytest.raises(ValueError, match="method must be"):
        Gmr([1.0], [[0.0, 0.0]], [np.eye(2)]).covariance(0.0, method="exactly")
