"""A researcher's own task, units and results folder: a model carries its task and a run is
judged against it; logs in other units are converted; results are written whole."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from lfd_drake.cli import main
from lfd_drake.experiments import DIAGRAMS, ModelTaskWarning, load_experiment
from lfd_drake.experiments.model_task import fit_to_model
from lfd_drake.io import read_demonstrations
from lfd_drake.io.output_folder import output_folder
from lfd_drake.learning.learned_models import learn_gmr_model

START, GOAL = np.array([-0.10, 0.06]), np.array([0.12, -0.02])


def own_reach(scale: float = 1.0, header: str = "t,x1,x2,f1,f2") -> str:
    """A 5 s reach from START to GOAL bending 3 cm to the left, with an assistive force."""
    t = np.arange(0.0, 5.0 + 1e-9, 0.01)
    s = 10 * (t / 5) ** 3 - 15 * (t / 5) ** 4 + 6 * (t / 5) ** 5
    d = GOAL - START
    normal = np.array([-d[1], d[0]]) / np.linalg.norm(d)
    x = START + s[:, None] * d + (0.03 * np.sin(np.pi * s))[:, None] * normal
    v = np.gradient(x, t, axis=0)
    tangent = v / np.maximum(np.linalg.norm(v, axis=1, keepdims=True), 1e-9)
    f = (4 * np.sin(np.pi * s))[:, None] * tangent + 8.0 * (GOAL - x)
    rows = [header] + [
        ",".join(f"{value:.6g}" for value in row)
        for row in zip(t, *(scale * x).T, *f.T, strict=True)
    ]
    return "\n".join(rows) + "\n"


def test_own_reach_passes_against_its_own_goal(tmp_path, capsys):
    log = tmp_path / "reach.csv"
    log.write_text(own_reach())
    model = tmp_path / "own.npz"
    assert main(["learn", "potential", str(log), "-o", str(model)]) == 0
    out = tmp_path / "run"
    config = DIAGRAMS / "ch5_exp1_reaching.yaml"
    code = main(["run", str(config), "--model", str(model), "--out", str(out)])
    err = capsys.readouterr().err
    assert "lfd-drake: warning:" in err and "is not the file's" in err
    result = json.loads((out / "result.json").read_text())
    # Every criterion holds but the speed's: the reach's recorded push (4 N at its peak) is
    # several times what this patient and robot need, so the robot outruns the reach over
    # every third (F_vel resisting), and the run says so.
    failed = [name for name, held in result["criteria"].items() if not held]
    assert code == 1 and failed == ["velocity_approaches_demonstration"]
    for trial in result["trials"]:
        assert trial["speed_ratio_third_3"] > 1.2 and trial["velocity_force_along_third_2_N"] < 0
    np.testing.assert_allclose(result["config"]["path_waypoints"][-1], GOAL, atol=1e-3)
    file_goal = np.array([0.10, 0.04])
    for trial in result["trials"]:
        assert trial["reached_goal"] and trial["final_distance_to_goal_m"] <= 0.01
    # judged against the file's B instead, every trial would have failed by > 5 cm
    assert np.linalg.norm(GOAL - file_goal) - 0.01 > 0.05
    # the first release point is the model's start; the others keep their offsets from it
    starts = [np.array(t["start"]) for t in result["config"]["trials"]]
    np.testing.assert_allclose(starts[0], START, atol=1e-6)
    file_trials = load_experiment(config)[0].trials
    for trial, start in zip(file_trials, starts, strict=True):
        offset = np.asarray(trial.start) - np.asarray(file_trials[0].start)
        assert np.linalg.norm(start - START) == pytest.approx(np.linalg.norm(offset), abs=1e-5)


def _task(start, goal, path):
    path = np.asarray(path, dtype=float)
    return SimpleNamespace(
        task=SimpleNamespace(start=np.asarray(start), goal=np.asarray(goal), path=path)
    )


def test_a_model_on_the_files_task_leaves_the_file_as_it_is():
    config, _ = load_experiment(DIAGRAMS / "ch4_tnvic_gaps.yaml")
    path = np.asarray(config.game.path_waypoints)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert fit_to_model(config, _task(config.game.start, config.game.goal, path)) is config


@pytest.mark.parametrize("turn_deg", [0.0, 90.0])
def test_gaps_keep_their_place_along_a_moved_path(turn_deg):
    config, _ = load_experiment(DIAGRAMS / "ch4_tnvic_gaps.yaml")
    c, s = np.cos(np.deg2rad(turn_deg)), np.sin(np.deg2rad(turn_deg))
    rotation, shift = np.array([[c, -s], [s, c]]), np.array([0.03, -0.02])

    def move(p):
        return rotation @ np.asarray(p, dtype=float) + shift

    path = np.array([move(p) for p in config.game.path_waypoints])
    model = _task(move(config.game.start), move(config.game.goal), path)
    with pytest.warns(ModelTaskWarning, match="the gaps"):
        fitted = fit_to_model(config, model)
    np.testing.assert_allclose(fitted.game.goal, move(config.game.goal), atol=1e-6)
    np.testing.assert_allclose(
        fitted.patient.wrong_goal, move(config.patient.wrong_goal), atol=1e-5
    )
    for name, gap in config.game.gaps.items():
        moved = fitted.game.gaps[name]
        np.testing.assert_allclose(moved.centre, move(gap.centre), atol=2e-3)
        turned = (gap.wall_angle_deg + turn_deg + 180.0) % 360.0 - 180.0
        assert moved.wall_angle_deg == pytest.approx(turned, abs=1.0)


def test_a_gmr_model_covers_every_trial_not_the_shortest():
    trials = []
    for duration in (2.0, 3.0):
        t = np.arange(0.0, duration + 1e-9, 0.01)
        s = 10 * (t / duration) ** 3 - 15 * (t / duration) ** 4 + 6 * (t / duration) ** 5
        trials.append((t, np.column_stack([0.2 * s, 0.1 * s])))
    model = learn_gmr_model(trials, range(3, 6), 0.01)
    assert model.time_range == (0.0, 3.0)
    np.testing.assert_allclose(model.task.goal, [0.2, 0.1], atol=5e-3)
    assert model.parameters["task"]["time_range"] == [0.0, 3.0]
    cut = learn_gmr_model(trials, range(3, 6), 0.01, time_span="shortest")
    assert cut.time_range == (0.0, 2.0) and cut.parameters["time_span"] == "shortest"


SI_LOG = "t,x1,x2\n0,-0.1,0.05\n0.5,0,0.06\n1,0.1,0.07\n"


@pytest.mark.parametrize(
    "name, text, units",
    [
        ("header_units.csv", "t [ms],x1 [mm],x2 [mm]\n0,-100,50\n500,0,60\n1000,100,70\n", None),
        ("parentheses.csv", "t (s),x1 (cm),x2 (cm)\n0,-10,5\n0.5,0,6\n1,10,7\n", None),
        ("units_row.csv", "t,x1,x2\nms,mm,mm\n0,-100,50\n500,0,60\n1000,100,70\n", None),
        ("bracket_row.csv", "t,x1,x2\n[s],[m],[m]\n0,-0.1,0.05\n0.5,0,0.06\n1,0.1,0.07\n", None),
        ("aliases.csv", "time,x,y\n0,-0.1,0.05\n0.5,0,0.06\n1,0.1,0.07\n", None),
        ("decimal_comma.csv", "t;x1;x2\n0;-0,1;0,05\n0,5;0;0,06\n1;0,1;0,07\n", None),
        ("trailing_empty.csv", "t,x1,x2,,\n0,-0.1,0.05,,\n0.5,0,0.06,,\n1,0.1,0.07,,\n", None),
        ("option.csv", "t,x1,x2\n0,-100,50\n500,0,60\n1000,100,70\n", {"t": "ms", "x": "mm"}),
        (
            "semicolon_export.csv",
            "Time [ms];X [mm];Y [mm];\n0;-100;50;\n500;0;60;\n1000;100;70;\n",
            None,
        ),
    ],
)
def test_logs_as_researchers_export_them_read_as_si(tmp_path, name, text, units):
    reference = tmp_path / "si.csv"
    reference.write_text(SI_LOG)
    path = tmp_path / name
    path.write_text(text)
    (expected,) = read_demonstrations([reference])
    (log,) = read_demonstrations([path], units)
    np.testing.assert_allclose(log.times, expected.times, atol=1e-12)
    np.testing.assert_allclose(log.positions, expected.positions, atol=1e-12)


def test_a_mm_log_declared_as_such_learns_the_same_model(tmp_path, capsys):
    si, mm = tmp_path / "si.csv", tmp_path / "mm.csv"
    si.write_text(own_reach())
    mm.write_text(own_reach(1000.0, "t,x1 [mm],x2 [mm],f1,f2"))
    assert main(["learn", "potential", str(si), "-o", str(tmp_path / "si.npz")]) == 0
    assert main(["learn", "potential", str(mm), "-o", str(tmp_path / "mm.npz")]) == 0
    with np.load(tmp_path / "si.npz") as a, np.load(tmp_path / "mm.npz") as b:
        np.testing.assert_allclose(a["potential_samples"], b["potential_samples"], atol=1e-9)
    undeclared = tmp_path / "undeclared.csv"
    undeclared.write_text(own_reach(1000.0))
    capsys.readouterr()
    assert main(["learn", "potential", str(undeclared), "-o", str(tmp_path / "x.npz")]) == 2
    assert "x1 [mm]" in capsys.readouterr().err


def test_a_failed_run_leaves_the_previous_results_and_a_good_one_replaces_them(tmp_path):
    out = tmp_path / "out"
    with output_folder(out) as folder:
        (folder / "result.json").write_text("previous")
    with pytest.raises(RuntimeError), output_folder(out) as folder:
        (folder / "result.json").write_text("half")
        raise RuntimeError("crash")
    assert (out / "result.json").read_text() == "previous"
    assert sorted(p.name for p in tmp_path.iterdir()) == [".out.lock", "out"]
    with output_folder(out) as folder:
        (folder / "result.json").write_text("new")
        assert (out / "result.json").read_text() == "previous"  # not before the end
    assert (out / "result.json").read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == [".out.lock", "out"]


def test_a_killed_run_leaves_the_previous_results_intact(tmp_path):
    out = tmp_path / "out"
    with output_folder(out, "run", "ch5_exp1_reaching") as folder:
        (folder / "result.json").write_text("previous")
    command = [
        sys.executable,
        "-m",
        "lfd_drake.cli",
        "run",
        str(DIAGRAMS / "ch5_exp1_reaching.yaml"),
        "--out",
        str(out),
    ]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 120.0
        while not list(tmp_path.glob(".out.*.partial")) and time.monotonic() < deadline:
            assert process.poll() is None, process.stderr.read().decode()
            time.sleep(0.1)
        time.sleep(2.0)  # well into the simulation
        os.kill(process.pid, signal.SIGKILL)
        process.wait(timeout=30)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == -signal.SIGKILL
    assert sorted(p.name for p in out.iterdir()) == [".lfd-drake.json", "result.json"]
    assert (out / "result.json").read_text() == "previous"
    # the next run tidies what the killed one left, and the lock was released by the kill
    with output_folder(out, "run", "ch5_exp1_reaching") as folder:
        assert not [p for p in tmp_path.glob(".out.*.partial") if p != folder]
        (folder / "result.json").write_text("new")
    assert (out / "result.json").read_text() == "new"


def test_results_moved_aside_by_a_killed_run_are_put_back(tmp_path):
    out = tmp_path / "out"
    with output_folder(out) as folder:
        (folder / "result.json").write_text("previous")
    aside = tmp_path / ".out.abc.previous" / "previous"
    aside.parent.mkdir()
    out.rename(aside)  # where a run killed between its two renames leaves them
    with pytest.raises(RuntimeError), output_folder(out):
        raise RuntimeError("crash")
    assert (out / "result.json").read_text() == "previous"
    assert not Path(tmp_path / ".out.abc.previous").exists()
