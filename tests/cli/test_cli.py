from pathlib import Path

import pytest

from lfd_drake.cli import main
from lfd_drake.experiments import DIAGRAMS, ConfigError, load_experiment, load_yaml
from lfd_drake.station.resources import shipped_experiments


def test_missing_config_is_one_clear_line_and_exit_code_2(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["run", str(tmp_path / "absent.yaml"), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "absent.yaml: no such file" in err[0]
    assert not out.exists()


def test_bad_config_names_the_key(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("experiment: ch4_tnvic_gaps\ngame: {}\npatient: {wrong_goal: [0, 0]}\n")
    assert main(["run", str(bad), "--out", str(tmp_path / "out")]) == 2
    assert "game.start: missing" in capsys.readouterr().err


def test_help_describes_the_outputs(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["run", "--help"])
    assert exit_info.value.code == 0
    text = capsys.readouterr().out
    assert "result.json" in text and "--meshcat" in text and "--seed" in text


def test_workflow_usage_errors_are_one_line_with_exit_code_2(tmp_path, capsys):
    logs = tmp_path / "logs.csv"
    logs.write_text("t,x1,x2\n0,0,0\n1,1,0\n2,2,0\n")
    cases = [
        (["learn", "gmr", str(logs), "-o", str(tmp_path / "absent" / "m.npz")], "does not exist"),
        (["learn", "gmr", str(logs), "-o", str(tmp_path / "m.txt")], "must end in .npz"),
        (
            [
                "run",
                str(DIAGRAMS / "ch4_tnvic_gaps.yaml"),
                "--out",
                str(tmp_path / "r"),
                "--model",
                str(tmp_path / "absent.npz"),
            ],
            "no such model file",
        ),
        (
            [
                "run",
                str(DIAGRAMS / "ch4_tnvic_gaps.yaml"),
                "--out",
                str(tmp_path / "r"),
                "--realtime-rate",
                "1",
            ],
            "--realtime-rate needs --meshcat",
        ),
        (["report", str(tmp_path / "nowhere")], "no such folder"),
    ]
    for argv, message in cases:
        assert main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and message in err[0] and "Traceback" not in err[0]
    assert not (tmp_path / "r").exists()


def test_every_command_has_help(capsys):
    for argv in (
        ["run"],
        ["inspect"],
        ["learn"],
        ["learn", "gmr"],
        ["learn", "potential"],
        ["report"],
        ["sweep"],
        ["bench"],
    ):
        with pytest.raises(SystemExit) as done:
            main([*argv, "--help"])
        assert done.value.code == 0
        assert len(capsys.readouterr().out) > 400


def test_a_shipped_experiment_is_found_by_name_from_any_folder(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    for name in ("ch4_tnvic_gaps", "ch5_exp1_reaching.yaml"):
        assert load_yaml(name)["experiment"] == name.removesuffix(".yaml")
    config, _ = load_experiment("ch3_pick_and_place")
    assert config.experiment == "ch3_pick_and_place"
    assert main(["list"]) == 0
    listed = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in listed] == shipped_experiments()
    assert all(Path(line.split()[1]).is_file() for line in listed)


def test_a_file_in_the_folder_wins_over_a_shipped_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("ch4_tnvic_gaps.yaml").write_text("experiment: ch4_tnvic_gaps\ngame: {}\n")
    with pytest.raises(ConfigError, match="game.start: missing"):
        load_experiment("ch4_tnvic_gaps.yaml")


def test_neither_a_file_nor_a_shipped_name_is_one_clear_line(tmp_path, capsys):
    assert main(["run", "ch4_tnvic", "--out", str(tmp_path / "out")]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert "ch4_tnvic: no such file, and not the name of a shipped experiment" in line
    assert "ch4_tnvic_gaps" in line and "lfd-drake list" in line
