"""What ``lfd-drake bench`` times of chapter 5 (:meth:`Experiment.bench_loops`): experiment 1's
reaching trial in closed loop (10 s; issue 27's target: ≥ 15× real time) and its field
controller tick; experiment 3's assisted trial (its seed draws the tremor) for memory: 10 ms
trials on the kept Diagram, its Diagram rebuilt, and a 60 s trial. The fields are learned
once per file."""

from __future__ import annotations

import functools

import numpy as np
from pydrake.systems.framework import DiagramBuilder

from lfd_drake.analysis.bench_loop import BenchLoop
from lfd_drake.analysis.controller_tick import ReplayRig, drive, recorded
from lfd_drake.experiments.ch5_fields import run as ch5
from lfd_drake.experiments.ch5_fields.trial_diagram import AssistanceDiagram
from lfd_drake.station.field_assistance import add_field_assistance
from lfd_drake.station.quanser_rig import configured_simulator
from lfd_drake.systems.safety.limits import ForceLimit

TRIAL_DURATION = 10.0  # s


def _learned(config):
    """``learned()``: (fields, bounded potential) of ``config``, learned once when first
    asked."""

    @functools.cache
    def learned():
        fields = ch5.learn_fields(ch5.demonstrate(config, np.random.default_rng(0)), config)
        return fields, ch5.bounded_field(fields.potential, config.safety)  # once, as a run does

    return learned


def _reaching(config) -> list[BenchLoop]:
    learned, first = _learned(config), config.trials[0]

    def trial():
        fields, potential = learned()
        return ch5.simulate_assistance(
            config,
            first,
            fields,
            np.random.default_rng(0),
            potential=potential,
            duration=TRIAL_DURATION,
        )

    return [
        BenchLoop(
            "chapter 5 reaching trial",
            config.simulation.simulator_config,
            learned,
            TRIAL_DURATION,
            trial=trial,
            real_time_target=15.0,
            tick_name="chapter 5 field controller tick",
            tick=lambda duration: field_ticks(config, *learned(), duration)[0],
        )
    ]


def _assisted_memory(config) -> list[BenchLoop]:
    learned, first = _learned(config), config.trials[0]

    def trial(seed: int, duration: float):
        fields, potential = learned()
        rng = np.random.default_rng(seed)
        ch5.simulate_assistance(config, first, fields, rng, potential=potential, duration=duration)

    def rebuild():
        fields, potential = learned()
        AssistanceDiagram.build(config, first, fields, potential, config.tank)

    return [
        BenchLoop(
            "chapter 5 assisted trial",
            prepare=learned,
            short_trial_name="chapter 5 assisted trials",
            short_trial=lambda seed: trial(seed, 1e-2),
            rebuild_name="the chapter 5 Diagram",
            rebuild=rebuild,
            long_trial=lambda: trial(0, 60.0),
        )
    ]


BENCHED = {"ch5_exp1_reaching": _reaching, "ch5_exp3_tens": _assisted_memory}


def bench_loops(config) -> list[BenchLoop]:
    offered = BENCHED.get(config.experiment)
    return offered(config) if offered else []


def field_ticks(config, fields, potential, duration: float):
    """Chapter 5's field assistance (plausibility guard, potential field, velocity field with
    its tank, Jᵀ F; ``potential`` the bounded form of ``fields``' potential, built once) driven
    by a reaching trial's recording (:mod:`~lfd_drake.analysis.controller_tick`): (tick times
    in µs, the actuation it commanded, the recording)."""
    trial = config.trials[0]
    found = recorded(
        lambda probe: ch5.simulate_assistance(
            config,
            trial,
            fields,
            np.random.default_rng(0),
            duration=duration,
            potential=potential,
            probe=probe,
        )
    )
    h = config.simulation.time_step
    tank = ch5.trial_tank(config.tank, trial)
    builder = DiagramBuilder()
    rig = ReplayRig(builder, config.robot, h)
    assistance = add_field_assistance(
        builder,
        rig,
        potential,
        fields.velocity,
        tank,
        None,
        ForceLimit(),
        config.safety,
        monitor=False,
    )
    diagram = builder.Build()
    simulator = configured_simulator(diagram, h, config.simulation.simulator_config)
    root = simulator.get_mutable_context()
    own = {
        s: s.GetMyMutableContextFromRoot(root) for s in (assistance.potential, assistance.velocity)
    }
    assistance.potential.set_field(own[assistance.potential], potential)
    assistance.velocity.set_field(own[assistance.velocity], fields.velocity)
    assistance.velocity.set_parameters(own[assistance.velocity], tank)
    assistance.velocity.set_initial_level(own[assistance.velocity], tank.initial_level)
    return (*drive(diagram, simulator, {"plant_state": found["plant_state"]}, h), found)
