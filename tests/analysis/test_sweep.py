"""Sweeps on Dask: rows per task, failures reported, results independent of the worker count."""

import csv
import json
from pathlib import Path

import pytest
import yaml

from lfd_drake.analysis.sweep import make_tasks, parse_grid, set_path
from lfd_drake.cli import main

EXP2 = Path(__file__).resolve().parents[2] / "diagrams" / "ch5_exp2_wire_loop.yaml"


def test_grid_and_seeds_make_tasks_with_stable_seeds():
    grid = parse_grid(["tank.capacity=10,20", "learning.sigma=0.02,0.03"])
    assert grid == {"tank.capacity": [10, 20], "learning.sigma": [0.02, 0.03]}
    tasks = make_tasks(grid, seeds=3, sweep_seed=7)
    assert len(tasks) == 12 and len({t.seed for t in tasks}) == 12
    assert [t.seed for t in make_tasks(grid, 3, 7)] == [t.seed for t in tasks]
    assert tasks[0].seed != make_tasks(grid, 3, 8)[0].seed


@pytest.mark.parametrize(
    "items, message",
    [(["tank.capacity"], "expected key=value"), (["a=1", "a=2"], "given twice")],
)
def test_bad_grid_is_rejected(items, message):
    with pytest.raises(ValueError, match=message):
        parse_grid(items)


def test_keys_must_exist_in_the_file():
    data = {"tank": {"capacity": 20}, "trials": [{"start": [0, 0]}]}
    set_path(data, "trials.0.start", [1, 1])
    assert data["trials"][0]["start"] == [1, 1]
    with pytest.raises(ValueError, match="no such key"):
        set_path(data, "tank.volume", 3)
    with pytest.raises(ValueError, match="not an index"):
        set_path(data, "trials.4.start", [1, 1])
    data["simulation"] = {"plant_config": {"time_step": 0.001}}
    with pytest.raises(ValueError, match=r"now simulation\.plant_config\.time_step"):
        set_path(data, "simulation.time_step", 0.002)


@pytest.fixture(scope="module")
def small_experiment(tmp_path_factory):
    """Experiment 2 cut to one 4 s trial, so that a task takes a few seconds."""
    data = yaml.safe_load(EXP2.read_text())
    data["trials"] = data["trials"][:1]
    data["compare_without_friction"] = []  # its trial (c_T_20) is cut
    data["simulation"]["trial_duration"] = 4.0
    data["criteria"] = {"passivity_tolerance_J": 0.001}
    path = tmp_path_factory.mktemp("sweep") / "small.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def read(path):
    with open(path) as stream:
        return list(csv.DictReader(stream))


@pytest.mark.slow
def test_results_do_not_depend_on_the_number_of_workers(small_experiment, tmp_path):
    grid = ["--grid", "trials.0.tangential_damping=0,40", "--seeds", "2", "--seed", "3"]
    for workers in (1, 2):
        code = main(
            [
                "sweep",
                str(small_experiment),
                *grid,
                "--workers",
                str(workers),
                "--out",
                str(tmp_path / f"w{workers}"),
            ]
        )
        assert code == 0
    one, two = read(tmp_path / "w1" / "sweep.csv"), read(tmp_path / "w2" / "sweep.csv")
    assert len(one) == 4 and one == two
    assert all(row["passed"] == "True" and row["error"] == "" for row in one)
    assert (tmp_path / "w2" / "sweep.png").read_bytes().startswith(b"\x89PNG")
    rates = {
        row["criterion"]: (row["held"], row["tasks"])
        for row in read(tmp_path / "w1" / "criteria.csv")
    }
    assert rates["criteria.passive"] == ("4", "4")
    assert "observations.slower_then_faster" in rates  # observations are rows too
    # The c_T = 40 tasks track the desired velocity better than the c_T = 0 ones.
    error = {
        row["trials.0.tangential_damping"]: float(row["c_T_0.velocity_tracking_error_mps"])
        for row in one
    }
    assert error["40"] < error["0"]


