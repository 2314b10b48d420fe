"""A campaign of seeded adversarial patients on the assisted loops, for safety reviewers
(docs/passivity_and_safety.md).

Chapter 5 loop (the Quanser robot, the bounded potential, the velocity field and its tank):
each case is booked independently of the passivity monitor, from the logged plant state and
the logged force of the humans and the environment: W_k = (J(q_k)ᵀ F_k)ᵀ (q_k+1 − q_k) and
V_k = kinetic energy (the plant's) + U_b(x_k) + S_k, up to the first step at which a reading
left its bounds. Time-indexed loops (the TNVIC of chapter 4, the T–N impedance of chapter 3,
on the Quanser robot): the same patients, for bounded speed and finite states.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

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
    def build(cls, fields, time_step: float) -> FieldCaseDiagram:
        potential, velocity = fields
        builder = DiagramBuilder()
        rig = QuanserRig.add_to(builder, time_step, sampled_output_ports=False)
        patient = builder.AddSystem(AdversarialPatient())
        builder.Connect(rig.state_port, patient.state_port)
        environment = builder.AddSystem(ViscousEnvironment(0.0))
        builder.Connect(rig.state_port, environment.end_effector_state_port)
        port = rig.connect_human_forces(builder, patient.get_output_port(), environment.force_port)
        assistance = add_field_assistance(builder, rig, potential, velocity, TankParameters(), port)
        logged = {
            "plant": rig.plant_state_port,
            "force": port,
            "patient": patient.get_output_port(),
            "tank": assistance.velocity.tank_level_port,
            "fault": assistance.reading.fault_port,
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


def run_case(fields, seed: int, time_step: float, duration: float = DURATION):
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
    built = FIELD_CASES.get(
        repr(float(time_step)), lambda: FieldCaseDiagram.build(fields, time_step)
    )
    data = built.run(fields, start, law, damping, tank, duration)
    return kind, built.rig, data, tank


def independent_margin(rig, potential, data) -> tuple[float, int]:
    """(min_k Σ W − (V_k − V_0), its step k) up to the first fault, booked from the logs
    alone."""
    plant, kinematics = rig.plant, rig.end_effector.kinematics
    plant_context = plant.CreateDefaultContext()
    states, forces, tank = data["plant"], data["force"], data["tank"][:, 0]
    end = first_fault(data)
    work, margins, initial = 0.0, [0.0], None
    for k in range(end):
        position, jacobian, _ = kinematics.evaluate(plant_context, states[k])
        storage = plant.CalcKineticEnergy(plant_context) + potential.potential(position) + tank[k]
        if initial is None:
            initial = storage
        else:
            margins.append(work - (storage - initial))
        if k + 1 < end:
            work += float((jacobian.T @ forces[k]) @ (states[k + 1][:2] - states[k][:2]))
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
    booked_fraction: float = 1.0  # of the case's steps, before the first fault
    speed_limit_energy_J: float = 0.0  # what the station's speed limit removed


def field_case(fields, seed: int, time_step: float, duration: float = DURATION) -> CaseResult:
    """One seeded adversarial case on the chapter 5 loop, booked independently."""
    kind, rig, data, _ = run_case(fields, seed, time_step, duration)
    margin, worst = independent_margin(rig, fields[0], data)
    level = data["tank"][:, 0]
    assistance = data["potential_force"] + data["velocity_force"]
    return CaseResult(
        kind,
        seed,
        time_step,
        margin,
        worst,
        float(level.min()),
        float(level.max()),
        float(np.linalg.norm(assistance, axis=1).max()),
        float(np.linalg.norm(data["state"][:, 2:], axis=1).max()),
        float(np.linalg.norm(data["patient"], axis=1).max()),
        booked_fraction(data),
        float(0.0 - data["speed_limit_power"][:, 0].sum() * time_step),
    )


def first_fault(data) -> int:
    """The first logged step with a reading out of its bounds (the number of steps when
    none): where a case's independent booking ends."""
    faulted = np.flatnonzero(data["fault"][:, 0] > 0.0)
    return int(faulted[0]) if len(faulted) else len(data["fault"])


def booked_fraction(data) -> float:
    """The fraction of a case's logged steps that its independent booking covers."""
    return first_fault(data) / len(data["fault"])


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
