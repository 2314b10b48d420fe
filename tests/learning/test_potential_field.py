import cvxpy as cp
import numpy as np
import pytest

from lfd_drake.learning.arc_length import resample_by_arc_length
from lfd_drake.learning.frames import tangent_normal_bases
from lfd_drake.learning.potential_field import (
    PotentialField,
    PotentialFieldParameters,
    _knot_interpolation,
    _solve,
    learn_potential_field,
    normal_stiffness,
)


def random_field(rng, m=30, n=2):
    samples = rng.normal(scale=0.05, size=(m, n))
    factors = rng.normal(size=(m, n, n))
    stiffness = 100 * (factors @ np.swapaxes(factors, 1, 2) + np.eye(n))
    return PotentialField(samples, stiffness, rng.uniform(0, 2, size=m), 0.02, samples[-1])


@pytest.mark.parametrize("n", [2, 3])
def test_closed_form_force_is_minus_the_gradient(n):
    field = random_field(np.random.default_rng(n), n=n)
    points = np.random.default_rng(9).normal(scale=0.05, size=(20, n))
    step = 1e-7
    numeric = np.stack(
        [
            (field.potential(points + step * e) - field.potential(points - step * e)) / (2 * step)
            for e in np.eye(n)
        ],
        axis=1,
    )
    np.testing.assert_allclose(field.force(points), -numeric, rtol=1e-5, atol=1e-6)


def test_far_from_the_path_the_field_is_finite_and_attracts():
    field = random_field(np.random.default_rng(0))
    far = np.array([[5.0, 5.0], [-3.0, 1e3]])
    potential, force = field.potential_and_force(far)
    assert np.all(np.isfinite(potential)) and np.all(np.isfinite(force))
    nearest = field.samples[np.argmin(np.linalg.norm(field.samples - far[0], axis=1))]
    assert force[0] @ (nearest - far[0]) > 0  # pulls back towards the data


@pytest.fixture(scope="module")
def learned(reach):
    demo = reach()
    parameters = PotentialFieldParameters(samples=100)
    return demo, parameters, learn_potential_field([demo], parameters)


def test_learned_field_reproduces_the_demonstrated_tangential_force(learned):
    demo, parameters, field = learned
    resampled = resample_by_arc_length(demo, parameters.samples)
    tangent = tangent_normal_bases(np.gradient(resampled.positions, axis=0))[:, :, 0]
    demonstrated = np.sum(resampled.forces * tangent, axis=1)
    reproduced = np.sum(field.force(resampled.positions) * tangent, axis=1)
    assisting = demonstrated > 0.5
    relative = np.abs(reproduced[assisting] - demonstrated[assisting]) / demonstrated[assisting]
    assert np.mean(relative) < 0.10  # 7.2 % measured
    # The target: a small residual force and a sub-millimetre equilibrium shift.
    assert field.residual_force < 0.2 and field.equilibrium_shift < 1e-3


def test_normal_stiffness_follows_the_normal_force(learned):
    demo, parameters, field = learned
    resampled = resample_by_arc_length(demo, parameters.samples)
    bases = tangent_normal_bases(np.gradient(resampled.positions, axis=0))
    force_normal = np.abs(np.sum(resampled.forces * bases[:, :, 1], axis=1))
    stiffness_normal = np.einsum("mi,mij,mj->m", bases[:, :, 1], field.stiffness, bases[:, :, 1])
    stiffness_tangential = np.einsum(
        "mi,mij,mj->m", bases[:, :, 0], field.stiffness, bases[:, :, 0]
    )
    expected = 200 + 400 * (force_normal - force_normal.min()) / np.ptp(force_normal)
    np.testing.assert_allclose(stiffness_normal, expected, rtol=1e-9)
    np.testing.assert_allclose(stiffness_tangential, 200.0)  # K_T = K_min (docs §6.1)


def test_u0_decreases_along_the_path_to_zero_at_the_target(learned):
    field = learned[2]
    assert np.all(np.diff(field.u0) <= 1e-7)
    assert field.u0[-1] == pytest.approx(0.0, abs=1e-6)


