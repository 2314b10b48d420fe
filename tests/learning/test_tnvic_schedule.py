import numpy as np
import pytest

from lfd_drake.learning import TnvicParameters, rotation, tnvic_schedule


def test_uncorrelated_axes_give_stiffness_inverse_to_three_sigma():
    parameters = TnvicParameters(time_constant=0.15, max_stiffness=1800.0, max_patient_force=10.0)
    sigma_t, sigma_n = 0.02, 0.004
    covariance = np.diag([sigma_t**2, sigma_n**2])
    schedule = tnvic_schedule(covariance, np.eye(2), parameters)
    np.testing.assert_allclose(schedule.standard_deviation, [sigma_t, sigma_n])
    np.testing.assert_allclose(schedule.stiffness, [10.0 / 0.06, 10.0 / 0.012])
    np.testing.assert_allclose(schedule.damping, 0.15 * schedule.stiffness)
    assert not schedule.capped.any()


def test_covariance_is_rotated_into_the_tangential_normal_frame():
    theta = 0.6
    covariance_tn = np.diag([0.03**2, 0.002**2])
    world = rotation(theta).T @ covariance_tn @ rotation(theta)
    schedule = tnvic_schedule(world, rotation(theta), TnvicParameters())
    np.testing.assert_allclose(schedule.standard_deviation, [0.03, 0.002], rtol=1e-9)


def test_correlation_shrinks_both_deviations_as_in_4_11():
    sigma_t, sigma_n, rho = 0.01, 0.02, 0.6
    covariance = np.array(
        [[sigma_t**2, rho * sigma_t * sigma_n], [rho * sigma_t * sigma_n, sigma_n**2]]
    )
    schedule = tnvic_schedule(covariance, np.eye(2), TnvicParameters(max_stiffness=1e9))
    np.testing.assert_allclose(
        schedule.standard_deviation, np.sqrt(1 - rho**2) * np.array([sigma_t, sigma_n])
    )


def test_small_and_degenerate_variability_is_capped_at_k_max():
    covariances = np.array([np.diag([1e-8, 1e-2]), [[1e-4, 1e-4], [1e-4, 1e-4]], np.zeros((2, 2))])
    schedule = tnvic_schedule(covariances, np.broadcast_to(np.eye(2), (3, 2, 2)), TnvicParameters())
    assert schedule.stiffness.shape == (3, 2)
    np.testing.assert_array_equal(schedule.capped, [[True, False], [True, True], [True, True]])
    assert np.all(schedule.stiffness <= 1800.0) and np.all(np.isfinite(schedule.stiffness))


@pytest.mark.parametrize("field", ["time_constant", "max_stiffness", "max_patient_force"])
@pytest.mark.parametrize("value", [0.0, -1.0, np.nan])
def test_bad_parameters_are_rejected(field, value):
    with pytest.raises(ValueError, match=field):
        TnvicParameters(**{field: value})


def test_one_time_and_batch_paths_agree():
    rng = np.random.default_rng(0)
    parameters = TnvicParameters()
    for _ in range(500):
        factor = rng.normal(size=(2, 2)) * rng.choice([1e-4, 1e-3, 1e-2])
        covariance = factor @ factor.T if rng.random() > 0.1 else 1e-4 * np.outer([1, 2], [1, 2])
        theta = rng.uniform(0.0, 2.0 * np.pi)
        frame = np.array([[np.cos(theta), np.sin(theta)], [-np.sin(theta), np.cos(theta)]])
        one = tnvic_schedule(covariance, frame, parameters)
        batch = tnvic_schedule(covariance[None], frame[None], parameters)
        np.testing.assert_allclose(one.standard_deviation, batch.standard_deviation[0], atol=1e-8)
        np.testing.assert_allclose(one.stiffness, batch.stiffness[0], rtol=1e-9)
        np.testing.assert_allclose(one.damping, batch.damping[0], rtol=1e-9)
        np.testing.assert_array_equal(one.capped, batch.capped[0])
