import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.primitives import Linearize

from lfd_drake.systems.controllers.tangential_normal_impedance import (
    ImpedanceParameters,
    TangentialNormalImpedance,
)
from lfd_drake.systems.safety.limits import WorkspaceBox

TABLE_3_1 = [(ordering, scale) for ordering in ("T<N", "N<T") for scale in (1, 2, 4)]
WIDE = WorkspaceBox((-10.0, -10.0), (10.0, 10.0))


def fixed_context(system, force=(0.0, 0.0), target=(0.0, 0.0), angle=0.3):
    context = system.CreateDefaultContext()
    system.patient_force_port.FixValue(context, np.asarray(force, float))
    system.target_port.FixValue(context, np.asarray(target, float))
    system.frame_port.FixValue(context, [np.cos(angle), np.sin(angle)])
    return context


@pytest.mark.parametrize("ordering, scale", TABLE_3_1)
def test_linearised_closed_loop_has_table_3_1_damping_ratio_and_frequency(ordering, scale):
    parameters = ImpedanceParameters.table_3_1(ordering, scale)
    system = TangentialNormalImpedance(parameters, period=1e-3, workspace=WIDE)
    context = fixed_context(system)
    # An operating point holds its force reading: started, any hold long over (the count stops
    # at the hold's 50 steps), the last reading within range (zero) known.
    own = system.law_context(context)
    held = own.get_discrete_state(0).CopyToVector()
    held[-5:-3] = [50.0, 1.0]
    held[-1] = 1.0
    own.SetDiscreteState(0, held)
    linear = Linearize(
        system,
        context,
        input_port_index=system.patient_force_port.get_index(),
        output_port_index=system.desired_position_port.get_index(),
    )
    assert linear.time_period() == pytest.approx(1e-3)
    z = np.linalg.eigvals(linear.A())
    # Drop the fault bookkeeping: the plausibility's state copies the reading or is held
    # (z = 0 or 1), the start flag cleared (z = 0), like the desired position and velocity it
    # copies (z = 0).
    s = np.log(z[(np.abs(z) > 1e-9) & (np.abs(z - 1.0) > 1e-12)].astype(complex)) / 1e-3
    assert len(s) == 4  # two virtual mass–spring–dampers
    np.testing.assert_allclose(np.abs(s), 2.0, rtol=1e-9)
    np.testing.assert_allclose(-s.real / np.abs(s), 0.7, rtol=1e-9)
    np.testing.assert_allclose(parameters.damping_ratio, 0.7)
    np.testing.assert_allclose(parameters.natural_frequency, 2.0)


def test_constant_push_settles_at_force_over_stiffness_in_each_axis():
    parameters = ImpedanceParameters.table_3_1("T<N", 1)  # k_T = 200, k_N = 400
    system = TangentialNormalImpedance(parameters, workspace=WIDE)
    angle, target = 0.8, np.array([0.01, -0.02])
    force_tn = np.array([4.0, -2.0])
    rotation = np.array([[np.cos(angle), np.sin(angle)], [-np.sin(angle), np.cos(angle)]])
    context = fixed_context(system, rotation.T @ force_tn, target, angle)
    system.set_initial_position(context, target)
    simulator = Simulator(system, context)
    simulator.AdvanceTo(8.0)
    deviation = system.deviation_port.Eval(context)
    np.testing.assert_allclose(deviation, force_tn / np.array([200.0, 400.0]), rtol=1e-4)
    desired = system.desired_position_port.Eval(context)
    np.testing.assert_allclose(desired, target + rotation.T @ deviation, atol=1e-12)


def test_non_finite_force_holds_the_last_desired_position_and_flags_a_fault():
    system = TangentialNormalImpedance(ImpedanceParameters.table_3_1("T<N", 1), workspace=WIDE)
    context = fixed_context(system, force=(3.0, 1.0))
    simulator = Simulator(system, context)
    simulator.AdvanceTo(0.5)
    held = system.desired_position_port.Eval(context).copy()
    assert system.fault_port.Eval(context)[0] == 0.0
    system.patient_force_port.FixValue(context, [np.nan, 0.0])
    simulator.AdvanceTo(0.6)
    np.testing.assert_array_equal(system.desired_position_port.Eval(context), held)
    np.testing.assert_array_equal(system.desired_state_port.Eval(context)[2:], [0.0, 0.0])
    assert system.fault_port.Eval(context)[0] == 1.0


def test_desired_position_is_clamped_to_the_workspace():
    box = WorkspaceBox((-0.05, -0.05), (0.05, 0.05))
    system = TangentialNormalImpedance(ImpedanceParameters.table_3_1("T<N", 1), workspace=box)
    context = fixed_context(system, force=(100.0, 0.0), angle=0.0)  # 100 N / 200 N/m = 0.5 m
    Simulator(system, context).AdvanceTo(6.0)
    assert system.desired_position_port.Eval(context)[0] == pytest.approx(0.05)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"mass": (1.0, 0.0), "damping": (1.0, 1.0), "stiffness": (1.0, 1.0)}, "mass"),
        ({"mass": (1.0, 1.0), "damping": (1.0, np.nan), "stiffness": (1.0, 1.0)}, "damping"),
    ],
)
def test_bad_parameters_are_rejected(kwargs, message):
    with pytest.raises(ValueError, match=message):
        ImpedanceParameters(**kwargs)


def test_unknown_ordering_is_rejected():
    with pytest.raises(ValueError, match="ordering"):
        ImpedanceParameters.table_3_1("T=N", 1)
