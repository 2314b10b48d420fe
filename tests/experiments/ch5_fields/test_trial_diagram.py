"""The chapter 5 assisted trials run on one Diagram per trial kind: a trial on the kept
Diagram, after another trial with other fields, wire, damping, start and tremor phase, equals
the same trial on a Diagram built for it alone."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from fixtures.kept_diagrams import assert_same_log

from lfd_drake.experiments import load_experiment
from lfd_drake.experiments.ch5_fields import run as ch5
from lfd_drake.experiments.ch5_fields import trial_diagram as field_trial_diagram
from lfd_drake.systems.environment.walls import EnvironmentDamping

DIAGRAMS = Path(__file__).resolve().parents[3] / "diagrams"
DURATION = 1.2  # s: through the tremor's section, past the first wire samples


@pytest.fixture(scope="module")
def exp3():
    """Experiment 3 (tremor, section 2, wire) and fields learned from two demonstrations
    (seeds 0 and 1: different tremor phases, so different paths and wires)."""
    config, _ = load_experiment(DIAGRAMS / "ch5_exp3_tens.yaml")
    first, second = config.trials
    second = replace(
        second, environment_damping=5.0, start=(-0.115, -0.045), tangential_damping=40.0
    )
    demos = [ch5.demonstrate(config, np.random.default_rng(seed)) for seed in (0, 1)]
    fields = [
        ch5.learn_fields(demos[0], config, first.stiffness_scale),
        ch5.learn_fields(demos[1], config, second.stiffness_scale),
    ]
    return config, (first, second), fields


def _run(config, trial, fields, seed, tank=None):
    """The trial's log and, at its end, the wire monitor's farthest distance (m)."""
    found = {}

    def probe(diagram, simulator):
        found["diagram"], found["simulator"] = diagram, simulator

    log = ch5.simulate_assistance(
        config, trial, fields, np.random.default_rng(seed), tank, duration=DURATION, probe=probe
    )
    wire = found["diagram"].GetSubsystemByName("wire_loop")
    context = wire.GetMyContextFromRoot(found["simulator"].get_context())
    return log, float(wire.max_wire_distance_port.Eval(context)[0]), found["diagram"]


def test_a_trial_on_the_kept_diagram_equals_it_on_its_own(exp3):
    config, (first, second), fields = exp3
    tank = replace(config.tank, initial_level=3.0)  # J, and c_T = 40 from the trial
    field_trial_diagram.KEPT.clear()
    _, _, kept = _run(config, first, fields[0], seed=0)
    log, wire_distance, diagram = _run(config, second, fields[1], seed=1, tank=tank)
    assert diagram is kept  # the second trial ran on the first one's Diagram
    assert log.series["tank"][0, 0] == 3.0
    field_trial_diagram.KEPT.clear()
    alone, alone_wire_distance, own = _run(config, second, fields[1], seed=1, tank=tank)
    assert own is not kept
    assert_same_log(log, alone)
    assert wire_distance == alone_wire_distance
    assert log.outcome["wire_touches"] == alone.outcome["wire_touches"]
    # What the Context carried mattered: the first trial's values give another run.
    field_trial_diagram.KEPT.clear()
    other, other_wire_distance, _ = _run(config, replace(second, start=first.start), fields[0], 1)
    assert np.abs(other.position - log.position).max() > 1e-3
    assert other_wire_distance != wire_distance


def test_the_seed_sets_the_tremor_phase_in_the_context(exp3):
    config, (first, _), fields = exp3
    runs = [_run(config, first, fields[0], seed)[0] for seed in (3, 4, 3)]
    np.testing.assert_array_equal(runs[0].patient_force, runs[2].patient_force)
    assert np.abs(runs[0].patient_force - runs[1].patient_force).max() > 0.1  # N


def test_the_kind_is_what_shapes_the_diagram(exp3):
    config, (first, second), _ = exp3
    kind = field_trial_diagram.kind_of
    assert kind(config, first) == kind(config, second)
    assert kind(config, first) != kind(replace(config, friction=None), first)
    assert kind(config, first) != kind(config, replace(first, section_2_environment_damping=None))
    assert kind(config, first) == kind(replace(config, seed=1), first)  # a sweep's seeds share
    louder = replace(config.patient, tremor=replace(config.patient.tremor, amplitude=12.0))
    assert kind(config, first) == kind(replace(config, patient=louder), first)
    still = replace(config.patient, tremor=replace(config.patient.tremor, amplitude=0.0))
    assert kind(config, first) != kind(replace(config, patient=still), first)


def test_the_kept_diagrams_are_bounded(exp3, monkeypatch):
    config, (first, _), fields = exp3
    monkeypatch.setattr(field_trial_diagram.KEPT, "size", 2)
    field_trial_diagram.KEPT.clear()
    potential = ch5.bounded_field(fields[0].potential, config.safety)
    for step in (0.001, 0.002, 0.0005):
        other = replace(config, simulation=config.simulation.with_time_step(step))
        field_trial_diagram.assistance_diagram(other, first, fields[0], potential, config.tank)
    assert len(field_trial_diagram.KEPT) == 2


def test_environment_damping_is_checked():
    with pytest.raises(ValueError, match="damping must be ≥ 0"):
        EnvironmentDamping(-1.0)
    with pytest.raises(ValueError, match="section 2"):
        EnvironmentDamping(1.0, (0.0, -2.0))
