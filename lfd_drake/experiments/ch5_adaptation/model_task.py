"""The reach placed on a learned model's task: as chapter 5's experiments (the same set-up)."""

from lfd_drake.experiments.ch5_fields.model_task import (  # noqa: F401
    file_task,
    fit_to_task,
    reached_positions,
)
