"""``lfd-drake check`` for chapter 5's fields: every closed loop linearised along its
trials, and every controller's storage from seeded starts (:mod:`lfd_drake.analysis.check`)."""

from __future__ import annotations

from dataclasses import asdict

import numpy as np

from lfd_drake.analysis import lyapunov
from lfd_drake.analysis.check import (
    POINTS,
    REST,
    linearise_trial,
    lyapunov_rng,
    therapist_parameters,
)
from lfd_drake.analysis.stability import LoopModes


def stability_loops(config, model, storages) -> list[LoopModes]:
    """The experiment's loops at operating points along its trials; ``storages`` gains the
    Lyapunov runs of its controllers."""
    from lfd_drake.experiments.ch5_fields import run as ch5
    from lfd_drake.experiments.reference_path import SmoothPath
    from lfd_drake.station.field_assistance import bounded_field

    sim, found = config.simulation, []
    path = SmoothPath.through(config.path_waypoints)
    demo_duration = path.length / config.therapist.cruise_speed + 1.0
    linearise_trial(
        found,
        "demonstration (therapist on the robot)",
        demo_duration,
        sim,
        {"therapist": therapist_parameters(config.therapist), "time_step_s": sim.time_step},
        lambda probe: ch5.demonstrate(config, np.random.default_rng(config.seed), probe=probe),
    )
    demo = None if model is not None else ch5.demonstrate(config, np.random.default_rng(0))
    for trial in config.trials:
        fields = (
            ch5.learn_fields(demo, config, trial.stiffness_scale)
            if model is None
            else ch5.relearn_with_scale(model, trial.stiffness_scale)
        )
        potential = bounded_field(fields.potential, config.safety)
        storages += lyapunov.field_runs(
            potential,
            fields.velocity,
            ch5.trial_tank(config.tank, trial),
            lyapunov_rng(config),
            f"fields and tank, {trial.name}",
            robot=config.robot,
            friction=config.friction,
        )
        linearise_trial(
            found,
            f"assisted {trial.name} (potential and velocity fields, tank)",
            sim.trial_duration,
            sim,
            {
                "tank": asdict(config.tank),
                "field": asdict(config.learning),
                "trial": asdict(trial),
                "time_step_s": sim.time_step,
            },
            lambda probe, trial=trial, fields=fields, potential=potential: ch5.simulate_assistance(
                config,
                trial,
                fields,
                np.random.default_rng(config.seed),
                potential=potential,
                probe=probe,
            ),
            points=(*POINTS, REST),
            judged=(REST,),
        )
    return found
