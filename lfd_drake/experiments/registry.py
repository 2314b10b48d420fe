"""The experiments by name (an experiment file's ``experiment`` key): each name, the package
whose ``EXPERIMENT`` runs it. A new experiment is its folder and one line here; a package of
the user's own is added with :func:`register`."""

from __future__ import annotations

import importlib

from lfd_drake.experiments.protocol import Experiment
from lfd_drake.io.config_file import ConfigError

EXPERIMENTS: dict[str, str] = {
    "ch3_pick_and_place": "lfd_drake.experiments.ch3_pick_and_place",
    "ch4_tnvic_gaps": "lfd_drake.experiments.ch4_tnvic_gaps",
    "ch4_adaptation": "lfd_drake.experiments.ch4_adaptation",
    "ch5_exp1_reaching": "lfd_drake.experiments.ch5_fields",
    "ch5_exp2_wire_loop": "lfd_drake.experiments.ch5_fields",
    "ch5_exp3_tens": "lfd_drake.experiments.ch5_fields",
    "ch5_adaptation": "lfd_drake.experiments.ch5_adaptation",
}


def register(name: str, package: str) -> None:
    """Run experiment files whose ``experiment`` is ``name`` with ``package``'s
    ``EXPERIMENT`` (imported when first asked for)."""
    EXPERIMENTS[name] = package


def experiment_for(name, where="experiment") -> Experiment:
    """The experiment that runs ``name``; an unknown name is a :class:`ConfigError`."""
    if not isinstance(name, str) or name not in EXPERIMENTS:
        known = ", ".join(repr(n) for n in EXPERIMENTS)
        raise ConfigError(f"{where}: experiment: unknown experiment {name!r} (known: {known})")
    experiment = importlib.import_module(EXPERIMENTS[name]).EXPERIMENT
    missing = [part for part in REQUIRED if not _has(experiment, part)]
    if missing:
        raise TypeError(
            f"{EXPERIMENTS[name]}.EXPERIMENT lacks {', '.join(missing)} of the Experiment protocol"
        )
    return experiment


# The members of the Experiment protocol, in the order it declares them (its attributes, then
# its methods and properties): what experiment_for checks, read off the protocol itself.
REQUIRED = (
    *Experiment.__annotations__,
    *(name for name in vars(Experiment) if not name.startswith("_")),
)


def _has(experiment, name: str) -> bool:
    """Without calling a property (``Config`` imports the experiment's run)."""
    return hasattr(type(experiment), name) or name in vars(experiment)
