"""``lfd-drake check`` for the adapted TNVIC: the repetition's closed loop linearised along a
trial at the two extremes of the scale, the learned stiffness (1) and the least floor of the
file's laws everywhere (docs/adaptation.md); and the TNVIC's storage from seeded starts, at
the learned stiffness and under the fastest change of scale each law can make."""

from __future__ import annotations

from dataclasses import asdict

import numpy as np

from lfd_drake.analysis import lyapunov
from lfd_drake.analysis.check import linearise_trial, lyapunov_rng
from lfd_drake.analysis.stability import LoopModes


def stability_loops(config, model, storages) -> list[LoopModes]:
    """The repetition's loop at both extremes of the scale; ``storages`` gains the TNVIC's
    Lyapunov runs."""
    from lfd_drake.experiments.ch4_adaptation import run as adaptation
    from lfd_drake.experiments.ch4_tnvic_gaps.run import simulate_trial
    from lfd_drake.learning.adaptation import ScaleSchedule

    sim, found = config.simulation, []
    if model is None:
        children = np.random.SeedSequence(config.seed).spawn(2 * config.demonstrations)
        model = adaptation.learned_model(config, children)
    laws = list(dict.fromkeys([config.law, *(s.law for s in config.sessions if s.law)]))
    storages += lyapunov.tnvic_runs(
        model.gmr, model.time_range, config.tnvic, lyapunov_rng(config), "TNVIC, learned"
    )
    # The storage ½ Σ k x̃² falls while d ln(s k)/dt ≤ 2/τ: the fastest a law's schedule can
    # change ln s is from its floor to 1 between neighbouring segments, at every segment.
    for segments, least in dict.fromkeys((law.segments, law.floor) for law in laws):
        alternating = np.where(np.arange(segments) % 2 == 0, 1.0, least)
        storages += lyapunov.tnvic_runs(
            model.gmr,
            model.time_range,
            config.tnvic,
            lyapunov_rng(config),
            f"TNVIC, scale alternating 1 and {least:g} over {segments} segments",
            stiffness_scale=ScaleSchedule.over(model.time_range, np.stack([alternating] * 2, 1)),
        )
    floor = min(law.floor for law in laws)
    voluntary = adaptation.voluntary_effort(config, adaptation.learned_movement(config, model), 1.0)
    for label, scale in (("learned", 1.0), ("floor", floor)):
        schedule = ScaleSchedule.over(model.time_range, np.full((1, 2), scale))
        controller = {
            "tnvic": asdict(config.tnvic),
            "stiffness_scale": scale,
            "pid": asdict(config.controller.pid),
            "time_step_s": sim.time_step,
        }
        linearise_trial(
            found,
            f"repetition at the {label} stiffness (scale {scale:g}; TNVIC, position PID)",
            sim.trial_duration,
            sim,
            controller,
            lambda probe, schedule=schedule: simulate_trial(
                config,
                "check",
                "repetition",
                np.random.default_rng(config.seed),
                gmr_source=(model.gmr, model.time_range),
                voluntary=voluntary,
                stiffness_scale=schedule,
                probe=probe,
            ),
        )
    return found
