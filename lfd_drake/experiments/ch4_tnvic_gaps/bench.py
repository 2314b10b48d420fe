"""What ``lfd-drake bench`` times of chapter 4 (:meth:`Experiment.bench_loops`): the TNVIC gap
trial in closed loop (10 s; issue 27's targets: ≥ 25× real time, ≤ 4× the bare plant), the
TNVIC chain's controller tick, and 10 ms trials on the kept Diagram (RSS growth). The GMR
model is learned once, from three demonstrations."""

from __future__ import annotations

import functools
from dataclasses import replace

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import PassThrough

from lfd_drake.analysis.bench_loop import BenchLoop
from lfd_drake.analysis.controller_tick import ReplayRig, drive, recorded
from lfd_drake.experiments.ch4_tnvic_gaps import run as ch4
from lfd_drake.experiments.common import learn
from lfd_drake.station.quanser_rig import configured_simulator
from lfd_drake.systems.safety.limits import ForceLimit, WorkspaceBox

TRIAL_DURATION = 10.0  # s


def bench_loops(config) -> list[BenchLoop]:
    config = replace(config, demonstrations=3)

    @functools.cache
    def source():
        result = ch4.run(replace(config, assisted_trials=0, worst_case_force=0.0))
        demonstrations = [log for log in result.logs.values() if log.kind == "demonstration"]
        model = learn(demonstrations, config.learning, 0)
        return model.gmr, model.time_range

    def lasting(duration: float):
        return replace(config, simulation=replace(config.simulation, trial_duration=duration))

    def trial(duration: float, seed: int = 0):
        rng = np.random.default_rng(seed)
        return ch4.simulate_trial(lasting(duration), "bench", "assisted", rng, gmr_source=source())

    return [
        BenchLoop(
            "TNVIC gap trial",
            config.simulation.simulator_config,
            source,
            TRIAL_DURATION,
            trial=lambda: trial(TRIAL_DURATION),
            real_time_target=25.0,
            plant_ratio_target=4.0,
            tick_name="TNVIC controller tick",
            tick=lambda duration: tnvic_ticks(config, source(), duration)[0],
            short_trial_name="chapter 4 TNVIC trials",
            short_trial=lambda seed: trial(1e-2, seed),
        )
    ]


def tnvic_ticks(config, gmr_source, duration: float):
    """Chapter 4's TNVIC chain (GMR target, TNVIC, task-space PID, Jᵀ F) driven by an assisted
    trial's recording (:mod:`~lfd_drake.analysis.controller_tick`): (tick times in µs, the
    actuation it commanded, the recording)."""
    config = replace(config, simulation=replace(config.simulation, trial_duration=duration))
    trial = recorded(
        lambda probe: ch4.simulate_trial(
            config,
            "tick",
            "assisted",
            np.random.default_rng(0),
            gmr_source=gmr_source,
            probe=probe,
        ),
        force_system="patient",
    )
    h, c = config.simulation.time_step, config.controller
    builder = DiagramBuilder()
    rig = ReplayRig(builder, config.robot, h)
    sensor = builder.AddNamedSystem("force_sensor", PassThrough(2))
    builder.ExportInput(sensor.get_input_port(), "patient_force")
    assistance = rig.add_tnvic_assistance(
        builder,
        *gmr_source,
        sensor.get_output_port(),
        config.tnvic,
        config.learning.covariance,
        c.pid,
        ForceLimit(c.max_force),
        WorkspaceBox(c.workspace_lower, c.workspace_upper),
    )
    diagram = builder.Build()
    simulator = configured_simulator(diagram, h, config.simulation.simulator_config)
    root = simulator.get_mutable_context()
    source, tnvic = assistance.source, assistance.tnvic
    source.set_target(source.GetMyMutableContextFromRoot(root), *gmr_source)
    tnvic.set_parameters(tnvic.GetMyMutableContextFromRoot(root), config.tnvic)
    tnvic.set_initial_position(tnvic.GetMyMutableContextFromRoot(root), config.game.start)
    readings = {key: trial[key] for key in ("plant_state", "patient_force")}
    return (*drive(diagram, simulator, readings, h), trial)
