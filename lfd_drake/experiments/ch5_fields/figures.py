"""Figures like thesis 5.8, 5.9, 5.11–5.13 and 5.15–5.18 from a chapter 5 run."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lfd_drake.experiments.ch5_fields.velocity_tracking import progress
from lfd_drake.learning.arc_length import arc_length
from lfd_drake.learning.frames import tangent_normal_bases
from lfd_drake.reporting.plotting import draw_fields, figure, save, trial_colours

# The thesis numbers a generic figure only in the experiment it shows; elsewhere it has
# the plain name (exp. 2's fields are fig. 5.11, exp. 3's tank is fig. 5.18).
THESIS_NUMBER = {
    ("ch5_exp1_reaching", "fields"): "fig5_8_",
    ("ch5_exp1_reaching", "velocity_and_forces"): "fig5_9_",
    ("ch5_exp3_tens", "tank_and_passivity"): "fig5_18_",
}


def _name(config, figure_name: str) -> str:
    return THESIS_NUMBER.get((config.experiment, figure_name), "") + figure_name + ".png"


def write_figures(result, config, out_dir: Path) -> list[str]:
    names = []
    fields = next(iter(result.fields.values()))
    demo = result.demonstration
    fig, axes = figure(1, 7.0, 5.0)
    ax = axes[0, 0]
    draw_fields(ax, fields)
    colours = trial_colours(len(result.logs))
    for (name, log), colour in zip(result.logs.items(), colours, strict=True):
        ax.plot(*log.position.T, lw=1.5, color=colour, label=name, zorder=3)
    ax.legend(fontsize=7)
    ax.set_title("Learned potential field, velocity field and assisted trials")
    names.append(save(fig, out_dir / _name(config, "fields")))

    fig, axes = figure(3)
    (a, b, c) = axes[0]
    a.plot(demo.position[:, 0], demo.velocity[:, 0], color="black", lw=1.5, label="demonstration")
    for (name, log), colour in zip(result.logs.items(), colours, strict=True):
        a.plot(log.position[:, 0], log.velocity[:, 0], lw=1, color=colour, label=name)
        b.plot(log.position[:, 0], log.series["velocity_force"][:, 0], lw=1, color=colour)
        c.plot(log.position[:, 0], log.series["potential_force"][:, 0], lw=1, color=colour)
    c.plot(demo.position[:, 0], demo.series["therapist_force"][:, 0], color="black", lw=1.5)
    a.legend(fontsize=7)
    a.set(title="(a) velocity along x₁", xlabel="x₁ (m)", ylabel="ẋ₁ (m/s)")
    b.set(title="(b) velocity-field force F_vel,1", xlabel="x₁ (m)", ylabel="N")
    c.set(
        title="(c) potential-field force F_pot,1 (black: demonstrated)", xlabel="x₁ (m)", ylabel="N"
    )
    names.append(save(fig, out_dir / _name(config, "velocity_and_forces")))

    split = config.patient.tremor.active_below_x1
    fig, axes = figure(2 if split is None else 3)
    (a, b) = axes[0][:2]
    for (name, log), colour in zip(result.logs.items(), colours, strict=True):
        a.plot(log.position[:, 0], log.series["tank"][:, 0], lw=1, color=colour, label=name)
        b.plot(log.times, log.series["energy"][:, 2], lw=1, color=colour, label=name)
    a.legend(fontsize=7)
    a.set(title="Energy tank S along x₁", xlabel="x₁ (m)", ylabel="S (J)")
    b.set(title="Passivity margin ∫ẋᵀ(F_pa+F_ext) − ΔV", xlabel="t (s)", ylabel="J")
    if split is not None:
        _section_2_drain(axes[0][2], result, split)
    names.append(save(fig, out_dir / _name(config, "tank_and_passivity")))
    if config.experiment == "ch5_exp2_wire_loop":
        names += _wire_loop_figures(result, config, out_dir)
    if config.experiment == "ch5_exp3_tens":
        names += _tens_figures(result, out_dir)
    if result.without_friction:
        names.append(_friction_figure(result, out_dir))
    return names


def _section_2_drain(ax, result, split: float) -> None:
    """The tank in section 2 (x₁ ≥ ``split``, tremor off) against its section-1 peak, in mJ:
    the drain is tens of mJ beside a rise of about a joule, too small to see on panel (a)."""
    for name, log in result.logs.items():
        x1, tank = log.position[:, 0], log.series["tank"][:, 0]
        first, second = x1 < split, x1 >= split
        if first.any() and second.any():
            peak = tank[first].max()
            ax.plot(x1[second], 1000.0 * (tank[second] - peak), lw=1, label=name)
    ax.set(
        title="(c) section 2: S − its section-1 peak",
        xlabel="x₁ (m)",
        ylabel="mJ",
    )


def _friction_figure(result, out_dir: Path) -> str:
    """Speed and F_vel along the path, the demonstration and each compared trial, with the
    robot's joint friction (solid) and without (dashed): figs. 5.9a/5.12 with friction on/off."""
    path = next(iter(result.fields.values())).resampled.positions
    fig, axes = figure(2)
    a, b = axes[0]
    runs = (("friction on", "-", result.demonstration, result.logs), ("off", "--", None, None))
    for label, style, demo, logs in runs:
        if demo is None:
            demo, logs = result.without_friction["demonstration"], result.without_friction
        a.plot(
            progress(path, demo.position),
            np.linalg.norm(demo.velocity, axis=1),
            style,
            color="black",
            lw=1.5,
            label=f"demonstration, {label}",
        )
        for name in result.without_friction:
            if name == "demonstration":
                continue
            log = logs[name]
            speed = np.linalg.norm(log.velocity, axis=1)
            along = np.einsum("ni,ni->n", log.series["velocity_force"], log.velocity)
            arc = progress(path, log.position)
            a.plot(arc, speed, style, lw=1, label=f"{name}, {label}")
            b.plot(arc, along / np.maximum(speed, 1e-6), style, lw=1, label=f"{name}, {label}")
    a.legend(fontsize=7)
    a.set(title="(a) speed along the path", xlabel="arc length (m)", ylabel="‖ẋ‖ (m/s)")
    b.legend(fontsize=7)
    b.set(title="(b) F_vel along the motion (> 0 assists)", xlabel="arc length (m)", ylabel="N")
    return save(fig, out_dir / "friction_on_off.png")


