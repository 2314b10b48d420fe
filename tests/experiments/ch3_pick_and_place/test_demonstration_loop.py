"""The chapter 3 demonstration loop (therapist on the Phantom, DFR to the master) is smooth:
no limit cycle at the step rate, fig. 3.9's shape from the raw force, the slave at rest when
the therapist is (one trial, ~20 s)."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from lfd_drake.experiments import load_experiment
from lfd_drake.experiments.ch3_pick_and_place import run as ch3
from lfd_drake.experiments.common import sign_flip_fraction, therapist_reference
from lfd_drake.experiments.reference_path import SmoothPath
from lfd_drake.learning import rotation

pytestmark = pytest.mark.slow

CH3 = Path(__file__).resolve().parents[3] / "diagrams" / "ch3_pick_and_place.yaml"


def demonstration(duration: float, **therapist):
    config, _ = load_experiment(CH3)
    config = replace(
        config,
        simulation=replace(config.simulation, trial_duration=duration),
        therapist=replace(config.therapist, **therapist),
    )
    path = SmoothPath.through(config.game.path_waypoints)
    seed = np.random.SeedSequence(config.seed).spawn(1)[0]
    reference = therapist_reference(
        config.therapist, path, [], config.simulation.time_step, np.random.default_rng(seed)
    )
    return ch3.simulate_trial(config, "demo", "demonstration", reference=reference), reference


@pytest.fixture(scope="module")
def shipped():
    return demonstration(11.0)


def test_raw_therapist_force_does_not_chatter(shipped):
    log, _ = shipped
    assert sign_flip_fraction(log.series["therapist_force"]) < 0.05
    assert sign_flip_fraction(log.series["commanded_force"]) < 0.05  # reflected to the child
    assert sign_flip_fraction(log.patient_force) < 0.05
    assert np.max(np.linalg.norm(log.series["therapist_force"], axis=1)) < 10.0  # off its limit


def test_raw_therapist_force_has_the_shape_of_fig_3_9(shipped):
    log, reference = shipped
    velocity = np.array([reference(t)[1] for t in log.times])
    moving = np.flatnonzero(np.linalg.norm(velocity, axis=1) > 1e-3)
    frames = rotation(np.arctan2(velocity[moving, 1], velocity[moving, 0]))
    therapist = np.einsum("nij,nj->ni", frames, log.series["therapist_force"][moving])
    child = np.einsum("nij,nj->ni", frames, log.patient_force[moving])
    quarter = len(moving) // 4
    assert therapist[:quarter, 0].mean() < -1.0  # first it holds back (tangential < 0) …
    assert therapist[-quarter:, 0].mean() > 1.0  # … then it pulls the child on to B
    assert np.mean(therapist[:, 1] * child[:, 1]) < 0.0  # the normal force opposes the child's
    assert log.outcome["reached_b"]


def test_the_slave_rests_when_the_therapist_does(shipped):
    log, reference = shipped
    rest = log.times > reference.times[-1] + 1.0
    speed = np.diff(log.series["slave"], axis=0) / np.diff(log.times)[:, None]
    assert rest.sum() > 500
    assert np.max(np.std(speed[rest[1:]], axis=0)) < 1e-4  # m/s (it was 0.14–0.36 m/s)


def test_a_grip_too_stiff_and_viscous_for_the_phantom_chatters():
    # The former therapist (2500 N/m, 100 N s/m) at 1 kHz on the light Phantom: a limit cycle
    # at the step rate, clipped by the ±40 N limit. The metric must see it.
    log, _ = demonstration(1.0, stiffness=2500.0, damping=100.0)
    assert sign_flip_fraction(log.series["therapist_force"]) > 0.5


def test_sign_flip_fraction():
    t = np.arange(0.0, 2.0, 1e-3)
    smooth = np.column_stack([np.sin(2 * np.pi * t), 3 * np.cos(2 * np.pi * 0.5 * t)])
    assert sign_flip_fraction(smooth) < 0.005
    chatter = np.where(np.arange(t.size) % 2 == 0, 40.0, -40.0)
    assert sign_flip_fraction(chatter) > 0.99
    assert sign_flip_fraction(smooth + 1e-6 * chatter[:, None]) < 0.005  # below resolution
    assert sign_flip_fraction(np.ones((2, 2))) == 0.0
