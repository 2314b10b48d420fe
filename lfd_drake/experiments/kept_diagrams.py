"""Diagrams built once per trial kind and kept, so that trials run by Context.

pydrake does not free the Python systems of a discarded Diagram (about 0.5 MiB per rebuild of
an experiment's Diagram here), so an experiment builds one Diagram per trial *kind* — what
shapes it — and each trial writes what is its own (learned models, human, damping, start,
random draws) into a fresh Context. The kind is a string naming every value that shapes
the Diagram; a kind not seen before is built on first use.
"""

from __future__ import annotations

from collections.abc import Callable
from enum import StrEnum
from typing import Any

from lfd_drake.io.config_file import drake_config_fields
from lfd_drake.station.visualization import advance


def trial_kind(kinds: type[StrEnum], kind) -> StrEnum:
    """``kind`` (a member or its value) as a member of ``kinds``; a ``ValueError`` naming
    the known kinds otherwise."""
    try:
        return kinds(kind)
    except ValueError:
        known = ", ".join(repr(k.value) for k in kinds)
        raise ValueError(f"kind must be one of {known}, got {kind!r}") from None


def kind_key(config, *shaping) -> str:
    """A trial kind: the experiment, its plant configuration and robot, and ``shaping`` (the
    other values that shape the trial's Diagram)."""
    plant = drake_config_fields(config.simulation.plant_config)
    return repr((config.experiment, plant, config.robot, *shaping))


class KeptDiagrams:
    """The most recently used ``size`` Diagrams (any built object), by kind."""

    def __init__(self, size: int = 8) -> None:
        self.size = size
        self._built: dict[str, Any] = {}

    def get(self, kind: str, build: Callable[[], Any]) -> Any:
        """The object kept for ``kind``, or ``build()`` kept for it."""
        built = self._built.pop(kind, None)
        if built is None:
            built = build()
            while len(self._built) >= self.size:
                self._built.pop(next(iter(self._built)))  # the least recently used
        self._built[kind] = built
        return built

    def clear(self) -> None:
        self._built.clear()

    def __len__(self) -> int:
        return len(self._built)


def run_trial(built, simulator, duration: float, visualizer=None, tuning=None, probe=None) -> dict:
    """Every experiment's trial run: on ``simulator`` (a fresh Context of ``built.diagram``,
    the trial's values written in), start the ``visualizer``'s recording (with
    ``tuning = (trial name, tunables)``, its live sliders), initialise, hand the simulator
    to ``probe(diagram, simulator)`` when given (``lfd-drake check``), run to ``duration``
    (through the visualizer's controls when there is one) and return each logger's log of
    this Context, by key (``built.loggers``)."""
    diagram, loggers = built.diagram, built.loggers
    if visualizer is not None:
        if tuning is not None:
            visualizer.tune(*tuning)
        visualizer.start()
    simulator.Initialize()
    if probe is not None:
        probe(diagram, simulator)
    advance(simulator, duration, visualizer)
    context = simulator.get_context()
    return {key: logger.FindLog(context) for key, logger in loggers.items()}
