"""Figures of a therapy session: assistance and error over repetitions, the patient's own
state, and the adapted stiffness beside the learned one."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lfd_drake.learning import rotation, tnvic_schedule
from lfd_drake.learning.adaptation import ScaleSchedule
from lfd_drake.reporting.plotting import figure, save
from lfd_drake.reporting.sessions import repetitions_figure
from lfd_drake.systems.controllers.gmr_trajectory_source import held_tangent_angles


def write_figures(result, config, out_dir: Path) -> list[str]:
    """Write adaptation_repetitions.png and adaptation_stiffness.png; return their names."""
    rows = result.summary["trials"]
    sessions = [s.name for s in config.sessions]
    names = [repetitions_figure(rows, sessions, out_dir)]

    model = result.model
    times = np.linspace(*model.time_range, 500)
    frames = rotation(held_tangent_angles(model.gmr, model.time_range, times))
    learned = tnvic_schedule(
        model.gmr.covariance(times, config.learning.covariance), frames, config.tnvic
    ).stiffness
    fig, axes = figure(2)
    for axis, ax in enumerate(axes[0]):
        ax.plot(times, learned[:, axis], color="black", lw=1.5, label="learned")
        for name in sessions:
            last = [row for row in rows if row["session"] == name][-1]
            scale = np.column_stack([last["scale_tangential"], last["scale_normal"]])
            schedule = ScaleSchedule.over(model.time_range, scale)
            factor = np.array([schedule.at(t)[axis] for t in times])
            ax.plot(times, factor * learned[:, axis], lw=1, label=f"{name}, last repetition")
        ax.set(
            title=f"({'ab'[axis]}) {('tangential', 'normal')[axis]} stiffness",
            xlabel="t (s)",
            ylabel="k (N/m)",
        )
        ax.legend(fontsize=6)
    names.append(save(fig, out_dir / "adaptation_stiffness.png"))
    return names
