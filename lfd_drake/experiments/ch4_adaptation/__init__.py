"""Chapter 4's TNVIC across repetitions: therapy sessions in which the stiffness learned from
the demonstrations is scaled, segment by segment, to what the patient still needs
(docs/adaptation.md).

Its parts: ``run`` (configuration and the run), ``figures``, ``check`` (its loops for
``lfd-drake check``, at the least and the learned scale).
"""

from __future__ import annotations

from lfd_drake.experiments.protocol import ExperimentFolder, end_to_goal_outcome

MODEL_KIND = "gmr"  # what `--model` must be

EXPERIMENT = ExperimentFolder(
    __name__,
    MODEL_KIND,
    trial_outcome=end_to_goal_outcome,
    patient_forces_refusal="its patients change from one repetition to the next, which a "
    "recorded force profile cannot",
)
