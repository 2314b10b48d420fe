"""A campaign of seeded adversarial patients on the assisted loops, for safety reviewers
(docs/passivity_and_safety.md).

Chapter 5 loop (the Quanser robot, the bounded potential, the velocity field and its tank):
each case is booked independently of the passivity monitor, from the logged plant state and
the logged force of the humans and the environment: W_k = (J(q_k)ᵀ F_k)ᵀ (q_k+1 − q_k) and
V_k = kinetic energy (the plant's) + U_b(x_k) + S_k, over the whole case: a reading out of its
bounds or inconsistent with the joints is a fault, and the joint path stands in for it, so the
storage stays valid; only a blind step (no finite estimate) would end the booking. A second
class injects plausible sensor faults (stuck, offset, jump, delayed readings of the end
effector's position or velocity) into such cases: each is found or reported as unseen, with
its effect. Time-indexed loops (the TNVIC of chapter 4, the T–N impedance of chapter 3,
on the Quanser robot): the same patients, for bounded speed and finite states.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from lfd_drake.experiments.common import AFTER_FAULT_S, fault_events, injected_fault_report
from lfd_drake.experiments.kept_diagrams import KeptDiagrams
from lfd_drake.learning.arc_length import Demonstration, resample_by_arc_length
from lfd_drake.learning.potential_field import PotentialFieldParameters, learn_potential_field
from lfd_drake.learning.velocity_field import VelocityField
from lfd_drake.station.field_assistance import add_field_assistance, bounded_field
from lfd_drake.station.quanser_rig import QuanserRig
from lfd_drake.systems.adversarial_patient import (
    DURATION,
    KINDS,
    AdversarialForce,
    AdversarialPatient,
)
from lfd_drake.systems.controllers.velocity_field_controller import TankParameters
from lfd_drake.systems.environment.walls import EnvironmentDamping, ViscousEnvironment
from lfd_drake.systems.safety.fault_injection import PLAUSIBLE_KINDS, SignalFault
from lfd_drake.systems.safety.limits import SafetyLimits


@dataclass
class FieldCaseDiagram:
    """The chapter 5 loop's Diagram for the campaign at one step, built once and kept: each
    case writes its patient, environment damping, fields, tank and start into a fresh
    Context."""

    diagram: object
    rig: QuanserRig
    patient: AdversarialPatient
    environment: ViscousEnvironment
    assistance: object
    logs: dict

    @classmethod
    def build(cls, fields, time_step: float, faults=()) -> FieldCaseDiagram:
        """With ``faults`` (:class:`SignalFault` objects: the end effector's readings) injected."""
        potential, velocity = fields
        builder = DiagramBuilder()
        rig = QuanserRig.add_to(builder, time_step, sampled_output_ports=False)
        patient = builder.AddSystem(AdversarialPatient())
        builder.Connect(rig.state_port, patient.state_port)
        environment = builder.AddSystem(ViscousEnvironment(0.0))
        builder.Connect(rig.state_port, environment.end_effector_state_port)
        port = rig.connect_human_forces(builder, patient.get_output_port(), environment.force_port)
        assistance = add_field_assistance(
            builder, rig, potential, velocity, TankParameters(), port, faults=tuple(faults)
        )
        logged = {
            "plant": rig.plant_state_port,
            "force": port,
            "patient": patient.get_output_port(),
            "tank": assistance.velocity.tank_level_port,
            "fault": assistance.reading.fault_port,
            "implausible": assistance.reading.implausible_port,
            "blind": assistance.reading.blind_port,
            "state": rig.state_port,
            "monitor": assistance.monitor.energy_port,
            "command": assistance.command.torque_port,
            "potential_force": assistance.potential.force_port,
            "velocity_force": assistance.velocity.force_port,
            "speed_limit_power": assistance.command.speed_limit_power_port,
        }
        logs = {key: LogVectorOutput(port, builder, time_step) for key, port in logged.items()}
        return cls(builder.Build(), rig, patient, environment, assistance, logs)

    def run(self, fields, start, law, damping: float, tank: TankParameters, duration: float):
        """One case on a fresh Context; its logs."""
        simulator = self.rig.simulator(self.diagram, start, "runge_kutta2")
        root = simulator.get_mutable_context()

        def own(system):
            return system.GetMyMutableContextFromRoot(root)

        a = self.assistance
        a.potential.set_field(own(a.potential), fields[0])
        a.velocity.set_field(own(a.velocity), fields[1])
        a.velocity.set_parameters(own(a.velocity), tank)
        a.velocity.set_initial_level(own(a.velocity), tank.initial_level)
        self.patient.set_parameters(own(self.patient), law)
        self.environment.set_parameters(own(self.environment), EnvironmentDamping(damping))
        simulator.AdvanceTo(duration)
        context = simulator.get_context()
        return {key: log.FindLog(context).data().T for key, log in self.logs.items()}


FIELD_CASES = KeptDiagrams()  # per process: one Diagram per step


def run_case(fields, seed: int, time_step: float, duration: float = DURATION, faults=None):
    """One seeded adversarial case; with ``faults`` (a function of the case's rng giving
    :class:`SignalFault` objects) those are injected too (the Diagram then is built for it)."""
    rng = np.random.default_rng(seed)
    kind = KINDS[seed % len(KINDS)]
    path = fields[0].samples
    start = path[rng.integers(len(path))] + rng.normal(0.0, 0.005, size=2)
    if kind == "far_start":
        start = path[rng.integers(len(path))] + rng.uniform(0.05, 0.12) * np.array([0.0, 1.0])
    tank = TankParameters(
        tangential_damping=rng.uniform(0.0, 40.0),
        normal_damping=rng.uniform(0.0, 40.0),
        capacity=2.0,
        initial_level=rng.uniform(0.0, 2.0),
    )
    law = AdversarialForce.draw(kind, rng, path)
    damping = rng.uniform(0.0, 10.0)
    if faults is None:
        built = FIELD_CASES.get(
            repr(float(time_step)), lambda: FieldCaseDiagram.build(fields, time_step)
        )
    else:
        built = FieldCaseDiagram.build(fields, time_step, faults(rng))
    data = built.run(fields, start, law, damping, tank, duration)
    return kind, built.rig, data, tank


def independent_margins(rig, potential, data) -> np.ndarray:
    """Σ W − (V_k − V_0) at each logged step k up to the first blind one, booked from the logs
    alone."""
    plant, kinematics = rig.plant, rig.end_effector.kinematics
    plant_context = plant.CreateDefaultContext()
    states, forces, tank = data["plant"], data["force"], data["tank"][:, 0]
    end = first_blind(data)
    work, margins, initial = 0.0, [], None
    for k in range(end):
        position, jacobian, _ = kinematics.evaluate(plant_context, states[k])
        storage = plant.CalcKineticEnergy(plant_context) + potential.potential(position) + tank[k]
        if initial is None:
            initial = storage
        margins.append(work - (storage - initial))
        if k + 1 < end:
            work += float((jacobian.T @ forces[k]) @ (states[k + 1][:2] - states[k][:2]))
    return np.array(margins)


def independent_margin(rig, potential, data) -> tuple[float, int]:
    """(min_k Σ W − (V_k − V_0), its step k) up to the first blind step."""
    margins = independent_margins(rig, potential, data)
    worst = int(np.argmin(margins))
    return float(margins[worst]), worst


@dataclass(frozen=True)
class CaseResult:
    kind: str
    seed: int
    time_step: float
    margin_J: float  # the independent bookkeeping's worst margin up to the first fault
    worst_step: int
    tank_min_J: float
    tank_max_J: float
    peak_assistance_N: float
    peak_speed_mps: float
    peak_patient_force_N: float
    booked_fraction: float = 1.0  # of the case's steps, before the first blind one
    speed_limit_energy_J: float = 0.0  # what the station's speed limit removed
    fault_steps: int = 0  # steps with a reading fault (the joint path standing in)


def field_case(fields, seed: int, time_step: float, duration: float = DURATION) -> CaseResult:
    """One seeded adversarial case on the chapter 5 loop, booked independently."""
    kind, rig, data, _ = run_case(fields, seed, time_step, duration)
    return case_result(kind, seed, time_step, data, independent_margins(rig, fields[0], data))


def case_result(kind: str, seed: int, time_step: float, data, margins) -> CaseResult:
    """A case's figures from its logs ``data`` and its independent ``margins``."""
    worst = int(np.argmin(margins))
    level = data["tank"][:, 0]
    assistance = data["potential_force"] + data["velocity_force"]
    return CaseResult(
        kind,
        seed,
        time_step,
        float(margins[worst]),
        worst,
        float(level.min()),
        float(level.max()),
        float(np.linalg.norm(assistance, axis=1).max()),
        float(np.linalg.norm(data["state"][:, 2:], axis=1).max()),
        float(np.linalg.norm(data["patient"], axis=1).max()),
        booked_fraction(data),
        float(0.0 - data["speed_limit_power"][:, 0].sum() * time_step),
        int(np.count_nonzero(data["fault"][:, 0])),
    )


def first_blind(data) -> int:
    """The first logged step at which the guard had no finite estimate of a faulted reading
    (the number of steps when none): where a case's independent booking ends."""
    blind = np.flatnonzero(data["blind"][:, 0] > 0.0)
    return int(blind[0]) if len(blind) else len(data["blind"])


def booked_fraction(data) -> float:
    """The fraction of a case's logged steps that its independent booking covers."""
    return first_blind(data) / len(data["blind"])


FAULT_START = (0.05, 0.4)  # s into a case
FAULT_DURATION = (0.01, 0.15)  # s
FAULT_SIZE = {  # per kind and signal: the range of |value| drawn (m, m/s, or s of delay)
    ("offset", "end_effector_position"): (0.002, 0.03),
    ("offset", "end_effector_velocity"): (0.02, 0.5),
    ("jump", "end_effector_position"): (0.002, 0.05),
    ("jump", "end_effector_velocity"): (0.02, 1.0),
    ("delayed", "end_effector_position"): (0.005, 0.2),
    ("delayed", "end_effector_velocity"): (0.005, 0.2),
}
FAULT_SIGNALS = ("end_effector_position", "end_effector_velocity")
# J: what a faulted reading accepted within the consistency tolerances (the tank books on it,
# the plant moves by the truth) may unbalance in a plausible-fault case: the experiments' own
# passivity tolerance (ch5's passivity_tolerance_J); measured 3.2e-4 J at worst
FAULT_TOLERANCE_J = 1e-3


def plausible_fault(index: int):
    """The fault of plausible-fault case ``index``: its kind and signal cycle through
    :data:`~lfd_drake.systems.safety.fault_injection.PLAUSIBLE_KINDS` × the two readings;
    start, duration and size are drawn from the case's rng (a function of it)."""
    kind = PLAUSIBLE_KINDS[index % len(PLAUSIBLE_KINDS)]
    signal = FAULT_SIGNALS[(index // len(PLAUSIBLE_KINDS)) % len(FAULT_SIGNALS)]

    def draw(rng) -> tuple[SignalFault]:
        start, duration = rng.uniform(*FAULT_START), rng.uniform(*FAULT_DURATION)
        value = 0.0
        if kind != "stuck":
            value = rng.uniform(*FAULT_SIZE[(kind, signal)])
            value *= rng.choice([-1.0, 1.0]) if kind != "delayed" else 1.0
        return (SignalFault(signal, start, duration, value, kind),)

    return draw


@dataclass(frozen=True)
class FaultCaseResult:
    """A plausible-fault case: the adversarial case's figures and its injected fault's
    report (``injected_fault_report``: detected, peak speed and worst independent margin
    over the fault and the :data:`AFTER_FAULT_S` after it), and the peak speed of the same
    case without the fault over that window (the fault's own effect is the difference)."""

    case: CaseResult
    fault: SignalFault
    detected: bool
    peak_speed_mps: float
    worst_margin_J: float
    unfaulted_peak_speed_mps: float  # the same case without the fault, over the same window


def plausible_fault_case(fields, seed: int, time_step: float, index: int) -> FaultCaseResult:
    """Adversarial case ``seed`` with plausible fault ``index`` (:func:`plausible_fault`)
    injected into the end effector's readings, booked independently over the whole case."""
    draw = plausible_fault(index)
    injected = []

    def faults(rng):
        injected.extend(draw(rng))
        return tuple(injected)

    kind, rig, data, _ = run_case(fields, seed, time_step, faults=faults)
    margins = independent_margins(rig, fields[0], data)
    times = np.arange(len(margins)) * time_step
    n = data["state"].shape[1] // 2
    events = fault_events(
        times,
        {
            "end_effector_position": data["implausible"][: len(times), :n],
            "end_effector_velocity": data["implausible"][: len(times), n:],
        },
    )
    speed = np.linalg.norm(data["state"][: len(times), n:], axis=1)
    (report,) = injected_fault_report(times, injected, events, speed, margins)
    case = case_result(kind, seed, time_step, data, margins)
    _, _, unfaulted, _ = run_case(fields, seed, time_step)
    fault = injected[0]
    window = (times >= fault.start) & (times <= fault.end + AFTER_FAULT_S)
    unfaulted_speed = np.linalg.norm(unfaulted["state"][: len(times), n:], axis=1)[window]
    return FaultCaseResult(
        case,
        fault,
        report["detected"],
        report["peak_speed_mps"],
        float(report["worst_margin_J"]),
        float(unfaulted_speed.max()),
    )


def run_fault_campaign(cases: int, time_step: float = 1e-3, progress=None) -> list:
    """``cases`` plausible-fault cases at ``time_step``, seeds 7000 + i (fault i)."""
    fields = learned_fields()
    rows = []
    for i in range(cases):
        rows.append(plausible_fault_case(fields, 7000 + i, time_step, i))
        if progress is not None:
            progress(rows[-1])
    return rows


def time_indexed_case(
    setup, seed: int, controller: str = "tnvic", duration: float = 2.0
) -> CaseResult:
    """One seeded adversarial patient on a time-indexed loop, the chapter 4 TNVIC
    (``controller="tnvic"``) or the chapter 3 T–N impedance (``"impedance"``, Table 3.1
    T<N S=2), on the Quanser robot (``setup`` = (config, (gmr, time range))): the robot's
    peak speed, inf when any state did not stay finite."""
    from lfd_drake.learning import TnvicParameters
    from lfd_drake.systems.controllers.tangential_normal_impedance import ImpedanceParameters

    config, (gmr, time_range) = setup
    rng = np.random.default_rng(seed)
    kind = KINDS[seed % len(KINDS)]
    builder = DiagramBuilder()
    rig = QuanserRig.add_to(
        builder, config.simulation.time_step, plant_config=config.simulation.plant_config
    )
    path = gmr.mean(np.linspace(*time_range, 100))
    patient = builder.AddSystem(AdversarialPatient(AdversarialForce.draw(kind, rng, path)))
    builder.Connect(rig.state_port, patient.state_port)
    rig.connect_human_forces(builder, patient.get_output_port())
    if controller == "tnvic":
        assistance = rig.add_tnvic_assistance(
            builder, gmr, time_range, patient.get_output_port(), TnvicParameters()
        )
    else:
        assistance = rig.add_impedance_assistance(
            builder,
            gmr,
            time_range,
            patient.get_output_port(),
            ImpedanceParameters.table_3_1("T<N", 2.0),
        )
    step = config.simulation.time_step
    state = LogVectorOutput(rig.state_port, builder, step)
    force = LogVectorOutput(patient.get_output_port(), builder, step)
    desired = LogVectorOutput(assistance.impedance.GetOutputPort("desired_state"), builder, step)
    start = path[0] if kind != "far_start" else path[0] + np.array([0.0, 0.08])
    simulator = rig.simulator(
        builder.Build(), start, config.simulation.simulator_config, assistance
    )
    simulator.AdvanceTo(duration)
    context = simulator.get_context()
    states, targets = state.FindLog(context).data().T, desired.FindLog(context).data().T
    finite = bool(np.all(np.isfinite(states)) and np.all(np.isfinite(targets)))
    speed = float(np.linalg.norm(states[:, 2:], axis=1).max()) if finite else float("inf")
    peak_force = float(np.linalg.norm(force.FindLog(context).data(), axis=0).max())
    return CaseResult(kind, seed, step, 0.0, 0, 0.0, 0.0, 0.0, speed, peak_force)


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


def learned_fields(samples: int = 100):
    """The chapter 5 loop's fields (the potential in its bounded form) from
    :func:`curved_reach`."""
    demo = curved_reach()
    potential = learn_potential_field([demo], PotentialFieldParameters(samples=samples))
    velocity = VelocityField.from_demonstrations(
        [resample_by_arc_length(demo, samples)], 0.02, 0.03
    )
    return bounded_field(potential, SafetyLimits()), velocity


def run_campaign(cases: int, time_steps, duration: float = DURATION, progress=None) -> list:
    """``cases`` seeded chapter 5 cases at each of ``time_steps``; seeds 1000·(step in ms) + i."""
    fields = learned_fields()
    rows = []
    for step in time_steps:
        for case in range(cases):
            rows.append(field_case(fields, int(round(1000 * step * 1e3)) + case, step, duration))
            if progress is not None:
                progress(rows[-1])
    return rows
