"""The chapter 5 assisted trial's Diagram, built once per trial kind and run per trial by its
Context (:mod:`~lfd_drake.experiments.kept_diagrams`).

What differs from trial to trial of an experiment, and from seed to seed — the learned fields
and the wire along them, c_T and the tank, the environment damping, the tremor, the start —
is written into a fresh Context of one Diagram (Context parameters: see
:mod:`lfd_drake.systems.context_parameters`). What shapes the Diagram — the robot and its
friction, the patient's springs, whether there is a tremor, a wire or a second section, the
safety limits, the injected faults, the step — is the kind (:func:`kind_of`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, LogVectorOutput

from lfd_drake.experiments.kept_diagrams import KeptDiagrams, kind_key
from lfd_drake.station.field_assistance import FieldAssistance, add_field_assistance
from lfd_drake.station.quanser_rig import QuanserRig
from lfd_drake.systems.environment.walls import EnvironmentDamping, ViscousEnvironment
from lfd_drake.systems.environment.wire_loop import WireLoopMonitor
from lfd_drake.systems.humans import (
    PracticingSpringPatient,
    SpringArrayPatient,
    Tremor,
    TremorForce,
    recorded_patient,
)
from lfd_drake.systems.safety.limits import ForceLimit

KEPT = KeptDiagrams()  # per process


def patient_ports(
    config, builder, rig, drawn: Tremor | None = None, practising: bool = False
) -> tuple[list, TremorForce | None]:
    """The spring array (``practising``: a patient with its own effort across repetitions, a
    Context parameter each repetition sets) and, with an amplitude, the tremor (by default the
    ``drawn`` one, the configured one at phase 0 without it; a Context parameter each trial
    sets); returns their force ports and the tremor system."""
    p = config.patient
    if practising:
        patient = PracticingSpringPatient(p.springs, p.arm_damping)
    else:
        patient = SpringArrayPatient(p.springs, p.arm_damping)
    springs = builder.AddNamedSystem("patient", patient)
    builder.Connect(rig.state_port, springs.end_effector_state_port)
    ports, tremor_system = [springs.force_port], None
    if p.tremor.amplitude > 0.0:
        law = drawn if drawn is not None else config.patient.tremor.law()
        tremor_system = builder.AddNamedSystem("tremor", TremorForce(law))
        builder.Connect(rig.state_port, tremor_system.end_effector_state_port)
        ports.append(tremor_system.force_port)
    return ports, tremor_system


def draw_tremor(config, rng: np.random.Generator) -> Tremor | None:
    """The trial's tremor, its phase drawn from ``rng`` (the one draw a seed enters); None
    without a tremor."""
    if not config.patient.tremor.amplitude > 0.0:
        return None
    return config.patient.tremor.drawn(rng)


def environment_damping(config, trial) -> EnvironmentDamping:
    """The trial's environment damping, and section 2's where it has one (experiment 3)."""
    if trial.section_2_environment_damping is None:
        return EnvironmentDamping(trial.environment_damping)
    split = config.patient.tremor.active_below_x1
    if split is None:
        raise ValueError(
            f"trial {trial.name}: section_2_environment_damping needs "
            "patient.tremor.active_below_x1 (where section 2 begins)"
        )
    return EnvironmentDamping(
        trial.environment_damping, (split, trial.section_2_environment_damping)
    )


def add_environment(builder, rig, damping: EnvironmentDamping):
    environment = builder.AddNamedSystem(
        "environment", ViscousEnvironment(damping.damping, 2, damping.section_2)
    )
    builder.Connect(rig.state_port, environment.end_effector_state_port)
    return environment


def _sum(builder, name: str, ports):
    """One port carrying the sum of ``ports``."""
    if len(ports) == 1:
        return ports[0]
    total = builder.AddNamedSystem(name, Adder(len(ports), ports[0].size()))
    for i, port in enumerate(ports):
        builder.Connect(port, total.get_input_port(i))
    return total.get_output_port()


@dataclass
class AssistanceDiagram:
    """An assisted trial's Diagram and the systems a trial writes into or reads from."""

    diagram: object
    rig: QuanserRig
    assistance: FieldAssistance
    environment: object
    tremor: TremorForce | None
    wire: WireLoopMonitor | None
    loggers: dict
    patient: object | None = None  # the practising patient, whose law each repetition sets

    @classmethod
    def build(
        cls,
        config,
        trial,
        fields,
        potential,
        tank,
        visualizer=None,
        patient_forces=None,
        practising=False,
    ):
        """Build the Diagram (its defaults from this trial; every trial sets its own); with
        ``practising``, the patient is a :class:`PracticingSpringPatient`."""
        sim = config.simulation
        builder = DiagramBuilder()
        rig = QuanserRig.add_to(
            builder,
            sim.time_step,
            sampled_output_ports=False,
            friction=config.friction,
            robot=config.robot,
            plant_config=sim.plant_config,
            visualizer=visualizer,
            speed_limit=config.safety.speed_limit,
        )
        tremor_system, patient = None, None
        if patient_forces is None:
            ports, tremor_system = patient_ports(config, builder, rig, practising=practising)
            if practising:
                patient = ports[0].get_system()
        else:
            recorded = builder.AddNamedSystem("recorded_patient", recorded_patient(*patient_forces))
            ports = [recorded.get_output_port()]
        patient_total = _sum(builder, "patient_forces", ports)
        environment = add_environment(builder, rig, environment_damping(config, trial))
        port_force = rig.connect_human_forces(builder, patient_total, environment.force_port)
        assistance = add_field_assistance(
            builder,
            rig,
            potential,
            fields.velocity,
            tank,
            port_force,
            ForceLimit(),
            config.safety,
            config.faults,
        )
        logged = {
            "state": rig.state_port,
            "patient_force": patient_total,
            "environment_force": environment.force_port,
            "energy": assistance.monitor.energy_port,
            "storage_terms": assistance.monitor.storage_terms_port,
            "tank": assistance.velocity.tank_level_port,
            "tank_flows": assistance.velocity.tank_flows_port,
            "desired_velocity": assistance.velocity.desired_velocity_port,
            "potential_force": assistance.potential.force_port,
            "velocity_force": assistance.velocity.force_port,
            "implausible_reading": assistance.reading.implausible_port,
            "fault_reading": assistance.reading.fault_port,
            "blind_reading": assistance.reading.blind_port,
            "fault_potential": assistance.potential.fault_port,
            "fault_velocity": assistance.velocity.fault_port,
            "fault_command": assistance.command.fault_port,
            "speed_limit_power": assistance.command.speed_limit_power_port,
        }
        if rig.friction is not None:
            logged["friction_power"] = rig.station.output("friction_power")
        loggers = {k: LogVectorOutput(port, builder, sim.time_step) for k, port in logged.items()}
        wire = None
        if config.wire_loop_radius is not None:
            wire = builder.AddNamedSystem(
                "wire_loop",
                WireLoopMonitor(fields.resampled.positions, config.wire_loop_radius, sim.time_step),
            )
            builder.Connect(rig.state_port, wire.end_effector_state_port)
        diagram = builder.Build()
        return cls(diagram, rig, assistance, environment, tremor_system, wire, loggers, patient)

    def simulator(
        self,
        config,
        trial,
        fields,
        potential,
        tank,
        rng: np.random.Generator,
        velocity=None,
        patient: dict | None = None,
    ):
        """A Simulator on a fresh Context of this Diagram, at rest at the trial's start, with
        the trial's fields (the velocity field ``velocity`` instead of the learned one when
        given), wire, tank, environment damping, tremor (its phase from ``rng``) and the
        practising patient's arguments ``patient`` written into the Context."""
        simulator = self.rig.simulator(
            self.diagram, trial.start, config.simulation.simulator_config
        )
        root = simulator.get_mutable_context()

        def own(system):
            return system.GetMyMutableContextFromRoot(root)

        a = self.assistance
        a.potential.set_field(own(a.potential), potential)
        a.velocity.set_field(own(a.velocity), velocity or fields.velocity)
        a.velocity.set_parameters(own(a.velocity), tank)
        a.velocity.set_initial_level(own(a.velocity), tank.initial_level)
        self.environment.set_parameters(own(self.environment), environment_damping(config, trial))
        drawn = draw_tremor(config, rng)
        if self.tremor is not None and drawn is not None:
            self.tremor.set_parameters(own(self.tremor), drawn)
        if self.wire is not None:
            self.wire.set_wire(own(self.wire), fields.resampled.positions)
        if (patient is None) != (self.patient is None):
            raise ValueError("a practising patient's arguments go with a practising Diagram")
        if patient is not None:
            self.patient.set_human(own(self.patient), **patient)
        return simulator


def kind_of(config, trial, practising: bool = False) -> str:
    """What shapes an assisted trial's Diagram (everything else is in its Context)."""
    return kind_key(
        config,
        config.friction,
        config.patient.springs,
        config.patient.arm_damping,
        config.patient.tremor.amplitude > 0.0,  # the tremor's values are in the Context
        config.wire_loop_radius,
        config.safety,
        config.faults,
        trial.section_2_environment_damping is not None,
        practising,
    )


def assistance_diagram(
    config, trial, fields, potential, tank, practising: bool = False
) -> AssistanceDiagram:
    """The assisted-trial Diagram of this trial's kind, built on first use and kept."""
    return KEPT.get(
        kind_of(config, trial, practising),
        lambda: AssistanceDiagram.build(
            config, trial, fields, potential, tank, practising=practising
        ),
    )
