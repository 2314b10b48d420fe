import numpy as np
import pytest

from lfd_drake.learning.arc_length import Demonstration


def curved_reach(n: int = 2, samples: int = 2000) -> Demonstration:
    """A 20 cm reach with one bend in 4 s (minimum-jerk timing), at rest at both ends, with
    an assistive tangential force (3 N peak) and a normal force (±2 N) along it."""
    t = np.linspace(0.0, 4.0, samples)
    s = 3 * (t / 4) ** 2 - 2 * (t / 4) ** 3
    columns = [-0.1 + 0.2 * s, 0.06 * np.sin(np.pi * s)] + ([0.03 * s] if n == 3 else [])
    x = np.column_stack(columns)
    v = np.gradient(x, t, axis=0)
    tangent = v / np.maximum(np.linalg.norm(v, axis=1, keepdims=True), 1e-12)
    normal = np.zeros_like(x)
    normal[:, 1] = 2.0 * np.sin(2 * np.pi * s)
    forces = (3.0 * np.sin(np.pi * s))[:, None] * tangent + normal
    return Demonstration.checked(x, v, forces)


@pytest.fixture(scope="session")
def reach():
    return curved_reach
