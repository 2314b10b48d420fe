"""``lfd-drake check`` for the adapted chapter 5 fields: the repetition's closed loop (fields,
tank, the practising patient at full effort) linearised along a reach at the two extremes of
the scale, the learned fields (1) and the least floor of the file's laws everywhere (at the
floor with the patient at full impairment and at 0.3; docs/adaptation.md); and the fields'
storage with the tank from seeded starts at both and with the scale alternating between
them from segment to segment."""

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

    def storage(potential, velocity, label):
        return lyapunov.field_runs(
            potential,
            velocity,
            config.tank,
            lyapunov_rng(config),
            f"fields and tank {label}",
            robot=config.robot,
            friction=config.friction,
        )

    # (label, scale, the patient's impairment, the points judged as an equilibrium). At the
    # floor the patient at full impairment stops short of the goal, where the field's 5 %
    # bowls and the friction's smoothing leave a creep of τ ≈ 45 s (docs/adaptation.md): its
    # reach is checked as a flow (no mode growing faster than 10 /s), none of it as an
    # equilibrium. The rest is judged for a patient who reaches the goal there (m = 0.3).
    loops = (
        ("learned", 1.0, 1.0, (REST,)),
        ("floor", floor, 1.0, ()),
        ("floor", floor, 0.3, (REST,)),
    )
    for label, scale, impairment, judged in loops:
        scales = np.full((segments, 2), scale)
        potential, velocity = scaled_fields(model, scales)
        bounded = bounded_field(potential, config.safety)
        if impairment == 1.0:
            storages += storage(bounded, velocity, f"at the {label} scale ({scale:g})")
        patient = adaptation.practising_patient(config, model, impairment, 1.0)
        linearise_trial(
            found,
            f"repetition at the {label} scale ({scale:g}; fields, tank, practising patient at "
            f"impairment {impairment:g}{'' if judged else '; a flow, not judged at rest'})",
            sim.trial_duration,
            sim,
            {
                "tank": asdict(config.tank),
                "field": asdict(config.learning),
                "field_scale": scale,
                "impairment": impairment,
                "time_step_s": sim.time_step,
            },
            lambda probe, scales=scales, patient=patient: adaptation.repetition(
                config, model, scales, patient, np.random.default_rng(config.seed), probe=probe
            ),
            points=(*POINTS, REST),
            judged=judged,
        )
    # The fastest change of scale a law can make: its floor and 1, segment by segment.
    alternating = np.where(np.arange(segments) % 2 == 0, 1.0, floor)
    potential, velocity = scaled_fields(model, np.stack([alternating] * 2, axis=1))
    storages += storage(
        bounded_field(potential, config.safety),
        velocity,
        f"with the scale alternating 1 and {floor:g} over {segments} segments",
    )
    return found
