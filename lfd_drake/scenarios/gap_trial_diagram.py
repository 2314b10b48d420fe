"""The chapter 4 trials' Diagrams, one per trial kind, built once and run per trial by Context
(:mod:`~lfd_drake.scenarios.kept_diagrams`).

Kinds: ``patient_alone`` (passive robot), ``demonstration`` (patient and therapist on a
passive robot), ``assisted`` (TENS patient, TNVIC) and ``worst_case`` (constant T–N force,
TNVIC). Each trial writes into a fresh Context what is its own: the patient's law (its
tremor frequency and phase drawn from the trial's generator), the therapist's reference,
the worst-case force, the learned GMR target, the TNVIC's parameters and the start. What
shapes a Diagram — the kind, the robot, the step, the controller's gains and limits, the
covariance method, the injected faults — is its key (:func:`kind_of`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from lfd_drake.scenarios.common import therapist_arguments
from lfd_drake.scenarios.kept_diagrams import KeptDiagrams, kind_key
from lfd_drake.scenarios.quanser_rig import QuanserRig, TnvicAssistance
from lfd_drake.scenarios.visualization import draw_gap_game
from lfd_drake.systems.fault_injection import faulted_reading
from lfd_drake.systems.humans import (
    TensPatient,
    Therapist,
    Tremor,
    WorstCasePatient,
    recorded_patient,
)
from lfd_drake.systems.safety import ForceLimit, WorkspaceBox

KINDS = ("patient_alone", "demonstration", "assisted", "worst_case")
KEPT = KeptDiagrams()  # per process


def tens_patient_arguments(config, rng: np.random.Generator | None) -> dict:
    """The TENS patient's law (§4.3.1) for one trial: its tremor's frequency (within the
    configured spread) and phase drawn from ``rng``; the configured ones without it."""
    p, tremor = config.patient, config.patient.tremor
    spread, phase = 0.0, 0.0
    if rng is not None:
        spread = rng.uniform(-1, 1)
        phase = rng.uniform(0.0, 2.0 * np.pi)
    frequency = tremor.frequency * (1.0 + tremor.frequency_spread * spread)
    return {
        "goal": p.wrong_goal,
        "intent_gain": p.intent_gain,
        "max_intent_force": p.max_intent_force,
        "arm_damping": p.arm_damping,
        "muscle_stiffness": p.muscle_stiffness,
        "rest_position": config.game.start,
        "tremor": Tremor(
            amplitude=tremor.amplitude,
            frequency=frequency,
            phase=phase,
            direction=tremor.direction,
        ),
        "max_force": p.max_force,
    }


@dataclass
class GapTrialDiagram:
    """A chapter 4 trial's Diagram and the systems a trial writes into or reads from."""

    kind: str
    diagram: object
    rig: QuanserRig
    patient: object
    therapist: Therapist | None
    assistance: TnvicAssistance | None
    loggers: dict

    @classmethod
    def build(
        cls,
        config,
        kind: str,
        reference=None,
        gmr_source=None,
        worst_case_force_tn=None,
        visualizer=None,
        patient_forces=None,
    ) -> GapTrialDiagram:
        """Build the Diagram of ``kind`` (its defaults from these arguments; every trial
        sets its own); recorded ``patient_forces`` replace the TENS patient of a trial."""
        if kind not in KINDS:
            raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
        sim = config.simulation
        builder = DiagramBuilder()
        rig = QuanserRig.add_to(
            builder, sim.time_step, robot=config.robot, plant_config=sim.plant_config
        )
        if kind == "worst_case":
            patient = builder.AddNamedSystem("patient", WorstCasePatient(worst_case_force_tn))
            patient_force = patient.force_port
        elif kind == "assisted" and patient_forces is not None:
            patient = builder.AddNamedSystem("patient", recorded_patient(*patient_forces))
            patient_force = patient.get_output_port()
        else:
            patient = builder.AddNamedSystem(
                "patient", TensPatient(**tens_patient_arguments(config, None))
            )
            builder.Connect(rig.end_effector.state_port, patient.end_effector_state_port)
            patient_force = patient.force_port
        loggers = {
            "state": LogVectorOutput(rig.end_effector.state_port, builder, sim.time_step),
            "patient_force": LogVectorOutput(patient_force, builder, sim.time_step),
        }
        therapist = None
        if kind == "demonstration":
            therapist = builder.AddNamedSystem(
                "therapist", Therapist(*therapist_arguments(config.therapist, reference))
            )
            builder.Connect(rig.end_effector.state_port, therapist.end_effector_state_port)
            rig.connect_human_forces(builder, patient_force, therapist.force_port)
            loggers["therapist_force"] = LogVectorOutput(
                therapist.force_port, builder, sim.time_step
            )
        else:
            rig.connect_human_forces(builder, patient_force)
        assistance = None
        if kind in ("assisted", "worst_case"):
            assistance = _add_assistance(builder, rig, config, gmr_source, patient_force, loggers)
            if kind == "worst_case":
                builder.Connect(assistance.source.GetOutputPort("frame"), patient.frame_port)
        else:
            rig.make_passive(builder)
        if visualizer is not None:
            game = config.game.game()
            visualizer.add_to(
                builder,
                rig.scene_graph,
                lambda meshcat: draw_gap_game(meshcat, game, config.patient.wrong_goal),
            )
        return cls(kind, builder.Build(), rig, patient, therapist, assistance, loggers)

    def simulator(self, config, rng, reference=None, gmr_source=None, worst_case_force_tn=None):
        """A Simulator on a fresh Context, at rest at the game's start, with this trial's
        patient (drawn from ``rng``), therapist reference, worst-case force, GMR target and
        TNVIC parameters written into the Context."""
        simulator = self.rig.simulator(
            self.diagram, config.game.start, config.simulation.simulator_config, self.assistance
        )
        root = simulator.get_mutable_context()

        def own(system):
            return system.GetMyMutableContextFromRoot(root)

        if self.kind == "worst_case":
            self.patient.set_force(own(self.patient), worst_case_force_tn)
        elif isinstance(self.patient, TensPatient):
            self.patient.set_human(own(self.patient), **tens_patient_arguments(config, rng))
        if self.therapist is not None:
            self.therapist.set_human(
                own(self.therapist), *therapist_arguments(config.therapist, reference)
            )
        if self.assistance is not None:
            source, tnvic = self.assistance.source, self.assistance.tnvic
            source.set_target(own(source), *gmr_source)
            tnvic.set_parameters(own(tnvic), config.tnvic)
        return simulator


