"""The learning figures shared by chapters 3 and 4: BIC against K, and the GMR density at
chosen times (thesis figs. 3.3 and 4.5)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lfd_drake.reporting.plotting import covariance_ellipse, figure, save


def write_bic_and_density(
    result, out_dir: Path, figure_name: str, times: tuple[float, ...], offset=(0.0, 0.0)
) -> str:
    """One PNG with (a) the BIC of every K tried, the K kept marked (the rule in
    ``lfd_drake.learning.gmm``), and (b) the demonstrations, the GMM's 2σ ellipses and the GMR
    PDF ``N(μ̂(t), Σ̂(t))`` (4.6)–(4.8) at each of ``times`` (clipped to the time range), shown
    as 1σ, 2σ, 3σ ellipses. ``offset`` maps the learned positions into the plotted frame."""
    gmm, gmr, time_range = result.gmm, result.gmr, result.time_range
    offset = np.asarray(offset, dtype=float)
    fig, axes = figure(2, 5.5, 4.5)
    a, b = axes[0]
    ks = sorted(gmm.bic)
    a.plot(ks, [gmm.bic[k] for k in ks], "o-", color="tab:blue")
    a.plot(gmm.n_components, gmm.bic[gmm.n_components], "o", ms=12, mfc="none", color="tab:red")
    samples = f"{gmm.effective_samples:.0f} effective samples" if gmm.effective_samples else ""
    a.set(
        title=f"(a) BIC against K: lowest at K = {gmm.n_components} ({samples})",
        xlabel="K (Gaussian components)",
        ylabel="BIC",
        xticks=ks,
    )
    demos = [log for log in result.logs.values() if log.kind == "demonstration"]
    for log in demos:
        b.plot(*(log.position + offset).T, color="black", lw=0.5)
    for k in range(gmm.n_components):
        covariance_ellipse(
            b, gmm.means[k, :2] + offset, gmm.covariances[k, :2, :2], 2.0, alpha=0.2, color="grey"
        )
    moments = np.clip(np.asarray(times, dtype=float), *time_range)
    mean = gmr.mean(moments) + offset
    covariance = gmr.covariance(moments, "exact")
    for i, t in enumerate(moments):
        for n_std in (1.0, 2.0, 3.0):
            covariance_ellipse(
                b, mean[i], covariance[i], n_std, fill=False, color=f"C{i + 1}", lw=1.2
            )
        b.plot(*mean[i], "+", color=f"C{i + 1}", ms=10, label=f"GMR PDF at t = {t:g} s")
    b.legend(fontsize=8)
    b.set_aspect("equal")
    b.set(title="(b) GMM (2σ) and GMR PDF (1σ, 2σ, 3σ)", xlabel="x₁ (m)", ylabel="x₂ (m)")
    return save(fig, out_dir / figure_name)
