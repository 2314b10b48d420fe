"""The chapter 4 experiment on a robot that is not shipped, named by the experiment file's
``robot:`` key (its model path relative to that file)."""

import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from lfd_drake.experiments import ConfigError, load_experiment
from lfd_drake.experiments.ch4_tnvic_gaps import run as ch4
from lfd_drake.experiments.ch5_fields import run as ch5
from lfd_drake.station.quanser_rig import QuanserRig
from lfd_drake.station.resources import DIAGRAMS
from lfd_drake.station.robots import RobotDescription

ARM = Path(__file__).resolve().parents[1] / "table_arm.urdf"  # not a shipped robot


def experiment_on_the_arm(folder, **changes):
    """The shipped chapter 4 file, shortened by ``changes``, on the arm: both in ``folder``."""
    (folder / "robots").mkdir(parents=True)
    shutil.copy(ARM, folder / "robots")
    data = yaml.safe_load((DIAGRAMS / "ch4_tnvic_gaps.yaml").read_text())
    data["robot"] = {"model": "robots/table_arm.urdf", "end_effector_frame": "tool"}
    data.update(changes)
    path = folder / "ch4_on_my_arm.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_the_rig_takes_its_kinematics_and_start_pose_from_the_model(tmp_path, monkeypatch):
    path = experiment_on_the_arm(tmp_path / "experiment")
    monkeypatch.chdir(tmp_path)  # the model path is relative to the file, not to here
    config, _ = load_experiment(path)
    assert config.robot.model == str(tmp_path / "experiment" / "robots" / "table_arm.urdf")
    builder = DiagramBuilder()
    rig = QuanserRig.add_to(builder, robot=config.robot)
    rig.make_passive(builder)
    rig.connect_human_forces(
        builder, builder.AddSystem(ConstantVectorSource([0.0, 0.0])).get_output_port()
    )
    assert {rig.plant.get_joint(i).name() for i in rig.plant.GetJointIndices()} >= {"j1", "j2"}
    start = np.array(config.game.start)
    simulator = rig.simulator(builder.Build(), start)
    context = rig.end_effector.GetMyContextFromRoot(simulator.get_context())
    np.testing.assert_allclose(rig.end_effector.state_port.Eval(context), [*start, 0, 0], atol=1e-9)


@pytest.mark.slow
def test_the_chapter_4_experiment_runs_on_the_arm(tmp_path):
    """About 30 s: 3 patient-alone, 3 demonstrations, 2 assisted and 4 worst-case trials."""
    config, _ = load_experiment(
        experiment_on_the_arm(tmp_path, demonstrations=3, assisted_trials=2)
    )
    result = ch4.run(config)
    for log in result.logs.values():
        np.testing.assert_allclose(log.position[0], config.game.start, atol=1e-9)
    assert result.summary["criteria"]["patient_alone_fails"]
    assert result.summary["criteria"]["assisted_all_succeed"]


def test_a_wrong_frame_or_file_names_what_is_wrong(tmp_path):
    path = experiment_on_the_arm(tmp_path)
    config, _ = load_experiment(path)
    with pytest.raises(ValueError, match=r"'handle' in .*table_arm.urdf \(its frames: .*tool"):
        QuanserRig.add_to(DiagramBuilder(), robot=RobotDescription(config.robot.model, "handle"))
    data = yaml.safe_load(path.read_text())
    data["robot"]["model"] = "robots/absent.urdf"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match=r"robot: model: .*robots/absent.urdf: no such file"):
        load_experiment(path)


def test_chapter_5_runs_on_the_arm(tmp_path):
    """Experiment 1's demonstration, learning and one assisted trial on the arm (its own
    lengths, base and joint names, with the files' joint friction): the trial starts at its
    release point and reaches B, passive."""
    (tmp_path / "robots").mkdir()
    shutil.copy(ARM, tmp_path / "robots")
    data = yaml.safe_load((DIAGRAMS / "ch5_exp1_reaching.yaml").read_text())
    data["robot"] = {"model": "robots/table_arm.urdf", "end_effector_frame": "tool"}
    data["trials"] = data["trials"][:1]
    data["compare_without_friction"] = []
    data["simulation"]["trial_duration"] = 12.0
    path = tmp_path / "ch5_on_my_arm.yaml"
    path.write_text(yaml.safe_dump(data))
    config, _ = load_experiment(path)
    result = ch5.run(config)
    (trial,) = result.summary["trials"]
    log = result.logs[trial["name"]]
    np.testing.assert_allclose(log.position[0], config.trials[0].start, atol=1e-9)
    assert trial["reached_goal"] and trial["passivity_margin_J"] >= -1e-4
    assert result.summary["passed"], result.summary["criteria"]
    # The Lyapunov check of `lfd-drake check` runs the fields on the same robot, with friction.
    from lfd_drake.analysis import lyapunov
    from lfd_drake.station.field_assistance import bounded_field

    fields = next(iter(result.fields.values()))
    potential = bounded_field(fields.potential, config.safety)

    def storages(**robot):
        runs = lyapunov.field_runs(
            potential, fields.velocity, config.tank, np.random.default_rng(0), "x", 0.3, **robot
        )
        assert all(run.non_increasing for run in runs)
        return np.concatenate([run.storage for run in runs])

    on_arm = storages(robot=config.robot, friction=config.friction)
    assert not np.allclose(on_arm, storages())  # not the Quanser's


def test_chapter_3_teleoperates_the_phantom_from_the_arm(tmp_path):
    """Chapter 3 with the arm as the master (the child's robot) and the Phantom as the slave,
    both in one plant: the direct-force-reflection contact test is as transparent as on the
    Quanser, and a child-alone trial starts where the game does."""
    from lfd_drake.experiments.ch3_pick_and_place import run as ch3

    (tmp_path / "robots").mkdir()
    shutil.copy(ARM, tmp_path / "robots")
    data = yaml.safe_load((DIAGRAMS / "ch3_pick_and_place.yaml").read_text())
    data["robot"] = {"model": "robots/table_arm.urdf", "end_effector_frame": "tool"}
    path = tmp_path / "ch3_on_my_arm.yaml"
    path.write_text(yaml.safe_dump(data))
    config, _ = load_experiment(path)
    result = ch3.transparency(config)
    assert result["steady_position_error_m"] < 1e-6
    assert result["max_reflected_minus_slave_force_N"] < 1e-9
    assert result["steady_reflected_force_N"] == pytest.approx(
        config.transparency.push_force, abs=1e-3
    )
    short = replace(config, simulation=replace(config.simulation, trial_duration=0.5))
    log = ch3.simulate_trial(short, "child alone", "child_alone")
    np.testing.assert_allclose(log.position[0], config.master_point(config.game.box_a), atol=1e-9)
