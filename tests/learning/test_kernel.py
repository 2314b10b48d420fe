import os
import subprocess
import sys

import numpy as np
import pytest
from pydrake.autodiffutils import ExtractValue, InitializeAutoDiff

from lfd_drake.learning import field_kernels
from lfd_drake.learning.kernel import normalised_weights
from lfd_drake.learning.potential_field import PotentialField
from lfd_drake.learning.velocity_field import VelocityField


def fields(rng, n):
    samples = np.cumsum(rng.normal(scale=0.01, size=(60, n)), axis=0)  # along a path
    factors = rng.normal(size=(60, n, n))
    stiffness = 100 * (factors @ np.swapaxes(factors, 1, 2) + np.eye(n))
    potential = PotentialField(samples, stiffness, rng.uniform(0, 2, 60), 0.02, samples[-1])
    velocity = VelocityField(samples, rng.normal(size=(60, n)), 0.02, 0.03, samples[-1])
    return potential, velocity


@pytest.mark.parametrize("n", [1, 2, 3])
def test_the_compiled_queries_equal_the_numpy_and_autodiff_paths(n):
    """Float queries are compiled, one point at a time and in rows; AutoDiffXd queries are
    numpy (written separately): all three agree near the path, on a sample, at the target and
    1 km away."""
    rng = np.random.default_rng(n)
    potential, velocity = fields(rng, n)
    points = np.vstack(
        [
            potential.samples[::7] + rng.normal(scale=0.01, size=(9, n)),
            potential.samples[:2],
            potential.target[None],
            np.full((1, n), 1e3),
        ]
    )
    batch_u, batch_f = potential.potential_and_force(points)
    batch_v = velocity.desired_velocity(points)
    for point, u, f, v in zip(points, batch_u, batch_f, batch_v, strict=True):
        one_u, one_f = potential.potential_and_force(point)
        scale = max(1.0, abs(u), np.abs(f).max())
        assert type(one_u) is float and abs(one_u - u) <= 1e-12 * scale
        np.testing.assert_allclose(one_f, f, rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(velocity.desired_velocity(point), v, rtol=0, atol=1e-12)
        ad_u, ad_f = potential.potential_and_force(InitializeAutoDiff(point).ravel())
        assert abs(ad_u.value() - one_u) <= 1e-12 * scale
        np.testing.assert_allclose(ExtractValue(ad_f).ravel(), one_f, atol=1e-12 * scale)
        ad_v = velocity.desired_velocity(InitializeAutoDiff(point).ravel())
        np.testing.assert_allclose(ExtractValue(ad_v).ravel(), v, rtol=0, atol=1e-12)


def test_a_strided_point_gives_the_same_answer():
    """x as a column of a matrix (not contiguous) is the same point."""
    potential, velocity = fields(np.random.default_rng(5), 2)
    matrix = np.zeros((2, 3))
    matrix[:, 0] = potential.samples[10] + 0.003
    strided, copy = matrix[:, 0], np.array(matrix[:, 0])
    assert not strided.flags.c_contiguous
    np.testing.assert_array_equal(
        potential.potential_and_force(strided)[1], potential.potential_and_force(copy)[1]
    )
    np.testing.assert_array_equal(
        velocity.desired_velocity(strided), velocity.desired_velocity(copy)
    )


def test_far_from_every_sample_the_nearest_still_has_weight_one():
    """1e3 m away, exp(−d²/2σ²) underflows for every sample; relative to the nearest it
    does not, so the blend is finite and the nearest sample's velocity."""
    samples = np.array([[0.0, 0.0], [0.05, 0.0]])
    velocities = np.array([[1.0, 0.0], [0.0, 1.0]])
    velocity = VelocityField(samples, velocities, 0.02, 0.03, np.array([5.0, 5.0]))
    far = np.array([1e3 + 0.05, 0.0])
    weights, _ = normalised_weights(far[None], samples, 0.02)
    np.testing.assert_array_equal(weights, [[0.0, 1.0]])
    out = field_kernels.kernels().desired_velocity(
        far, samples, velocities, velocity.damping_scale, 0.02, 0.03, velocity.target
    )
    assert np.all(np.isfinite(out)) and out[0] == 0.0 and out[1] == pytest.approx(0.0, abs=1e-300)


CHECK = """
import sys
import numpy as np
from pydrake.autodiffutils import ExtractValue, InitializeAutoDiff
from lfd_drake.learning.potential_field import PotentialField
print("ready", flush=True)
worst = 0.0
for n in map(int, sys.argv[1:]):
    rng = np.random.default_rng(n)
    samples = np.cumsum(rng.normal(scale=0.01, size=(40, n)), axis=0)
    factors = rng.normal(size=(40, n, n))
    stiffness = 100 * (factors @ np.swapaxes(factors, 1, 2) + np.eye(n))
    field = PotentialField(samples, stiffness, rng.uniform(0, 2, 40), 0.02, samples[-1])
    x = samples[7] + 0.003
    autodiff = ExtractValue(field.potential_and_force(InitializeAutoDiff(x).ravel())[1]).ravel()
    worst = max(worst, float(np.abs(field.potential_and_force(x)[1] - autodiff).max()))
print(worst, flush=True)
"""


def test_kernels_from_numba_s_cache_answer_in_every_dimension(tmp_path):
    """Two processes compile the kernels at once into one fresh cache, each asking for other
    dimensions; a third loads them from it and asks for 1-, 2- and 3-D fields: each answer
    equals the AutoDiffXd path (numpy)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    run = [sys.executable, "-c", CHECK]
    at_once = [
        subprocess.Popen([*run, *dims], env=env, stdout=subprocess.PIPE, text=True)
        for dims in (["2", "3"], ["3", "1"])
    ]
    for process in at_once:
        out, _ = process.communicate(timeout=600)
        assert process.returncode == 0 and float(out.split()[-1]) < 1e-9
    assert any(tmp_path.rglob("*.nbc"))  # the cache was written
    loaded = subprocess.run([*run, "3", "2", "1"], env=env, capture_output=True, text=True)
    assert loaded.returncode == 0 and float(loaded.stdout.split()[-1]) < 1e-9, loaded.stderr
