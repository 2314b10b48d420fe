"""The thesis's experiments, each built from a ``diagrams/*.yaml`` file."""

from __future__ import annotations

from dataclasses import replace
from functools import partial
from pathlib import Path

from lfd_drake.resources import DIAGRAMS
from lfd_drake.scenarios.bounds import check_bounds
from lfd_drake.scenarios.config import ConfigError, from_mapping, load_yaml
from lfd_drake.scenarios.model_task import ModelTaskWarning, fit_to_model


def experiment_module(name, where):
    """The scenario module that runs experiment ``name`` (the YAML's ``experiment`` key)."""
    if name == "ch4_tnvic_gaps":
        from lfd_drake.scenarios import ch4_tnvic_gaps as module
    elif name == "ch3_pick_and_place":
        from lfd_drake.scenarios import ch3_pick_and_place as module
    elif isinstance(name, str) and name.startswith("ch5_"):
        from lfd_drake.scenarios import ch5_fields as module
    else:
        raise ConfigError(
            f"{where}: experiment: unknown experiment {name!r} "
            "(known: 'ch3_pick_and_place', 'ch4_tnvic_gaps', 'ch5_exp1_reaching', "
            "'ch5_exp2_wire_loop', 'ch5_exp3_tens')"
        )
    return module


def load_experiment(path: str | Path, seed: int | None = None, model: str | Path | None = None):
    """Read an experiment YAML file; return ``(config, runner)`` for its ``experiment`` key.

    With ``model`` (a file from ``lfd-drake learn``), the runner uses that learned model
    instead of simulated demonstrations; the file is checked before anything runs, and the
    experiment's set-up is placed on the model's task when the two disagree
    (:mod:`lfd_drake.scenarios.model_task`, with a :class:`ModelTaskWarning`).
    """
    data = load_yaml(path)
    module = experiment_module(data.get("experiment"), path)
    try:
        config = from_mapping(module.Config, data)
    except ConfigError as error:
        raise ConfigError(f"{path}: {error}") from None
    if seed is not None:
        config = replace(config, seed=seed)
    if model is None:
        return config, module.run_and_write
    from lfd_drake.files.model_file import load_model
    from lfd_drake.scenarios.common import check_model

    learned = load_model(model, kind=module.MODEL_KIND)
    check_model(learned, module.MODEL_KIND, config.experiment)
    try:
        config = fit_to_model(config, learned, where=f"{model}: ")
        check_bounds(config)
    except ValueError as error:
        raise ConfigError(f"{path} with {model}: {error}") from None
    return config, partial(module.run_and_write, model=learned)


__all__ = ["DIAGRAMS", "ConfigError", "ModelTaskWarning", "experiment_module", "load_experiment"]
