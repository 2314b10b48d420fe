import numpy as np
import pytest

from lfd_drake.learning.bounded_potential import BoundedPotential, _grid
from lfd_drake.learning.potential_field import PotentialField


@pytest.fixture(scope="module")
def steep():
    """A field gentle on its path (≤ 2.4 N) whose bowls give > 100 N at the box's corners, and
    its bounded form (20 N)."""
    samples = np.column_stack([np.linspace(-0.05, 0.05, 21), np.zeros(21)])
    stiffness = np.tile(np.diag([300.0, 600.0]), (21, 1, 1))
    field = PotentialField(samples, stiffness, np.linspace(0.1, 0.0, 21), 0.02, samples[-1])
    return field, BoundedPotential(field, 20.0, (-0.2, -0.2), (0.2, 0.2))


def test_the_force_stays_within_its_bound_over_the_box(steep):
    """Within the bound at every point of the construction grid (5 mm), and within a few
    newtons of it between them (docs/passivity_and_safety.md)."""
    field, bounded = steep
    corner = np.array([0.2, 0.2])
    assert np.linalg.norm(field.force(corner)) > 100.0  # the learned field is steep there
    grid = _grid(bounded.lower, bounded.upper, 0.005, 100_000)
    assert np.linalg.norm(bounded.force(grid), axis=1).max() <= 20.0 * (1 + 1e-9)
    largest, _ = bounded.largest_force(spacing=0.002)
    assert 19.0 < largest <= 22.0


def test_near_the_path_the_learned_force_is_unchanged(steep):
    field, bounded = steep
    on_path = field.samples[3:18] + [0.0, 0.002]
    np.testing.assert_array_equal(bounded.force(on_path), field.force(on_path))


@pytest.mark.parametrize("point", [(0.19, 0.17), (-0.15, 0.1), (0.0, -0.18)])
def test_the_bounded_force_is_minus_the_gradient_of_its_storage(steep, point):
    """F_b = −∇U_b where the reshaping acts, so U_b is F_b's exact storage."""
    _, bounded = steep
    x, step = np.array(point), 1e-6
    gradient = [
        (bounded.potential(x + step * e) - bounded.potential(x - step * e)) / (2 * step)
        for e in np.eye(2)
    ]
    np.testing.assert_allclose(bounded.force(x), -np.array(gradient), rtol=1e-5)
    assert 0.0 < bounded.slope(bounded.field.potential(x)) < 1.0  # reshaped here


@pytest.mark.parametrize("bound", [0.0, -1.0, np.inf, np.nan])
def test_a_bound_that_is_not_a_positive_force_is_refused(steep, bound):
    with pytest.raises(ValueError, match="force_bound must be a finite number > 0 N"):
        BoundedPotential(steep[0], bound, (-0.2, -0.2), (0.2, 0.2))
