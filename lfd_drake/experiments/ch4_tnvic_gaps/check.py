"""``lfd-drake check`` for chapter 4's TNVIC gap game: every closed loop linearised along its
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
    from lfd_drake.experiments.ch4_tnvic_gaps import run as ch4
    from lfd_drake.experiments.common import learn, therapist_reference
    from lfd_drake.experiments.reference_path import SmoothPath

    sim, found = config.simulation, []
    rng = lambda: np.random.default_rng(config.seed)  # noqa: E731
    path = SmoothPath.through(config.game.path_waypoints)
    gaps = [g.centre for g in config.game.gaps.values()]

    def reference(j):
        seed = np.random.SeedSequence([config.seed, j])
        return therapist_reference(
            config.therapist, path, gaps, sim.time_step, np.random.default_rng(seed)
        )

    linearise_trial(
        found,
        "demonstration (therapist on the robot)",
        sim.trial_duration,
        sim,
        {"therapist": therapist_parameters(config.therapist), "time_step_s": sim.time_step},
        lambda probe: ch4.simulate_trial(
            config, "check", "demonstration", rng(), reference=reference(0), probe=probe
        ),
    )
    if model is None:
        demos = [
            ch4.simulate_trial(config, f"d{j}", "demonstration", rng(), reference=reference(j))
            for j in range(config.demonstrations)
        ]
        model = learn(demos, config.learning, config.seed)
    storages += lyapunov.tnvic_runs(model.gmr, model.time_range, config.tnvic, lyapunov_rng(config))
    controller = {
        "tnvic": asdict(config.tnvic),
        "pid": asdict(config.controller.pid),
        "time_step_s": sim.time_step,
    }
    for kind, extra in (
        ("assisted", {}),
        (
            "worst_case",
            {"worst_case_force_tn": ch4.worst_case_directions(config.worst_case_force)[0]},
        ),
    ):
        linearise_trial(
            found,
            f"{kind} (TNVIC, position PID)",
            sim.trial_duration,
            sim,
            controller,
            lambda probe, kind=kind, extra=extra: ch4.simulate_trial(
                config,
                "check",
                kind,
                rng(),
                gmr_source=(model.gmr, model.time_range),
                probe=probe,
                **extra,
            ),
        )
    return found
