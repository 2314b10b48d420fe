"""Figures like thesis 4.7–4.10 from a chapter 4 run."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lfd_drake.learning import rotation, tnvic_schedule
from lfd_drake.reporting.gmm_figures import write_bic_and_density
from lfd_drake.reporting.plotting import covariance_ellipse, draw_gap_game, figure, save
from lfd_drake.systems.controllers.gmr_trajectory_source import held_tangent_angles


def write_figures(result, config, out_dir: Path) -> list[str]:
    """Write fig4_5, fig4_7 … fig4_10 PNGs into ``out_dir``; return their file names."""
    game, wrong_goal = config.game.game(), config.patient.wrong_goal
    logs, gmr, time_range = result.logs, result.gmr, result.time_range
    times = np.linspace(*time_range, 700)
    mean = gmr.mean(times)
    covariance = gmr.covariance(times, config.learning.covariance)
    frames = rotation(held_tangent_angles(gmr, time_range, times))
    kind = lambda k: [log for log in logs.values() if log.kind == k]  # noqa: E731
    # Fig. 4.5: BIC against K and the GMR PDF at t = 4 s and t = 6 s.
    names = [write_bic_and_density(result, out_dir, "fig4_5_bic_gmr.png", (4.0, 6.0))]

    fig, axes = figure(3)
    (a, b, c) = axes[0]
    for ax in (a, b, c):
        draw_gap_game(ax, game, wrong_goal)
    for log in kind("patient_alone"):
        a.plot(*log.position.T, color="tab:red")
    a.set_title("(a) patient alone")
    for log in kind("demonstration"):
        b.plot(*log.position.T, lw=1)
        c.plot(*log.position.T, color="black", lw=0.6)
    b.set_title("(b) cooperative demonstrations")
    for k in range(result.gmm.n_components):
        covariance_ellipse(
            c,
            result.gmm.means[k, :2],
            result.gmm.covariances[k, :2, :2],
            2.0,
            alpha=0.35,
            color=f"C{k % 10}",
        )
    c.set_title(f"(c) GMM, K = {result.gmm.n_components} (BIC)")
    names.append(save(fig, out_dir / "fig4_7_demonstrations.png"))

    schedule = tnvic_schedule(covariance, frames, config.tnvic)
    fig, axes = figure(3)
    (a, b, c) = axes[0]
    draw_gap_game(a, game)
    for i in range(0, len(times), 10):
        covariance_ellipse(a, mean[i], covariance[i], 3.0, alpha=0.15, color="tab:blue", lw=0)
    a.plot(*mean.T, color="navy")
    a.set_title("(a) GMR mean and 3σ")
    for ax, axis, label in ((b, 0, "tangential"), (c, 1, "normal")):
        ax.plot(times, 1000 * schedule.standard_deviation[:, axis], color="tab:blue")
        ax.set_ylabel("σ (mm)", color="tab:blue")
        twin = ax.twinx()
        twin.plot(times, schedule.stiffness[:, axis], color="tab:red")
        twin.set_ylabel("k (N/m)", color="tab:red")
        ax.set_xlabel("t (s)")
        ax.set_title(f"({'bc'[axis]}) {label} σ and stiffness")
    names.append(save(fig, out_dir / "fig4_8_gmr_stiffness.png"))

    fig, axes = figure(3)
    (a, b, c) = axes[0]
    draw_gap_game(a, game, wrong_goal)
    a.plot(*mean.T, color="tab:red", lw=1, label="GMR mean")
    for log in kind("assisted"):
        a.plot(*log.position.T, lw=1, label=log.name)
        theta = held_tangent_angles(gmr, time_range, log.times)
        normal = np.stack([-np.sin(theta), np.cos(theta)], axis=1)
        b.plot(log.times, np.sum(log.patient_force * normal, axis=1), lw=0.8)
        c.plot(log.times, np.sum(log.velocity * normal, axis=1), lw=0.8)
    a.legend(fontsize=7)
    a.set_title("(a) TNVIC-assisted trials")
    b.set(title="(b) patient force, normal", xlabel="t (s)", ylabel="F_N (N)")
    c.set(title="(c) velocity, normal", xlabel="t (s)", ylabel="ẋ_N (m/s)")
    names.append(save(fig, out_dir / "fig4_9_assisted.png"))

    fig, axes = figure(1, 7.0, 5.0)
    ax = axes[0, 0]
    draw_gap_game(ax, game)
    ax.plot(*mean.T, color="black", lw=1, ls="--", label="GMR mean")
    for log in kind("worst_case"):
        ax.plot(
            *log.position.T, lw=1, label=f"{log.name} ({log.outcome['wall_contacts']} contacts)"
        )
    ax.legend(fontsize=7)
    ax.set_title("Worst case: F_P,max along the T–N diagonals")
    names.append(save(fig, out_dir / "fig4_10_worst_case.png"))
    return names
