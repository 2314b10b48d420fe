"""Lyapunov functions checked by simulation, as the thesis argues stability: unforced, each
storage is non-increasing along the simulated trajectory from seeded starts."""

import numpy as np
import pytest
from fixtures.synthetic import straight_reach_gmr
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from lfd_drake.analysis import check, lyapunov
from lfd_drake.analysis.campaign import learned_fields
from lfd_drake.learning import TnvicParameters
from lfd_drake.systems.controllers import tangential_normal_impedance as tn_impedance
from lfd_drake.systems.controllers.tangential_normal_impedance import (
    ImpedanceParameters,
    TangentialNormalImpedance,
)
from lfd_drake.systems.controllers.tnvic import Tnvic
from lfd_drake.systems.controllers.velocity_field_controller import TankParameters

IMPEDANCE_STATE = sum(size for _, size in tn_impedance.LAYOUT)

H = 1e-3
ROUNDING = 1e-12


def _simulate(system, ports, duration, start_state=None, start_position=None):
    builder = DiagramBuilder()
    builder.AddSystem(system)
    for port, source in ports:
        builder.Connect(builder.AddSystem(source).get_output_port(), port)
    log = LogVectorOutput(system.deviation_port, builder, H)
    extra = {}
    for name in ("stiffness_port",):
        if hasattr(system, name):
            extra[name] = LogVectorOutput(getattr(system, name), builder, H)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = system.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    if start_state is not None:
        context.SetDiscreteState(start_state)
    if start_position is not None:
        system.set_initial_position(context, start_position)
    simulator.AdvanceTo(duration)
    root = simulator.get_context()
    return log.FindLog(root).data().T, {k: v.FindLog(root).data().T for k, v in extra.items()}


@pytest.mark.parametrize("ordering", ["T<N", "N<T"])
@pytest.mark.parametrize("scale", [1.0, 4.0])
def test_tn_impedance_energy_never_increases_unforced(ordering, scale):
    """(3.23)–(3.28) with F_pa = 0: V = Σ_ς ½ k_ς x̃_ς² + ½ m_ς ẋ̃_ς², dV/dt = −Σ c_ς ẋ̃_ς²;
    the exact zero-order hold samples that trajectory, so V_k is non-increasing."""
    parameters = ImpedanceParameters.table_3_1(ordering, scale)
    m, c, k = (np.asarray(v) for v in (parameters.mass, parameters.damping, parameters.stiffness))
    rng = np.random.default_rng(int(10 * scale) + len(ordering))
    for _ in range(3):
        impedance = TangentialNormalImpedance(parameters, H)
        state = np.zeros(IMPEDANCE_STATE)  # no patient force seen yet, no fault
        state[:4] = rng.normal(0.0, [0.02, 0.1, 0.02, 0.1])  # x̃_TN, ẋ̃_TN
        builder_ports = [
            (impedance.patient_force_port, ConstantVectorSource([0.0, 0.0])),
            (impedance.target_port, ConstantVectorSource([0.0, 0.0])),
            (impedance.frame_port, ConstantVectorSource([0.6, 0.8])),
        ]
        # The deviation port gives x̃; the velocities come from the state, via a second run.
        deviation, _ = _simulate(impedance, builder_ports, 2.0, start_state=state)
        velocity = np.gradient(deviation, H, axis=0)
        energy = 0.5 * (deviation**2 @ k + velocity**2 @ m)
        assert energy[0] > 1e-4
        assert np.all(np.diff(energy[5:-5]) <= 1e-9 * energy[0])
        assert energy[-1] < 0.05 * energy[0]  # it decays, not just stays


