"""The chapter 4 experiment end to end, through the command line (slow: ~1 min)."""

import json
from pathlib import Path

import numpy as np
import pytest
from fixtures.golden import assert_same_as_recorded

from lfd_drake.cli import main
from lfd_drake.experiments import load_experiment
from lfd_drake.experiments.ch4_tnvic_gaps import run as ch4
from lfd_drake.experiments.common import therapist_reference
from lfd_drake.experiments.reference_path import SmoothPath

CH4 = Path(__file__).resolve().parents[3] / "diagrams" / "ch4_tnvic_gaps.yaml"
TRIAL_KEYS = {
    "name",
    "success",
    "wall_contacts",
    "max_normal_deviation_m",
    "max_tangential_deviation_m",
    "peak_patient_force_N",
}

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("ch4")
    code = main(["run", str(CH4), "--out", str(out)])
    return code, out, json.loads((out / "result.json").read_text())


def test_result_json_is_the_recorded_one_key_by_key(cli_run):
    assert_same_as_recorded(cli_run[2], "ch4_tnvic_gaps")


def trials_of(result, kind):
    return [t for t in result["trials"] if t["kind"] == kind]


def test_run_writes_the_result_file_and_figures(cli_run):
    code, out, result = cli_run
    assert code == 0 and result["passed"] is True
    assert len(result["trials"]) == 3 + 5 + 3 + 4
    assert {"fig4_5_bic_gmr.png", "fig4_7_demonstrations.png"} <= set(result["figures"])
    for trial in result["trials"]:
        assert TRIAL_KEYS <= set(trial)
        assert trial["commanded_force_sign_flip_fraction"] < 0.05  # no chatter
        assert trial["human_force_sign_flip_fraction"] < 0.05
    assert result["criteria"]["no_chatter"] is True
    assert result["criteria"]["k_at_most_max_k"] and result["chosen_k"] <= 8
    for name in result["figures"]:
        data = (out / name).read_bytes()
        assert data.startswith(b"\x89PNG") and len(data) > 20_000
    assert not list(out.glob(".*.tmp"))  # nothing half-written left behind


def test_bic_chooses_k(cli_run):
    result = cli_run[2]
    bic = {int(k): v for k, v in result["bic"].items()}
    assert set(bic) <= set(range(1, 13)) and min(bic) == 1  # the search stops past the minimum
    assert result["chosen_k"] == min(bic, key=bic.get)
    # The effective-sample rule finds its minimum inside the range, near the thesis's K = 7.
    assert 3 <= result["chosen_k"] <= 8
    assert min(int(k) for k in bic) < result["chosen_k"] < max(int(k) for k in bic)


def test_the_patient_alone_fails_and_the_demonstrations_succeed(cli_run):
    result = cli_run[2]
    alone = trials_of(result, "patient_alone")
    assert len(alone) == 3  # as the thesis runs it
    for trial in alone:
        assert not trial["success"]
        assert trial["wall_contacts"] > 0 or not trial["reached_goal"]
    assert all(t["success"] for t in trials_of(result, "demonstration"))


def test_tnvic_assisted_trials_succeed_without_touching_a_wall(cli_run):
    assisted = trials_of(cli_run[2], "assisted")
    assert len(assisted) == 3
    for trial in assisted:
        assert trial["success"] and trial["wall_contacts"] == 0 and trial["faults"] == 0
        assert trial["final_distance_to_goal_m"] < 0.01
        # The patient pushes towards B' with up to F_P,max = 10 N throughout.
        assert 5.0 < trial["peak_patient_force_N"] <= 10.0


def test_worst_case_forces_along_the_diagonals(cli_run):
    result = cli_run[2]
    worst = trials_of(result, "worst_case")
    assert len(worst) == 4
    assert all(t["peak_patient_force_N"] == pytest.approx(10.0) for t in worst)
    assert sum(t["wall_contacts"] for t in worst) <= 1
    assert all(t["reached_goal"] for t in worst)


def test_results_are_identical_for_a_seed(cli_run):
    result = cli_run[2]
    config, _ = load_experiment(CH4)
    again = ch4.run(config).summary
    assert json.loads(json.dumps(again["trials"])) == result["trials"]
    assert again["chosen_k"] == result["chosen_k"]


def test_the_seed_changes_the_demonstrations():
    config, _ = load_experiment(CH4)
    path = SmoothPath.through(config.game.path_waypoints)
    a, b, c = (
        therapist_reference(
            config.therapist,
            path,
            [gap.centre for gap in config.game.gaps.values()],
            config.simulation.time_step,
            np.random.default_rng(seed),
        )
        for seed in (1, 1, 2)
    )
    np.testing.assert_array_equal(a.positions, b.positions)
    assert a.positions.shape != c.positions.shape or not np.allclose(a.positions, c.positions)
