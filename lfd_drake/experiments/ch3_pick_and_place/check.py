"""``lfd-drake check`` for chapter 3's pick-and-place: every closed loop linearised along its
trials, and every controller's storage from seeded starts (:mod:`lfd_drake.analysis.check`)."""

from __future__ import annotations

from dataclasses import asdict

import numpy as np

from lfd_drake.analysis import lyapunov
from lfd_drake.analysis.check import linearise_trial, lyapunov_rng, therapist_parameters
from lfd_drake.analysis.stability import LoopModes


def stability_loops(config, model, storages) -> list[LoopModes]:
    """The experiment's loops at operating points along its trials; ``storages`` gains the
    Lyapunov runs of its controllers."""
    from lfd_drake.experiments.ch3_pick_and_place import run as ch3
    from lfd_drake.experiments.common import learn, therapist_reference
    from lfd_drake.experiments.reference_path import SmoothPath
    from lfd_drake.systems.controllers.tangential_normal_impedance import ImpedanceParameters

    sim, teleop, found = config.simulation, config.teleoperation, []
    slave = {"slave_pid": asdict(teleop.slave_pid), "time_step_s": sim.time_step}
    linearise_trial(
        found,
        "teleoperation (child alone)",
        sim.trial_duration,
        sim,
        {**slave, "child_arm_damping": config.child.arm_damping},
        lambda probe: ch3.simulate_trial(config, "check", "child_alone", probe=probe),
    )
    path = SmoothPath.through(config.game.path_waypoints)
    seeds = np.random.SeedSequence(config.seed).spawn(config.demonstrations)

    def reference(j):
        return therapist_reference(
            config.therapist, path, [], sim.time_step, np.random.default_rng(seeds[j])
        )

    linearise_trial(
        found,
        "demonstration (therapist on the slave, DFR)",
        sim.trial_duration,
        sim,
        {**slave, "therapist": therapist_parameters(config.therapist)},
        lambda probe: ch3.simulate_trial(
            config, "check", "demonstration", reference=reference(0), probe=probe
        ),
    )
    if model is None:
        demos = [
            ch3.simulate_trial(config, f"d{j}", "demonstration", reference=reference(j))
            for j in range(config.demonstrations)
        ]
        model = learn(demos, config.learning, config.seed)
    for ordering in config.table_3_1.orderings:
        for scale in config.table_3_1.scales:
            impedance = ImpedanceParameters.table_3_1(ordering, scale)
            storages += lyapunov.impedance_runs(
                impedance, lyapunov_rng(config), f"T–N impedance {ordering} S={scale:g}"
            )
            linearise_trial(
                found,
                f"assisted {ordering} S={scale:g} (T–N impedance, master PID)",
                sim.trial_duration,
                sim,
                {**slave, "impedance": asdict(impedance), "master_pid": asdict(teleop.master_pid)},
                lambda probe, impedance=impedance: ch3.simulate_trial(
                    config,
                    "check",
                    "assisted",
                    gmr_source=(model.gmr, model.time_range),
                    impedance=impedance,
                    probe=probe,
                ),
            )
    return found
