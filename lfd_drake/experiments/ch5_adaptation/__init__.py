"""Chapter 5's fields across repetitions: therapy sessions in which the potential-field force
and c_T learned from the demonstrations are scaled, path segment by path segment, to what
the patient still needs (docs/adaptation.md).

Its parts: ``run`` (configuration and the run), ``figures``, ``check`` (its loops for
``lfd-drake check``, at the least and the learned scale), ``findings``, ``report``.
"""

from __future__ import annotations

from lfd_drake.experiments.protocol import ExperimentFolder, end_to_goal_outcome

MODEL_KIND = "field"  # what `--model` must be

EXPERIMENT = ExperimentFolder(
    __name__,
    MODEL_KIND,
    trial_outcome=end_to_goal_outcome,
    patient_forces_refusal="its patients change from one repetition to the next, which a "
    "recorded force profile cannot",
)
