import numpy as np
import pytest
from fixtures.synthetic import START, straight_reach_gmr
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import LogVectorOutput

from lfd_drake.learning import TnvicParameters
from lfd_drake.station.quanser_rig import QuanserRig
from lfd_drake.systems.controllers.tnvic import Tnvic
from lfd_drake.systems.humans import WorstCasePatient
from lfd_drake.systems.safety.limits import WorkspaceBox

TIME_RANGE = (0.0, 11.0)


def assisted_run(force_tn, duration=12.0):
    """The Quanser robot under TNVIC with a constant T–N patient force, logged at 1 kHz."""
    builder = DiagramBuilder()
    rig = QuanserRig.add_to(builder)
    patient = builder.AddSystem(WorstCasePatient(force_tn))
    rig.connect_human_forces(builder, patient.force_port)
    assistance = rig.add_tnvic_assistance(
        builder, straight_reach_gmr(), TIME_RANGE, patient.force_port
    )
    builder.Connect(assistance.source.GetOutputPort("frame"), patient.frame_port)
    logs = {
        "deviation": LogVectorOutput(assistance.tnvic.deviation_port, builder, 1e-3),
        "sigma": LogVectorOutput(assistance.tnvic.standard_deviation_port, builder, 1e-3),
        "stiffness": LogVectorOutput(assistance.tnvic.stiffness_port, builder, 1e-3),
        "state": LogVectorOutput(rig.state_port, builder, 1e-3),
        "target": LogVectorOutput(assistance.source.GetOutputPort("target"), builder, 1e-3),
    }
    diagram = builder.Build()
    simulator = rig.simulator(diagram, START, assistance=assistance)
    simulator.AdvanceTo(duration)
    context = simulator.get_context()
    return {key: logger.FindLog(context).data().T for key, logger in logs.items()} | {
        "times": logs["state"].FindLog(context).sample_times()
    }


@pytest.mark.parametrize("force_tn", [(10.0, 10.0), (-10.0, 6.0), (4.0, -10.0)])
def test_patient_force_up_to_the_maximum_keeps_deviation_within_three_sigma(force_tn):
    run = assisted_run(np.array(force_tn))
    # After the first-order transient from rest (τ = 0.15 s).
    settled = {key: value[run["times"] > 5 * 0.15] for key, value in run.items()}
    uncapped = settled["stiffness"] < 1800.0 - 1e-9
    three_sigma = 3.0 * settled["sigma"]
    ratio = np.abs(settled["deviation"]) / three_sigma
    # Where σ is steady, the virtual spring–damper keeps |x̃_ς| ≤ 3σ_ς (4.9).
    sigma_rate = np.gradient(settled["sigma"], settled["times"], axis=0) / settled["sigma"]
    # x̃ remembers the last few τ: take the largest shrink rate over the trailing 5τ.
    window = 750
    padded = np.vstack([np.zeros((window - 1, 2)), np.maximum(0.0, -sigma_rate)])
    shrink_rate = np.lib.stride_tricks.sliding_window_view(padded, window, axis=0).max(axis=-1)
    steady = uncapped & (shrink_rate < 0.02)
    assert steady.sum() > 1000
    assert np.max(ratio[steady]) <= 1.005
    # Where σ shrinks, x̃ lags by τ: the bound grows to first order by τ |σ̇|/σ, no more.
    assert np.all(ratio[uncapped] <= 1.005 + 0.15 * shrink_rate[uncapped])
    # The robot itself, tracked by the PID: the same bound plus 1 mm of tracking error
    # (T = x₁ and N = x₂ on this straight path).
    robot = np.abs(settled["state"][:, :2] - settled["target"])
    assert np.all((robot <= three_sigma * (1.005 + 0.15 * shrink_rate) + 1e-3)[uncapped])
    # And the bound is nearly reached: the patient really uses the freedom it is given.
    assert np.max(ratio[steady]) > 0.6


class NanAfter(LeafSystem):
    """A force sensor that reads (1, 2) N and fails with NaN from ``t_fail`` on."""

    def __init__(self, t_fail):
        super().__init__()
        self.t_fail = t_fail
        self.force_port = self.DeclareVectorOutputPort("force", 2, self._calc)

    def _calc(self, context, output):
        output.SetFromVector([np.nan, np.nan] if context.get_time() >= self.t_fail else [1.0, 2.0])


