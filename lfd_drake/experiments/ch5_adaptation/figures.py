"""Figures of a chapter 5 therapy session: assistance and error over repetitions, the
patient's own state, and the adapted field scales beside the learned ones."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lfd_drake.learning.field_scaling import sample_scales
from lfd_drake.reporting.plotting import draw_fields, figure, save
from lfd_drake.reporting.sessions import repetitions_figure


def write_figures(result, config, out_dir: Path) -> list[str]:
    """Write adaptation_repetitions.png and adaptation_field_scale.png; return their names."""
    rows = result.summary["trials"]
    sessions = [s.name for s in config.sessions]
    names = [repetitions_figure(rows, sessions, out_dir)]

    model = result.model
    m = int(model.parameters["samples"])
    fraction = np.linspace(0.0, 1.0, m)
    fig, axes = figure(3)
    (a, b, c) = axes[0]
    for ax, key, title in (
        (a, "scale_potential", "(a) scale of F_pot along the path"),
        (b, "scale_damping", "(b) scale of c_T along the path"),
    ):
        ax.plot(fraction, np.ones(m), color="black", lw=1.5, label="learned")
        for name in sessions:
            last = [row for row in rows if row["session"] == name][-1]
            ax.plot(fraction, sample_scales(last[key], m, 1), lw=1, label=f"{name}, last")
        ax.set(title=title, xlabel="arc length (fraction of the path)", ylabel="scale")
        ax.set_ylim(0.0, 1.05)
        ax.legend(fontsize=6)
    draw_fields(c, model)
    for name, log in result.logs.items():
        c.plot(*log.position.T, lw=1, label=name)
    c.set_title("(c) the learned fields, first and last repetitions")
    c.legend(fontsize=5)
    names.append(save(fig, out_dir / "adaptation_field_scale.png"))
    return names
