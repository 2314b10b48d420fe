"""Chapter 5's experiments (exp. 1 reaching, exp. 2 the wire loop, exp. 3 the TENS patient): the
potential field learned by convex optimisation, the velocity field with its variable dissipative
field and the energy tank.

Its parts: ``run`` (configuration and the run), ``trial_diagram``, ``figures``, ``check``
(its loops for ``lfd-drake check``), ``model_task`` (its set-up on a model's task),
``findings``.
"""

from __future__ import annotations

from lfd_drake.experiments.protocol import ExperimentFolder, end_to_goal_outcome

MODEL_KIND = "field"  # what `--model` must be


EXPERIMENT = ExperimentFolder(
    __name__,
    MODEL_KIND,
    trial_outcome=end_to_goal_outcome,
)
