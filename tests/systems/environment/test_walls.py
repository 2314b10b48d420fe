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


def test_the_damping_is_a_parameter_of_each_context_and_its_default_holds_in_a_diagram():
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

    from lfd_drake.analysis.bench import python_callbacks
    from lfd_drake.systems.environment.walls import EnvironmentDamping

    builder = DiagramBuilder()
    environment = builder.AddSystem(ViscousEnvironment(15.0, 2, section_2=(-0.01, 40.0)))
    state = builder.AddSystem(ConstantVectorSource([0.02, 0.0, 0.1, 0.0]))
    builder.Connect(state.get_output_port(), environment.end_effector_state_port)
    logger = LogVectorOutput(environment.force_port, builder, 1e-3)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    root = simulator.get_mutable_context()
    own = environment.GetMyMutableContextFromRoot(root)
    assert environment.get_parameters(own) == EnvironmentDamping(15.0, (-0.01, 40.0))
    np.testing.assert_allclose(environment.force_port.Eval(own), [-4.0, 0.0])  # section 2
    environment.set_parameters(own, EnvironmentDamping(5.0))
    assert environment.get_parameters(own) == EnvironmentDamping(5.0)
    np.testing.assert_allclose(environment.force_port.Eval(own), [-0.5, 0.0])
    other = diagram.CreateDefaultContext()  # another Context keeps the default
    mine = environment.GetMyContextFromRoot(other)
    np.testing.assert_allclose(environment.force_port.Eval(mine), [-4.0, 0.0])
    assert python_callbacks(lambda: simulator.AdvanceTo(0.01)) == 0  # its law is C++
    forces = logger.FindLog(root).data()
    assert forces.shape == (2, 11) and np.allclose(forces[0], -0.5)  # evaluated each step
