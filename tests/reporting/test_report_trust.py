"""The report shows only what the run wrote: figures and replays from inside the run's folder
(no absolute path, no ``..``, no link out, figures that are PNGs), ``passed`` recomputed from
the criteria, a metric that is not a number shown as such, and a file nested or sized past
reason refused with one line."""

import json
import shutil
from pathlib import Path

import pytest

from lfd_drake.cli import main
from lfd_drake.reporting.report import ReportError, write_report

GOLDEN = Path(__file__).resolve().parents[1] / "experiments" / "golden"
PNG = b"\x89PNG\r\n\x1a\n" + b"\0" * 32


@pytest.fixture
def run(tmp_path):
    folder = tmp_path / "run"
    folder.mkdir()
    result = json.loads((GOLDEN / "ch4_tnvic_gaps.json").read_text())
    (folder / "ok.png").write_bytes(PNG)
    (folder / "fake.png").write_text("not an image")
    outside = tmp_path / "outside.png"
    outside.write_bytes(PNG)
    (folder / "link.png").symlink_to(outside)
    (folder / "sub").mkdir()
    (folder / "sub" / "up.png").write_bytes(PNG)
    names = ["/etc/passwd", "../outside.png", "link.png", "fake.png", "ok.png", 7]
    # an absolute path, and a ".." path, even to the run's own PNGs: refused as named
    result["figures"] = [*names, str(folder / "ok.png"), "sub/../ok.png"]
    result["replays"] = {"a": "/etc/hostname", "b": "../x.html"}
    return folder, result


def write(folder, result):
    (folder / "result.json").write_text(json.dumps(result))


def test_only_the_runs_own_pngs_are_embedded(run):
    folder, result = run
    write(folder, result)
    page = write_report(folder).read_text()
    assert page.count("<img ") == 1 and 'alt="ok.png"' in page
    assert "passwd" not in page and "hostname" not in page and "x.html" not in page


def test_passed_is_recomputed_from_the_criteria(run):
    folder, result = run
    result["passed"] = True
    name = next(iter(result["criteria"]))
    result["criteria"][name] = False
    write(folder, result)
    page = write_report(folder).read_text()
    assert 'Outcome: <span class="fail">not passed</span>' in page
    assert f"these criteria failed: {name}" in page
    index = write_report(folder.parent).read_text()
    assert '<span class="fail">not passed</span>' in index and "K by BIC" in index
    assert "not checked" in index  # no stability.json yet


def test_a_metric_that_is_not_a_number_is_shown_as_such(run):
    folder, result = run
    key = "final_distance_to_goal_m"
    assert key in result["trials"][0]
    result["trials"][0][key] = float("nan")
    result["trials"][1][key] = "12 mm"
    write(folder, result)
    page = write_report(folder).read_text()
    assert "<td>undefined</td>" in page
    assert "not a number in result.json: &#x27;12 mm&#x27;" in page


def test_a_file_nested_past_reason_is_one_line(run, capsys):
    folder, _ = run
    (folder / "result.json").write_text("[" * 100_000 + "]" * 100_000)
    with pytest.raises(ReportError, match="nested too deeply"):
        write_report(folder)
    assert main(["report", str(folder)]) == 2
    assert "nested too deeply" in capsys.readouterr().err
    shutil.rmtree(folder)


def test_the_index_says_each_runs_stability_and_an_unreadable_one(run):
    folder, result = run
    write(folder, result)
    other = folder.parent / "other"
    shutil.copytree(folder, other, symlinks=True)
    checked = {"stable": True, "margin": 1e-3, "points": [], "lyapunov": {"runs": []}}
    (folder / "stability.json").write_text(json.dumps(checked))
    (other / "stability.json").write_text("[" * 100_000)
    index = write_report(folder.parent).read_text()
    k = result["chosen_k"]
    assert f'<td>{k}</td><td><span class="pass">passed</span></td>' in index  # its stability
    assert "other" in index and "nested too deeply" in index  # said, and the index written
