import numpy as np
import pytest

from lfd_drake.systems.environment.walls import ViscousEnvironment


def force(environment, state):
    context = environment.CreateDefaultContext()
    environment.end_effector_state_port.FixValue(context, state)
    return environment.force_port.Eval(context)


def test_section_2_damping_applies_from_its_split_on():
    environment = ViscousEnvironment(15.0, 2, section_2=(-0.01, 40.0))
    np.testing.assert_allclose(force(environment, [-0.05, 0.0, 0.1, 0.0]), [-1.5, 0.0])
    np.testing.assert_allclose(force(environment, [0.02, 0.0, 0.1, 0.0]), [-4.0, 0.0])
    with pytest.raises(ValueError):
        ViscousEnvironment(15.0, 2, section_2=(0.0, -1.0))
