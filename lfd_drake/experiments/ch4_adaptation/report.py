"""The adaptation experiment's own section of a run's report page: each session's first and
last five repetitions side by side."""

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
