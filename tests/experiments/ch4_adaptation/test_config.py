"""The adaptation experiment's file: its own keys refused by name, before anything runs."""

from pathlib import Path

import pytest

from lfd_drake.experiments import ConfigError, load_experiment

FILE = Path(__file__).resolve().parents[3] / "diagrams" / "ch4_adaptation.yaml"


def test_the_shipped_file_loads_with_its_sessions():
    config, _ = load_experiment(FILE)
    names = [s.name for s in config.sessions]
    assert names == ["learner", "learner_fixed", "tiring", "slacker_slow_law", "slacker_fast_law"]
    assert config.sessions[1].adapt is False and config.sessions[3].law.forgetting == 0.99


@pytest.mark.parametrize(
    "old, new, named",
    [
        ("forgetting: 0.85", "forgetting: 1.5", "law: forgetting"),
        ("repetitions: 20 ", "repetitions: 0 ", "repetitions"),
        ("kind: tiring,", "kind: tired,", r"sessions\[2\].patient: kind"),
        ("  segments: 6 ", "  segmentz: 6 ", "law.segmentz: unknown key"),
        ("max_assistance_ratio: 0.5", "max_assistance_ratio: 2", "max_assistance_ratio"),
        ("impairment: 0.3, slacking", "impairment: -1, slacking", r"sessions\[3\].patient"),
        ("rest_every: 10", "rest_every: 2.5", r"sessions\[2\].patient.rest_every"),
        ("    adapt: false", "    adapt: maybe", r"sessions\[1\].adapt"),
        ("max_force: 4.0}", "max_force: -4.0}", "voluntary"),
    ],
)
def test_a_bad_value_is_refused_naming_its_key(tmp_path, old, new, named):
    text = FILE.read_text()
    assert old in text
    (tmp_path / "f.yaml").write_text(text.replace(old, new, 1))
    with pytest.raises(ConfigError, match=named):
        load_experiment(tmp_path / "f.yaml")
