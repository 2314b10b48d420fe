"""The bench command's output shape (speed itself is judged by the bench, never by a test)."""

import json

from lfd_drake import bench
from lfd_drake.cli import main


def test_figures_compare_against_their_targets():
    assert bench.Figure.at_most("a", 1.0, "s", 2.0).met
    assert not bench.Figure.at_most("a", 3.0, "s", 2.0).met
    assert bench.Figure.at_least("b", 30.0, "×", 25.0).met
    assert not bench.Figure.at_least("b", 5.0, "×", 25.0).met
    text = bench.table([bench.Figure.at_most("speed", 3.0, "s", 2.0)])
    assert "speed" in text and "<= 2" in text and "NO" in text


def test_bench_json_has_value_unit_target_and_met(capsys):
    main(["bench", "--only", "gmr", "--repeats", "1", "--json"])
    figures = json.loads(capsys.readouterr().out)
    assert len(figures) == 3
    for figure in figures.values():
        assert set(figure) == {"value", "unit", "target", "met"}
        assert figure["value"] > 0 and isinstance(figure["met"], bool)
