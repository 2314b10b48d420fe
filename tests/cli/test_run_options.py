"""`lfd-drake run` options a safety reviewer needs: --trials, --patient-forces, --logs and a
`faults:` section in the experiment file; result.json stays strict JSON."""

import json

import numpy as np
import pytest
import yaml

from lfd_drake.cli import main
from lfd_drake.experiments import DIAGRAMS
from lfd_drake.io.force_profile import load_force_profile


def short_reaching(tmp_path, **extra):
    data = yaml.safe_load((DIAGRAMS / "ch5_exp1_reaching.yaml").read_text())
    data["simulation"]["trial_duration"] = 1.0
    data.update(extra)
    path = tmp_path / "short.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def strict(path):
    def refuse(name):
        raise AssertionError(f"{path} holds {name}")

    return json.loads(path.read_text(), parse_constant=refuse)


@pytest.mark.slow
def test_trials_patient_forces_and_logs(tmp_path):
    profile = tmp_path / "forces.csv"
    profile.write_text("t,f1,f2\n0.0,1.5,-0.5\n0.5,-2.0,1.0\n1.0,-2.0,1.0\n")
    out = tmp_path / "out"
    code = main(
        [
            "run",
            str(short_reaching(tmp_path)),
            "--out",
            str(out),
            "--trials",
            "release_up,release_A",
            "--patient-forces",
            str(profile),
            "--logs",
        ]
    )
    summary = strict(out / "result.json")
    assert code in (0, 1)
    assert [t["name"] for t in summary["trials"]] == ["release_A", "release_up"]  # file order
    logs = np.load(out / "logs" / "release_A.npz")
    for key in ("t", "x", "v", "patient_force", "environment_force", "assistance_force"):
        assert len(logs[key]) == len(logs["t"])
    for key in ("tank", "potential", "kinetic_energy"):
        assert logs[key].shape == logs["t"].shape
    t, force = logs["t"], logs["patient_force"]
    np.testing.assert_allclose(force[t < 0.5 - 1e-9], [[1.5, -0.5]] * int(np.sum(t < 0.5 - 1e-9)))
    later = t > 0.5 + 1e-9
    np.testing.assert_allclose(force[later], [[-2.0, 1.0]] * int(np.sum(later)))
    assert not (out / "logs" / "release_down.npz").exists()


@pytest.mark.slow
def test_a_faults_section_is_injected_counted_and_named(tmp_path, capsys):
    fault = {"signal": "end_effector_velocity", "start": 0.3, "duration": 0.005, "value": "NAN"}
    config = short_reaching(tmp_path, faults=[fault])
    config.write_text(config.read_text().replace("value: NAN", "value: .nan"))
    out = tmp_path / "out"
    assert main(["run", str(config), "--out", str(out), "--trials", "release_A"]) == 1
    assert "trial 1 of 1: release_A" in capsys.readouterr().err  # of the trials run
    summary = strict(out / "result.json")
    (trial,) = summary["trials"]
    assert trial["faults"] > 0 and summary["faults"] == trial["faults"]
    assert summary["criteria"]["no_faults"] is False
    signals = {event["signal"] for event in trial["fault_events"]}
    assert "end_effector_velocity" in signals and "end_effector_position" not in signals
    first = min(e["start_s"] for e in trial["fault_events"])
    assert first == pytest.approx(0.3, abs=2e-3)


def test_unknown_trials_and_bad_profiles_are_one_line_errors(tmp_path, capsys):
    config = short_reaching(tmp_path)
    assert main(["run", str(config), "--out", str(tmp_path / "o"), "--trials", "nope"]) == 2
    assert "no trial named 'nope'" in capsys.readouterr().err
    bad = tmp_path / "bad.csv"
    for text, message in (
        ("time,f1\n0,1\n1,2\n", "a force profile has the columns t, f1, f2"),
        ("t,x1,f2\n0,1,2\n1,1,2\n", "a force profile has the columns t, f1, f2"),
        ("t,f1,f2\n", "no data rows"),
        ("t,f1,f2\n0,1,2\n", "1 sample; a profile needs at least two"),
        ("t,f1,f2\n0,1,2\n0,1,2\n", "must increase strictly"),
        ("t,f1,f2\n0,nan,2\n1,1,2\n", "column 'f1' is not finite"),
        ("t,f1,f2\n0,1\n1,1,2\n", "line 2 has 2 fields"),
        ("t,f1,f2\n0,a,2\n1,1,2\n", "'a' is not a number"),
        ("t,f1,f2\n0,1e6,2\n1,1,2\n", "too strong for a rehabilitation task"),
        ("t,f1,f2\n0,1e300,2\n1,1,2\n", "too strong"),
        ("t,f1,f2\n0,1,2\n20000,1,2\n", "if it is in ms, declare it"),
        ("t,f1,f2\n5,1,2\n6,1,2\n", "starts at t = 5 s"),
        ("t,f1 [kN],f2\n0,2,2\n1,1,2\n", "too strong"),  # 2 kN: 2000 N, over 1000 N
    ):
        bad.write_text(text)
        with pytest.raises(ValueError, match=message):
            load_force_profile(bad, 2)
    bad.write_text("t,f1,f2\n0,1,2\n0.5,1,2\n")
    with pytest.raises(ValueError, match="ends at t = 0.5 s and the trial lasts 1 s"):
        load_force_profile(bad, 2, duration=1.0)


