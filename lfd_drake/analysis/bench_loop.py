"""What an experiment offers ``lfd-drake bench`` (:meth:`Experiment.bench_loops`): its closed
loops, each with the parts bench times. A part left None is not offered; a file whose
experiment offers nothing is not benched."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class BenchLoop:
    """One closed loop of an experiment file. ``prepare()`` learns what its parts need (the
    experiment's model, once); bench calls it before it times any part.

    - ``trial()``: the loop simulated for ``duration`` s, timed against the bare plant under
      ``simulator_config`` (its Drake ``SimulatorConfig``), with the issue's targets when it
      has them: ``real_time_target`` (≥, × real time) and ``plant_ratio_target`` (≤, × the
      bare plant);
    - ``tick(duration)``: the loop's assistance systems alone driven at 1 kHz by a recorded
      trial of ``duration`` s (:mod:`~lfd_drake.analysis.controller_tick`): each tick's time,
      µs; its figures are named ``tick_name``;
    - ``short_trial(seed)``: one short trial on the kept Diagram (``short_trial_name``, plural:
      the RSS growth over 100 of them); ``rebuild()``: its Diagram built anew
      (``rebuild_name``); ``long_trial()``: a long trial, before the bench's peak RSS.
    """

    name: str
    simulator_config: Any = None
    prepare: Callable[[], Any] = lambda: None
    duration: float = 10.0
    trial: Callable[[], Any] | None = None
    real_time_target: float | None = None
    plant_ratio_target: float | None = None
    tick_name: str = ""
    tick: Callable[[float], Any] | None = None
    short_trial_name: str = ""
    short_trial: Callable[[int], Any] | None = None
    rebuild_name: str = ""
    rebuild: Callable[[], Any] | None = None
    long_trial: Callable[[], Any] | None = None
