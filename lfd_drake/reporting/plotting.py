"""Matplotlib drawings shared by the experiment figures (written as PNG, no display needed)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

from pathlib import Path  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle, Ellipse  # noqa: E402


def draw_gap_game(ax, game, wrong_goal=None) -> None:
    """Walls, A, B (with its goal radius) and optionally B'."""
    for a, b in game.walls:
        ax.plot(*np.column_stack([a, b]), color="black", lw=3, solid_capstyle="butt")
    ax.add_patch(Circle(game.goal, game.goal_radius, color="tab:blue", alpha=0.3))
    ax.annotate("A", game.start, xytext=(-12, -12), textcoords="offset points")
    ax.annotate("B", game.goal, xytext=(6, -12), textcoords="offset points")
    ax.plot(*game.start, "o", color="tab:green")
    ax.plot(*game.goal, "o", color="tab:blue")
    if wrong_goal is not None:
        ax.plot(*wrong_goal, "x", color="tab:red")
        ax.annotate("B'", wrong_goal, xytext=(6, 4), textcoords="offset points", color="tab:red")
    ax.set_aspect("equal")
    ax.set_xlabel("x₁ (m)")
    ax.set_ylabel("x₂ (m)")


def covariance_ellipse(ax, mean, covariance, n_std: float = 1.0, **kwargs) -> None:
    """The n-σ ellipse of a 2-D Gaussian."""
    values, vectors = np.linalg.eigh(covariance)
    angle = np.degrees(np.arctan2(vectors[1, 1], vectors[0, 1]))
    width, height = 2.0 * n_std * np.sqrt(np.maximum(values[::-1], 0.0))
    ax.add_patch(Ellipse(mean, width, height, angle=angle, **kwargs))


def save(fig, path) -> str:
    """Write ``fig`` as PNG at ``path`` and close it; return the file's name."""
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path).name


def figure(ncols: int, width: float = 5.0, height: float = 4.0):
    return plt.subplots(1, ncols, figsize=(width * ncols, height), squeeze=False)


def draw_fields(ax, field_model, margin: float = 0.05) -> None:
    """A field model's potential U (filled contours, with their colour bar), the direction of
    F_pot (grey arrows) and its first demonstration (black, dashed) with the demonstrated
    velocity (thin black arrows), on the x₁–x₂ plane; trials drawn next go between the field
    and the demonstration."""
    path = field_model.resampled.positions
    low, high = path.min(axis=0) - margin, path.max(axis=0) + margin
    grid = np.stack(
        np.meshgrid(np.linspace(low[0], high[0], 60), np.linspace(low[1], high[1], 45)), -1
    )
    potential, force = field_model.potential.potential_and_force(grid.reshape(-1, 2))
    levels = ax.contourf(
        grid[..., 0], grid[..., 1], potential.reshape(grid.shape[:2]), 30, cmap="Blues_r", zorder=0
    )
    ax.figure.colorbar(levels, ax=ax, label="U (J)", shrink=0.8)
    direction = force / np.maximum(np.linalg.norm(force, axis=1, keepdims=True), 1e-12)
    arrows = grid.reshape(-1, 2)[::3], direction[::3]
    ax.quiver(*arrows[0].T, *arrows[1].T, color="0.6", angles="xy", scale=40, width=0.002, zorder=1)
    # On top, dashed: trials that follow it closely still let it show through.
    ax.plot(*path.T, color="black", lw=1.2, ls="--", label="demonstration", zorder=4)
    velocity = field_model.resampled.velocities
    ax.quiver(
        path[::12, 0],
        path[::12, 1],
        velocity[::12, 0],
        velocity[::12, 1],
        color="black",
        angles="xy",
        scale_units="xy",
        scale=4.0,  # 0.1 m/s is a 2.5 cm arrow
        width=0.003,
        zorder=4,
    )
    ax.set_aspect("equal")
    ax.set(xlabel="x₁ (m)", ylabel="x₂ (m)")


def distinct_colours(count: int) -> list:
    """``count`` colours told apart easily (tab20's, then a continuous map beyond 20)."""
    if count <= 20:
        return [plt.cm.tab20(i) for i in range(count)]
    return list(plt.cm.turbo(np.linspace(0.0, 1.0, count)))


def trial_colours(count: int) -> list:
    """One colour per trial, none of them the demonstration's black nor the field's blues."""
    return list(plt.cm.autumn(np.linspace(0.0, 0.85, max(count, 1))))[:count]


def draw_gmr_tube(ax, gmr_model, n_std: float = 3.0, every: int = 10) -> None:
    """A GMR model on the x₁–x₂ plane: its samples, the mean μ̂(t) and n-σ ellipses of Σ̂(t)."""
    times = np.linspace(*gmr_model.time_range, 500)
    mean, _, covariance = gmr_model.gmr.evaluate(times, gmr_model.covariance)
    ax.plot(*gmr_model.data[:, :2].T, ".", color="grey", ms=1, alpha=0.5, label="samples")
    for i in range(0, len(times), every):
        covariance_ellipse(ax, mean[i], covariance[i], n_std, alpha=0.15, color="tab:blue", lw=0)
    ax.plot(*mean.T, color="navy", label=f"GMR mean and {n_std:g}σ")
    ax.set_aspect("equal")
    ax.set(xlabel="x₁ (m)", ylabel="x₂ (m)")