def test_a_nan_force_reading_is_a_fault_and_never_reaches_the_plant():
    builder = DiagramBuilder()
    rig = QuanserRig.add_to(builder)
    sensor = builder.AddSystem(NanAfter(1.0))
    rig.connect_human_forces(builder, builder.AddSystem(WorstCasePatient([0.0, 0.0])).force_port)
    assistance = rig.add_tnvic_assistance(
        builder, straight_reach_gmr(), TIME_RANGE, sensor.force_port
    )
    zero_patient = [s for s in builder.GetSystems() if isinstance(s, WorstCasePatient)][0]
    builder.Connect(assistance.source.GetOutputPort("frame"), zero_patient.frame_port)
    desired = LogVectorOutput(assistance.tnvic.desired_position_port, builder, 1e-3)
    fault = LogVectorOutput(assistance.tnvic.fault_port, builder, 1e-3)
    diagram = builder.Build()
    simulator = rig.simulator(diagram, START, assistance=assistance)
    simulator.AdvanceTo(2.0)
    context = simulator.get_context()
    times = desired.FindLog(context).sample_times()
    positions = desired.FindLog(context).data().T
    faults = fault.FindLog(context).data()[0]
    assert faults[times < 0.999].max() == 0.0
    assert np.all(faults[times > 1.002] == 1.0)
    held = positions[np.searchsorted(times, 1.0)]
    np.testing.assert_array_equal(
        positions[times > 1.002], np.broadcast_to(held, positions[times > 1.002].shape)
    )
    plant_state = rig.plant.GetPositionsAndVelocities(rig.plant.GetMyContextFromRoot(context))
    assert np.all(np.isfinite(plant_state))


def test_non_finite_covariance_is_a_fault_too():
    tnvic = Tnvic(TnvicParameters(), workspace=WorkspaceBox())
    context = tnvic.CreateDefaultContext()
    tnvic.set_initial_position(context, [0.01, 0.02])
    tnvic.patient_force_port.FixValue(context, [1.0, 0.0])
    tnvic.target_port.FixValue(context, [0.0, 0.0])
    tnvic.frame_port.FixValue(context, [1.0, 0.0])
    tnvic.covariance_port.FixValue(context, [np.nan, 0.0, 0.0, 1e-4])
    Simulator(tnvic, context).AdvanceTo(0.01)
    assert tnvic.fault_port.Eval(context)[0] == 1.0
    np.testing.assert_array_equal(tnvic.desired_position_port.Eval(context), [0.01, 0.02])


def _law_alone(schedule=None, force=(3.0, -2.0), steps=2000):
    """The TNVIC's law alone on fixed inputs (frame along x₁, Σ̂ = diag(9, 4) mm²): its state
    after ``steps`` at 1 kHz, with a stiffness ``schedule`` when given."""
    from pydrake.systems.analysis import Simulator

    from lfd_drake.systems.controllers.tnvic import TnvicLaw

    law = TnvicLaw(TnvicParameters())
    context = law.CreateDefaultContext()
    law.patient_force_port.FixValue(context, np.array(force))
    law.target_port.FixValue(context, np.zeros(2))
    law.frame_port.FixValue(context, np.array([1.0, 0.0]))
    law.covariance_port.FixValue(context, np.array([9e-6, 0.0, 0.0, 4e-6]))
    if schedule is not None:
        law.set_stiffness_scale(context, schedule)
    simulator = Simulator(law, context)
    simulator.AdvanceTo(steps * 1e-3)
    return law.get_output_port().Eval(context)


def test_a_stiffness_scale_scales_k_keeps_c_and_lets_the_deviation_grow_as_one_over_it():
    from lfd_drake.learning.adaptation import ScaleSchedule

    halved = ScaleSchedule((1.0,), ((0.5, 0.25),))
    learned = _law_alone()
    k = learned[8:10]
    assert k == pytest.approx([10.0 / (3 * 3e-3), 10.0 / (3 * 2e-3)])  # F_P,max / 3σ (4.9)
    scaled = _law_alone(halved, steps=12_000)
    assert scaled[8:10] == pytest.approx([0.5 * k[0], 0.25 * k[1]])
    # Settled (≫ τ/s = 0.6 s): x̃ = F / (s k), twice and four times the learned one.
    assert learned[0:2] == pytest.approx(np.array([3.0, -2.0]) / k, rel=1e-5)
    assert scaled[0:2] == pytest.approx([2.0 * learned[0], 4.0 * learned[1]], rel=1e-5)
    # The damping c = τ k stays as learned: the first step moves x̃ as far as the learned
    # controller's does (c ẋ̃ = F at x̃ = 0), where a scaled c would move it 2 and 4 times as far.
    first, first_scaled = _law_alone(steps=1), _law_alone(halved, steps=1)
    assert first_scaled[0:2] == pytest.approx(first[0:2], rel=5e-3)
    # A scale of 1 everywhere is the learned controller, to the last digit.
    assert np.array_equal(_law_alone(ScaleSchedule((1.0,), ((1.0, 1.0),))), learned)
