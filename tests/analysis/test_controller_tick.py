"""The controller tick harness runs the controller the closed loop ran: fed a trial's recorded
robot states (and measured patient force), the assistance systems alone command, tick by tick,
the actuation the plant received in that trial; and each tick is timed."""

from dataclasses import replace

import numpy as np
import pytest

from lfd_drake.analysis.controller_tick import field_ticks, percentiles, tnvic_ticks
from lfd_drake.experiments import DIAGRAMS, load_experiment
from lfd_drake.experiments.ch4_tnvic_gaps import run as ch4
from lfd_drake.experiments.ch5_fields import run as ch5
from lfd_drake.experiments.common import learn

DURATION = 0.4  # s: 400 ticks


def assert_replays(ticks, commanded, trial):
    assert len(ticks) == len(commanded) == len(trial["actuation"]) == DURATION / 1e-3 + 1
    assert np.all(ticks > 0.0)
    assert np.abs(trial["actuation"]).max() > 0.1  # the trial's controller did act
    np.testing.assert_allclose(commanded, trial["actuation"], rtol=0, atol=1e-12)


def test_the_tnvic_tick_commands_what_the_closed_loop_commanded():
    """Without the PID's integral: Drake integrates it over a step on the plant's state after
    the step's update (unsampled output ports), a robot's loop on the reading the step began
    with, which moves the command by ~1e-4 of its size; every other term is the same to
    rounding."""
    config, _ = load_experiment(DIAGRAMS / "ch4_tnvic_gaps.yaml")
    controller = replace(config.controller, pid=replace(config.controller.pid, integral=0.0))
    config = replace(config, demonstrations=2, controller=controller)
    result = ch4.run(replace(config, assisted_trials=0, worst_case_force=0.0))
    model = learn(
        [log for log in result.logs.values() if log.kind == "demonstration"], config.learning, 0
    )
    assert_replays(*tnvic_ticks(config, (model.gmr, model.time_range), DURATION))


def test_the_field_tick_commands_what_the_closed_loop_commanded():
    config, _ = load_experiment(DIAGRAMS / "ch5_exp1_reaching.yaml")
    fields = ch5.learn_fields(ch5.demonstrate(config, np.random.default_rng(0)), config)
    assert_replays(*field_ticks(config, fields, DURATION))


def test_percentiles_are_ordered_and_name_the_tail():
    ticks = np.concatenate([np.full(998, 10.0), [200.0, 900.0]])
    found = percentiles(ticks)
    assert found["median"] == 10.0 and found["maximum"] == 900.0
    assert found["median"] <= found["99th percentile"] <= found["99.9th percentile"] <= 900.0
    assert found["99.9th percentile"] == pytest.approx(200.7)  # numpy's linear interpolation
