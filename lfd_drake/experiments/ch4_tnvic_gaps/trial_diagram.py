"""The chapter 4 trials' Diagrams, one per trial kind, built once and run per trial by Context
(:mod:`~lfd_drake.experiments.kept_diagrams`).

Kinds (:class:`GapTrialKind`): ``patient_alone`` (passive robot), ``demonstration`` (patient
and therapist on a passive robot), ``assisted`` (TENS patient, TNVIC) and ``worst_case``
(constant T–N force, TNVIC). Each trial writes into a fresh Context what is its own: the
patient's law (its tremor frequency and phase drawn from the trial's generator), the
therapist's reference, the worst-case force, the learned GMR target, the TNVIC's parameters
and the start. What shapes a Diagram — the kind, the robot, the step, the controller's gains
and limits, the covariance method, the injected faults — is its key (:func:`kind_of`).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Demultiplexer, LogVectorOutput

from lfd_drake.experiments.common import therapist_arguments
from lfd_drake.experiments.kept_diagrams import KeptDiagrams, kind_key, trial_kind
from lfd_drake.station.quanser_rig import QuanserRig, TnvicAssistance
from lfd_drake.station.visualization import draw_gap_game
from lfd_drake.systems.humans import (
    PracticingPatient,
    TensPatient,
    Therapist,
    WorstCasePatient,
    recorded_patient,
)
from lfd_drake.systems.safety.fault_injection import faulted_reading
from lfd_drake.systems.safety.limits import ForceLimit, WorkspaceBox


class GapTrialKind(StrEnum):
    """What a chapter 4 trial is: it shapes the trial's Diagram."""

    PATIENT_ALONE = "patient_alone"  # the TENS patient on the passive robot
    DEMONSTRATION = "demonstration"  # the patient and the therapist on the passive robot
    ASSISTED = "assisted"  # the TENS patient (or its recorded forces), TNVIC
    WORST_CASE = "worst_case"  # a constant T–N force, TNVIC
    REPETITION = "repetition"  # the practising patient (its own effort), TNVIC at a scale


KINDS = tuple(GapTrialKind)
ASSISTED_KINDS = (GapTrialKind.ASSISTED, GapTrialKind.WORST_CASE, GapTrialKind.REPETITION)
KEPT = KeptDiagrams()  # per process


def tens_patient_arguments(config, rng: np.random.Generator | None) -> dict:
    """The TENS patient's law (§4.3.1) for one trial: its tremor's frequency (within the
    configured spread) and phase drawn from ``rng``; the configured ones without it."""
    p = config.patient
    return {
        "goal": p.wrong_goal,
        "intent_gain": p.intent_gain,
        "max_intent_force": p.max_intent_force,
        "arm_damping": p.arm_damping,
        "muscle_stiffness": p.muscle_stiffness,
        "rest_position": config.game.start,
        "tremor": p.tremor.drawn(rng),
        "max_force": p.max_force,
    }


def practising_patient_arguments(config, rng: np.random.Generator | None, voluntary) -> dict:
    """A repetition's practising patient: the TENS patient's law (:func:`tens_patient_arguments`)
    and its own ``voluntary`` effort (``reference``, ``effort_force``, ``grip_stiffness``,
    ``grip_damping``; none without)."""
    return {**tens_patient_arguments(config, rng), **(voluntary or {})}


