"""The result schema every reader of ``result.json`` uses: what it holds, what it refuses."""

import copy

import pytest

from lfd_drake.reporting.results import ResultError, RunResult

RESULT = {
    "experiment": "ch4_tnvic_gaps",
    "seed": 3,
    "chosen_k": 7,
    "bic": {"1": 10.0, "2": 8.0},
    "trials": [
        {"name": "a1", "kind": "assisted", "success": True, "wall_contacts": 0, "note": "x"},
        {"name": "w1", "kind": "worst_case", "success": False, "min_wall_clearance_m": None},
    ],
    "criteria": {"assisted_all_succeed": True},
    "observations": {"slower_then_faster": False},
    "passed": True,
}


def test_a_result_reads_and_writes_back_the_same():
    result = RunResult.from_json(RESULT)
    assert result.experiment == "ch4_tnvic_gaps" and result.seed == 3 and result.chosen_k == 7
    assert result.passed and result.criteria == {"assisted_all_succeed": True}
    assert result.observations == {"slower_then_faster": False}
    assert result.details == {"bic": {"1": 10.0, "2": 8.0}}
    assert result.trial("a1").get("wall_contacts") == 0 and result.trial("a1").kind == "assisted"
    assert result.trial("a1").numbers() == {"success": True, "wall_contacts": 0}
    assert result.to_json() == RESULT
    with pytest.raises(KeyError, match="no trial named 'b2'"):
        result.trial("b2")


@pytest.mark.parametrize(
    "path, value, message",
    [
        (("passed",), None, "result.passed: missing"),
        (("seed",), "3", "result.seed: expected int"),
        (("seed",), True, "result.seed: expected int"),
        (("criteria",), [], "result.criteria: expected dict"),
        (("criteria", "assisted_all_succeed"), 1, "criteria.assisted_all_succeed: expected true"),
        (("chosen_k",), 7.5, "result.chosen_k: expected an integer"),
        (("trials", 1, "success"), None, "result.trials[1].success: missing"),
        (("trials", 0, "name"), 3, "result.trials[0].name: expected str"),
    ],
)
def test_a_result_that_does_not_fit_is_refused_naming_the_key(path, value, message):
    data = copy.deepcopy(RESULT)
    parent = data
    for key in path[:-1]:
        parent = parent[key]
    if value is None:
        del parent[path[-1]]
    else:
        parent[path[-1]] = value
    with pytest.raises(ResultError, match=message.replace("[", r"\[").replace("]", r"\]")):
        RunResult.from_json(data)


def test_a_folder_of_runs_lists_a_run_that_does_not_fit_and_shows_the_others(tmp_path):
    import json

    from lfd_drake.reporting.report import write_report

    (tmp_path / "good").mkdir()
    (tmp_path / "good" / "result.json").write_text(json.dumps(RESULT))
    broken = {k: v for k, v in RESULT.items() if k != "passed"}
    (tmp_path / "broken").mkdir()
    (tmp_path / "broken" / "result.json").write_text(json.dumps(broken))
    page = write_report(tmp_path).read_text()
    assert 'href="good/index.html"' in page and "result.passed: missing" in page
    assert (tmp_path / "good" / "index.html").is_file()
    assert not (tmp_path / "broken" / "index.html").exists()