def _add_assistance(builder, rig, config, gmr_source, patient_force, loggers) -> TnvicAssistance:
    """The TNVIC chain on the measured patient force (after any injected faults), and its
    loggers."""
    sim, c = config.simulation, config.controller
    gmr, time_range = gmr_source
    measured_force = faulted_reading(
        builder, patient_force, config.faults, {"patient_force": slice(0, 2)}, "faults"
    )
    assistance = rig.add_tnvic_assistance(
        builder,
        gmr,
        time_range,
        measured_force,
        config.tnvic,
        config.learning.covariance,
        c.pid,
        ForceLimit(c.max_force),
        WorkspaceBox(c.workspace_lower, c.workspace_upper),
    )
    tnvic = assistance.tnvic
    for key, port in (
        ("desired", tnvic.desired_position_port),
        ("stiffness", tnvic.stiffness_port),
        ("tnvic_fault", tnvic.fault_port),
        ("controller_fault", assistance.controller.GetOutputPort("fault")),
        ("commanded_force", assistance.controller.GetOutputPort("force")),
    ):
        loggers[key] = LogVectorOutput(port, builder, sim.time_step)
    return assistance


def kind_of(config, kind: str) -> str:
    """What shapes a chapter 4 trial's Diagram (everything else is in its Context)."""
    faults = config.faults if kind in ("assisted", "worst_case") else ()
    return kind_key(config, kind, config.controller, config.learning.covariance, faults)


def gap_trial_diagram(config, kind: str, **defaults) -> GapTrialDiagram:
    """The Diagram of ``kind`` for ``config``, built on first use (with ``defaults``: see
    :meth:`GapTrialDiagram.build`) and kept."""
    return KEPT.get(kind_of(config, kind), lambda: GapTrialDiagram.build(config, kind, **defaults))
