"""Chapter 3, pick and place: the Quanser master–slave teleoperation rig, the child as a spring
array, T–N impedance assistance learned from a therapist's demonstrations (Table 3.1, figs.
3.7–3.10).

Its parts: ``run`` (configuration and the run), ``trial_diagram``, ``figures``, ``check``
(its loops for ``lfd-drake check``), ``model_task`` (its set-up on a model's task),
``findings``, ``report`` (its report sections).
"""

from __future__ import annotations

from lfd_drake.experiments.protocol import ExperimentFolder, path_deviations

MODEL_KIND = "gmr"  # what `--model` must be


def reached_b_outcome(metrics: dict) -> str:
    """A trial's outcome: whether the token reached box B, and its path deviations."""
    return f"reached_b={metrics['reached_b']!s:<5} {path_deviations(metrics)}"


EXPERIMENT = ExperimentFolder(
    __name__,
    MODEL_KIND,
    trial_outcome=reached_b_outcome,
    patient_forces_refusal=(
        "chapter 3's child is a spring array on the master; the chapter 4 and 5 experiments "
        "take a recorded profile"
    ),
)
