from dataclasses import replace
from pathlib import Path

import pytest
import yaml

from lfd_drake.experiments import ConfigError, load_experiment
from lfd_drake.experiments.ch4_tnvic_gaps.run import Ch4Config

CH4 = Path(__file__).resolve().parents[2] / "diagrams" / "ch4_tnvic_gaps.yaml"


def write_variant(tmp_path, change):
    data = yaml.safe_load(CH4.read_text())
    change(data)
    path = tmp_path / "variant.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_the_shipped_file_loads_with_the_thesis_table_4_1():
    config, _ = load_experiment(CH4)
    assert isinstance(config, Ch4Config)
    assert (
        config.tnvic.time_constant,
        config.tnvic.max_stiffness,
        config.tnvic.max_patient_force,
    ) == (
        0.15,
        1800.0,
        10.0,
    )
    assert config.demonstrations == 5 and config.assisted_trials == 3
    assert load_experiment(CH4, seed=7)[0].seed == 7


@pytest.mark.parametrize(
    "change, message",
    [
        (lambda d: d["therapist"].update(stifness=1.0), r"therapist\.stifness: unknown key"),
        (
            lambda d: d["tnvic"].update(max_stiffness="high"),
            r"tnvic\.max_stiffness: expected a number",
        ),
        (lambda d: d["game"].pop("goal"), r"game\.goal: missing"),
        (lambda d: d["game"].update(start=[0.0]), r"game\.start: expected 2 values"),
        (lambda d: d.update(demonstrations=1), "demonstrations must be ≥ 2"),
        (lambda d: d["tnvic"].update(time_constant=-1.0), "time_constant must be finite and > 0"),
        (lambda d: d.update(experiment="ch9"), "unknown experiment 'ch9'"),
        (lambda d: d["learning"].update(covariance="approx"), "learning.covariance"),
    ],
)
def test_a_bad_file_names_what_is_wrong(tmp_path, change, message):
    with pytest.raises(ConfigError, match=message):
        load_experiment(write_variant(tmp_path, change))


def test_missing_and_malformed_files_are_reported(tmp_path):
    with pytest.raises(ConfigError, match="no such file"):
        load_experiment(tmp_path / "absent.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("experiment: [unclosed\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_experiment(bad)


def test_the_chapter_3_file_loads_with_table_3_1():
    config, _ = load_experiment(CH4.parent / "ch3_pick_and_place.yaml")
    assert config.table_3_1.orderings == ("T<N", "N<T")
    assert config.table_3_1.scales == (1.0, 2.0, 4.0)
    assert len(config.child.springs) == 2


def test_a_bad_table_3_1_ordering_is_named(tmp_path):
    data = yaml.safe_load((CH4.parent / "ch3_pick_and_place.yaml").read_text())
    data["table_3_1"]["orderings"] = ["T<N", "T=N"]
    path = tmp_path / "ch3.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match="ordering must be 'T<N' or 'N<T'"):
        load_experiment(path)


def test_drake_config_blocks_are_applied_as_written(tmp_path):
    """A Drake user's SimulatorConfig and MultibodyPlantConfig blocks reach the Simulator and
    the plant of a trial; the fields a block leaves out keep the project's defaults."""
    import numpy as np

    from lfd_drake.experiments.ch4_tnvic_gaps import run as ch4
    from lfd_drake.experiments.ch4_tnvic_gaps import trial_diagram as gap_trial_diagram

    path = Path(__file__).resolve().parents[2] / "diagrams" / "ch4_tnvic_gaps.yaml"
    data = yaml.safe_load(path.read_text())
    data["simulation"] = {
        "trial_duration": 0.05,
        "plant_config": {"time_step": 0.002, "discrete_contact_approximation": "sap"},
        "simulator_config": {"integration_scheme": "runge_kutta3", "max_step_size": 0.0005},
    }
    written = tmp_path / "drake_blocks.yaml"
    written.write_text(yaml.safe_dump(data))
    config, _ = load_experiment(written)
    assert config.simulation.time_step == 0.002 and config.simulation.integrator == "runge_kutta3"
    assert config.simulation.simulator_config.publish_every_time_step is False  # our default
    found = {}

    def probe(diagram, simulator):
        found["plant"] = diagram.GetSubsystemByName("station").GetSubsystemByName("plant")
        found["integrator"] = simulator.get_integrator()

    gap_trial_diagram.KEPT.clear()
    log = ch4.simulate_trial(config, "x", "patient_alone", np.random.default_rng(0), probe=probe)
    assert found["plant"].time_step() == 0.002
    assert found["plant"].get_discrete_contact_approximation().name == "kSap"
    assert type(found["integrator"]).__name__.startswith("RungeKutta3Integrator")
    assert found["integrator"].get_maximum_step_size() == 0.0005
    assert np.allclose(np.diff(log.times), 0.002)  # logged at the plant's step


def test_a_visualization_config_block_reaches_meshcat(tmp_path):
    """Drake's VisualizationConfig as written: its visualizers are in the trial's station, its
    colour and period are applied; left out, the illustration alone at 30 Hz; and a block that
    draws nothing is refused when a run is visualized."""
    import numpy as np
    from pydrake.geometry import MeshcatVisualizer

    from lfd_drake.experiments.ch4_tnvic_gaps import run as ch4
    from lfd_drake.experiments.common import SimulationConfig
    from lfd_drake.station.visualization import TrialVisualizer, start_meshcat

    data = yaml.safe_load(CH4.read_text())
    data["simulation"]["trial_duration"] = 0.05
    data["simulation"]["visualization_config"] = {
        "publish_period": 0.05,
        "publish_proximity": True,
        "default_illustration_color": {"rgba": [0.2, 0.4, 0.6, 1.0]},
    }
    written = tmp_path / "visualized.yaml"
    written.write_text(yaml.safe_dump(data))
    config, _ = load_experiment(written)
    block = config.simulation.visualization_config
    assert block.publish_period == 0.05 and block.publish_proximity
    np.testing.assert_allclose(block.default_illustration_color.rgba, [0.2, 0.4, 0.6, 1.0])
    assert block.publish_contacts is False  # left out: the project's default

    def visualizers(config):
        found = {}

        def probe(diagram, simulator):
            station = diagram.GetSubsystemByName("station")
            found.update(
                (s.get_name(), s) for s in station.GetSystems() if isinstance(s, MeshcatVisualizer)
            )

        meshcat = start_meshcat()
        visualizer = TrialVisualizer(meshcat, 0.0, config.simulation.visualization_config)
        ch4.simulate_trial(
            config,
            "x",
            "patient_alone",
            np.random.default_rng(0),
            visualizer=visualizer,
            probe=probe,
        )
        return found

    shown = visualizers(config)
    assert set(shown) == {"meshcat_visualizer(illustration)", "meshcat_visualizer(proximity)"}
    default = replace(config, simulation=SimulationConfig(trial_duration=0.05))
    assert set(visualizers(default)) == {"meshcat_visualizer(illustration)"}
    nothing = default.simulation.visualization_config
    nothing.publish_illustration = False
    with pytest.raises(ValueError, match="draws nothing in Meshcat"):
        SimulationConfig(visualization_config=nothing)
