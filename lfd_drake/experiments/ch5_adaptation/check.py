"""``lfd-drake check`` for the adapted chapter 5 fields: the repetition's closed loop (fields,
tank, the practising patient at full effort) linearised along a reach at the two extremes of
the scale, the learned fields (1) and the least floor of the file's laws everywhere
(docs/adaptation.md); and the fields' storage with the tank from seeded starts at both and
with the scale alternating between them from segment to segment."""

from __future__ import annotations

from dataclasses import asdict

import numpy as np

from lfd_drake.analysis import lyapunov
from lfd_drake.analysis.check import POINTS, REST, linearise_trial, lyapunov_rng
from lfd_drake.analysis.stability import LoopModes


def stability_loops(config, model, storages) -> list[LoopModes]:
    """The repetition's loop at both extremes of the scale; ``storages`` gains the fields'
    Lyapunov runs there."""
    from lfd_drake.experiments.ch5_adaptation import run as adaptation
    from lfd_drake.learning.field_scaling import scaled_fields
    from lfd_drake.station.field_assistance import bounded_field

    sim, found = config.simulation, []
    if model is None:
        children = np.random.SeedSequence(config.seed).spawn(2 * config.demonstrations)
        model = adaptation.learned_model(config, children)[0]
    laws = [config.law, *(s.law for s in config.sessions if s.law)]
    floor = min(law.floor for law in laws)
    segments = config.law.segments
    patient = adaptation.practising_patient(config, model, 1.0, 1.0)
    for label, scale in (("learned", 1.0), ("floor", floor)):
        scales = np.full((segments, 2), scale)
        potential, velocity = scaled_fields(model, scales)
        bounded = bounded_field(potential, config.safety)
        storages += lyapunov.field_runs(
            bounded,
            velocity,
            config.tank,
            lyapunov_rng(config),
            f"fields and tank at the {label} scale ({scale:g})",
            robot=config.robot,
            friction=config.friction,
        )
        linearise_trial(
            found,
            f"repetition at the {label} scale ({scale:g}; fields, tank, practising patient)",
            sim.trial_duration,
            sim,
            {
                "tank": asdict(config.tank),
                "field": asdict(config.learning),
                "field_scale": scale,
                "time_step_s": sim.time_step,
            },
            lambda probe, scales=scales: adaptation.repetition(
                config, model, scales, patient, np.random.default_rng(config.seed), probe=probe
            ),
            points=(*POINTS, REST),
            judged=(REST,),
        )
    # The fastest change of scale a law can make: its floor and 1, segment by segment.
    alternating = np.where(np.arange(segments) % 2 == 0, 1.0, floor)
    potential, velocity = scaled_fields(model, np.stack([alternating] * 2, axis=1))
    storages += lyapunov.field_runs(
        bounded_field(potential, config.safety),
        velocity,
        config.tank,
        lyapunov_rng(config),
        f"fields and tank, scale alternating 1 and {floor:g} over {segments} segments",
        robot=config.robot,
        friction=config.friction,
    )
    return found
