"""A new experiment is its own package plus one registration: `run`, `check`, `report`, `sweep`
and `bench` work on a toy experiment written here, in a temporary package, touching no other
file."""

import csv
import json
import sys
import textwrap

import pytest

from lfd_drake.cli import main
from lfd_drake.experiments import EXPERIMENTS, Experiment, experiment_for, register

TOY = '''
"""A toy experiment: a discrete loop x ← pole x, judged by where it ends."""

from dataclasses import dataclass

import numpy as np

from lfd_drake.analysis.stability import modes_of
from lfd_drake.experiments.protocol import ExperimentBase
from lfd_drake.io.atomic import write_json


@dataclass(frozen=True)
class ToyConfig:
    experiment: str = "toy"
    seed: int = 0
    pole: float = 0.5
    steps: int = 20


class Result:
    def __init__(self, summary):
        self.summary = summary


class Toy(ExperimentBase):
    model_kind = "gmr"
    Config = ToyConfig
    criteria_words = {"settles": "the toy loop settles"}

    def run(self, config):
        x = 1.0 + float(np.random.default_rng(config.seed).uniform(0.0, 0.1))
        for _ in range(config.steps):
            x *= config.pole
        trial = {"name": "only", "kind": "assisted", "success": bool(abs(x) < 1e-3), "end_m": x}
        return Result({
            "experiment": config.experiment, "seed": config.seed, "passed": trial["success"],
            "criteria": {"settles": trial["success"]}, "trials": [trial],
        })

    def run_and_write(self, config, out_dir, **options):
        summary = self.run(config).summary
        write_json(out_dir / "result.json", summary)
        return summary

    def stability_loops(self, config, model, storages):
        a = np.array([[config.pole, 0.1], [-0.1, config.pole]])  # |λ| = √(pole² + 0.01)
        return [modes_of("toy loop", a, ["x", "v"], 0.0, 1e-3, {"pole": config.pole})]

    def trial_outcome(self, metrics):
        return f"end={metrics['end_m']:.2e} m"

    def bench_loops(self, config):
        from pydrake.systems.analysis import Simulator
        from pydrake.systems.primitives import LinearSystem

        from lfd_drake.analysis.bench_loop import BenchLoop

        built = {}

        def prepare():  # what bench must call before it times the trial
            built["system"] = LinearSystem([[config.pole]], [[0.0]], [[1.0]], [[0.0]], 1e-3)

        def trial():
            system = built["system"]
            simulator = Simulator(system)
            context = simulator.get_mutable_context()
            system.get_input_port().FixValue(context, [0.0])
            context.SetDiscreteState([1.0])
            simulator.AdvanceTo(0.2)

        def tick(duration):
            return np.linspace(1.0, 2.0, int(duration / 1e-3))

        return [
            BenchLoop("toy loop", "explicit_euler", prepare, 0.2, trial=trial,
                      real_time_target=1.0, tick_name="toy tick", tick=tick)
        ]


EXPERIMENT = Toy()
'''


@pytest.fixture
def toy(tmp_path, monkeypatch):
    package = tmp_path / "site" / "toy_experiment"
    package.mkdir(parents=True)
    (package / "__init__.py").write_text(textwrap.dedent(TOY))
    monkeypatch.syspath_prepend(str(tmp_path / "site"))
    monkeypatch.setenv("PYTHONPATH", str(tmp_path / "site"))  # the sweep's worker processes
    monkeypatch.setitem(EXPERIMENTS, "toy", "toy_experiment")
    config = tmp_path / "toy.yaml"
    config.write_text("experiment: toy\nseed: 3\npole: 0.5\n")
    yield config
    sys.modules.pop("toy_experiment", None)


def test_the_toy_satisfies_the_protocol_and_the_shipped_ones_do_too(toy):
    assert isinstance(experiment_for("toy"), Experiment)
    for name in ("ch3_pick_and_place", "ch4_tnvic_gaps", "ch5_exp1_reaching"):
        assert isinstance(experiment_for(name), Experiment)


def test_run_check_report_and_sweep_on_a_toy_experiment(toy, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["run", str(toy), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "only" in printed and "success=True" in printed and "end=" in printed
    result = json.loads((out / "result.json").read_text())
    assert result["experiment"] == "toy" and result["seed"] == 3 and result["passed"] is True

    assert main(["check", str(toy), "--out", str(out), "--json"]) == 0
    verdict = json.loads(capsys.readouterr().out)
    assert verdict["stable"] is True
    assert [p["loop"] for p in verdict["points"]] == ["toy loop"]
    assert verdict["points"][0]["spectral_radius"] == pytest.approx((0.5**2 + 0.01) ** 0.5)

    assert main(["report", str(out)]) == 0
    page = (out / "index.html").read_text()
    assert "the toy loop settles" in page  # the experiment's own words for its criterion

    unstable = tmp_path / "unstable.yaml"
    unstable.write_text("experiment: toy\npole: 1.5\n")
    assert main(["check", str(unstable)]) == 1  # |λ| = 1.5: the protocol's loop is judged

    sweep_out = tmp_path / "sweep"
    code = main(
        ["sweep", str(toy), "--grid", "pole=0.5,0.999", "--seeds", "2", "--workers", "1"]
        + ["--out", str(sweep_out)]
    )
    assert code == 0
    rows = list(csv.DictReader((sweep_out / "sweep.csv").open()))
    assert len(rows) == 4 and all(row["error"] == "" for row in rows)
    assert {row["pole"]: row["passed"] for row in rows} == {"0.5": "True", "0.999": "False"}


def test_bench_times_the_loops_a_toy_experiment_offers(toy, capsys):
    code = main(
        ["bench", "--only", "closed_loop", "tick", "--repeats", "1", "--experiment", str(toy)]
        + ["--json"]
    )
    figures = json.loads(capsys.readouterr().out)
    assert code == 0
    real_time = figures["toy loop: real-time factor"]
    assert real_time["target"] == ">= 1" and real_time["value"] > 1.0 and real_time["met"]
    assert figures["toy loop: wall time / bare plant"]["target"] == "reported"
    assert figures["toy loop: calls from Drake into Python per 1 ms step"]["value"] == 0.0
    assert figures["toy tick, maximum"]["value"] == 2.0
    assert figures["toy tick, median"]["value"] == pytest.approx(1.5, abs=1e-3)
    assert not any(name.startswith(("TNVIC", "chapter")) for name in figures)  # only the toy's


def test_an_unknown_experiment_names_the_known_ones(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("experiment: ch9_nothing\n")
    assert main(["run", str(bad), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "unknown experiment 'ch9_nothing'" in err and "'ch4_tnvic_gaps'" in err


def test_register_adds_a_name(monkeypatch):
    monkeypatch.setattr("lfd_drake.experiments.registry.EXPERIMENTS", dict(EXPERIMENTS))
    register("also_ch4", "lfd_drake.experiments.ch4_tnvic_gaps")
    assert experiment_for("also_ch4") is experiment_for("ch4_tnvic_gaps")


def test_a_package_whose_experiment_lacks_parts_is_refused_naming_them(tmp_path, monkeypatch):
    (tmp_path / "half_experiment.py").write_text(
        "class Half:\n    model_kind = 'gmr'\n\n\nEXPERIMENT = Half()\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setitem(EXPERIMENTS, "half", "half_experiment")
    with pytest.raises(
        TypeError, match="lacks patient_forces_refusal, criteria_words, Config, run,"
    ):
        experiment_for("half")