def test_tnvic_spring_energy_never_increases_unforced():
    """(4.5)–(4.12) with F_pa = 0 and k constant: c ẋ̃ + k x̃ = 0, V = ½ Σ k_ς x̃_ς² falls as
    a² per step (a = exp(−Δt/τ)); checked from seeded starts away from the target."""
    rng = np.random.default_rng(7)
    for covariance in ([1e-4, 0.0, 0.0, 4e-4], [9e-6, 2e-6, 2e-6, 4e-6]):
        tnvic = Tnvic(TnvicParameters(), H)
        ports = [
            (tnvic.patient_force_port, ConstantVectorSource([0.0, 0.0])),
            (tnvic.target_port, ConstantVectorSource([0.0, 0.0])),
            (tnvic.frame_port, ConstantVectorSource([1.0, 0.0])),
            (tnvic.covariance_port, ConstantVectorSource(covariance)),
        ]
        start = rng.normal(0.0, 0.03, size=2)
        deviation, extra = _simulate(tnvic, ports, 1.0, start_position=start)
        stiffness = extra["stiffness_port"]
        energy = 0.5 * np.sum(stiffness * deviation**2, axis=1)
        moving = energy[2:]
        assert moving[0] > 1e-3
        assert np.all(np.diff(moving) <= ROUNDING)
        ratio = moving[1:] / moving[:-1]
        np.testing.assert_allclose(ratio[:200], np.exp(-2 * H / 0.15), rtol=1e-9)


def test_tnvic_spring_energy_never_increases_while_k_grows_slowly():
    """With k(t) varying, d/dt ½ k x̃² = x̃² (½ k̇ − k/τ): non-increasing while k̇ ≤ 2k/τ. The
    covariance shrinks (k grows) at a rate 1 /s, well inside that."""
    tnvic = Tnvic(TnvicParameters(), H)
    times = np.linspace(0.0, 1.0, 11)
    variances = 4e-4 * np.exp(-2.0 * times)  # σ ∝ e^{−t}, k ∝ e^{t} (uncapped)
    covariance = np.vstack([variances, 0 * variances, 0 * variances, variances])
    ports = [
        (tnvic.patient_force_port, ConstantVectorSource([0.0, 0.0])),
        (tnvic.target_port, ConstantVectorSource([0.0, 0.0])),
        (tnvic.frame_port, ConstantVectorSource([1.0, 0.0])),
        (
            tnvic.covariance_port,
            TrajectorySource(PiecewisePolynomial.FirstOrderHold(times, covariance)),
        ),
    ]
    deviation, extra = _simulate(tnvic, ports, 1.0, start_position=[0.02, -0.01])
    energy = 0.5 * np.sum(extra["stiffness_port"] * deviation**2, axis=1)[2:]
    assert np.all(np.diff(energy) <= ROUNDING)


def test_chapter_5_storage_never_increases_without_a_human():
    """Chapter 5 with no patient and no environment: V = ½ vᵀM v + U + S (5.28–5.31) is
    non-increasing along the discrete loop, from seeded starts near the path and tank levels."""
    potential, velocity = learned_fields()
    runs = lyapunov.field_runs(
        potential,
        velocity,
        TankParameters(capacity=2.0, initial_level=2.0),
        np.random.default_rng(3),
        "fields",
    )
    assert len(runs) == lyapunov.STARTS
    for run in runs:
        assert run.storage[0] > 0.0
        assert run.non_increasing and run.largest_rise <= 1e-9
        assert run.storage[-1] < run.storage[0]


def test_library_impedance_runs_decay_and_a_rise_is_caught():
    runs = lyapunov.impedance_runs(
        ImpedanceParameters.table_3_1("N<T", 4.0), np.random.default_rng(1), "N<T S=4"
    )
    assert all(r.non_increasing and r.storage[-1] < 0.05 * r.storage[0] for r in runs)
    rising = lyapunov.StorageRun("x", np.arange(3.0), np.array([1.0, 0.9, 0.9 + 1e-6]))
    assert not rising.non_increasing and rising.largest_rise == pytest.approx(1e-6)


def test_tnvic_on_a_learned_schedule_holds_with_the_shipped_time_constant_only():
    """V = ½ Σ k_ς(t) x̃_ς² falls while k̇ ≤ 2k/τ (docs §5): with τ = 0.15 s (Table 4.1) on a
    GMR's schedule it never rises; with τ = 50 s the deviation decays too slowly for the
    stiffness growing along the reach, and the check says so."""
    gmr, time_range = straight_reach_gmr(), (0.0, 11.0)
    shipped = lyapunov.tnvic_runs(gmr, time_range, TnvicParameters(), np.random.default_rng(2))
    assert all(r.non_increasing for r in shipped)
    slow = lyapunov.tnvic_runs(
        gmr, time_range, TnvicParameters(time_constant=50.0), np.random.default_rng(2)
    )
    assert not any(r.non_increasing for r in slow)
    text, ok = check.lyapunov_report(shipped + slow)
    assert not ok and "NO" in text