@pytest.mark.slow
def test_a_failed_task_is_a_row_not_the_end(small_experiment, tmp_path):
    # The second start is out of the robot's reach: that task fails, the first still runs.
    code = main(
        [
            "sweep",
            str(small_experiment),
            "--grid",
            "trials.0.start=[-0.12, -0.04],[0.0, 2.0]",
            "--workers",
            "1",
            "--out",
            str(tmp_path),
        ]
    )
    rows = read(tmp_path / "sweep.csv")
    assert code == 1 and len(rows) == 2
    assert rows[0]["error"] == "" and "outside the robot's reach" in rows[1]["error"]


def test_criterion_rates_count_failed_and_unchecked_tasks_as_not_held():
    from lfd_drake.analysis.sweep import criterion_rates

    rows = [
        {"passed": True, "criteria.a": True, "observations.o": False},
        {"passed": False, "criteria.a": False, "criteria.b": True},
        {"passed": None, "error": "boom"},
    ]
    assert criterion_rates(rows) == {
        "criteria.a": (1, 3),
        "observations.o": (0, 3),
        "criteria.b": (1, 3),
    }


def test_a_sweep_over_seeds_alone_draws_each_criterion_not_one_bar(tmp_path):
    """Without a grid the figure is one bar per criterion and observation (seeds in which
    it held), so it grows with them; with a grid, one bar per combination."""
    import matplotlib.image

    from lfd_drake.analysis.sweep import summary_figure

    def rows(criteria):
        return [
            {"passed": True, **{f"criteria.c{j}": (i + j) % 3 > 0 for j in range(criteria)}}
            for i in range(10)
        ]

    heights = []
    for count in (3, 20):
        summary_figure(tmp_path / f"{count}.png", rows(count), [])
        heights.append(matplotlib.image.imread(tmp_path / f"{count}.png").shape[0])
    assert heights[1] > 2 * heights[0]
    grid = [{**row, "a": i % 2} for i, row in enumerate(rows(20))]
    summary_figure(
        tmp_path / "grid.png", grid, ["a"]
    )  # 2 combinations: 4 in high, whatever the criteria
    assert matplotlib.image.imread(tmp_path / "grid.png").shape[0] < heights[1]


@pytest.mark.slow
def test_a_stopped_sweep_keeps_its_finished_tasks_and_the_same_sweep_resumes_from_them(
    small_experiment, tmp_path, monkeypatch
):
    from lfd_drake.analysis import sweep as sweeping
    from lfd_drake.analysis.sweep_journal import journal_path

    grid = {"trials.0.tangential_damping": [0, 40]}
    out = tmp_path / "out"

    def stopped(*args):
        raise KeyboardInterrupt  # stopped after its tasks, before the results were written

    with monkeypatch.context() as patch:
        patch.setattr(sweeping, "_write_results", stopped)
        with pytest.raises(KeyboardInterrupt):
            sweeping.sweep(small_experiment, grid, 1, 1, out, progress=False)
    assert not out.exists()
    kept = [json.loads(line) for line in journal_path(out).read_text().splitlines()[1:]]
    assert sorted(row["task"] for row in kept) == [0, 1]
    # Resumed with one task's row marked, the other lost: only that one runs again.
    lines = journal_path(out).read_text().splitlines()
    marked = json.loads(lines[1]) | {"resumed": "from the journal"}
    journal_path(out).write_text(f"{lines[0]}\n{json.dumps(marked)}\n")
    rows = sweeping.sweep(small_experiment, grid, 1, 1, out, progress=False)
    assert [row["task"] for row in rows] == [0, 1]
    assert rows[marked["task"]]["resumed"] == "from the journal"
    again = next(row for row in rows if row["task"] != marked["task"])
    assert again["passed"] is True and "resumed" not in again
    assert {k: v for k, v in again.items()} == next(r for r in kept if r["task"] == again["task"])
    assert not journal_path(out).exists()  # removed once the results are written
    written = read(out / "sweep.csv")
    assert [row["resumed"] for row in written] == [
        "from the journal" if row["task"] == str(marked["task"]) else "" for row in written
    ]
