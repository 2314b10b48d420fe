"""Figures like thesis 5.8, 5.9, 5.12–5.13 and 5.15–5.18 from a chapter 5 run."""

from __future__ import annotations

from pathlib import Path

from lfd_drake.scenarios.plotting import draw_fields, figure, save


def write_figures(result, config, out_dir: Path) -> list[str]:
    names = []
    fields = next(iter(result.fields.values()))
    demo = result.demonstration
    fig, axes = figure(1, 7.0, 5.0)
    ax = axes[0, 0]
    draw_fields(ax, fields)
    for name, log in result.logs.items():
        ax.plot(*log.position.T, lw=1, label=name)
    ax.legend(fontsize=7)
    ax.set_title("Learned potential field, velocity field and assisted trials")
    names.append(save(fig, out_dir / "fig5_8_fields.png"))

    fig, axes = figure(3)
    (a, b, c) = axes[0]
    a.plot(demo.position[:, 0], demo.velocity[:, 0], color="tab:red", lw=2, label="demonstration")
    for name, log in result.logs.items():
        a.plot(log.position[:, 0], log.velocity[:, 0], lw=1, label=name)
        b.plot(log.position[:, 0], log.series["velocity_force"][:, 0], lw=1)
        c.plot(log.position[:, 0], log.series["potential_force"][:, 0], lw=1)
    c.plot(demo.position[:, 0], demo.series["therapist_force"][:, 0], color="tab:red", lw=2)
    a.legend(fontsize=7)
    a.set(title="(a) velocity along x₁", xlabel="x₁ (m)", ylabel="ẋ₁ (m/s)")
    b.set(title="(b) velocity-field force F_vel,1", xlabel="x₁ (m)", ylabel="N")
    c.set(
        title="(c) potential-field force F_pot,1 (red: demonstrated)", xlabel="x₁ (m)", ylabel="N"
    )
    names.append(save(fig, out_dir / "fig5_9_velocity_and_forces.png"))

    fig, axes = figure(2)
    (a, b) = axes[0]
    for name, log in result.logs.items():
        a.plot(log.position[:, 0], log.series["tank"][:, 0], lw=1, label=name)
        b.plot(log.times, log.series["energy"][:, 2], lw=1, label=name)
    a.legend(fontsize=7)
    a.set(title="Energy tank S along x₁", xlabel="x₁ (m)", ylabel="S (J)")
    b.set(title="Passivity margin ∫ẋᵀ(F_pa+F_ext) − ΔV", xlabel="t (s)", ylabel="J")
    names.append(save(fig, out_dir / "fig5_18_tank_and_passivity.png"))
    return names
