import numpy as np
import pytest

from lfd_drake.cli import main
from lfd_drake.io import save_model
from lfd_drake.learning.learned_models import TimedDemonstration, learn_field_model, learn_gmr_model
from lfd_drake.learning.potential_field import PotentialFieldParameters
from lfd_drake.reporting.model_summary import describe, plot_model


@pytest.fixture(scope="module")
def models(reach):
    t = np.linspace(0.0, 2.0, 101)
    rng = np.random.default_rng(0)
    trials = [(t, np.column_stack([t, np.sin(t)]) + 0.01 * rng.standard_normal((101, 2)))] * 3
    gmr = learn_gmr_model(trials, range(1, 4), 0.02, sources=["logs.csv"])
    demonstration = reach()
    times = np.linspace(0.0, 4.0, len(demonstration.positions))
    field = learn_field_model(
        [TimedDemonstration(times, demonstration)], PotentialFieldParameters(samples=50), 0.03
    )
    return gmr, field


def test_describe_names_the_kind_sources_and_numbers(models):
    gmr, field = models
    text = describe(gmr)
    assert "kind: gmr (format version 1), 2-D" in text and "logs.csv — 3 demonstration(s)" in text
    assert f"K = {gmr.gmm.n_components} by BIC over K = 1..3" in text and "0–2 s" in text
    text = describe(field)
    assert (
        "kind: field, from `lfd-drake learn potential` (format version 1)" in text
        and "M = 50 samples" in text
        and "K_min/K_max = 200.0/600.0" in text
    )


def test_plot_writes_a_png_and_insists_on_png(models, tmp_path):
    for model in models:
        path = plot_model(model, tmp_path / f"{model.kind}.png")
        assert path.read_bytes().startswith(b"\x89PNG") and path.stat().st_size > 20_000
    with pytest.raises(ValueError, match="give a .png file"):
        plot_model(models[0], tmp_path / "model.jpg")


def test_inspect_command(models, tmp_path, capsys):
    path = save_model(models[0], tmp_path / "gmr.npz")
    assert main(["inspect", str(path), "--plot", str(tmp_path / "gmr.png")]) == 0
    out = capsys.readouterr().out
    assert "kind: gmr" in out and (tmp_path / "gmr.png").is_file()
    (tmp_path / "bad.npz").write_bytes(b"not a zip")
    assert main(["inspect", str(tmp_path / "bad.npz")]) == 2
    assert "not a readable model file" in capsys.readouterr().err
