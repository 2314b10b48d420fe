"""Live tuning from Meshcat: a slider moved during a trial acts on the running controller,
and Stop ends the run (Meshcat on localhost)."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from lfd_drake.experiments import load_experiment
from lfd_drake.experiments.ch4_tnvic_gaps import run as ch4
from lfd_drake.experiments.ch5_fields import run as ch5
from lfd_drake.experiments.reference_path import SmoothPath, walk
from lfd_drake.learning.learned_models import TimedDemonstration, learn_field_model, learn_gmr_model
from lfd_drake.learning.potential_field import PotentialFieldParameters
from lfd_drake.station.field_assistance import bounded_field
from lfd_drake.station.live_tuning import StoppedFromMeshcat, Tunable, table_3_1_scale_tunable
from lfd_drake.station.visualization import TrialVisualizer, start_meshcat
from lfd_drake.systems.controllers.tangential_normal_impedance import (
    ImpedanceParameters,
    TangentialNormalImpedance,
)

DIAGRAMS = Path(__file__).resolve().parents[2] / "diagrams"
# A Stop click as the browser sends it (msgpack of {"type": "button", "name": "Stop"}).
STOP_CLICK = b"\x82\xa4type\xa6button\xa4name\xa4Stop"


class MovesSliders(TrialVisualizer):
    """Sets sliders (or presses Stop) as soon as a trial shows its controls."""

    def __init__(self, meshcat, settings=None, stop=False):
        super().__init__(meshcat)
        self.settings, self.stop = settings or {}, stop

    def tune(self, trial, tunables):
        super().tune(trial, tunables)
        for name, value in self.settings.items():
            self.meshcat.SetSliderValue(name, value)
        if self.stop:
            self.meshcat._InjectWebsocketMessage(STOP_CLICK)  # what a click in the page sends


@pytest.fixture(scope="module")
def meshcat():
    return start_meshcat()


@pytest.fixture(scope="module")
def ch4_setup():
    config, _ = load_experiment(DIAGRAMS / "ch4_tnvic_gaps.yaml")
    config = replace(config, simulation=replace(config.simulation, trial_duration=2.0))
    path = SmoothPath.through(config.game.path_waypoints)
    rng = np.random.default_rng(0)
    trials = []
    for _ in range(3):
        times, s = walk(path.length, lambda _: 0.06, 0.01)
        trials.append((times, path.at(s, 0.004 * rng.standard_normal() * np.sin(s / path.length))))
    model = learn_gmr_model(trials, range(1, 6))
    return config, (model.gmr, model.time_range)


def test_k_max_slider_caps_the_running_tnvic_stiffness(meshcat, ch4_setup):
    config, source = ch4_setup
    plain = ch4.simulate_trial(
        config,
        "a",
        "assisted",
        np.random.default_rng(1),
        gmr_source=source,
        visualizer=TrialVisualizer(meshcat),
    )
    tuned = ch4.simulate_trial(
        config,
        "a",
        "assisted",
        np.random.default_rng(1),
        gmr_source=source,
        visualizer=MovesSliders(meshcat, {"k_max (N/m)": 600.0}),
    )
    assert plain.series["stiffness"].max() > 1000.0  # the schedule alone goes well past 600
    assert tuned.series["stiffness"][1:].max() <= 600.0 + 1e-9
    assert tuned.tuning == [{"time_s": 0.0, "parameter": "k_max (N/m)", "value": 600.0}]
    assert plain.tuning == []


def test_field_sliders_relearn_the_potential_and_set_c_t(meshcat, reach):
    config, _ = load_experiment(DIAGRAMS / "ch5_exp1_reaching.yaml")
    demonstration = reach()
    times = np.linspace(0.0, 4.0, len(demonstration.positions))
    model = learn_field_model(
        [TimedDemonstration(times, demonstration)], PotentialFieldParameters(samples=60), 0.03
    )
    trial = ch5.TrialConfig(name="tuned", start=(-0.09, 0.01))
    log = ch5.simulate_assistance(
        config,
        trial,
        model,
        np.random.default_rng(0),
        visualizer=MovesSliders(meshcat, {"K_max (N/m)": 1500.0, "c_T (N s/m)": 55.0}),
        duration=0.5,
    )
    relearned = learn_field_model(
        model.demonstrations,
        PotentialFieldParameters(max_stiffness=1500.0, samples=60),
        0.03,
    )
    k = 20  # 20 ms in: the force on the robot is the relearned (bounded) field's at its position
    expected = bounded_field(relearned.potential, config.safety).force(log.position[k])
    np.testing.assert_allclose(log.series["potential_force"][k], expected, atol=1e-9)
    assert not np.allclose(
        log.series["potential_force"][k], model.potential.force(log.position[k]), atol=1e-3
    )
    assert {c["parameter"] for c in log.tuning} == {"K_max (N/m)", "c_T (N s/m)"}


def test_stop_button_ends_the_trial(meshcat, ch4_setup):
    config, source = ch4_setup
    with pytest.raises(StoppedFromMeshcat, match="trial 'a' at t = 0.00 s"):
        ch4.simulate_trial(
            config,
            "a",
            "assisted",
            np.random.default_rng(1),
            gmr_source=source,
            visualizer=MovesSliders(meshcat, stop=True),
        )


@pytest.mark.parametrize("ordering", ["T<N", "N<T"])
def test_s_slider_gives_the_table_3_1_set_at_the_new_scale(ordering):
    impedance = TangentialNormalImpedance(ImpedanceParameters.table_3_1(ordering, 2.0))
    (s_slider,) = table_3_1_scale_tunable(impedance)
    assert s_slider.value == pytest.approx(2.0)
    tuned, untouched = impedance.CreateDefaultContext(), impedance.CreateDefaultContext()
    s_slider.apply(tuned, 4.0)
    expected = ImpedanceParameters.table_3_1(ordering, 4.0)
    for name in ("mass", "damping", "stiffness"):
        np.testing.assert_allclose(
            getattr(impedance.get_parameters(tuned), name), getattr(expected, name)
        )
    # only that Context is tuned: the system and another Context keep S = 2
    assert impedance.get_parameters(untouched) == impedance.parameters
    assert impedance.parameters == ImpedanceParameters.table_3_1(ordering, 2.0)
    # the Context's per-axis discretisation follows
    reference = TangentialNormalImpedance(expected)
    ours = impedance.law._tuned.derived(impedance.law_context(tuned))
    theirs = reference.law._tuned.derived(reference.law_context(reference.CreateDefaultContext()))
    for axis, other in zip(ours, theirs, strict=True):
        for a, b in zip(axis, other, strict=True):
            np.testing.assert_allclose(a, b)


def test_tunable_values_outside_the_slider_are_rejected():
    with pytest.raises(ValueError, match="outside"):
        Tunable("k", 0.0, 1.0, 0.1, 2.0, lambda value: None)
