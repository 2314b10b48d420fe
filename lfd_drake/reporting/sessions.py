"""The therapy sessions of an adaptation experiment on paper: assistance, error and the patient
over repetitions (a figure) and each session's first and last five repetitions side by side
(a section of the run's report page)."""

from __future__ import annotations

import html
from pathlib import Path

from lfd_drake.reporting.results import RunResult

COLUMNS = (  # (session summary key suffix, heading, factor, format)
    ("assistance_impulse_Ns", "assistance ∫|F_c| dt (N s)", 1.0, "{:.1f}"),
    ("assistance_energy_J", "positive work (J)", 1.0, "{:.3f}"),
    ("rms_normal_error_m", "RMS normal error (mm)", 1e3, "{:.1f}"),
    ("effort", "the patient's effort", 1.0, "{:.2f}"),
)


def repetitions_figure(rows: list[dict], sessions: list[str], out_dir: Path) -> str:
    """adaptation_repetitions.png: each session's assistance, RMS normal error and patient
    (effort, impairment) over its repetitions; returns the file's name."""
    from lfd_drake.reporting.plotting import figure, save  # matplotlib: 1 s

    fig, axes = figure(3)
    (a, b, c) = axes[0]
    for name in sessions:
        mine = [row for row in rows if row["session"] == name]
        r = [row["repetition"] for row in mine]
        a.plot(r, [row["assistance_impulse_Ns"] for row in mine], marker=".", label=name)
        b.plot(r, [1000 * row["rms_normal_error_m"] for row in mine], marker=".", label=name)
        c.plot(r, [row["effort"] for row in mine], ls="-", label=f"{name}: effort")
        c.plot(r, [row["impairment"] for row in mine], ls=":", label=f"{name}: impairment")
    a.set(title="(a) assistance ∫|F_c| dt", xlabel="repetition", ylabel="N s")
    b.set(title="(b) RMS normal error", xlabel="repetition", ylabel="mm")
    c.set(title="(c) the patient", xlabel="repetition", ylabel="factor")
    for ax in (a, b, c):
        ax.legend(fontsize=6)
    return save(fig, out_dir / "adaptation_repetitions.png")


def report_sections(folder: Path, result: RunResult) -> list[str]:
    """A table of the sessions (``result.json``'s ``sessions``), when present."""
    sessions = result.details.get("sessions")
    if not sessions:
        return []
    e = html.escape
    head = "".join(f"<th>{e(h)}, first five → last five</th>" for _, h, _, _ in COLUMNS)
    rows = []
    for name, s in sessions.items():
        cells = "".join(
            "<td>"
            + " → ".join(e(f.format(s[f"{part}_five_{k}"] * x)) for part in ("first", "last"))
            + "</td>"
            for k, _, x, f in COLUMNS
        )
        rows.append(
            f"<tr><td>{e(name)}</td>{cells}<td>{100 * s['success_rate']:.0f} %</td>"
            f"<td>{s['least_scale']:.2f}</td></tr>"
        )
    return [
        "<h2>Sessions</h2>"
        f"<table><tr><th>session</th>{head}<th>success</th><th>least scale</th></tr>"
        + "".join(rows)
        + "</table>"
    ]
