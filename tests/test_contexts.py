"""Two Contexts of one Diagram, stepped alternately, give the results of separate runs: no
system keeps a value outside its Context that one run could leave for the other (the
kinematics are cache entries of each Context, the kernel keeps nothing between calls), and
tunables tuned in one Context stay in it."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from fixtures.synthetic import straight_reach_gmr
from pydrake.systems.analysis import Simulator

from lfd_drake.analysis import check
from lfd_drake.analysis.stability import get_state
from lfd_drake.experiments.ch4_tnvic_gaps import run as ch4
from lfd_drake.experiments.ch5_fields import run as ch5
from lfd_drake.station.field_assistance import bounded_field

DIAGRAMS = Path(__file__).resolve().parents[1] / "diagrams"
STEPS = 400  # 0.4 s at 1 kHz


class _Built(Exception):
    pass


def _diagram_and_start(simulate):
    """An experiment's own Diagram and its initialised start Context."""
    found = {}

    def probe(diagram, simulator):
        found["diagram"], found["start"] = diagram, simulator.get_context().Clone()
        raise _Built

    with pytest.raises(_Built):
        simulate(probe)
    return found["diagram"], found["start"]


def _tnvic_trial(probe):
    config = check.shortened(check.load(DIAGRAMS / "ch4_tnvic_gaps.yaml")[0], 1.0)
    source = (straight_reach_gmr(), (0.0, 11.0))
    rng = np.random.default_rng(0)
    return ch4.simulate_trial(config, "x", "assisted", rng, gmr_source=source, probe=probe)


def _field_trial(probe):
    config = check.load(DIAGRAMS / "ch5_exp1_reaching.yaml")[0]
    fields = ch5.learn_fields(ch5.demonstrate(config, np.random.default_rng(0)), config)
    potential = bounded_field(fields.potential, config.safety)
    rng = np.random.default_rng(0)
    trial = config.trials[0]
    return ch5.simulate_assistance(config, trial, fields, rng, potential=potential, probe=probe)


def _run_alone(diagram, context):
    simulator = Simulator(diagram, context.Clone())
    simulator.Initialize()
    simulator.AdvanceTo(STEPS * 1e-3)
    return get_state(simulator.get_context())


def _alternately_as_alone(diagram, contexts):
    """Step a Simulator per Context in turn, 1 ms at a time; assert each ends as its own run
    alone would; return the runs' end states."""
    alone = [_run_alone(diagram, context) for context in contexts]
    together = [Simulator(diagram, context.Clone()) for context in contexts]
    for simulator in together:
        simulator.Initialize()
    for k in range(1, STEPS + 1):
        for simulator in together:
            simulator.AdvanceTo(k * 1e-3)
    for simulator, reference in zip(together, alone, strict=True):
        np.testing.assert_array_equal(get_state(simulator.get_context()), reference)
    return alone


@pytest.mark.parametrize("simulate", [_tnvic_trial, _field_trial], ids=["tnvic", "fields"])
def test_two_contexts_stepped_alternately_match_separate_runs(simulate):
    diagram, start = _diagram_and_start(simulate)
    other = start.Clone()
    plant = diagram.GetSubsystemByName("station").GetSubsystemByName("plant")
    plant_context = plant.GetMyMutableContextFromRoot(other)
    # The second run starts elsewhere: the plant's first joint turned by 0.05 rad.
    plant.SetPositions(plant_context, plant.GetPositions(plant_context) + [0.05, 0.0])
    alone = _alternately_as_alone(diagram, [start, other])
    assert np.abs(alone[0] - alone[1]).max() > 1e-3  # two different runs


def _tune_tnvic(diagram, context):
    tnvic = diagram.GetSubsystemByName("tnvic")
    own = tnvic.GetMyMutableContextFromRoot(context)
    tnvic.set_parameters(own, replace(tnvic.get_parameters(own), max_stiffness=400.0))


def _tune_fields(diagram, context):
    velocity = diagram.GetSubsystemByName("velocity_field")
    own = velocity.GetMyMutableContextFromRoot(context)
    velocity.set_parameters(own, replace(velocity.get_parameters(own), tangential_damping=60.0))


@pytest.mark.parametrize(
    "simulate, tune",
    [(_tnvic_trial, _tune_tnvic), (_field_trial, _tune_fields)],
    ids=["tnvic", "fields"],
)
def test_parameters_tuned_in_one_context_stay_in_it(simulate, tune):
    """The tunables are Context parameters: a Context tuned before its run gives the tuned
    run, its twin the untuned one, stepped alternately or alone; the systems keep their
    defaults."""
    diagram, start = _diagram_and_start(simulate)
    tuned = start.Clone()
    tune(diagram, tuned)
    alone = _alternately_as_alone(diagram, [start, tuned])
    assert np.abs(alone[0] - alone[1]).max() > 1e-6  # the tuning changed the run
    assert np.array_equal(_run_alone(diagram, start), alone[0])  # the systems kept defaults
