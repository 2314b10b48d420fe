import pytest

from lfd_drake.cli import main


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
