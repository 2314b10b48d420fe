"""Where the seed enters the chapter 5 experiments: the tremor's phase, nothing else."""

from pathlib import Path

import numpy as np
from pydrake.systems.framework import DiagramBuilder

from lfd_drake.experiments import load_experiment
from lfd_drake.experiments.ch5_fields.run import _patient
from lfd_drake.station.quanser_rig import QuanserRig

DIAGRAMS = Path(__file__).resolve().parents[3] / "diagrams"


def draws(name: str) -> bool:
    """Whether building the experiment's patient draws from the run's random numbers (the
    demonstration and every trial get their generator only for this)."""
    config, _ = load_experiment(DIAGRAMS / f"{name}.yaml")
    rng = np.random.default_rng(0)
    before = rng.bit_generator.state
    builder = DiagramBuilder()
    _patient(config, builder, QuanserRig.add_to(builder), rng)
    return rng.bit_generator.state != before


def test_experiments_1_and_2_do_not_depend_on_the_seed_experiment_3_does():
    assert not draws("ch5_exp1_reaching") and not draws("ch5_exp2_wire_loop")
    assert draws("ch5_exp3_tens")  # the tremor's phase
