"""The chapter 3 experiment end to end, through the command line (slow: ~1.5 min)."""

import json
from pathlib import Path

import numpy as np
import pytest
from fixtures.golden import assert_same_as_recorded

from lfd_drake.cli import main
from lfd_drake.experiments import load_experiment
from lfd_drake.experiments.ch3_pick_and_place import run as ch3
from lfd_drake.experiments.common import therapist_reference
from lfd_drake.experiments.reference_path import SmoothPath

CH3 = Path(__file__).resolve().parents[3] / "diagrams" / "ch3_pick_and_place.yaml"

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("ch3")
    code = main(["run", str(CH3), "--out", str(out)])
    return code, out, json.loads((out / "result.json").read_text())


def test_result_json_is_the_recorded_one_key_by_key(cli_run):
    assert_same_as_recorded(cli_run[2], "ch3_pick_and_place")


def assisted(result):
    return {t["parameter_set"]: t for t in result["trials"] if t["kind"] == "assisted"}


def test_run_writes_results_table_and_figures(cli_run):
    code, out, result = cli_run
    assert code == 0 and result["passed"] is True
    assert set(assisted(result)) == {f"{o} S={s}" for o in ("T<N", "N<T") for s in (1, 2, 4)}
    for trial in result["trials"]:
        assert {
            "name",
            "success",
            "wall_contacts",
            "max_normal_deviation_m",
            "max_tangential_deviation_m",
            "peak_patient_force_N",
            "parameter_set",
            "reached_b",
            "time_to_b_s",
        } <= set(trial)
    table = (out / "table_3_1.md").read_text()
    assert table.count("\n") == 2 + 6 and "T<N S=1 | no" in table
    for name in result["figures"]:
        assert (out / name).read_bytes().startswith(b"\x89PNG")
    assert "fig3_3_bic_gmr.png" in result["figures"]


def test_bic_has_its_minimum_inside_the_range_near_the_thesis_k(cli_run):
    result = cli_run[2]
    bic = {int(k): v for k, v in result["bic"].items()}
    assert result["chosen_k"] == min(bic, key=bic.get)
    assert 3 <= result["chosen_k"] <= 8  # the thesis: K = 5
    assert min(bic) < result["chosen_k"] < max(bic) <= 12


def test_the_child_alone_never_reaches_b_and_demonstrations_do(cli_run):
    trials = cli_run[2]["trials"]
    (alone,) = [t for t in trials if t["kind"] == "child_alone"]
    assert not alone["reached_b"] and not alone["success"]
    demos = [t for t in trials if t["kind"] == "demonstration"]
    assert len(demos) == 5 and all(t["success"] for t in demos)


def test_table_3_1_findings(cli_run):
    sets = assisted(cli_run[2])
    # T<N: S = 1 gives too little tangential assistance to reach B; S = 2 reaches it.
    assert not sets["T<N S=1"]["reached_b"]
    assert sets["T<N S=2"]["success"] and sets["T<N S=4"]["success"]
    # A larger scale gives less deviation in the stiffer direction.
    for ordering, stiffer in (("T<N", "normal"), ("N<T", "tangential")):
        values = [sets[f"{ordering} S={s}"][f"max_{stiffer}_deviation_m"] for s in (1, 2, 4)]
        assert values[0] > values[1] > values[2]
    # The softer normal (N<T) allows more normal and less tangential deviation than T<N.
    for s in (1, 2, 4):
        soft_normal, stiff_normal = sets[f"N<T S={s}"], sets[f"T<N S={s}"]
        assert soft_normal["max_normal_deviation_m"] > stiff_normal["max_normal_deviation_m"]
        assert (
            soft_normal["max_tangential_deviation_m"] < stiff_normal["max_tangential_deviation_m"]
        )


def test_no_trial_chatters(cli_run):
    result = cli_run[2]
    assert result["criteria"]["no_chatter"] is True
    for trial in result["trials"]:
        assert trial["commanded_force_sign_flip_fraction"] < 0.05
        assert trial["human_force_sign_flip_fraction"] < 0.05
    demos = [t for t in result["trials"] if t["kind"] == "demonstration"]
    assert max(t["human_force_sign_flip_fraction"] for t in demos) < 0.01  # it was ≈ 1


def test_dfr_transparency_numbers(cli_run):
    transparency = cli_run[2]["transparency"]
    assert transparency["steady_position_error_m"] < 1e-6
    assert transparency["max_reflected_minus_slave_force_N"] < 1e-9
    assert transparency["steady_reflected_force_N"] == pytest.approx(5.0, abs=1e-3)


def test_a_trial_is_identical_for_a_seed(cli_run):
    config, _ = load_experiment(CH3)
    path = SmoothPath.through(config.game.path_waypoints)
    seed = np.random.SeedSequence(config.seed).spawn(1)[0]
    logs = [
        ch3.simulate_trial(
            config,
            "demonstration_1",
            "demonstration",
            reference=therapist_reference(
                config.therapist, path, [], config.simulation.time_step, np.random.default_rng(seed)
            ),
        )
        for _ in range(2)
    ]
    np.testing.assert_array_equal(logs[0].position, logs[1].position)
    (first,) = [t for t in cli_run[2]["trials"] if t["name"] == "demonstration_1"]
    assert logs[0].outcome["time_to_b_s"] == first["time_to_b_s"]


def test_bics_k_is_within_the_thesiss_neighbourhood(cli_run):
    result = cli_run[2]
    assert result["criteria"]["k_at_most_max_k"] and result["chosen_k"] <= 8  # thesis: 5


def test_the_reports_trials_table_and_table_3_1_give_one_number(cli_run, tmp_path):
    """Each assisted set's deviations are the same number on the report page's trials table
    and in its Table 3.1, the set that misses B included (flagged, not left undefined)."""
    import html
    import re
    import shutil

    from lfd_drake.reporting.report import write_report

    _, out, result = cli_run
    folder = tmp_path / "run"
    shutil.copytree(out, folder)
    page = write_report(folder).read_text()
    trials_table = page[page.index("<h2>Trials</h2>") :]
    trials_table = trials_table[: trials_table.index("</table>")]
    table_3_1 = (out / "table_3_1.md").read_text()
    for name, trial in assisted(result).items():
        cell = re.escape(html.escape(trial["name"]))
        row = re.search(rf"<tr><td>{cell}</td>(.*?)</tr>", trials_table)
        line = next(line for line in table_3_1.splitlines() if line.startswith(f"| {name} |"))
        for key in ("max_tangential_deviation_m", "max_normal_deviation_m"):
            number = f"{1000 * trial[key]:.1f}"
            assert f"| {number} |" in line, (name, key, line)
            assert f"<td>{number}" in row.group(1), (name, key)
        if not trial["reached_b"]:
            assert "(did not reach B)" in row.group(1)
