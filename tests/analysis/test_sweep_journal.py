"""The sweep's journal: finished tasks kept as they finish, taken back only by the same sweep."""

import json

import pytest

from lfd_drake.analysis.sweep import Task, _same_task, make_tasks
from lfd_drake.analysis.sweep_journal import SweepJournal, journal_path, sweep_identity
from lfd_drake.io.output_folder import OutputFolderError


def row(task, **values):
    return {"task": task, "seed": 10 + task, "passed": True, "error": "", **values}


def record(out, identity, *rows):
    """Keep ``rows`` in a journal of ``identity`` (a new one when the last was another's)."""
    with SweepJournal(out, identity) as journal:
        for each in rows:
            journal.record(each)


def finished(out, identity):
    with SweepJournal(out, identity) as journal:
        return journal.finished


def test_rows_kept_are_taken_back_by_the_same_sweep(tmp_path):
    out = tmp_path / "results"
    assert finished(out, "same") == {}
    record(out, "same", row(0, metric=0.1 + 0.2), row(3, metric=float("nan")))
    kept = finished(out, "same")
    assert set(kept) == {0, 3}
    assert kept[0]["metric"] == 0.1 + 0.2  # floats exactly
    assert kept[3]["metric"] != kept[3]["metric"]  # NaN stays NaN


def test_a_line_cut_short_by_a_kill_is_not_a_row(tmp_path):
    out = tmp_path / "results"
    record(out, "same", row(0))
    with open(journal_path(out), "a") as stream:
        stream.write(json.dumps(row(1))[:-7])  # killed while writing
    assert set(finished(out, "same")) == {0}
    record(out, "same", row(2))  # the next row starts on a line of its own
    assert set(finished(out, "same")) == {0, 2}


def test_a_journal_of_another_sweep_with_finished_tasks_is_refused_not_overwritten(tmp_path):
    out = tmp_path / "results"
    record(out, "first", row(0), row(1))
    with pytest.raises(OutputFolderError, match="2 finished tasks of another sweep"):
        finished(out, "second")
    assert set(finished(out, "first")) == {0, 1}  # nothing lost: the first can still resume
    empty = tmp_path / "empty"
    record(empty, "first")  # a journal with no finished task is replaced
    assert finished(empty, "second") == {}


def test_a_failed_task_is_not_kept_so_a_resumed_sweep_runs_it_again(tmp_path):
    out = tmp_path / "results"
    record(out, "same", row(0) | {"passed": None, "error": "RuntimeError: worker died"}, row(1))
    assert set(finished(out, "same")) == {1}


def test_a_second_sweep_into_the_same_folder_is_refused_while_one_runs(tmp_path):
    out = tmp_path / "results"
    with SweepJournal(out, "same") as journal:
        journal.record(row(0))
        with pytest.raises(OutputFolderError, match="another sweep into this folder is running"):
            with SweepJournal(out, "same"):
                pass
        assert set(journal.finished) == {0}
    assert set(finished(out, "same")) == {0}  # released when the first one ends


def test_the_journal_is_removed_when_the_sweep_ends(tmp_path):
    out = tmp_path / "results"
    with SweepJournal(out, "same") as journal:
        journal.record(row(0))
        journal.remove()
    assert not journal_path(out).exists()


def test_the_identity_names_the_file_the_tasks_in_order_and_the_code():
    data = {"experiment": "ch5_exp2_wire_loop", "seed": 0}
    grid = {"a.b": [1, 2], "c": [3, 4]}
    base = sweep_identity(data, make_tasks(grid, 2, 0))
    assert base == sweep_identity(dict(data), make_tasks(dict(grid), 2, 0))
    assert base != sweep_identity(data | {"seed": 1}, make_tasks(grid, 2, 0))
    assert base != sweep_identity(data, make_tasks({"a.b": [1, 3], "c": [3, 4]}, 2, 0))
    assert base != sweep_identity(data, make_tasks({"c": [3, 4], "a.b": [1, 2]}, 2, 0))
    assert base != sweep_identity(data, make_tasks(grid, 3, 0))
    assert base != sweep_identity(data, make_tasks(grid, 2, 1))
    assert base != sweep_identity(data, make_tasks(grid, 2, 0), ("lfd_drake", "json"))
    mixed = {1: "one", "two": 2}  # YAML allows keys of several types
    assert sweep_identity(mixed, make_tasks({}, 1, 0)) != base


def test_a_row_is_a_task_s_only_with_its_seed_and_every_parameter():
    task = Task(1, {"x": 2, "y": [0.5, 1]}, 77)
    assert _same_task({"task": 1, "x": 2, "y": [0.5, 1], "seed": 77}, task)
    assert not _same_task({"task": 1, "x": 1, "y": [0.5, 1], "seed": 77}, task)
    assert not _same_task({"task": 1, "x": 2, "y": [0.5, 1], "seed": 78}, task)
    assert not _same_task(None, task)


def test_an_out_folder_in_folders_not_made_yet_gets_its_journal(tmp_path):
    out = tmp_path / "new" / "deeper" / "results"
    record(out, "same", row(0))
    assert set(finished(out, "same")) == {0}
    assert journal_path(out).parent == tmp_path / "new" / "deeper"


def test_an_out_folder_under_a_file_is_refused_by_name(tmp_path):
    (tmp_path / "a_file").write_text("notes")
    with pytest.raises(OutputFolderError, match="cannot create"):
        record(tmp_path / "a_file" / "results", "same", row(0))
