import cvxpy as cp
import numpy as np
import pytest

from lfd_drake.learning.arc_length import Demonstration, resample_by_arc_length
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


def straight_demonstration(force=0.3):
    """4 s along x₁ at 50 mm/s, pushed with a constant ``force`` (N) along the motion."""
    s = 0.05 * np.arange(0.0, 4.0, 0.01)
    positions = np.column_stack([s, np.zeros_like(s)])
    velocities = np.column_stack([np.full_like(s, 0.05), np.zeros_like(s)])
    forces = np.column_stack([np.full_like(s, force), np.zeros_like(s)])
    return Demonstration.checked(positions, velocities, forces)


@pytest.mark.parametrize("k_t", [200.0, 50.0])
def test_at_the_paths_start_the_bowls_pull_forward_by_about_0_4_sigma_k_t(k_t):
    # docs §6.1 (the pull at the path's start): with every sample ahead, the bowls of (5.9)
    # pull forward by ≈ ½√(2/π) σ K_T whatever u0; u0, non-increasing (5.15), cannot cancel it.
    field = learn_potential_field(
        [straight_demonstration()], PotentialFieldParameters(tangential_stiffness=k_t)
    )
    flat = PotentialField(
        field.samples, field.stiffness, np.zeros_like(field.u0), 0.02, field.target
    )
    bowls = flat.force(field.samples[0])
    estimate = 0.5 * np.sqrt(2.0 / np.pi) * field.sigma * k_t
    assert bowls[0] == pytest.approx(estimate, rel=0.1) and abs(bowls[1]) < 1e-9
    start, middle = (
        field.force(field.samples[0]),
        field.force(field.samples[len(field.samples) // 2]),
    )
    assert start[0] >= bowls[0] - 1e-6  # u0 adds to the pull, never cancels it
    assert middle[0] == pytest.approx(0.3, rel=0.05)  # inside the path: the demonstrated force
    if k_t == 200.0:  # K_T = K_min: over five times the demonstrated 0.3 N
        assert start[0] > 5 * 0.3
    # The other end of the trade: at the target the bowls hold with about K_T / 2.
    h = 1e-4
    holding = (
        field.force(field.target - [h, 0.0])[0] - field.force(field.target + [h, 0.0])[0]
    ) / (2 * h)
    assert holding == pytest.approx(k_t / 2, rel=0.1)
