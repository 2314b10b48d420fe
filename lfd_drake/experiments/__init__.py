"""The thesis's experiments, one folder each (``ch3_pick_and_place/``, ``ch4_tnvic_gaps/``,
``ch5_fields/``), each run from a ``diagrams/*.yaml`` file through the :class:`Experiment`
protocol and the registry (:mod:`lfd_drake.experiments.registry`); what they share: the
typed configuration loader, its bounds, the run and its result folder (``common``), the
humans' configurations, the reference path, the kept Diagrams, the placing on a model's task."""

from __future__ import annotations

from dataclasses import replace
from functools import partial
from pathlib import Path

from lfd_drake.experiments.bounds import check_bounds
from lfd_drake.experiments.model_task import ModelTaskWarning, fit_to_model
from lfd_drake.experiments.protocol import Experiment, ExperimentBase
from lfd_drake.experiments.reach_check import check_reach
from lfd_drake.experiments.registry import EXPERIMENTS, experiment_for, register
from lfd_drake.io.config_file import ConfigError, from_mapping, load_yaml
from lfd_drake.station.resources import DIAGRAMS


def load_experiment(path: str | Path, seed: int | None = None, model: str | Path | None = None):
    """Read an experiment YAML file; return ``(config, runner)`` for its ``experiment`` key.

    With ``model`` (a file from ``lfd-drake learn``), the runner uses that learned model
    instead of simulated demonstrations; the file is checked before anything runs, and the
    experiment's set-up is placed on the model's task when the two disagree
    (:mod:`lfd_drake.experiments.model_task`, with a :class:`ModelTaskWarning`).
    """
    data = load_yaml(path)
    experiment = experiment_for(data.get("experiment"), path)
    try:
        config = from_mapping(experiment.Config, data)
    except ConfigError as error:
        raise ConfigError(f"{path}: {error}") from None
    if seed is not None:
        config = replace(config, seed=seed)
    if model is None:
        check_reach(config, experiment.reached_positions(config), f"{path}: ")
        return config, experiment.run_and_write
    from lfd_drake.experiments.common import check_model
    from lfd_drake.io.model_file import load_model

    learned = load_model(model, kind=experiment.model_kind)
    check_model(learned, experiment.model_kind, config.experiment)
    try:
        config = fit_to_model(config, learned, where=f"{model}: ")
        check_bounds(config)
    except ValueError as error:
        raise ConfigError(f"{path} with {model}: {error}") from None
    check_reach(config, experiment.reached_positions(config), f"{path} with {model}: ")
    return config, partial(experiment.run_and_write, model=learned)


__all__ = [
    "DIAGRAMS",
    "EXPERIMENTS",
    "ConfigError",
    "Experiment",
    "ExperimentBase",
    "ModelTaskWarning",
    "experiment_for",
    "load_experiment",
    "register",
]
