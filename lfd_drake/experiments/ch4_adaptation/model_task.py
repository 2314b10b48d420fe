"""The gap game placed on a learned model's task: as ``ch4_tnvic_gaps`` (the same game)."""

from lfd_drake.experiments.ch4_tnvic_gaps.model_task import (  # noqa: F401
    file_task,
    fit_to_task,
    reached_positions,
)
