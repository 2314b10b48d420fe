"""What generic code (the CLI, ``check``, ``report``, ``sweep``, ``bench``) asks of an experiment.

An experiment is a folder under ``lfd_drake/experiments/`` (or a package of the user's own)
whose ``EXPERIMENT`` satisfies :class:`Experiment`, named in the registry
(:mod:`lfd_drake.experiments.registry`). :class:`ExperimentBase` gives the optional parts a
default, so a new experiment writes only what it has.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from typing import Any, Protocol, runtime_checkable


@runtime_checkable
class Experiment(Protocol):
    """One experiment (or a family sharing code, as chapter 5's three), as generic code sees it."""

    model_kind: str  # what `--model` must be: "gmr" or "field"
    patient_forces_refusal: str | None  # why `--patient-forces` does not apply, or None
    criteria_words: dict[str, str]  # its own criteria of result.json, in words

    @property
    def Config(self) -> type:  # noqa: N802 — the typed configuration its YAML file is read into
        ...

    def run(self, config) -> Any:
        """Run it; the returned object's ``summary`` is a result (``RunResult.from_json``)."""

    def run_and_write(self, config, out_dir: Path, **options) -> dict:
        """Run it and write its results folder; returns the summary written as result.json."""

    def stability_loops(self, config, model, storages: list) -> list:
        """For ``lfd-drake check``: its closed loops linearised along its trials (``LoopModes``);
        appends its controllers' Lyapunov runs to ``storages``."""

    def file_task(self, config):
        """The file's start and goal (arrays), or None when it has no task to place."""

    def fit_to_task(self, config, task, placement) -> tuple[Any, list[str]]:
        """``config`` moved onto a model's ``task``, and what was moved, in words."""

    def reached_positions(self, config) -> dict:
        """Every position of the file the robot's end effector must reach, by dotted key
        (checked against the robot's reach when the file is loaded)."""

    def findings(self, name: str) -> tuple[tuple, dict]:
        """Experiment ``name``'s findings (``Finding``) and what they gave over seeds."""

    def report_sections(self, folder: Path, result) -> list[str]:
        """HTML sections of its own for a run's report page."""

    def trial_outcome(self, metrics: dict) -> str:
        """A trial's outcome in a few words, for the line ``lfd-drake run`` prints."""

    def bench_loops(self, config) -> list:
        """For ``lfd-drake bench``: the file ``config``'s closed loops to time
        (:class:`~lfd_drake.analysis.bench_loop.BenchLoop`), none when it offers none."""


class ExperimentBase:
    """Defaults for the optional parts of :class:`Experiment`."""

    patient_forces_refusal: str | None = None
    criteria_words: dict[str, str] = {}

    def file_task(self, config):
        return None

    def fit_to_task(self, config, task, placement):
        return config, []

    def reached_positions(self, config) -> dict:
        return {}

    def findings(self, name: str) -> tuple[tuple, dict]:
        return (), {}

    def report_sections(self, folder: Path, result) -> list[str]:
        return []

    def trial_outcome(self, metrics: dict) -> str:
        return ""

    def bench_loops(self, config) -> list:
        return []


def path_deviations(metrics: dict) -> str:
    """A trial's largest normal and tangential deviations from the learned path, in mm."""
    return (
        f"normal={1000 * metrics['max_normal_deviation_m']:.1f} mm "
        f"tangential={1000 * metrics['max_tangential_deviation_m']:.1f} mm"
    )


def end_to_goal_outcome(metrics: dict) -> str:
    """The outcome of a trial judged by where it ended: its distance to the goal, its contacts,
    its deviations."""
    return (
        f"end to goal {1000 * metrics['final_distance_to_goal_m']:.1f} mm "
        f"contacts={metrics['wall_contacts']} {path_deviations(metrics)}"
    )


class ExperimentFolder(ExperimentBase):
    """An experiment laid out as a folder (the shipped ones): ``run`` (``Config``, ``run``,
    ``run_and_write``) and ``check`` (``stability_loops``), and where present ``model_task``
    (``file_task``, ``fit_to_task``), ``findings`` (``FINDINGS``, ``OVER_SEEDS``,
    ``CRITERIA_WORDS``), ``report`` (``report_sections``) and ``bench`` (``bench_loops``); each
    imported when first asked for, so that naming an experiment costs nothing."""

    def __init__(
        self,
        package: str,
        model_kind: str,
        trial_outcome=None,
        patient_forces_refusal: str | None = None,
    ) -> None:
        self.package = package
        self.model_kind = model_kind
        self.patient_forces_refusal = patient_forces_refusal
        self._trial_outcome = trial_outcome

    def _part(self, name: str):
        """The folder's module ``name``, or None when the folder has none."""
        module = f"{self.package}.{name}"
        try:
            return importlib.import_module(module)
        except ModuleNotFoundError as error:
            if error.name != module:
                raise
            return None

    @property
    def Config(self) -> type:  # noqa: N802
        return self._part("run").Config

    @property
    def criteria_words(self) -> dict[str, str]:
        findings = self._part("findings")
        return getattr(findings, "CRITERIA_WORDS", {}) if findings else {}

    def run(self, config):
        return self._part("run").run(config)

    def run_and_write(self, config, out_dir: Path, **options) -> dict:
        return self._part("run").run_and_write(config, out_dir, **options)

    def stability_loops(self, config, model, storages: list) -> list:
        return self._part("check").stability_loops(config, model, storages)

    def file_task(self, config):
        part = self._part("model_task")
        return part.file_task(config) if part else None

    def fit_to_task(self, config, task, placement):
        return self._part("model_task").fit_to_task(config, task, placement)

    def reached_positions(self, config) -> dict:
        part = self._part("model_task")
        return part.reached_positions(config) if hasattr(part, "reached_positions") else {}

    def findings(self, name: str) -> tuple[tuple, dict]:
        part = self._part("findings")
        if part is None:
            return (), {}
        return part.FINDINGS.get(name, ()), part.OVER_SEEDS.get(name, {})

    def report_sections(self, folder: Path, result) -> list[str]:
        part = self._part("report")
        return part.report_sections(folder, result) if part else []

    def trial_outcome(self, metrics: dict) -> str:
        return self._trial_outcome(metrics) if self._trial_outcome else ""

    def bench_loops(self, config) -> list:
        part = self._part("bench")
        return part.bench_loops(config) if part else []
