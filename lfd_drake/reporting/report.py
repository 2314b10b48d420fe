"""``lfd-drake report DIR``: one ``index.html`` per run, viewable offline.

The page holds what the run decided (the thesis's findings beside the run's and beside what
they gave over seeds, the criteria in words, per-trial metrics and their definitions, Table
3.1 and the DFR transparency test for chapter 3, what it learned from), every figure the run
wrote (embedded, so the page stands alone) and its Meshcat replays (the ``StaticHtml()``
pages beside it, linked, the first one shown in place). A folder of runs gets an index
linking each run's report.
"""

from __future__ import annotations

import base64
import html
import json
import math
import re
from datetime import datetime, timezone
from pathlib import Path

from lfd_drake.io.atomic import write_atomically
from lfd_drake.io.output_folder import read_manifest, write_into_result
from lfd_drake.reporting.findings import (
    METRIC_DEFINITIONS,
    PATH_METRICS,
    criterion_words,
    findings_for,
)
from lfd_drake.reporting.results import ResultError, RunResult

_STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1100px; color: #222; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: right; }
th:first-child, td:first-child { text-align: left; }
.pass { color: #17702f; font-weight: bold; } .fail { color: #b01c1c; font-weight: bold; }
figure { margin: 1.5em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
iframe { width: 100%; height: 520px; border: 1px solid #ccc; }
table.trials { table-layout: fixed; width: 100%; font-size: 0.8em; }
table.trials th { overflow-wrap: break-word; hyphens: auto; font-size: 0.9em;
  padding: 0.25em 0.2em; vertical-align: bottom; }
table.trials td { overflow-wrap: anywhere; padding: 0.25em 0.3em; }
table.trials th:first-child { width: 8em; }
"""

# per-trial metrics shown, in this order, when the run has them: (key, heading, scale, format)
_METRICS = [
    ("success", "success", None, "{}"),
    ("wall_contacts", "contacts", None, "{}"),
    ("reached_b", "reached B", None, "{}"),
    ("b_clearance_m", "clearance to B (mm)", 1000.0, "{:.1f}"),
    ("max_normal_deviation_m", "normal dev. (mm)", 1000.0, "{:.1f}"),
    ("max_tangential_deviation_m", "tangential dev. (mm)", 1000.0, "{:.1f}"),
    ("final_distance_to_goal_m", "end to goal (mm)", 1000.0, "{:.1f}"),
    ("peak_patient_force_N", "peak patient force (N)", 1.0, "{:.2f}"),
    ("velocity_tracking_error_mps", "velocity error (mm/s)", 1000.0, "{:.1f}"),
    ("speed_ratio_third_1", "speed / demonstrated, first third", 1.0, "{:.2f}"),
    ("velocity_force_along_third_1_N", "F_vel along motion, first third (N)", 1.0, "{:.3f}"),
    ("speed_ratio_third_2", "speed / demonstrated, middle third", 1.0, "{:.2f}"),
    ("velocity_force_along_third_2_N", "F_vel along motion, middle third (N)", 1.0, "{:.3f}"),
    ("speed_ratio_third_3", "speed / demonstrated, last third", 1.0, "{:.2f}"),
    ("velocity_force_along_third_3_N", "F_vel along motion, last third (N)", 1.0, "{:.3f}"),
    ("tank_min_J", "tank min (J)", 1.0, "{:.2f}"),
    ("tank_max_J", "tank max (J)", 1.0, "{:.2f}"),
    ("tank_rise_section_1_J", "tank rise, section 1 (mJ)", 1000.0, "{:.0f}"),
    ("tank_drop_section_2_J", "tank drop, section 2 (mJ)", 1000.0, "{:.0f}"),
    ("passivity_margin_J", "passivity margin (J)", 1.0, "{:.1e}"),
    ("faults", "faults", None, "{}"),
    ("commanded_force_sign_flip_fraction", "command chatter (%)", 100.0, "{:.2f}"),
    ("human_force_sign_flip_fraction", "human force chatter (%)", 100.0, "{:.2f}"),
]


GENERATOR = "lfd-drake report"
MAX_JSON_BYTES = 20 * 2**20  # a result.json or stability.json of a run is well below this
PNG = b"\x89PNG\r\n\x1a\n"


class ReportError(ValueError):
    """A folder that holds no run to report on."""


def write_report(folder: str | Path) -> Path:
    """Write ``folder/index.html`` for a run (``result.json``) or a folder of runs."""
    folder = Path(folder)
    if not folder.is_dir():
        raise ReportError(f"{folder}: no such folder")
    if (folder / "result.json").is_file():
        page = _run_page(folder)
    else:
        runs = sorted(  # not the hidden folders of a run still writing (or killed)
            p.parent for p in folder.glob("*/result.json") if not p.parent.name.startswith(".")
        )
        if not runs:
            raise ReportError(
                f"{folder}: no result.json here or in its sub-folders (write one with "
                "`lfd-drake run CONFIG --out DIR`)"
            )
        _check_index_is_ours(folder / "index.html")
        unreadable = {}
        for run in runs:
            try:
                write_report(run)
            except ReportError as error:  # listed as such; the other runs are still shown
                unreadable[run] = str(error)
        page = _index_page(folder, runs, unreadable)
    index = folder / "index.html"
    if read_manifest(folder) is not None:  # a run's folder: its manifest lists the page
        write_into_result(folder, {"index.html": page.encode("utf-8")})
    else:
        write_atomically(index, page)
    return index


def _check_index_is_ours(index: Path) -> None:
    """A folder of runs is not one of ours: write over its page only if the report wrote it."""
    if index.exists() and GENERATOR not in index.read_text(errors="replace")[:2000]:
        raise ReportError(
            f"{index}: exists and was not written by `lfd-drake report`; nothing was written "
            "(move it away first)"
        )


def _load_json(path: Path):
    """``path``'s JSON, bounded: at most :data:`MAX_JSON_BYTES`, not nested past Python's
    recursion limit (a ReportError naming the file otherwise)."""
    if path.stat().st_size > MAX_JSON_BYTES:
        raise ReportError(f"{path}: larger than {MAX_JSON_BYTES // 2**20} MiB; not a run's file")
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as error:
        raise ReportError(f"{path}: not valid JSON ({error})") from None
    except RecursionError:
        raise ReportError(f"{path}: nested too deeply to be a run's file") from None
    except UnicodeDecodeError:
        raise ReportError(f"{path}: not a UTF-8 text file") from None


def _read_result(folder: Path) -> RunResult:
    path = folder / "result.json"
    try:
        return RunResult.from_json(_load_json(path))
    except ResultError as error:
        raise ReportError(f"{path}: not a run's result: {error}") from None


def _run_passed(result: RunResult) -> tuple[bool, list[str]]:
    """Whether the run passed, recomputed from its criteria (a ``passed: true`` beside a
    failed criterion is not a pass), and the criteria that failed."""
    failed = [name for name, held in result.criteria.items() if not held]
    return bool(result.passed) and not failed, failed


def _verdict(passed) -> str:
    return '<span class="pass">passed</span>' if passed else '<span class="fail">not passed</span>'


def _inside(folder: Path, name, png: bool = False) -> bool:
    """``name`` is a relative path (no absolute path, no ``..``) to a file inside ``folder``,
    after links are followed; with ``png``, a PNG image by its first bytes. A result names
    only what its run wrote there."""
    if not isinstance(name, str) or not name or "\x00" in name:
        return False
    relative = Path(name)
    if relative.is_absolute() or ".." in relative.parts:
        return False
    try:
        target = (folder / relative).resolve(strict=True)
    except (OSError, RuntimeError):
        return False
    if not (target.is_relative_to(folder.resolve()) and target.is_file()):
        return False
    if png:
        with open(target, "rb") as stream:
            return stream.read(len(PNG)) == PNG
    return True


def _listed(details, key: str, kind: type) -> list | dict:
    """``details[key]`` when it is a ``kind`` (list or dict), empty otherwise."""
    value = details.get(key)
    return value if isinstance(value, kind) else kind()


def _cell(value, scale, form) -> str:
    """A metric's table cell: a number as ``form``; NaN or ±inf "undefined"; anything that is
    not a number (a string a hand put there) a dash, its value in the tooltip."""
    e = html.escape
    if isinstance(value, bool) or (form == "{}" and isinstance(value, int)):
        return f"<td>{e(form.format(value))}</td>"
    if not isinstance(value, int | float):
        return f'<td title="not a number in result.json: {e(repr(value)[:80])}">—</td>'
    if not math.isfinite(value):
        return "<td>undefined</td>"
    return f"<td>{e(form.format(value * scale if scale else value))}</td>"


def _caption(name: str) -> str:
    match = re.match(r"fig(\d+)_(\d+)_(.*)\.png$", name)
    if not match:
        return html.escape(name)
    chapter, number, words = match.groups()
    return f"Fig. {chapter}.{number} (thesis numbering) — {html.escape(words.replace('_', ' '))}"


def _run_page(folder: Path) -> str:
    result = _read_result(folder)
    e = html.escape
    details = result.details
    title = f"{result.experiment} — seed {result.seed}"
    passed, failed = _run_passed(result)
    parts = [f"<h1>{e(title)}</h1>", f"<p>Outcome: {_verdict(passed)}."]
    if result.passed and failed:
        parts.append(
            f" (result.json says passed, but these criteria failed: {e(', '.join(failed))}.)"
        )
    if result.chosen_k is not None:
        parts.append(f" GMM components by BIC: K = {result.chosen_k}.")
    learned_from = details.get("learned_from")
    if learned_from:
        parts.append(f" Learned from: {e(', '.join(map(str, learned_from)))}.")
    parts.append("</p>")

    findings = findings_for(result)
    if findings:
        rows = "".join(
            f"<tr><td>{e(f['finding'])}</td><td>{e(f['thesis'])}</td><td>{e(f['this_run'])}</td>"
            f"<td>{e(f['over_seeds'])}</td></tr>"
            for f in findings
        )
        parts.append(
            "<h2>Findings: the thesis beside this project</h2><table><tr><th>finding</th>"
            "<th>thesis</th><th>this run</th><th>over seeds (lfd-drake sweep)</th></tr>"
            f"{rows}</table>"
        )

    criteria = result.criteria
    if criteria:
        rows = "".join(
            f"<tr><td>{e(criterion_words(name, result.experiment))}</td>"
            f"<td>{_verdict(value)}</td></tr>"
            for name, value in criteria.items()
        )
        parts.append(f"<h2>Criteria</h2><table><tr><th>criterion</th><th></th></tr>{rows}</table>")

    trials = result.trials
    if trials:
        shown = [m for m in _METRICS if any(m[0] in t.to_json() for t in trials)]
        head = "".join(f"<th>{e(heading)}</th>" for _, heading, _, _ in shown)
        body = []
        for trial in trials:
            cells = []
            unreached = trial.get("reached_b", trial.get("reached_goal", True)) is False
            for key, _, scale, form in shown:
                value = trial.get(key)
                if isinstance(value, dict):  # a metric that could not be computed, and why
                    cells.append(f'<td title="{e(str(value.get("reason", "")))}">—</td>')
                elif value is None:
                    cells.append("<td>—</td>")
                elif key in PATH_METRICS and unreached:  # as Table 3.1 gives it, flagged
                    cells.append(
                        _cell(value, scale, form).replace("</td>", " (did not reach B)</td>")
                    )
                else:
                    cells.append(_cell(value, scale, form))
            body.append(f"<tr><td>{e(trial.name)}</td>{''.join(cells)}</tr>")
        parts.append(  # fixed layout: as many columns as there are metrics, within the page
            f'<h2>Trials</h2><table class="trials"><tr><th>trial</th>{head}</tr>'
            f"{''.join(body)}</table>"
        )
        definitions = "".join(
            f"<dt>{e(heading)}</dt><dd>{e(METRIC_DEFINITIONS[key])}</dd>"
            for key, heading, _, _ in shown
            if key in METRIC_DEFINITIONS
        )
        parts.append(
            f"<details><summary>metric definitions</summary><dl>{definitions}</dl></details>"
        )
    from lfd_drake.experiments import experiment_for

    parts.extend(experiment_for(result.experiment).report_sections(folder, result))

    figures = [name for name in _listed(details, "figures", list) if _inside(folder, name, True)]
    if figures:
        parts.append("<h2>Figures</h2>")
    parts += [_figure(folder, name, _caption(name)) for name in figures]
    parts.extend(_stability(folder))

    replays = {
        str(trial): name
        for trial, name in _listed(details, "replays", dict).items()
        if _inside(folder, name) and name.endswith(".html")
    }
    parts.append("<h2>Meshcat replays</h2>")
    if replays:
        links = "".join(
            f'<li><a href="{e(name)}">{e(trial)}</a></li>' for trial, name in replays.items()
        )
        first_trial, first = next(iter(replays.items()))
        parts.append(
            f"<p>Each replay is a self-contained page (press play in its Animation panel).</p>"
            f"<ul>{links}</ul><h3>{e(first_trial)}</h3>"
            f'<iframe title="replay {e(first_trial)}" src="{e(first)}"></iframe>'
        )
    else:
        parts.append("<p>None recorded: run with <code>--meshcat</code> to record them.</p>")
    if "config" in details:
        parts.append(
            "<h2>Parameters</h2><details><summary>the configuration this run used</summary>"
            f"<pre>{e(json.dumps(details['config'], indent=2))}</pre></details>"
        )
    return _page(title, "".join(parts))


def _figure(folder: Path, name: str, caption: str) -> str:
    """A PNG of ``folder`` embedded in the page (the report is one self-contained file)."""
    data = base64.b64encode((folder / name).read_bytes()).decode("ascii")
    return (
        f'<figure><img alt="{html.escape(name)}" src="data:image/png;base64,{data}">'
        f"<figcaption>{caption}</figcaption></figure>"
    )


def _stability(folder: Path) -> list[str]:
    """``lfd-drake check``'s verdicts (``stability.json``): per loop its worst operating
    point, then the Lyapunov runs and their figure; or how to get them."""
    e = html.escape
    path = folder / "stability.json"
    if not path.is_file():
        return [
            "<h2>Stability</h2><p>Not checked for this run: <code>lfd-drake check CONFIG "
            f"--out {e(folder.name)}</code> linearises every closed loop and runs the Lyapunov "
            "check, and the report then shows them here.</p>"
        ]
    document = _load_json(path)
    try:
        points, runs = document["points"], document["lyapunov"]["runs"]
    except (KeyError, TypeError) as error:
        raise ReportError(f"{path}: not a stability file of lfd-drake check ({error})") from None
    loops: dict[str, list[dict]] = {}
    for point in points:
        loops.setdefault(point["loop"], []).append(point)
    rows = []
    for loop, found in loops.items():
        judged = [p for p in found if p.get("judged", True)] or found
        worst = max(judged, key=lambda p: p["spectral_radius_without_neutral"])
        along = "" if len(judged) == len(found) else " (at rest; along the way: no fast growth)"
        rho = worst["spectral_radius_without_neutral"]
        rows.append(
            f"<tr><td>{e(loop + along)}</td><td>{len(found)}</td><td>{rho:.6f}</td>"
            f"<td>{1.0 - rho:.2e}</td><td>{e(str(worst['parameters'].get('jacobian', '')))}</td>"
            f"<td>{_verdict(all(p['stable'] for p in found))}</td></tr>"
        )
    parts = [
        f"<h2>Stability (lfd-drake check): {_verdict(document.get('stable'))}</h2>"
        "<p>Each closed loop linearised at operating points along its trial: the spectral "
        "radius ρ of one discrete step of the whole Diagram (stable when ρ ≤ 1 − "
        f"{document.get('margin', 0):g}, neutral storage modes set aside).</p>"
        "<table><tr><th>loop</th><th>points</th><th>largest ρ</th><th>margin 1 − ρ</th>"
        f"<th>Jacobian by</th><th></th></tr>{''.join(rows)}</table>"
    ]
    lyapunov_rows = "".join(
        f"<tr><td>{e(r['label'])}</td><td>{r['start_J']:.3g}</td><td>{r['end_J']:.3g}</td>"
        f"<td>{r['largest_rise_J']:.2e}</td><td>{_verdict(r['non_increasing'])}</td></tr>"
        for r in runs
    )
    parts.append(
        "<h3>Lyapunov storage by simulation</h3><p>Each controller unforced (no patient) from "
        "seeded starts: its storage V must never rise from one step to the next.</p>"
        "<table><tr><th>run</th><th>V at the start (J)</th><th>V at the end (J)</th>"
        f"<th>largest rise per step (J)</th><th></th></tr>{lyapunov_rows}</table>"
    )
    figure = document.get("figure")
    if _inside(folder, figure, True):
        parts.append(_figure(folder, figure, "Lyapunov storage V / V(0) of every run"))
    return parts


def _index_page(folder: Path, runs: list[Path], unreadable: dict) -> str:
    """A row per run: its experiment, seed, outcome (recomputed from its criteria), K by BIC,
    stability verdict (``lfd-drake check``'s, if run) and when its result was written."""
    e = html.escape
    rows = []
    for run in runs:
        name = e(run.name)
        if run in unreadable:
            rows.append(f'<tr><td>{name}</td><td colspan="6">{e(unreadable[run])}</td></tr>')
            continue
        result = _read_result(run)
        stability = "not checked"
        if (run / "stability.json").is_file():
            try:
                document = _load_json(run / "stability.json")
            except ReportError:
                document = None  # the run's own page says why
            stable = document.get("stable") if isinstance(document, dict) else None
            stability = _verdict(stable) if isinstance(stable, bool) else "unreadable"
        written = datetime.fromtimestamp((run / "result.json").stat().st_mtime, timezone.utc)
        k = "—" if result.chosen_k is None else str(result.chosen_k)
        rows.append(
            f'<tr><td><a href="{name}/index.html">{name}</a></td>'
            f"<td>{e(result.experiment)}</td><td>{result.seed}</td>"
            f"<td>{_verdict(_run_passed(result)[0])}</td><td>{k}</td><td>{stability}</td>"
            f"<td>{written:%Y-%m-%d %H:%M} UTC</td></tr>"
        )
    body = (
        f"<h1>Runs in {e(folder.name)}</h1><table><tr><th>run</th><th>experiment</th>"
        "<th>seed</th><th>outcome</th><th>K by BIC</th><th>stability</th><th>written</th></tr>"
        f"{''.join(rows)}</table>"
    )
    return _page(f"lfd_drake runs — {folder.name}", body)


def _page(title: str, body: str) -> str:
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f'<meta name="generator" content="{GENERATOR}">'
        f"<title>{html.escape(title)}</title><style>{_STYLE}</style></head>"
        f"<body>{body}</body></html>\n"
    )
