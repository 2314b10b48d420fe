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
