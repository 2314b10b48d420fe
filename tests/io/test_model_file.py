import io
import os
import zipfile

import numpy as np
import pytest

from lfd_drake.cli import main
from lfd_drake.io import ModelFileError, load_model, save_model
from lfd_drake.io.model_file import FORMAT_VERSION
from lfd_drake.learning.learned_models import TimedDemonstration, learn_field_model, learn_gmr_model
from lfd_drake.learning.potential_field import PotentialFieldParameters


@pytest.fixture(scope="module")
def gmr_model():
    rng = np.random.default_rng(0)
    t = np.linspace(0.0, 2.0, 201)
    trials = [
        (t, np.column_stack([np.sin(t), np.cos(t)]) + 0.01 * rng.standard_normal((len(t), 2)))
        for _ in range(3)
    ]
    return learn_gmr_model(trials, range(1, 5), 0.02, "exact", 0, ["made up"])


@pytest.fixture(scope="module")
def field_model(reach):
    demonstration = reach()
    times = np.linspace(0.0, 4.0, len(demonstration.positions))
    return learn_field_model(
        [TimedDemonstration(times, demonstration)], PotentialFieldParameters(samples=60), 0.03
    )


def test_gmr_round_trip_keeps_the_model_and_its_parameters(tmp_path, gmr_model):
    path = save_model(gmr_model, tmp_path / "gmr.npz")
    loaded = load_model(path, kind="gmr")
    times = np.linspace(0.0, 2.0, 50)
    for a, b in zip(gmr_model.gmr.evaluate(times), loaded.gmr.evaluate(times), strict=True):
        np.testing.assert_array_equal(a, b)
    assert loaded.gmm.bic == gmr_model.gmm.bic
    assert loaded.time_range == gmr_model.time_range
    assert loaded.parameters == gmr_model.parameters
    assert loaded.parameters["sources"] == ["made up"] and loaded.covariance == "exact"


def test_field_round_trip(tmp_path, field_model):
    loaded = load_model(save_model(field_model, tmp_path / "field.npz"), kind="field")
    points = np.random.default_rng(1).uniform(-0.1, 0.1, (20, 2))
    np.testing.assert_array_equal(
        loaded.potential.force(points), field_model.potential.force(points)
    )
    np.testing.assert_array_equal(
        loaded.velocity.desired_velocity(points), field_model.velocity.desired_velocity(points)
    )
    np.testing.assert_array_equal(loaded.resampled.positions, field_model.resampled.positions)
    assert loaded.parameters["samples"] == 60


def rewrite(source, target, change):
    """Copy an NPZ, letting ``change(arrays)`` edit its arrays."""
    with np.load(source) as archive:
        arrays = {name: archive[name] for name in archive.files}
    change(arrays)
    np.savez(target, **arrays)


@pytest.mark.parametrize(
    "change, message",
    [
        (lambda a: a.update(format_version=np.array(FORMAT_VERSION + 1)), "format version 2"),
        (lambda a: a.pop("format"), "not an lfd_drake model file"),
        (lambda a: a.update(kind=np.array("spline")), "unknown model kind 'spline'"),
        (lambda a: a.pop("covariances"), "incomplete gmr model, missing 'covariances'"),
        (lambda a: a.update(weights=np.array([1.0, 2.0])), "inconsistent gmr model"),
        (lambda a: a.update(time_range=np.array([2.0, 1.0])), "start < end"),
    ],
)
def test_bad_model_files_get_clear_errors(tmp_path, gmr_model, change, message):
    good = save_model(gmr_model, tmp_path / "good.npz")
    bad = tmp_path / "bad.npz"
    rewrite(good, bad, change)
    with pytest.raises(ModelFileError, match=message):
        load_model(bad)


def test_truncated_wrong_kind_and_foreign_files(tmp_path, gmr_model):
    good = save_model(gmr_model, tmp_path / "good.npz")
    truncated = tmp_path / "truncated.npz"
    truncated.write_bytes(good.read_bytes()[: len(good.read_bytes()) // 2])
    with pytest.raises(ModelFileError, match="truncated or another format"):
        load_model(truncated)
    with pytest.raises(
        ModelFileError, match="this is a 'gmr' model, a 'potential' model is needed"
    ):
        load_model(good, kind="field")
    foreign = tmp_path / "foreign.npz"
    np.savez(foreign, a=np.zeros(3))
    with pytest.raises(ModelFileError, match="no format marker"):
        load_model(foreign)
    pickled = tmp_path / "pickled.npz"
    np.savez(pickled, format=np.array([{"a": 1}], dtype=object))
    with pytest.raises(ModelFileError, match="holds Python objects"):
        load_model(pickled)
    with pytest.raises(ModelFileError, match="no such model file"):
        load_model(tmp_path / "absent.npz")


def test_a_failed_save_leaves_the_old_model_and_no_temporary_file(tmp_path, gmr_model, monkeypatch):
    path = save_model(gmr_model, tmp_path / "model.npz")
    before = path.read_bytes()

    def crash(*args):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", crash)
    with pytest.raises(OSError, match="disk full"):
        save_model(gmr_model, path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["model.npz"]
    assert zipfile.is_zipfile(io.BytesIO(before))


def test_learn_cli_writes_a_model_run_can_use(tmp_path, capsys):
    t = np.linspace(0.0, 3.0, 31)
    rows = ["t,x1,x2,trial"] + [
        f"{ti:.2f},{-0.16 + 0.1 * ti + 0.002 * k:.4f},{-0.06 + 0.03 * ti:.4f},{k}"
        for k in range(3)
        for ti in t
    ]
    logs = tmp_path / "logs.csv"
    logs.write_text("\n".join(rows) + "\n")
    out = tmp_path / "model.npz"
    assert main(["learn", "gmr", str(logs), "-o", str(out), "--max-components", "3"]) == 0
    model = load_model(out, kind="gmr")
    assert model.time_range == (0.0, 3.0) and model.parameters["demonstrations"] == 3
    assert 1 <= model.gmm.n_components <= 3
    # a potential field needs the demonstrator's force
    assert main(["learn", "potential", str(logs), "-o", str(tmp_path / "f.npz")]) == 2
    assert "no force columns" in capsys.readouterr().err
    assert not (tmp_path / "f.npz").exists()
