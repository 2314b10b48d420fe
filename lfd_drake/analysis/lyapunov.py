"""Lyapunov storages checked by simulation, as the thesis argues stability (docs §4, §5, §6.5).

Each controller is simulated unforced (no patient) from seeded starts away from its target,
and its storage V is recorded at every update:

- T–N impedance (3.23–3.28): V = Σ_ς ½ k_ς x̃_ς² + ½ m_ς ẋ̃_ς², dV/dt = −Σ c_ς ẋ̃_ς²;
- TNVIC (4.5–4.12) along the learned schedule k_ς(t): V = Σ_ς ½ k_ς(t) x̃_ς², non-increasing
  while k̇_ς ≤ 2 k_ς/τ (docs §5);
- chapter 5 (5.28–5.31): V = ½ vᵀM v + U_b(x) + S, the passivity monitor's storage.

A run passes when V never rises by more than ``ROUNDING`` (relative to its start) from one
update to the next.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from lfd_drake.analysis.progress import Progress

ROUNDING = 1e-9  # largest rise of V per step, relative to V at the start
STARTS = 3  # seeded starts per controller setting


@dataclass
class StorageRun:
    """V at each update of one unforced simulation."""

    label: str
    times: NDArray[np.float64]
    storage: NDArray[np.float64]

    @property
    def largest_rise(self) -> float:
        """max_k (V_{k+1} − V_k), J (≤ 0 when V never rises)."""
        return float(np.diff(self.storage).max(initial=-np.inf))

    @property
    def non_increasing(self) -> bool:
        return self.largest_rise <= ROUNDING * max(abs(float(self.storage[0])), 1e-12)

    def summary(self) -> dict:
        return {
            "label": self.label,
            "start_J": float(self.storage[0]),
            "end_J": float(self.storage[-1]),
            "largest_rise_J": self.largest_rise,
            "non_increasing": self.non_increasing,
        }


def _stepped(simulator, duration: float, h: float, read) -> tuple[np.ndarray, np.ndarray]:
    """``read(context)`` after every update up to ``duration``."""
    times, values = [], []
    for k in range(int(round(duration / h)) + 1):
        simulator.AdvanceTo(k * h)
        times.append(k * h)
        values.append(read(simulator.get_context()))
    return np.array(times), np.array(values)


def impedance_runs(parameters, rng, label: str, duration: float = 2.0, h: float = 1e-3):
    """T–N impedance ``parameters``, unforced, from ``STARTS`` seeded deviations."""
    Progress.say(f"Lyapunov storage runs: {label}")
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource

    from lfd_drake.systems.controllers.tangential_normal_impedance import TangentialNormalImpedance

    m, k = np.asarray(parameters.mass), np.asarray(parameters.stiffness)
    runs = []
    for i in range(STARTS):
        builder = DiagramBuilder()
        impedance = builder.AddSystem(TangentialNormalImpedance(parameters, h))
        for port, value in (
            (impedance.patient_force_port, [0.0, 0.0]),
            (impedance.target_port, [0.0, 0.0]),
            (impedance.frame_port, [1.0, 0.0]),
        ):
            builder.Connect(builder.AddSystem(ConstantVectorSource(value)).get_output_port(), port)
        diagram = builder.Build()
        simulator = Simulator(diagram)
        law = impedance.law
        context = law.GetMyMutableContextFromRoot(simulator.get_mutable_context())
        state = np.array(law._state.read(context))  # its default: no fault, no force yet
        drawn = rng.normal(0.0, [0.02, 0.1, 0.02, 0.1])  # x̃_T, ẋ̃_T, x̃_N, ẋ̃_N
        state[:4] = drawn[[0, 2, 1, 3]]  # the law's layout: x̃_TN, then ẋ̃_TN
        law._state.set(context, state)

        def storage(root, law=law):
            x = np.array(law._state.read(law.GetMyContextFromRoot(root))[:4])
            return 0.5 * (k @ x[0:2] ** 2 + m @ x[2:4] ** 2)

        times, values = _stepped(simulator, duration, h, storage)
        runs.append(StorageRun(f"{label} start {i + 1}", times, values))
    return runs


def tnvic_runs(
    gmr, time_range, parameters, rng, label: str = "TNVIC", h: float = 1e-3, stiffness_scale=None
):
    """The TNVIC ``parameters`` on the learned GMR's covariance and frame along its time range,
    unforced, from ``STARTS`` seeded starts 1–3 cm off the mean path (its k scaled by
    ``stiffness_scale``, a :class:`~lfd_drake.learning.adaptation.ScaleSchedule`, when given)."""
    Progress.say(f"Lyapunov storage runs: {label}")
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource

    from lfd_drake.systems.controllers.gmr_trajectory_source import GmrTrajectorySource
    from lfd_drake.systems.controllers.tnvic import Tnvic

    runs = []
    for i in range(STARTS):
        builder = DiagramBuilder()
        source = builder.AddSystem(GmrTrajectorySource(gmr, time_range, h))
        tnvic = builder.AddSystem(Tnvic(parameters, h))
        for name in ("target", "frame", "covariance"):
            builder.Connect(source.GetOutputPort(name), tnvic.GetInputPort(name))
        zero = builder.AddSystem(ConstantVectorSource([0.0, 0.0]))
        builder.Connect(zero.get_output_port(), tnvic.patient_force_port)
        simulator = Simulator(builder.Build())
        root = simulator.get_mutable_context()
        offset = rng.normal(size=2)
        offset *= rng.uniform(0.01, 0.03) / np.linalg.norm(offset)
        tnvic.set_initial_position(
            tnvic.GetMyMutableContextFromRoot(root), gmr.mean(time_range[0]) + offset
        )
        if stiffness_scale is not None:
            tnvic.set_stiffness_scale(tnvic.GetMyMutableContextFromRoot(root), stiffness_scale)

        def storage(root, tnvic=tnvic):
            context = tnvic.GetMyContextFromRoot(root)
            x, k = tnvic.deviation_port.Eval(context), tnvic.stiffness_port.Eval(context)
            return 0.5 * float(k @ x**2)

        times, values = _stepped(simulator, time_range[1], h, storage)
        # The first update sets x̃ from the start and k from the schedule: V starts there.
        runs.append(StorageRun(f"{label} start {i + 1}", times[1:], values[1:]))
    return runs


def field_runs(
    potential,
    velocity,
    tank,
    rng,
    label: str,
    duration: float = 1.5,
    h: float = 1e-3,
    robot=None,
    friction=None,
):
    """The chapter 5 loop with no human, from ``STARTS`` seeded starts near the first half of
    the path and seeded tank levels, on the experiment's ``robot`` with its joint
    ``friction`` (the Quanser and none when not given); V is the passivity monitor's
    storage."""
    Progress.say(f"Lyapunov storage runs: {label}")
    from dataclasses import replace

    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

    from lfd_drake.station.field_assistance import add_field_assistance
    from lfd_drake.station.quanser_rig import QuanserRig

    runs = []
    for i in range(STARTS):
        builder = DiagramBuilder()
        rig = QuanserRig.add_to(
            builder, h, sampled_output_ports=False, friction=friction, robot=robot
        )
        nobody = builder.AddSystem(ConstantVectorSource([0.0, 0.0]))
        port = rig.connect_human_forces(builder, nobody.get_output_port())
        level = replace(tank, initial_level=rng.uniform(0.0, tank.capacity))
        assistance = add_field_assistance(builder, rig, potential, velocity, level, port)
        energy = LogVectorOutput(assistance.monitor.energy_port, builder, h)
        path = potential.samples
        start = path[rng.integers(len(path) // 2)] + rng.normal(0.0, 0.005, size=2)
        simulator = rig.simulator(builder.Build(), start, "runge_kutta2")
        simulator.AdvanceTo(duration)
        log = energy.FindLog(simulator.get_context())
        runs.append(StorageRun(f"{label} start {i + 1}", log.sample_times(), log.data()[0]))
    return runs


def summary(runs: list[StorageRun]) -> dict:
    return {
        "runs": [r.summary() for r in runs],
        "non_increasing": all(r.non_increasing for r in runs),
        "rounding": ROUNDING,
    }


def controller_of(label: str) -> str:
    """The controller a storage run belongs to: its label without " start i"."""
    return label.rsplit(" start ", 1)[0]


def write_figure(runs: list[StorageRun], path) -> str:
    """V/V(0) of every run against time, one line per run, one colour and legend entry per
    controller; returns the file name."""
    from lfd_drake.reporting.plotting import distinct_colours, figure, save

    fig, axes = figure(1, 7.0, 4.5)
    ax = axes[0, 0]
    # One colour and one legend entry per controller, its seeded starts drawn alike.
    controllers = list(dict.fromkeys(controller_of(run.label) for run in runs))
    colours = dict(zip(controllers, distinct_colours(len(controllers)), strict=True))
    named = set()
    for run in runs:
        controller = controller_of(run.label)
        label = None if controller in named else f"{controller} ({STARTS} starts)"
        named.add(controller)
        ax.plot(
            run.times, run.storage / run.storage[0], lw=1, color=colours[controller], label=label
        )
    ax.set(
        title="Lyapunov storage, unforced, from seeded starts (V / V(0))",
        xlabel="t (s)",
        ylabel="V / V(0)",
        yscale="log",
    )
    ax.legend(fontsize=7)
    return save(fig, path)
