"""The chapter 3 trials run on one Diagram per trial kind: a trial on the kept Diagram, after
another trial with another GMR target, Table 3.1 set or therapist reference, equals the same
trial on a Diagram built for it alone."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from fixtures.kept_diagrams import kept_then_alone
from fixtures.synthetic import START, straight_reach_gmr

from lfd_drake.analysis import check
from lfd_drake.experiments.ch3_pick_and_place import run as ch3
from lfd_drake.experiments.ch3_pick_and_place import trial_diagram as pick_and_place_diagram
from lfd_drake.learning import Gmr
from lfd_drake.systems.controllers.tangential_normal_impedance import ImpedanceParameters
from lfd_drake.systems.humans import SampledReference

DIAGRAMS = Path(__file__).resolve().parents[3] / "diagrams"
TIME_RANGE = (0.0, 11.0)


@pytest.fixture(scope="module")
def config():
    return check.shortened(check.load(DIAGRAMS / "ch3_pick_and_place.yaml")[0], 0.8)


def _run(config, kind, trial):
    found = {}

    def probe(diagram, simulator):
        found["diagram"] = diagram

    return ch3.simulate_trial(config, kind, kind, probe=probe, **trial), found["diagram"]


def _kept_then_alone(first, second):
    return kept_then_alone(pick_and_place_diagram.KEPT, _run, first, second)


def _moved(gmr: Gmr, offset) -> Gmr:
    """``gmr`` with its mean path moved by ``offset`` (m) in the play plane."""
    return Gmr(gmr.weights, gmr.means + [*offset, 0.0], gmr.covariances)


def test_assisted_trials_share_a_diagram(config):
    gmr = _moved(straight_reach_gmr(), config.master_point(config.game.box_a) - START)
    soft = ImpedanceParameters.table_3_1("T<N", 1.0)
    stiff = ImpedanceParameters.table_3_1("N<T", 2.0)
    first = (config, "assisted", {"gmr_source": (gmr, TIME_RANGE), "impedance": soft})
    moved = _moved(gmr, (0.0, 0.01))
    second = (config, "assisted", {"gmr_source": (moved, TIME_RANGE), "impedance": stiff})
    log = _kept_then_alone(first, second)
    first_log, _ = _run(*first)
    assert np.isclose(log.position[0, 1] - first_log.position[0, 1], 0.01)  # its own start
    assert np.abs(log.series["commanded_force"] - first_log.series["commanded_force"]).max() > 0.1


def test_demonstrations_share_a_diagram(config):
    def reference(dy):  # in the slave's play plane, from box A
        times = np.linspace(0.0, 2.0, 201)
        start = np.asarray(config.game.box_a, dtype=float)
        return SampledReference(times, start + np.outer(times, [0.03, dy]))

    first = (config, "demonstration", {"reference": reference(0.0)})
    second = (config, "demonstration", {"reference": reference(0.02)})
    log = _kept_then_alone(first, second)
    first_log, _ = _run(*first)
    assert log.position[-1, 1] - first_log.position[-1, 1] > 0.005


def test_the_kind_is_what_shapes_the_diagram(config):
    kind = pick_and_place_diagram.kind_of
    assert kind(config, "assisted") == kind(replace(config, seed=2), "assisted")
    assert kind(config, "assisted") != kind(config, "demonstration")
    with pytest.raises(ValueError, match="kind must be one of"):
        pick_and_place_diagram.PickAndPlaceDiagram.build(config, "assisted_twice")
