import json

from lfd_drake.experiments import EXPERIMENTS, experiment_for
from lfd_drake.reporting.findings import criterion_words, findings_for
from lfd_drake.reporting.report import write_report
from lfd_drake.reporting.results import RunResult


def ch3_result():
    return {
        "experiment": "ch3_pick_and_place",
        "seed": 3,
        "chosen_k": 5,
        "passed": False,
        "criteria": {
            "child_alone_fails": True,
            "t_lt_n_scale_1_misses_b": False,
            "S=2: N<T more normal, less tangential deviation than T<N": True,
        },
        "transparency": {"steady_position_error_m": 7.7e-9, "steady_wall_force_N": 5.0},
        "trials": [
            {
                "name": "child_alone",
                "kind": "child_alone",
                "success": False,
                "reached_b": False,
                "max_normal_deviation_m": 0.231,
                "max_tangential_deviation_m": 0.16,
            },
            {
                "name": "assisted T<N S=2",
                "kind": "assisted",
                "success": True,
                "reached_b": True,
                "max_normal_deviation_m": 0.0011,
                "max_tangential_deviation_m": 0.0108,
            },
        ],
    }


def test_every_experiment_criterion_a_finding_checks_has_words():
    for name in EXPERIMENTS:
        findings, _ = experiment_for(name).findings(name)
        assert findings, name  # every shipped experiment states its findings
        for finding in findings:
            assert finding.words and finding.thesis
    own = experiment_for("ch3_pick_and_place").criteria_words
    words = criterion_words("t_lt_n_scale_1_misses_b", "ch3_pick_and_place")
    assert words == own["t_lt_n_scale_1_misses_b"] and "_" not in words


def test_findings_show_the_thesis_beside_the_run():
    rows = {row["finding"]: row for row in findings_for(RunResult.from_json(ch3_result()))}
    k = next(row for text, row in rows.items() if "Gaussian components" in text)
    assert (k["thesis"], k["this_run"]) == ("K = 5", "K = 5: holds (the thesis's value)")
    misses = next(row for text, row in rows.items() if "S = 1" in text)
    assert misses["this_run"] == "does not hold" and misses["thesis"] == "does not reach B"
    assert misses["over_seeds"].startswith("holds in 20 of 20 seeds")


def test_a_k_that_is_not_the_thesiss_does_not_hold_and_an_own_model_has_no_seed_figures():
    """K = 8 against the thesis's 5 is within criteria.max_k, which is not the thesis's value;
    a run on a model of one's own says the over-seed figures are not its own."""
    data = {**ch3_result(), "chosen_k": 8, "learned_from": ["simulated demonstrations"]}
    data["criteria"] = {**data["criteria"], "k_at_most_max_k": True}
    rows = findings_for(RunResult.from_json(data))
    (k,) = [row for row in rows if "Gaussian components" in row["finding"]]
    assert k["this_run"] == "K = 8: not the thesis's 5; within criteria.max_k"
    assert "holds" not in k["this_run"]
    assert all(not row["over_seeds"].startswith("not measured for") for row in rows)
    mine = {**data, "learned_from": ["/home/me/my_reaches.csv"]}
    rows = findings_for(RunResult.from_json(mine))
    assert {row["over_seeds"] for row in rows} == {
        "not measured for this model (the shipped experiment's are)"
    }


def test_report_shows_findings_words_table_3_1_and_transparency(tmp_path):
    (tmp_path / "result.json").write_text(json.dumps(ch3_result()))
    (tmp_path / "table_3_1.md").write_text(
        "| parameter set | reached B |\n| --- | --- |\n| T<N S=1 | no |\n| T<N S=2 | yes |\n"
    )
    page = write_report(tmp_path).read_text()
    assert "Findings: the thesis beside this project" in page
    assert "with T&lt;N, S = 1 the child does not reach box B" in page
    assert "t_lt_n_scale_1_misses_b" not in page  # criteria in words, not identifiers
    assert "231.0 (did not reach B)" in page  # the number Table 3.1 gives, flagged
    assert "10.8" in page  # a trial that reached B keeps its deviations
    assert "Table 3.1" in page and "<td>T&lt;N S=2</td>" in page
    assert "DFR transparency test" in page and "0.0000" in page
    assert "metric definitions" in page


def test_every_finding_has_its_value_over_seeds():
    for name in EXPERIMENTS:
        findings, over_seeds = experiment_for(name).findings(name)
        for finding in findings:
            over, _ = over_seeds[finding.criterion]
            assert over and "not measured" not in over


def test_every_metric_the_report_shows_and_every_fixed_criterion_has_words():
    from lfd_drake.reporting.findings import METRIC_DEFINITIONS
    from lfd_drake.reporting.report import _METRICS

    assert {key for key, *_ in _METRICS} - {"success"} <= set(METRIC_DEFINITIONS) | {
        "reached_b",
        "wall_contacts",
    }
    for key, experiment in (
        ("no_chatter", "ch4_tnvic_gaps"),
        ("field_force_within_limit", "ch5_exp1_reaching"),
        ("transparency_force", "ch3_pick_and_place"),
        ("no_faults", "ch5_exp3_tens"),
    ):
        assert criterion_words(key, experiment) != key


def test_a_finding_holds_only_when_every_criterion_it_covers_holds():
    result = ch3_result()
    result["criteria"] |= {
        "T<N: larger S, less normal deviation": True,
        "N<T: larger S, less tangential deviation": False,
        "transparency_position_error": True,
        "transparency_force": False,
    }
    rows = {row["finding"]: row for row in findings_for(RunResult.from_json(result))}
    larger = next(row for text, row in rows.items() if text.startswith("A larger S"))
    transparent = next(row for text, row in rows.items() if "transparent" in text)
    assert larger["this_run"] == transparent["this_run"] == "does not hold"