@dataclass
class GapTrialDiagram:
    """A chapter 4 trial's Diagram and the systems a trial writes into or reads from."""

    kind: GapTrialKind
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
        kind: GapTrialKind | str,
        reference=None,
        gmr_source=None,
        worst_case_force_tn=None,
        visualizer=None,
        patient_forces=None,
        voluntary=None,
        stiffness_scale=None,
    ) -> GapTrialDiagram:
        """Build the Diagram of ``kind`` (its defaults from these arguments; every trial
        sets its own); recorded ``patient_forces`` replace the TENS patient of a trial."""
        kind = trial_kind(GapTrialKind, kind)
        sim = config.simulation
        builder = DiagramBuilder()
        rig = QuanserRig.add_to(
            builder,
            sim.time_step,
            robot=config.robot,
            plant_config=sim.plant_config,
            visualizer=visualizer,
        )
        if kind == GapTrialKind.WORST_CASE:
            patient = builder.AddNamedSystem("patient", WorstCasePatient(worst_case_force_tn))
            patient_force = patient.force_port
        elif kind == GapTrialKind.ASSISTED and patient_forces is not None:
            patient = builder.AddNamedSystem("patient", recorded_patient(*patient_forces))
            patient_force = patient.get_output_port()
        elif kind == GapTrialKind.REPETITION:
            patient = builder.AddNamedSystem(
                "patient",
                PracticingPatient(**practising_patient_arguments(config, None, voluntary)),
            )
            builder.Connect(rig.state_port, patient.end_effector_state_port)
            patient_force = patient.force_port
        else:
            patient = builder.AddNamedSystem(
                "patient", TensPatient(**tens_patient_arguments(config, None))
            )
            builder.Connect(rig.state_port, patient.end_effector_state_port)
            patient_force = patient.force_port
        loggers = {
            "state": LogVectorOutput(rig.state_port, builder, sim.time_step),
            "patient_force": LogVectorOutput(patient_force, builder, sim.time_step),
        }
        therapist = None
        if kind == GapTrialKind.DEMONSTRATION:
            therapist = builder.AddNamedSystem(
                "therapist", Therapist(*therapist_arguments(config.therapist, reference))
            )
            builder.Connect(rig.state_port, therapist.end_effector_state_port)
            rig.connect_human_forces(builder, patient_force, therapist.force_port)
            loggers["therapist_force"] = LogVectorOutput(
                therapist.force_port, builder, sim.time_step
            )
        else:
            rig.connect_human_forces(builder, patient_force)
        assistance = None
        if kind in ASSISTED_KINDS:
            assistance = _add_assistance(builder, rig, config, gmr_source, patient_force, loggers)
            if kind == GapTrialKind.WORST_CASE:
                builder.Connect(assistance.source.GetOutputPort("frame"), patient.frame_port)
        else:
            rig.make_passive(builder)
        if visualizer is not None:
            game = config.game.game()
            visualizer.draw(
                lambda meshcat: draw_gap_game(meshcat, game, config.patient.wrong_goal),
            )
        return cls(kind, builder.Build(), rig, patient, therapist, assistance, loggers)

    def simulator(
        self,
        config,
        rng,
        reference=None,
        gmr_source=None,
        worst_case_force_tn=None,
        voluntary=None,
        stiffness_scale=None,
    ):
        """A Simulator on a fresh Context, at rest at the game's start, with this trial's
        patient (drawn from ``rng``; its ``voluntary`` effort in a repetition), therapist
        reference, worst-case force, GMR target and TNVIC parameters (with a repetition's
        ``stiffness_scale``) written into the Context."""
        simulator = self.rig.simulator(
            self.diagram, config.game.start, config.simulation.simulator_config, self.assistance
        )
        root = simulator.get_mutable_context()

        def own(system):
            return system.GetMyMutableContextFromRoot(root)

        if self.kind == GapTrialKind.WORST_CASE:
            self.patient.set_force(own(self.patient), worst_case_force_tn)
        elif isinstance(self.patient, PracticingPatient):
            self.patient.set_human(
                own(self.patient), **practising_patient_arguments(config, rng, voluntary)
            )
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
            if stiffness_scale is not None:  # a fresh Context is unscaled
                tnvic.set_stiffness_scale(own(tnvic), stiffness_scale)
        return simulator


def _add_assistance(builder, rig, config, gmr_source, patient_force, loggers) -> TnvicAssistance:
    """The TNVIC chain on the measured patient force (after any injected faults), and its
    loggers."""
    sim, c = config.simulation, config.controller
    gmr, time_range = gmr_source
    measured_force = faulted_reading(
        builder,
        patient_force,
        config.faults,
        {"patient_force": slice(0, 2)},
        "faults",
        sim.time_step,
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
    # x_des out of [x_des; ẋ_des] by Drake's Demultiplexer (C++, no Python call per step).
    desired = builder.AddNamedSystem("desired_position", Demultiplexer([2, 2]))
    builder.Connect(tnvic.desired_state_port, desired.get_input_port())
    for key, port in (
        ("desired", desired.get_output_port(0)),
        ("stiffness", tnvic.stiffness_port),
        ("tnvic_fault", tnvic.fault_port),
        ("controller_fault", assistance.controller.GetOutputPort("fault")),
        ("commanded_force", assistance.controller.GetOutputPort("force")),
    ):
        loggers[key] = LogVectorOutput(port, builder, sim.time_step)
    return assistance


def injected_faults(config, kind: GapTrialKind | str) -> tuple:
    """The faults a trial of ``kind`` injects: the file's, where the TNVIC reads the force."""
    kind = trial_kind(GapTrialKind, kind)
    return config.faults if kind in ASSISTED_KINDS else ()


def kind_of(config, kind: GapTrialKind | str) -> str:
    """What shapes a chapter 4 trial's Diagram (everything else is in its Context)."""
    kind = trial_kind(GapTrialKind, kind)
    faults = injected_faults(config, kind)
    return kind_key(config, kind.value, config.controller, config.learning.covariance, faults)


def gap_trial_diagram(config, kind: GapTrialKind | str, **defaults) -> GapTrialDiagram:
    """The Diagram of ``kind`` for ``config``, built on first use (with ``defaults``: see
    :meth:`GapTrialDiagram.build`) and kept."""
    return KEPT.get(kind_of(config, kind), lambda: GapTrialDiagram.build(config, kind, **defaults))
