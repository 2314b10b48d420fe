"""An output folder never deletes what this program did not write."""

from pathlib import Path

import pytest

from lfd_drake.analysis.check import write_results
from lfd_drake.cli import main
from lfd_drake.experiments import DIAGRAMS
from lfd_drake.io.output_folder import (
    MANIFEST,
    OutputFolderError,
    check_output_folder,
    check_result_folder,
    output_folder,
    read_manifest,
    write_into_result,
)
from lfd_drake.reporting.report import ReportError, write_report

REACHING = str(DIAGRAMS / "ch5_exp1_reaching.yaml")


def _user_files(folder: Path) -> dict[str, str]:
    folder.mkdir(parents=True, exist_ok=True)
    files = {"analysis.py": "print('mine')\n", "patient_07.csv": "t,fx\n0,1\n"}
    for name, text in files.items():
        (folder / name).write_text(text)
    return files


def _assert_untouched(folder: Path, files: dict[str, str]) -> None:
    assert sorted(p.name for p in folder.iterdir()) == sorted(files)
    for name, text in files.items():
        assert (folder / name).read_text() == text


def _previous_run(out: Path, experiment: str = "ch5_exp1_reaching") -> None:
    with output_folder(out, "run", experiment) as folder:
        (folder / "result.json").write_text("previous")
        (folder / "logs").mkdir()
        (folder / "logs" / "trial.npz").write_text("log")


def test_run_out_dot_in_a_project_folder_is_refused_and_leaves_every_file(
    tmp_path, monkeypatch, capsys
):
    files = _user_files(tmp_path / "project")
    monkeypatch.chdir(tmp_path / "project")
    assert main(["run", REACHING, "--out", "."]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "current folder" in err[0] and "nothing was written" in err[0]
    _assert_untouched(tmp_path / "project", files)


def test_run_into_a_folder_of_the_users_files_is_refused_and_names_them(tmp_path, capsys):
    files = _user_files(tmp_path / "project")
    assert main(["run", REACHING, "--out", str(tmp_path / "project")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "did not write" in err[0] and "analysis.py" in err[0]
    _assert_untouched(tmp_path / "project", files)


def test_a_folder_of_several_runs_is_not_one_run_to_replace(tmp_path):
    results = tmp_path / "results"
    _previous_run(results / "ch5_exp1_reaching")
    _previous_run(results / "ch3_pick_and_place", "ch3_pick_and_place")
    with pytest.raises(OutputFolderError, match="did not write"):
        check_output_folder(results, "run", "ch5_exp1_reaching")
    with pytest.raises(OutputFolderError), output_folder(results, "run", "ch5_exp1_reaching"):
        pass
    assert sorted(p.name for p in results.iterdir()) == sorted(
        [
            ".ch3_pick_and_place.lock",
            ".ch5_exp1_reaching.lock",
            "ch3_pick_and_place",
            "ch5_exp1_reaching",
        ]
    )


def test_a_previous_result_is_replaced_only_by_the_same_command_and_experiment(tmp_path):
    out = tmp_path / "out"
    _previous_run(out)
    with pytest.raises(OutputFolderError, match="`run` of ch5_exp1_reaching, not of `run` of ch4"):
        check_output_folder(out, "run", "ch4_tnvic_gaps")
    with pytest.raises(OutputFolderError, match="not of `sweep`"):
        check_output_folder(out, "sweep", "ch5_exp1_reaching")
    with output_folder(out, "run", "ch5_exp1_reaching") as folder:
        (folder / "result.json").write_text("new")
    assert (out / "result.json").read_text() == "new"
    assert not (out / "logs").exists()  # the previous result went whole: it was all ours
    assert read_manifest(out) == {
        "command": "run",
        "experiment": "ch5_exp1_reaching",
        "files": ["result.json"],
    }


def test_a_file_the_user_added_to_a_result_stops_its_replacement(tmp_path):
    out = tmp_path / "out"
    _previous_run(out)
    (out / "notes.txt").write_text("the child was tired")
    (out / "logs" / "annotated.csv").write_text("mine")
    with pytest.raises(OutputFolderError, match="notes.txt") as error:
        check_output_folder(out, "run", "ch5_exp1_reaching")
    assert "logs/annotated.csv" in str(error.value)
    assert (out / "notes.txt").read_text() == "the child was tired"
    assert (out / "result.json").read_text() == "previous"


def test_an_empty_existing_folder_is_used(tmp_path):
    out = tmp_path / "empty"
    out.mkdir()
    with output_folder(out, "run", "x") as folder:
        (folder / "result.json").write_text("new")
    assert (out / "result.json").read_text() == "new"


def test_a_manifest_that_is_not_ours_counts_as_a_user_file(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / MANIFEST).write_text("not json")
    (out / "result.json").write_text("the user's")
    with pytest.raises(OutputFolderError, match="did not write"):
        check_output_folder(out, "run", None)


def test_check_adds_its_files_to_a_result_and_a_later_run_still_replaces_it(tmp_path):
    out = tmp_path / "out"
    _previous_run(out)
    assert write_results(out, [], [], 1e-4, True) == ["stability.json"]
    assert "stability.json" in read_manifest(out)["files"]
    write_report_files = {"index.html": b"<html></html>"}
    write_into_result(out, write_report_files)
    with output_folder(out, "run", "ch5_exp1_reaching") as folder:
        (folder / "result.json").write_text("new")
    assert sorted(p.name for p in out.iterdir()) == [MANIFEST, "result.json"]


def test_check_never_writes_over_a_users_file(tmp_path):
    files = _user_files(tmp_path / "project")
    with pytest.raises(OutputFolderError, match="not a results folder"):
        check_result_folder(tmp_path / "project", ["stability.json"])
    out = tmp_path / "out"
    _previous_run(out)
    (out / "stability.json").write_text("the user's own analysis")
    with pytest.raises(OutputFolderError, match="stability.json"):
        write_results(out, [], [], 1e-4, True)
    assert (out / "stability.json").read_text() == "the user's own analysis"
    _assert_untouched(tmp_path / "project", files)


def test_report_never_writes_over_an_index_page_it_did_not_write(tmp_path):
    results = tmp_path / "results"
    _previous_run(results / "run")
    (results / "index.html").write_text("<html>the lab's own page</html>")
    with pytest.raises(ReportError, match="not written by `lfd-drake report`"):
        write_report(results)
    assert (results / "index.html").read_text() == "<html>the lab's own page</html>"
    assert not (results / "run" / "index.html").exists()
