"""The chapter 4 trials run on one Diagram per trial kind: a trial on the kept Diagram, after
another trial with another GMR target, TNVIC tuning, patient draw, therapist reference or
worst-case force, equals the same trial on a Diagram built for it alone."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from fixtures.kept_diagrams import kept_then_alone
from fixtures.synthetic import straight_reach_gmr

from lfd_drake.analysis import check
from lfd_drake.experiments.ch4_tnvic_gaps import run as ch4
from lfd_drake.experiments.ch4_tnvic_gaps import trial_diagram as gap_trial_diagram
from lfd_drake.learning import Gmr
from lfd_drake.systems.humans import SampledReference, WorstCasePatient

DIAGRAMS = Path(__file__).resolve().parents[3] / "diagrams"
TIME_RANGE = (0.0, 11.0)


@pytest.fixture(scope="module")
def config():
    return check.shortened(check.load(DIAGRAMS / "ch4_tnvic_gaps.yaml")[0], 0.8)


def _shifted(gmr: Gmr, dy: float) -> Gmr:
    """``gmr`` with its mean path moved by ``dy`` (m) along x₂."""
    return Gmr(gmr.weights, gmr.means + [0.0, dy, 0.0], gmr.covariances)


def _reference(config, dy: float) -> SampledReference:
    times = np.linspace(0.0, 2.0, 201)
    start = np.asarray(config.game.start)
    return SampledReference(times, start + np.outer(times, [0.03, dy]))


def _run(config, kind, seed, **trial):
    found = {}

    def probe(diagram, simulator):
        found["diagram"] = diagram

    rng = np.random.default_rng(seed)
    log = ch4.simulate_trial(config, kind, kind, rng, probe=probe, **trial)
    return log, found["diagram"]


def _kept_then_alone(first, second):
    """``second`` (config, kind, seed, trial keywords) after ``first`` on the kept Diagram,
    equal to it alone on its own (:func:`scenarios.kept_diagrams.kept_then_alone`)."""
    return kept_then_alone(
        gap_trial_diagram.KEPT, lambda c, k, seed, trial: _run(c, k, seed, **trial), first, second
    )


def test_assisted_trials_share_a_diagram(config):
    gmr = straight_reach_gmr()
    tuned = replace(config, tnvic=replace(config.tnvic, max_stiffness=900.0))
    first = (config, "assisted", 0, {"gmr_source": (gmr, TIME_RANGE)})
    second = (tuned, "assisted", 1, {"gmr_source": (_shifted(gmr, 0.01), TIME_RANGE)})
    log = _kept_then_alone(first, second)
    first_log, _ = _run(first[0], first[1], first[2], **first[3])
    # The second trial's own values mattered: its target 1 cm higher, its k_max halved.
    higher = log.series["desired"][-100:, 1] - first_log.series["desired"][-100:, 1]
    assert higher.mean() > 0.005
    assert log.series["stiffness"].max() <= 900.0 < first_log.series["stiffness"].max()
    assert np.abs(log.patient_force - first_log.patient_force).max() > 0.1  # another draw


def test_worst_case_trials_share_a_diagram(config):
    source = {"gmr_source": (straight_reach_gmr(), TIME_RANGE)}
    first = (config, "worst_case", 0, {**source, "worst_case_force_tn": np.array([5.0, 5.0])})
    second = (config, "worst_case", 0, {**source, "worst_case_force_tn": np.array([-5.0, 2.0])})
    log = _kept_then_alone(first, second)
    assert np.allclose(np.linalg.norm(log.patient_force, axis=1), np.hypot(5.0, 2.0))


def test_demonstrations_share_a_diagram(config):
    first = (config, "demonstration", 0, {"reference": _reference(config, 0.0)})
    second = (config, "demonstration", 1, {"reference": _reference(config, 0.02)})
    log = _kept_then_alone(first, second)
    assert log.position[-1, 1] - config.game.start[1] > 0.01  # it followed the second reference


def test_the_patient_alone_is_drawn_per_trial(config):
    log = _kept_then_alone((config, "patient_alone", 3, {}), (config, "patient_alone", 4, {}))
    again, _ = _run(config, "patient_alone", 3)
    assert np.abs(log.patient_force - again.patient_force).max() > 0.1


def test_the_kind_is_what_shapes_the_diagram(config):
    kind = gap_trial_diagram.kind_of
    assert kind(config, "assisted") == kind(replace(config, seed=3), "assisted")
    tuned = replace(config, tnvic=replace(config.tnvic, max_stiffness=900.0))
    assert kind(config, "assisted") == kind(tuned, "assisted")
    assert kind(config, "assisted") != kind(config, "worst_case")
    stiffer = replace(config, controller=replace(config.controller, max_force=20.0))
    assert kind(config, "assisted") != kind(stiffer, "assisted")
    # A kind is typed: its member and its value are one kind; a wrong one is named.
    assert kind(config, gap_trial_diagram.GapTrialKind.WORST_CASE) == kind(config, "worst_case")
    with pytest.raises(ValueError, match="kind must be one of 'patient_alone', .*'assisted_twice'"):
        gap_trial_diagram.GapTrialDiagram.build(config, "assisted_twice")
    with pytest.raises(ValueError, match="kind must be one of"):
        kind(config, "Assisted")


def test_the_worst_case_force_is_checked():
    patient = WorstCasePatient([1.0, 2.0])
    context = patient.CreateDefaultContext()
    with pytest.raises(ValueError, match="two finite numbers"):
        patient.set_force(context, [np.nan, 1.0])
    with pytest.raises(ValueError, match="two finite numbers"):
        WorstCasePatient([1.0, 2.0, 3.0])