def test_a_profile_is_read_as_learn_reads_a_log(tmp_path):
    """Spreadsheet exports, aliases, units in the header, a units row or --units: the same
    profile in SI every time."""
    want_t, want_f = np.array([0.0, 0.5, 1.0]), np.array([[1.5, -0.5], [-2.0, 1.0], [0.0, 0.0]])
    forms = {
        "plain.csv": ("t,f1,f2\n0,1.5,-0.5\n0.5,-2,1\n1,0,0\n", None),
        "excel.csv": ("\ufefftime;fx;fy\r\n0;1,5;-0,5\r\n0,5;-2;1\r\n1;0;0\r\n", None),
        "header_units.csv": ("t [ms],fx [mN],fy [N]\n0,1500,-0.5\n500,-2000,1\n1000,0,0\n", None),
        "units_row.csv": ("# exported\nt,f1,f2\nms,N,N\n0,1.5,-0.5\n500,-2,1\n1000,0,0\n", None),
        "option.csv": ("f2,t,f1\n-0.5,0,1.5\n1,500,-2\n0,1000,0\n", {"t": "ms"}),
    }
    for name, (text, units) in forms.items():
        path = tmp_path / name
        path.write_text(text, encoding="utf-8")
        times, forces = load_force_profile(path, 2, units, duration=1.0)
        np.testing.assert_allclose(times, want_t, err_msg=name)
        np.testing.assert_allclose(forces, want_f, err_msg=name)


def test_a_bad_profile_stops_the_run_before_it_starts(tmp_path, capsys):
    config = short_reaching(tmp_path)
    profile = tmp_path / "forces.csv"
    profile.write_text("t,f1,f2\n0,1,2\n0.5,1,2\n")  # the trial lasts 1 s
    out = tmp_path / "o"
    args = ["run", str(config), "--out", str(out), "--patient-forces", str(profile)]
    assert main(args) == 2
    assert "ends at t = 0.5 s and the trial lasts 1 s" in capsys.readouterr().err
    assert main([*args[:4], "--units", "t=ms"]) == 2
    assert "--units applies to --patient-forces" in capsys.readouterr().err
    assert not out.exists()
    assert main(["run", str(config), "--out", str(tmp_path / "o"), "--patient-forces", "x"]) == 2
    assert "no such file" in capsys.readouterr().err


def test_patient_forces_only_where_a_patient_force_can_be_replaced(tmp_path, capsys):
    profile = tmp_path / "forces.csv"
    profile.write_text("t,f1,f2\n0.0,1.0,0.0\n")
    code = main(
        [
            "run",
            str(DIAGRAMS / "ch3_pick_and_place.yaml"),
            "--out",
            str(tmp_path / "o"),
            "--patient-forces",
            str(profile),
        ]
    )
    assert code == 2
    assert "chapter 4 and 5" in capsys.readouterr().err


def test_a_recorded_profile_replaces_the_tnvic_patient():
    from dataclasses import replace

    from lfd_drake.experiments import load_experiment
    from lfd_drake.experiments.ch4_tnvic_gaps import run as ch4
    from lfd_drake.experiments.reference_path import SmoothPath, walk
    from lfd_drake.learning.learned_models import learn_gmr_model

    config, _ = load_experiment(DIAGRAMS / "ch4_tnvic_gaps.yaml")
    config = replace(config, simulation=replace(config.simulation, trial_duration=0.5))
    path = SmoothPath.through(config.game.path_waypoints)
    times, s = walk(path.length, lambda _: 0.06, 0.01)
    zero = np.zeros_like(s)
    model = learn_gmr_model(
        [(times, path.at(s, zero)), (times, path.at(s, zero + 0.002))], range(1, 3)
    )
    profile = (np.array([0.0, 0.2]), np.array([[3.0, -1.0], [0.0, 2.0]]))
    log = ch4.simulate_trial(
        config,
        "assisted_1",
        "assisted",
        np.random.default_rng(0),
        gmr_source=(model.gmr, model.time_range),
        patient_forces=profile,
    )
    early, late = log.times < 0.2 - 1e-9, log.times > 0.2 + 1e-9
    np.testing.assert_allclose(log.patient_force[early], [[3.0, -1.0]] * int(early.sum()))
    np.testing.assert_allclose(log.patient_force[late], [[0.0, 2.0]] * int(late.sum()))
