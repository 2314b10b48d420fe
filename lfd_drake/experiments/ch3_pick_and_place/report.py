"""Chapter 3's own sections of a run's report page."""

from __future__ import annotations

import html
from pathlib import Path

from lfd_drake.reporting.results import RunResult


def report_sections(folder: Path, result: RunResult) -> list[str]:
    """Table 3.1 (the run's ``table_3_1.md``) and the DFR transparency test, when present."""
    e = html.escape
    parts = []
    table = folder / "table_3_1.md"
    if table.is_file():
        lines = [line for line in table.read_text(encoding="utf-8").splitlines() if line.strip()]
        cells = [[c.strip() for c in line.strip("|").split("|")] for line in lines]
        if len(cells) >= 2:
            head = "".join(f"<th>{e(c)}</th>" for c in cells[0])
            body = "".join(
                "<tr>" + "".join(f"<td>{e(c)}</td>" for c in row) + "</tr>" for row in cells[2:]
            )
            parts.append(
                "<h2>Table 3.1: assistance for each parameter set</h2>"
                f"<table><tr>{head}</tr>{body}</table>"
            )
    transparency = result.details.get("transparency")
    if transparency:
        words = {
            "push_force_N": ("the operator's push on the master", "N", 1.0, "{:.2f}"),
            "steady_position_error_m": ("steady master–slave position error", "mm", 1e3, "{:.4f}"),
            "peak_position_error_in_contact_m": (
                "peak position error on contact",
                "mm",
                1e3,
                "{:.2f}",
            ),
            "steady_wall_force_N": ("steady wall force on the slave", "N", 1.0, "{:.3f}"),
            "steady_reflected_force_N": (
                "steady force reflected to the master",
                "N",
                1.0,
                "{:.3f}",
            ),
            "max_reflected_minus_slave_force_N": (
                "largest |reflected − slave contact force|",
                "N",
                1.0,
                "{:.2e}",
            ),
            "steady_force_balance_N": ("steady |push − reflected force|", "N", 1.0, "{:.2e}"),
        }
        rows = "".join(
            f"<tr><td>{e(words[k][0])} ({words[k][1]})</td>"
            f"<td>{e(words[k][3].format(v * words[k][2]))}</td></tr>"
            for k, v in transparency.items()
            if k in words and isinstance(v, int | float)
        )
        parts.append(
            "<h2>DFR transparency test</h2><p>The master is pushed against a stiff wall met by "
            f"the slave (§3.3).</p><table>{rows}</table>"
        )
    return parts