def test_a_three_dimensional_demonstration_learns(reach):
    field = learn_potential_field([reach(3)], PotentialFieldParameters(samples=80))
    assert field.dimension == 3 and field.equilibrium_shift < 1e-3


def test_several_demonstrations_to_one_target(reach):
    a = reach()
    b_positions = a.positions + np.outer(
        np.sin(np.linspace(0, np.pi, len(a.positions))), [0.0, 0.01]
    )
    b = type(a).checked(b_positions, a.velocities, a.forces)
    field = learn_potential_field([a, b], PotentialFieldParameters(samples=60))
    assert len(field.samples) == 120 and field.residual_force < 0.3


def test_normal_stiffness_map_is_linear_between_the_extremes():
    np.testing.assert_allclose(
        normal_stiffness([[0.0], [5.0], [10.0]], 200, 600), [[200], [400], [600]]
    )
    np.testing.assert_allclose(normal_stiffness([[3.0], [3.0]], 200, 600), [[200], [200]])


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"sigma": 0.0}, "sigma must be > 0"),
        ({"min_stiffness": 700.0}, r"K_min \(700.0\) > K_max \(600.0\)"),
        ({"samples": 1}, "samples must be ≥ 2"),
    ],
)
def test_bad_parameters_are_rejected(kwargs, message):
    with pytest.raises(ValueError, match=message):
        PotentialFieldParameters(**kwargs)


def test_demonstrations_must_share_a_target(reach):
    a = reach()
    b = type(a).checked(a.positions + [0.0, 0.1], a.velocities, a.forces)
    with pytest.raises(ValueError, match="same target"):
        learn_potential_field([a, b], PotentialFieldParameters())


def test_an_infeasible_optimisation_says_so():
    x = cp.Variable()
    with pytest.raises(ValueError, match="infeasible; no field learned"):
        _solve(cp.Problem(cp.Minimize(x), [x >= 1, x <= 0]), "stage 1")


def test_knots_keep_the_field_when_m_is_past_max_knots(reach):
    demonstration = reach()
    exact = learn_potential_field(
        [demonstration], PotentialFieldParameters(samples=300, max_knots=300)
    )
    knotted = learn_potential_field([demonstration], PotentialFieldParameters(samples=300))
    points = np.random.default_rng(0).uniform([-0.12, -0.03], [0.12, 0.09], (300, 2))
    scale = np.abs(exact.force(points)).max()
    # 100 knots over 300 samples: the force differs by < 0.2 % of its largest value
    assert np.abs(knotted.force(points) - exact.force(points)).max() < 2e-3 * scale
    assert np.all(np.diff(knotted.u0) <= 1e-6)  # still monotone along the path (solver tolerance)
    assert knotted.residual_force < 0.2


def test_knot_interpolation_is_linear_and_exact_at_the_knots():
    matrix = _knot_interpolation(7, 4).toarray()
    np.testing.assert_allclose(matrix.sum(axis=1), 1.0)
    np.testing.assert_allclose(matrix @ np.array([0.0, 1.0, 2.0, 3.0]), np.linspace(0, 3, 7))
    np.testing.assert_array_equal(_knot_interpolation(5, 5).toarray(), np.eye(5))


def test_one_point_path_matches_the_batch_path(learned):
    _, _, field = learned
    rng = np.random.default_rng(3)
    points = np.vstack(
        [
            rng.uniform([-0.15, -0.05], [0.15, 0.1], (200, 2)),  # around the path
            rng.uniform(-5.0, 5.0, (20, 2)),  # far from it
            field.samples[::10],  # on samples
            field.target[None],
        ]
    )
    potential, force = field.potential_and_force(points)
    for point, u, f in zip(points, potential, force, strict=True):
        one_u, one_f = field.potential_and_force(point)
        assert one_u == pytest.approx(u, rel=1e-10, abs=1e-10)
        np.testing.assert_allclose(one_f, f, rtol=1e-9, atol=1e-9 * max(1.0, np.abs(f).max()))
