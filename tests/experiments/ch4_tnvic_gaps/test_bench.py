"""What bench times of chapter 4: what its experiment offers, and a controller tick that
runs the controller the closed loop ran (fed a trial's recorded robot states and measured
patient force, the assistance systems alone command the actuation the plant received)."""

from dataclasses import replace

from fixtures.controller_tick import DURATION, assert_replays

from lfd_drake.experiments import DIAGRAMS, experiment_for, load_experiment
from lfd_drake.experiments.ch4_tnvic_gaps import run as ch4
from lfd_drake.experiments.ch4_tnvic_gaps.bench import tnvic_ticks
from lfd_drake.experiments.common import learn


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


def test_chapter_4_offers_the_gap_trial_with_the_issue_targets():
    config, _ = load_experiment(DIAGRAMS / "ch4_tnvic_gaps.yaml")
    (loop,) = experiment_for(config.experiment).bench_loops(config)
    assert loop.name == "TNVIC gap trial" and loop.duration == 10.0
    assert (loop.real_time_target, loop.plant_ratio_target) == (25.0, 4.0)
    assert loop.trial and loop.tick and loop.short_trial and loop.rebuild is None
    adaptation, _ = load_experiment(DIAGRAMS / "ch4_adaptation.yaml")
    assert experiment_for(adaptation.experiment).bench_loops(adaptation) == []
