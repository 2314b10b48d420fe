"""What a saved model holds, in words and in a picture (``lfd-drake inspect``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lfd_drake.io.model_file import FORMAT_VERSION
from lfd_drake.learning.learned_models import FieldModel, GmrModel, kind_name


def describe(model: GmrModel | FieldModel) -> str:
    """A few lines: the kind, what it was learned from and with, and its main numbers."""
    p = model.parameters
    lines = [
        f"kind: {model.kind}{_made_by(model.kind)} (format version {FORMAT_VERSION}), "
        f"{model.dimension}-D",
        f"learned from: {', '.join(map(str, p.get('sources', []))) or '(not recorded)'}"
        f" — {p.get('demonstrations', '?')} demonstration(s)",
    ]
    if isinstance(model, GmrModel):
        bic = model.gmm.bic
        lines += [
            f"K = {model.gmm.n_components} by BIC over K = {min(bic)}..{max(bic)}"
            if bic
            else f"K = {model.gmm.n_components}",
            f"time range: {model.time_range[0]:g}–{model.time_range[1]:g} s; covariance: "
            f"{model.covariance}; {len(model.data)} samples every {p.get('sample_period', '?')} s",
        ]
        if bic:
            lines.append("BIC: " + ", ".join(f"{k}: {v:.4g}" for k, v in sorted(bic.items())))
    else:
        potential = model.potential
        lines += [
            f"M = {len(potential.samples)} samples, σ = {potential.sigma:g} m, "
            f"K_min/K_max = {p.get('min_stiffness', '?')}/{p.get('max_stiffness', '?')} N/m, "
            f"Lim = {model.velocity.lim:g} m",
            f"target {np.array2string(potential.target, precision=4)} m; residual force there "
            f"{potential.residual_force:.3g} N (equilibrium shift "
            f"{1000 * potential.equilibrium_shift:.2f} mm)",
        ]
    task = model.task
    given = task.units.get("given") or {}
    lines.append(
        f"task: start {np.array2string(task.start, precision=4, suppress_small=True)} m, goal "
        f"{np.array2string(task.goal, precision=4, suppress_small=True)} m, "
        f"{task.time_range[1] - task.time_range[0]:.3g} s; logs in "
        + (", ".join(f"{q}: {u}" for q, u in given.items()) + ", else SI" if given else "SI units")
    )
    return "\n".join(lines)


def plot_model(model: GmrModel | FieldModel, path: str | Path) -> Path:
    """A PNG of the model on the x₁–x₂ plane: the GMR tube over its samples, or the potential
    and velocity fields over the demonstrated path. Needs a model of at least two dimensions."""
    from lfd_drake.reporting.plotting import draw_fields, draw_gmr_tube, figure, save

    path = Path(path)
    if path.suffix.lower() != ".png":
        raise ValueError(f"--plot {path}: the picture is written as PNG (give a .png file)")
    fig, axes = figure(1, 7.0, 5.0)
    ax = axes[0, 0]
    if isinstance(model, GmrModel):
        draw_gmr_tube(ax, model)
        ax.set_title(f"GMR model, K = {model.gmm.n_components}")
    else:
        draw_fields(ax, model)
        ax.set_title("potential field (U, direction of F_pot) and velocity field")
    ax.legend(fontsize=7)
    save(fig, path)
    return path


def _made_by(kind: str) -> str:
    """The command that makes ``kind``, where its name differs (a field: ``learn potential``)."""
    name = kind_name(kind)
    return "" if name == kind else f", from `lfd-drake learn {name}`"
