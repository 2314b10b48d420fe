"""Figures like thesis 3.7–3.11 from a chapter 3 run (slave play-plane coordinates)."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Rectangle

from lfd_drake.learning import rotation
from lfd_drake.reporting.gmm_figures import write_bic_and_density
from lfd_drake.reporting.plotting import covariance_ellipse, figure, save
from lfd_drake.systems.controllers.gmr_trajectory_source import held_tangent_angles


def _boxes(ax, config) -> None:
    h = config.game.box_half_size
    for label, centre, colour in (
        ("A", config.game.box_a, "tab:green"),
        ("B", config.game.box_b, "tab:blue"),
    ):
        ax.add_patch(Rectangle(np.subtract(centre, h), 2 * h, 2 * h, color=colour, alpha=0.3))
        ax.annotate(label, centre, ha="center", va="center")
    ax.set_aspect("equal")
    ax.set_xlabel("x₁ (m)")
    ax.set_ylabel("x₂ (m)")


def write_figures(result, config, out_dir: Path) -> list[str]:
    """Write fig3_3, fig3_7 … fig3_11 PNGs into ``out_dir``; return their file names."""
    logs, gmr, time_range = result.logs, result.gmr, result.time_range
    rest_fraction = config.table_3_1.frame_rest_fraction
    offset = np.asarray(config.teleoperation.slave_offset)
    times = np.linspace(*time_range, 600)
    mean = gmr.mean(times) + offset
    covariance = gmr.covariance(times, config.learning.covariance)
    kind = lambda k: [log for log in logs.values() if log.kind == k]  # noqa: E731
    # Fig. 3.3: BIC against K and the GMR PDF at t = 8 s (3.3b), on the slave's plane.
    names = [write_bic_and_density(result, out_dir, "fig3_3_bic_gmr.png", (8.0,), offset)]

    fig, axes = figure(1, 6.0, 4.5)
    ax = axes[0, 0]
    _boxes(ax, config)
    for log in kind("child_alone"):
        ax.plot(*log.series["slave"].T, color="tab:red", label="slave")
        ax.plot(*(log.position + offset).T, color="black", ls=":", label="master (mapped)")
    ax.legend(fontsize=8)
    ax.set_title("Child (spring array) alone: settles short of B")
    names.append(save(fig, out_dir / "fig3_7_child_alone.png"))

    fig, axes = figure(3)
    (a, b, c) = axes[0]
    for ax in (a, b, c):
        _boxes(ax, config)
    for log in kind("demonstration"):
        a.plot(*log.series["slave"].T, lw=1)
        b.plot(*log.series["slave"].T, color="black", lw=0.6)
    for k in range(result.gmm.n_components):
        covariance_ellipse(
            b,
            result.gmm.means[k, :2] + offset,
            result.gmm.covariances[k, :2, :2],
            2.0,
            alpha=0.35,
            color=f"C{k % 10}",
        )
    for i in range(0, len(times), 12):
        covariance_ellipse(c, mean[i], covariance[i], 3.0, alpha=0.15, color="tab:blue", lw=0)
    c.plot(*mean.T, color="navy")
    a.set_title("(a) therapist–child demonstrations (DFR)")
    b.set_title(f"(b) GMM, K = {result.gmm.n_components}")
    c.set_title("(c) GMR mean and 3σ")
    names.append(save(fig, out_dir / "fig3_8_demonstrations.png"))

    demos = kind("demonstration")  # none when the run used a given model
    if demos:
        demo = demos[min(3, len(demos) - 1)]
        theta = held_tangent_angles(gmr, time_range, demo.times, rest_fraction)
        force_tn = np.einsum("nij,nj->ni", rotation(theta), demo.series["therapist_force"])
        fig, axes = figure(2)
        for ax, axis, label in zip(axes[0], (0, 1), ("tangential", "normal"), strict=True):
            ax.plot(demo.times, force_tn[:, axis])
            ax.set(
                title=f"({'ab'[axis]}) therapist force, {label} ({demo.name})",
                xlabel="t (s)",
                ylabel="F (N)",
            )
        names.append(save(fig, out_dir / "fig3_9_therapist_force.png"))

    # The thesis's point is a few millimetres at B (S = 1 T<N stops short of it): the lower
    # row shows B close up.
    fig, axes = plt.subplots(2, 2, figsize=(10.0, 7.5), gridspec_kw={"height_ratios": [1, 1.4]})
    for column, ordering in enumerate(("T<N", "N<T")):
        for ax in axes[:, column]:
            _boxes(ax, config)
            ax.plot(*mean.T, color="black", ls="--", lw=1, label="GMR mean")
            for log in kind("assisted"):
                if log.name.startswith(f"assisted {ordering}"):
                    ax.plot(*log.series["slave"].T, lw=1, label=log.name.removeprefix("assisted "))
        full, near = axes[:, column]
        full.legend(fontsize=8, loc="upper left")
        full.set_title(f"Assistance, {ordering} (Table 3.1)")
        half = 1.6 * config.game.box_half_size
        near.set(
            xlim=(config.game.box_b[0] - half, config.game.box_b[0] + half),
            ylim=(config.game.box_b[1] - half, config.game.box_b[1] + half),
            title=f"{ordering}: at box B",
        )
        full.indicate_inset_zoom(near, edgecolor="0.4")
    names.append(save(fig, out_dir / "fig3_10_assisted.png"))

    chosen = next((log for log in kind("assisted") if log.name == "assisted T<N S=2"), None)
    if chosen is not None:
        theta = held_tangent_angles(gmr, time_range, chosen.times, rest_fraction)
        force_tn = np.einsum("nij,nj->ni", rotation(theta), chosen.patient_force)
        fig, axes = figure(3)
        (a, b, c) = axes[0]
        a.plot(chosen.times, 1000 * chosen.series["deviation"][:, 0])
        a.set(title="(a) deviation, tangential", xlabel="t (s)", ylabel="x̃_T (mm)")
        b.plot(chosen.times, 1000 * chosen.series["deviation"][:, 1])
        b.set(title="(b) deviation, normal", xlabel="t (s)", ylabel="x̃_N (mm)")
        c.plot(chosen.times, force_tn[:, 0], label="F_T")
        c.plot(chosen.times, force_tn[:, 1], label="F_N")
        c.legend()
        c.set(title="(c) child force in T–N", xlabel="t (s)", ylabel="F (N)")
        names.append(save(fig, out_dir / "fig3_11_deviation_T_lt_N_S2.png"))
    return names
