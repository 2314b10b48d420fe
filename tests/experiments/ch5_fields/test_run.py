"""The chapter 5 experiments end to end, through the command line (slow: ~2 min)."""

import json
from pathlib import Path

import pytest
from fixtures.golden import assert_same_as_recorded

from lfd_drake.cli import main

DIAGRAMS = Path(__file__).resolve().parents[3] / "diagrams"
KEYS = {
    "name",
    "success",
    "wall_contacts",
    "max_normal_deviation_m",
    "max_tangential_deviation_m",
    "peak_patient_force_N",
    "max_wire_distance_m",
    "tank_min_J",
    "tank_max_J",
    "passivity_margin_J",
}
TOL = 1e-4  # J, as in tests/systems/safety/test_passivity_monitor.py

pytestmark = pytest.mark.slow


def run(name, tmp_path_factory):
    out = tmp_path_factory.mktemp(name)
    code = main(["run", str(DIAGRAMS / f"{name}.yaml"), "--out", str(out)])
    result = json.loads((out / "result.json").read_text())
    for trial in result["trials"]:
        assert KEYS <= set(trial)
        assert trial["passivity_margin_J"] >= -TOL
        assert -1e-9 <= trial["tank_min_J"] <= trial["tank_max_J"] <= 20.0 + 1e-9
        assert trial["commanded_force_sign_flip_fraction"] < 0.05  # no chatter
        assert trial["human_force_sign_flip_fraction"] < 0.05
    for figure in result["figures"]:
        assert (out / figure).read_bytes().startswith(b"\x89PNG")
    assert_same_as_recorded(result, name)  # key by key, as recorded before the layout change
    return code, result


def test_experiment_1_every_release_point_converges_to_b(tmp_path_factory):
    code, result = run("ch5_exp1_reaching", tmp_path_factory)
    assert code == 0 and result["passed"]
    assert len(result["trials"]) == 5
    assert all(t["final_distance_to_goal_m"] < 0.01 for t in result["trials"])
    assert result["field"]["equilibrium_shift_m"] < 1e-3
    # Against environment damping the demonstration did not have, F_vel assists along the
    # middle and last thirds and the speed there is within 20 % of the demonstrated one.
    for trial in result["trials"]:
        assert 0.8 <= trial["speed_ratio_third_3"] <= 1.2
        assert trial["velocity_force_along_third_2_N"] > 0.05
        assert trial["velocity_force_along_third_3_N"] > 0.05
    assert result["criteria"]["velocity_approaches_demonstration"]
    (off,) = result["without_friction"]["trials"]
    on = result["trials"][0]
    assert off["name"] == on["name"] == "release_A" and off["reached_goal"]
    assert off["speed_ratio_third_3"] != on["speed_ratio_third_3"]  # friction is on the robot
    assert "friction_on_off.png" in result["figures"]
    assert {"fig5_8_fields.png", "fig5_9_velocity_and_forces.png"} <= set(result["figures"])


def test_experiment_2_velocity_error_falls_as_c_t_rises(tmp_path_factory):
    code, result = run("ch5_exp2_wire_loop", tmp_path_factory)
    assert code == 0 and result["passed"]
    errors = [t["velocity_tracking_error_mps"] for t in result["trials"]]  # c_T = 0, 10, 20, 40
    assert errors == sorted(errors, reverse=True) and errors[0] > 2 * errors[-1]
    assert all(
        t["wall_contacts"] == 0 and t["max_wire_distance_m"] < 0.015 for t in result["trials"]
    )
    # Not the thesis's slower-then-faster: the robot leaves A faster than demonstrated, F_vel
    # resisting, then runs close to the demonstration (docs/experiments.md, chapter 5: within 3 %).
    assert not result["observations"]["slower_then_faster"]
    # Why (docs §6.1, the pull at the path's start): at A the field pulls with over three times
    # the largest force demonstrated over the first σ of the path (1.68 against 0.53 N).
    field = result["field"]
    assert field["force_at_start_N"] > 3 * field["demonstrated_force_near_start_N"] > 0.3
    for trial in result["trials"][1:]:  # c_T > 0
        assert trial["speed_ratio_third_1"] > 1.1 and trial["velocity_force_along_third_1_N"] < 0
        assert abs(trial["speed_ratio_third_2"] - 1.0) < 0.05
    assert "friction_on_off.png" in result["figures"]
    # Thesis numbers only on the experiment's own figures (figs. 5.8, 5.9 are exp. 1's).
    assert {"fig5_11_wire_fields.png", "fields.png", "velocity_and_forces.png"} <= set(
        result["figures"]
    )
    assert not any(name.startswith(("fig5_8", "fig5_9", "fig5_18")) for name in result["figures"])


def test_experiment_3_stiffer_field_keeps_the_tremor_off_the_wire(tmp_path_factory):
    code, result = run("ch5_exp3_tens", tmp_path_factory)
    assert code == 0 and result["passed"]
    soft, stiff = result["trials"]
    assert soft["wall_contacts"] > 0 and soft["max_wire_distance_m"] >= 0.015
    assert stiff["wall_contacts"] == 0 and stiff["max_wire_distance_m"] < 0.015
    assert result["criteria"]["tank_fills_in_section_1"]
    assert result["criteria"]["tank_drains_in_section_2"]
    assert "fig5_18_tank_and_passivity.png" in result["figures"]


def test_tank_rise_and_drop_when_a_trial_never_leaves_or_never_enters_section_1():
    import numpy as np

    from lfd_drake.experiments.ch5_fields.run import tank_rise_and_drop

    rising = np.array([20.0, 20.5, 21.0, 20.0])
    assert tank_rise_and_drop(rising, [True, True, False, False]) == (0.5, 0.5)
    assert tank_rise_and_drop(rising, [True, True, True, True]) == (1.0, 0.0)
    assert tank_rise_and_drop(rising, [False] * 4) == (0.0, 0.0)
    assert tank_rise_and_drop([20.0, 20.0, 19.0], [True, False, False]) == (0.0, 1.0)


def test_the_learned_field_gives_the_demonstrated_tangential_force():
    """docs/experiments.md, chapter 5: on exp. 1's demonstration (with the robot's friction)
    the learned field's tangential force at the samples is within 8.5 % (mean) of the
    demonstrated one where that exceeds 0.5 N, 15 % over the whole path (but its first
    sample, at rest); the residual force at B is < 0.1 N."""
    import numpy as np

    from lfd_drake.experiments import load_experiment
    from lfd_drake.experiments.ch5_fields import run as ch5
    from lfd_drake.learning.frames import tangent_normal_bases

    config, _ = load_experiment(DIAGRAMS / "ch5_exp1_reaching.yaml")
    fields = ch5.learn_fields(ch5.demonstrate(config, np.random.default_rng(0)), config)
    samples = fields.resampled
    tangents = tangent_normal_bases(np.gradient(samples.positions, axis=0))[:, :, 0]
    shown = np.einsum("mi,mi->m", tangents, samples.forces)
    learned = np.einsum(
        "mi,mi->m", tangents, np.array([fields.potential.force(x) for x in samples.positions])
    )
    assisted = shown > 0.1  # all but the first sample, taken at rest
    assert assisted.sum() == len(shown) - 1
    error = np.abs(learned - shown)[assisted] / shown[assisted]
    assert error[shown[assisted] > 0.5].mean() < 0.09 and error.mean() < 0.16
    assert fields.potential.residual_force < 0.1