def _wire_loop_figures(result, config, out_dir: Path) -> list[str]:
    """Fig. 5.11 (the fields around the wire) and 5.12–5.13 (velocity tracking and F_vel in
    x₁ and x₂ against time, every c_T, the demonstration in black)."""
    fields = next(iter(result.fields.values()))
    demo = result.demonstration
    fig, axes = figure(1, 7.0, 5.0)
    ax = axes[0, 0]
    draw_fields(ax, fields)
    path = fields.resampled.positions
    for side in (1.0, -1.0):  # the loop's reach on either side of the wire
        normals = tangent_normal_bases(np.gradient(path, axis=0))[:, :, 1]
        ax.plot(*(path + side * config.wire_loop_radius * normals).T, color="black", lw=0.6)
    ax.set_title("Fig. 5.11: potential and velocity fields around the wire (loop radius)")
    names = [save(fig, out_dir / "fig5_11_wire_fields.png")]
    for axis, number in ((0, "5_12"), (1, "5_13")):
        fig, axes = figure(2)
        a, b = axes[0]
        a.plot(demo.times, demo.velocity[:, axis], color="black", lw=1.5, label="demonstration")
        colours = trial_colours(len(result.logs))
        for (name, log), colour in zip(result.logs.items(), colours, strict=True):
            a.plot(log.times, log.velocity[:, axis], lw=1, color=colour, label=name)
            b.plot(log.times, log.series["velocity_force"][:, axis], lw=1, color=colour)
        a.legend(fontsize=7)
        x = f"x{'₁₂'[axis]}"
        a.set(title=f"(a) velocity tracking in {x}", xlabel="t (s)", ylabel=f"ẋ (m/s), {x}")
        b.set(title=f"(b) F_vel in {x}", xlabel="t (s)", ylabel="N")
        names.append(save(fig, out_dir / f"fig{number}_velocity_x{axis + 1}.png"))
    return names


def _tens_figures(result, out_dir: Path) -> list[str]:
    """Fig. 5.15 (demonstrated tangential force, learned u₀ (5.14)), 5.16 (demonstrated normal
    force, the stiffness K_N mapped from it (5.13)) and 5.17 (the fields with both stiffness
    scales and the trials; the user's normal force)."""
    names = []
    by_scale = sorted(result.fields.items())
    resampled = by_scale[0][1].resampled
    frames = tangent_normal_bases(np.gradient(resampled.positions, axis=0))
    force_tn = np.einsum("mij,mi->mj", frames, resampled.forces)  # [F_T, F_N] per sample
    arc = arc_length(resampled.positions)
    fig, axes = figure(2)
    a, b = axes[0]
    a.plot(arc, force_tn[:, 0], color="black")
    a.set(title="(a) demonstrated tangential force F_in,T", xlabel="arc length (m)", ylabel="N")
    for scale, model in by_scale:
        b.plot(arc, model.potential.u0, label=f"K × {scale:g}")
    b.legend(fontsize=8)
    b.set(title="(b) learned bias potential u₀ (5.14)", xlabel="arc length (m)", ylabel="J")
    names.append(save(fig, out_dir / "fig5_15_tangential_force_u0.png"))

    fig, axes = figure(2)
    a, b = axes[0]
    a.plot(arc, force_tn[:, 1], color="black")
    a.set(title="(a) demonstrated normal force F_in,N", xlabel="arc length (m)", ylabel="N")
    for scale, model in by_scale:
        normal_stiffness = np.einsum(
            "mi,mij,mj->m", frames[:, :, 1], model.potential.stiffness, frames[:, :, 1]
        )
        b.plot(arc, normal_stiffness, label=f"K × {scale:g}")
    b.legend(fontsize=8)
    b.set(title="(b) normal stiffness K_N (5.13)", xlabel="arc length (m)", ylabel="N/m")
    names.append(save(fig, out_dir / "fig5_16_normal_force_stiffness.png"))

    fig, axes = figure(len(by_scale) + 1, 5.0, 4.0)
    trials = {t.stiffness_scale: t.name for t in result.config.trials}
    for ax, (scale, model) in zip(axes[0], by_scale, strict=False):
        draw_fields(ax, model)
        if scale in trials:
            ax.plot(*result.logs[trials[scale]].position.T, color=trial_colours(1)[0], lw=1.5)
        ax.set_title(f"(a) fields and trial, K × {scale:g}")
    c = axes[0, -1]
    for name, log in result.logs.items():
        frames_t = tangent_normal_bases(
            np.where(np.linalg.norm(log.velocity, axis=1, keepdims=True) > 1e-4, log.velocity, 1.0)
        )
        c.plot(log.times, np.einsum("ni,ni->n", frames_t[:, :, 1], log.patient_force), label=name)
    c.legend(fontsize=7)
    c.set(title="(b) the user's normal force", xlabel="t (s)", ylabel="N")
    names.append(save(fig, out_dir / "fig5_17_fields_and_normal_force.png"))
    return names
