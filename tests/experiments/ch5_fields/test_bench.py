"""What bench times of chapter 5: what its experiment offers, and a controller tick that
runs the controller the closed loop ran (fed a trial's recorded robot states,
the assistance systems alone command the actuation the plant received in that trial)."""

import numpy as np
from fixtures.controller_tick import DURATION, assert_replays

from lfd_drake.experiments import DIAGRAMS, experiment_for, load_experiment
from lfd_drake.experiments.ch5_fields import run as ch5
from lfd_drake.experiments.ch5_fields.bench import field_ticks


def test_the_field_tick_commands_what_the_closed_loop_commanded():
    config, _ = load_experiment(DIAGRAMS / "ch5_exp1_reaching.yaml")
    fields = ch5.learn_fields(ch5.demonstrate(config, np.random.default_rng(0)), config)
    potential = ch5.bounded_field(fields.potential, config.safety)
    assert_replays(*field_ticks(config, fields, potential, DURATION))


def test_chapter_5_offers_the_reach_to_time_and_experiment_3_for_memory():
    offered = {}
    for name in ("ch5_exp1_reaching", "ch5_exp2_wire_loop", "ch5_exp3_tens"):
        config, _ = load_experiment(DIAGRAMS / f"{name}.yaml")
        offered[name] = experiment_for(config.experiment).bench_loops(config)
    (reach,) = offered["ch5_exp1_reaching"]
    assert reach.name == "chapter 5 reaching trial" and reach.real_time_target == 15.0
    assert reach.plant_ratio_target is None and reach.trial and reach.tick
    assert offered["ch5_exp2_wire_loop"] == []
    (memory,) = offered["ch5_exp3_tens"]
    assert memory.trial is None and memory.tick is None
    assert memory.short_trial and memory.rebuild and memory.long_trial
