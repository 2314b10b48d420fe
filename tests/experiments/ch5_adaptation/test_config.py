"""The chapter 5 adaptation experiment's file: its own keys refused by name, before anything
runs."""

from pathlib import Path

import pytest

from lfd_drake.experiments import ConfigError, load_experiment

FILE = Path(__file__).resolve().parents[3] / "diagrams" / "ch5_adaptation.yaml"


def test_the_shipped_file_loads_with_its_sessions():
    config, _ = load_experiment(FILE)
    names = [s.name for s in config.sessions]
    assert names == ["learner", "tiring", "slacker_slow_law", "slacker_fast_law"]
    assert config.demonstrations == 3 and len(config.trials) == 1
    assert config.voluntary.damping == 60.0 and config.law.segments == 5


@pytest.mark.parametrize(
    "old, new, named",
    [
        ("demonstrations: 3 ", "demonstrations: 1 ", "demonstrations"),
        ("repetitions: 20 ", "repetitions: 0 ", "repetitions"),
        ("forgetting: 0.85", "forgetting: 0", "law: forgetting"),
        ("kind: tiring,", "kind: tired,", r"sessions\[1\].patient: kind"),
        ("hold_stiffness: 300.0", "hold_stiffness: -3", "voluntary.hold_stiffness"),
        ("max_patient_force: 10.0", "max_patient_force: 0.0", "max_patient_force"),
        (
            "  - {name: repetition, start: [-0.12, -0.04], environment_damping: 3.0}",
            "  - {name: repetition, start: [-0.12, -0.04], environment_damping: 3.0}\n"
            "  - {name: again, start: [-0.12, -0.04]}",
            "exactly one trial",
        ),
        ("experiment: ch5_adaptation", "experiment: ch5_adaptatoin", "unknown experiment"),
    ],
)
def test_a_bad_value_is_refused_naming_its_key(tmp_path, old, new, named):
    text = FILE.read_text()
    assert old in text
    (tmp_path / "f.yaml").write_text(text.replace(old, new, 1))
    with pytest.raises(ConfigError, match=named):
        load_experiment(tmp_path / "f.yaml")
