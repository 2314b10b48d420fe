"""Chapter 4, the gap game: the TENS patient alone, a therapist's demonstrations, GMM/GMR, and
TNVIC-assisted trials with the worst case (figs. 4.6–4.12).

Its parts: ``run`` (configuration and the run), ``trial_diagram``, ``figures``, ``check``
(its loops for ``lfd-drake check``), ``model_task`` (its set-up on a model's task),
``findings``.
"""

from __future__ import annotations

from lfd_drake.experiments.protocol import ExperimentFolder, end_to_goal_outcome

MODEL_KIND = "gmr"  # what `--model` must be


EXPERIMENT = ExperimentFolder(
    __name__,
    MODEL_KIND,
    trial_outcome=end_to_goal_outcome,
)
