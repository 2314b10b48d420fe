"""The discrete step map's Jacobian (finite differences of one simulator step) against
Drake's ``FirstOrderTaylorApproximation`` (AutoDiffXd) where both apply, and ``lfd-drake
check`` on shipped and unstable loops."""

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml
from fixtures.synthetic import straight_reach_gmr
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    ConstantVectorSource,
    FirstOrderTaylorApproximation,
    MatrixGain,
)

from lfd_drake.analysis import check
from lfd_drake.analysis.stability import (
    AutoDiffStepMap,
    StepMap,
    get_state,
    loop_states,
    modes_of,
    set_state,
    step_map,
)
from lfd_drake.cli import main
from lfd_drake.experiments.ch3_pick_and_place import run as ch3
from lfd_drake.experiments.ch4_tnvic_gaps import run as ch4
from lfd_drake.experiments.common import therapist_reference
from lfd_drake.experiments.reference_path import SmoothPath
from lfd_drake.station.resources import MODELS
from lfd_drake.systems.controllers import tangential_normal_impedance as tn_impedance
from lfd_drake.systems.controllers.tangential_normal_impedance import (
    ImpedanceParameters,
    TangentialNormalImpedance,
)
from lfd_drake.systems.humans import Spring, SpringArrayPatient

IMPEDANCE_STATE = sum(size for _, size in tn_impedance.LAYOUT)

DIAGRAMS = Path(__file__).resolve().parents[2] / "diagrams"
H = 1e-3


def pd_on_the_quanser(stiffness: float, damping: float):
    """The discrete Quanser plant under joint PD by a MatrixGain: every system AutoDiff-able."""
    builder = DiagramBuilder()
    # Unsampled output ports: no abstract state, so Drake sees a purely discrete system.
    plant, _ = AddMultibodyPlant(
        MultibodyPlantConfig(time_step=H, use_sampled_output_ports=False), builder
    )
    Parser(plant).AddModels(str(MODELS / "quanser_rehab.urdf"))
    plant.Finalize()
    nq = plant.num_positions()
    gain = builder.AddSystem(MatrixGain(-np.hstack([stiffness * np.eye(nq), damping * np.eye(nq)])))
    builder.Connect(plant.get_state_output_port(), gain.get_input_port())
    builder.Connect(gain.get_output_port(), plant.get_applied_generalized_force_input_port())
    zero = builder.AddSystem(ConstantVectorSource(np.zeros(plant.num_actuators())))
    builder.Connect(zero.get_output_port(), plant.get_actuation_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant.SetPositionsAndVelocities(
        plant.GetMyMutableContextFromRoot(context), [0.3, 1.2, 0.4, -0.7]
    )
    return diagram, context


def impedance_on_a_spring(spring: float):
    """The T–N impedance whose patient force is a spring on its own desired position."""
    builder = DiagramBuilder()
    impedance = builder.AddSystem(
        TangentialNormalImpedance(ImpedanceParameters.table_3_1("T<N", 1.0), H)
    )
    spring_force = builder.AddSystem(MatrixGain(-spring * np.eye(2)))
    builder.Connect(impedance.desired_position_port, spring_force.get_input_port())
    builder.Connect(spring_force.get_output_port(), impedance.patient_force_port)
    for port, value in ((impedance.target_port, [0.0, 0.0]), (impedance.frame_port, [0.8, 0.6])):
        builder.Connect(builder.AddSystem(ConstantVectorSource(value)).get_output_port(), port)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    state = np.zeros(IMPEDANCE_STATE)  # no patient force seen yet, no fault
    state[:4] = [0.01, -0.02, 0.005, 0.03]  # x̃_TN, ẋ̃_TN
    state[4:6] = [0.01, 0.004]  # x_des
    impedance.GetMyMutableContextFromRoot(context).SetDiscreteState(state)
    return diagram, context


def impedance_with_the_child():
    """The T–N impedance with the chapter 3 child (a spring array, scalar-convertible) acting
    on its desired state, as if the master followed it exactly."""
    builder = DiagramBuilder()
    impedance = builder.AddSystem(
        TangentialNormalImpedance(ImpedanceParameters.table_3_1("N<T", 2.0), H)
    )
    child = builder.AddSystem(
        SpringArrayPatient((Spring((0.098, -0.0244), 14.0), Spring((-0.102, -0.1244), 14.0)), 5.0)
    )
    builder.Connect(impedance.desired_state_port, child.end_effector_state_port)
    builder.Connect(child.force_port, impedance.patient_force_port)
    for port, value in ((impedance.target_port, [0.02, 0.01]), (impedance.frame_port, [0.6, 0.8])):
        builder.Connect(builder.AddSystem(ConstantVectorSource(value)).get_output_port(), port)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    state = np.zeros(IMPEDANCE_STATE)  # no patient force seen yet, no fault
    state[:4] = [0.01, -0.02, 0.005, 0.03]  # x̃_TN, ẋ̃_TN
    state[4:8] = [0.03, 0.02, 0.1, -0.05]  # [x_des; ẋ_des]
    impedance.GetMyMutableContextFromRoot(context).SetDiscreteState(state)
    return diagram, context


@pytest.mark.parametrize(
    "loop",
    [
        lambda: pd_on_the_quanser(40.0, 2.0),
        lambda: impedance_on_a_spring(300.0),
        impedance_with_the_child,
    ],
)
def test_finite_difference_step_map_matches_drake_linearize(loop):
    diagram, context = loop()
    drake = FirstOrderTaylorApproximation(diagram, context).A()  # AutoDiffXd
    ours = StepMap(diagram, H).jacobian(context)
    assert drake.shape == ours.shape
    # The loop's states; the fault timer and start flag are logic, not dynamics.
    keep = loop_states(drake)
    np.testing.assert_array_equal(loop_states(ours), keep)
    drake, ours = drake[np.ix_(keep, keep)], ours[np.ix_(keep, keep)]
    np.testing.assert_allclose(ours, drake, atol=2e-6 * max(1.0, np.abs(drake).max()))
    assert np.abs(drake).max() > 0.5  # a real coupling, not a trivial map


def test_step_map_is_one_step_of_the_simulation():
    diagram, context = pd_on_the_quanser(40.0, 2.0)
    step = StepMap(diagram, H)
    after = step(0.0, get_state(context), context)
    from pydrake.systems.analysis import Simulator

    simulator = Simulator(diagram, context.Clone())
    simulator.AdvanceTo(H)
    np.testing.assert_array_equal(after, get_state(simulator.get_context()))
    other = context.Clone()
    set_state(other, after)
    np.testing.assert_array_equal(get_state(other), after)


def test_spectral_radius_sees_a_gain_too_high_for_the_rate():
    # Joint damping D with an explicit force at step h is stable only while D h / I < 2.
    stable = pd_on_the_quanser(40.0, 2.0)
    unstable = pd_on_the_quanser(40.0, 200.0)
    radii = []
    for diagram, context in (stable, unstable):
        step = StepMap(diagram, H)
        radii.append(modes_of("pd", step.jacobian(context), step.names, 0.0, H, {}).spectral_radius)
    assert radii[0] < 1.0 < radii[1]


def test_loop_states_drop_what_feeds_or_is_fed_by_nothing():
    a = np.array([[0.5, 0.2, 0.0, 0.0], [0.1, 0.5, 0.0, 0.0], [0.3, 0.0, 1.0, 0.0], [0, 0, 0, 2.0]])
    np.testing.assert_array_equal(loop_states(a), [0, 1])


def _demonstration_modes(stiffness, damping, duration=1.0):
    config, _ = check.load(DIAGRAMS / "ch3_pick_and_place.yaml")
    config = replace(
        check.shortened(config, duration),
        therapist=replace(config.therapist, stiffness=stiffness, damping=damping),
    )
    reference = therapist_reference(
        config.therapist,
        SmoothPath.through(config.game.path_waypoints),
        [],
        H,
        np.random.default_rng(0),
    )
    found = []
    check.linearise_trial(
        found,
        "demonstration",
        duration,
        config.simulation,
        {"therapist": [stiffness, damping]},
        lambda probe: ch3.simulate_trial(
            config, "x", "demonstration", reference=reference, probe=probe
        ),
    )
    return [check.verdict(m) for m in found]


@pytest.mark.slow
def test_check_passes_the_shipped_therapist_and_flags_tenfold_damping():
    shipped = _demonstration_modes(600.0, 15.0)
    assert all(v["stable"] for v in shipped)
    assert max(v["spectral_radius"] for v in shipped) < 0.999
    tenfold = _demonstration_modes(600.0, 150.0)
    assert not tenfold[0]["stable"]
    # At the start, at rest: a mode at the step rate (λ < −1) is what chattered.
    assert tenfold[0]["spectral_radius"] > 1.1
    assert tenfold[0]["dominant_mode"]["frequency_Hz"] > 400.0
    text, ok = check.report(tenfold)
    assert not ok and "UNSTABLE: demonstration at t = 0.000 s" in text and "150.0" in text


@pytest.fixture(scope="module")
def short_ch4(tmp_path_factory):
    data = yaml.safe_load((DIAGRAMS / "ch4_tnvic_gaps.yaml").read_text())
    data["simulation"]["trial_duration"] = 3.0
    data["demonstrations"] = 2
    path = tmp_path_factory.mktemp("check") / "ch4_short.yaml"
    path.write_text(yaml.safe_dump(data))
    return path, data


@pytest.mark.slow
def test_cli_check_passes_the_chapter_4_loops(short_ch4, capsys):
    code = main(["check", str(short_ch4[0]), "--json"])
    report = json.loads(capsys.readouterr().out)
    assert code == 0 and report["stable"] is True
    loops = {p["loop"] for p in report["points"]}
    assert any("demonstration" in loop for loop in loops)
    assert any("assisted" in loop for loop in loops) and any("worst_case" in loop for loop in loops)
    assert all(p["spectral_radius"] < 1.0 for p in report["points"])


@pytest.mark.slow
def test_cli_check_flags_a_pid_too_stiff_for_the_rate(short_ch4, tmp_path, capsys):
    data = dict(short_ch4[1])
    data["controller"] = {**data["controller"]}
    data["controller"]["pid"] = {**data["controller"]["pid"], "derivative": 3000.0}
    path = tmp_path / "ch4_stiff.yaml"
    path.write_text(yaml.safe_dump(data))
    code = main(["check", str(path)])
    out = capsys.readouterr().out
    assert code == 1
    assert "UNSTABLE: assisted (TNVIC, position PID)" in out and "3000.0" in out


class _Probed(Exception):
    pass


def _jacobians_along(simulate, at: float = 0.3):
    """Both Jacobians of one step of an experiment's own Diagram at ``at`` s into a trial."""
    found = {}

    def probe(diagram, simulator):
        simulator.AdvanceTo(at)
        context = simulator.get_context()
        drake = step_map(diagram, H)
        assert isinstance(drake, AutoDiffStepMap)  # every system of the loop converts
        found["drake"] = drake.jacobian(context)
        found["ours"] = StepMap(diagram, H).jacobian(context)
        found["names"] = drake.names
        raise _Probed

    with pytest.raises(_Probed):
        simulate(probe)
    return found["drake"], found["ours"], found["names"]


def _ch3_config():
    return check.shortened(check.load(DIAGRAMS / "ch3_pick_and_place.yaml")[0], 1.0)


def _ch4_config():
    return check.shortened(check.load(DIAGRAMS / "ch4_tnvic_gaps.yaml")[0], 1.0)


def _reference(config, waypoints):
    return therapist_reference(
        config.therapist, SmoothPath.through(waypoints), [], H, np.random.default_rng(0)
    )


def _ch5_release_right(probe):
    from lfd_drake.experiments.ch5_fields import run as ch5
    from lfd_drake.station.field_assistance import bounded_field

    config = check.load(DIAGRAMS / "ch5_exp1_reaching.yaml")[0]
    (trial,) = [t for t in config.trials if t.name == "release_right"]
    fields = ch5.learn_fields(ch5.demonstrate(config, np.random.default_rng(0)), config)
    potential = bounded_field(fields.potential, config.safety)
    rng = np.random.default_rng(0)
    return ch5.simulate_assistance(config, trial, fields, rng, potential=potential, probe=probe)


EXPERIMENT_LOOPS = {
    "ch3 child alone": lambda probe: ch3.simulate_trial(
        _ch3_config(), "x", "child_alone", probe=probe
    ),
    "ch3 demonstration (therapist, DFR)": lambda probe: ch3.simulate_trial(
        _ch3_config(),
        "x",
        "demonstration",
        reference=_reference(_ch3_config(), _ch3_config().game.path_waypoints),
        probe=probe,
    ),
    "ch3 assisted (T–N impedance)": lambda probe: ch3.simulate_trial(
        _ch3_config(),
        "x",
        "assisted",
        gmr_source=(straight_reach_gmr(), (0.0, 11.0)),
        impedance=ImpedanceParameters.table_3_1("N<T", 2.0),
        probe=probe,
    ),
    "ch4 demonstration": lambda probe: ch4.simulate_trial(
        _ch4_config(),
        "x",
        "demonstration",
        np.random.default_rng(0),
        reference=_reference(_ch4_config(), _ch4_config().game.path_waypoints),
        probe=probe,
    ),
    "ch4 assisted (TNVIC, PID)": lambda probe: ch4.simulate_trial(
        _ch4_config(),
        "x",
        "assisted",
        np.random.default_rng(0),
        gmr_source=(straight_reach_gmr(), (0.0, 11.0)),
        probe=probe,
    ),
    "ch5 assisted (fields, tank, monitors)": _ch5_release_right,
}


@pytest.mark.parametrize("loop", EXPERIMENT_LOOPS)
def test_drake_autodiff_step_map_matches_finite_differences_on_the_experiments(loop):
    """The shipped Diagrams convert to AutoDiffXd whole (plant, humans, adapters, GMR source,
    T–N impedance or TNVIC, PIDs with their continuous integrals, the learned fields and the
    tank, monitors, loggers), and Drake's derivative of one step equals the finite-difference
    one."""
    drake, ours, names = _jacobians_along(EXPERIMENT_LOOPS[loop])
    keep = loop_states(drake)
    np.testing.assert_array_equal(loop_states(ours), keep)
    drake, ours = drake[np.ix_(keep, keep)], ours[np.ix_(keep, keep)]
    np.testing.assert_allclose(ours, drake, atol=1e-5 * max(1.0, np.abs(drake).max()))
    assert np.abs(drake - np.eye(len(keep))).max() > 1e-3  # a real coupling
    # The controllers' own states are in the loop, not only the plant's.
    controller = {"TNVIC": "tnvic", "T–N": "tangential_normal_impedance"}
    for word, system in controller.items():
        if word in loop:
            assert any(names[i].startswith(system) for i in keep)


@pytest.mark.slow
def test_check_judges_chapter_5_along_the_way_and_writes_its_results(tmp_path):
    """Along a chapter 5 trial no mode grows faster than the field's own flow (|λ| ≤
    exp(h · 10 /s)); at rest ρ < 1. Before the tank's smoothed switches were made monotone, the
    start of release_right had |λ| = 1.107 (a negative damping inside the power band). The
    Lyapunov runs of the trial's fields are written beside the verdicts."""
    from lfd_drake.analysis.progress import Progress

    config, _ = check.load(DIAGRAMS / "ch5_exp1_reaching.yaml")
    config = config.with_trials(["release_right"])
    told = []
    Progress.to(told.append)
    try:
        modes, storages = check.check_experiment(config)
    finally:
        Progress.to(None)
    # It says where it is as it goes: each loop and each controller's storage runs.
    assert told[0].startswith("linearising demonstration")
    assert told[-1].startswith("linearising assisted release_right")
    assert "Lyapunov storage runs: fields and tank, release_right" in told
    verdicts = [check.verdict(m) for m in modes]
    assisted = [v for v in verdicts if v["loop"].startswith("assisted release_right")]
    assert [v["judged"] for v in assisted] == [False, False, False, False, True]
    assert all(v["stable"] for v in verdicts)
    assert assisted[0]["time_s"] == 0.0 and assisted[0]["spectral_radius"] < 1.0
    assert max(v["spectral_radius"] for v in assisted) <= np.exp(H * check.FLOW_GROWTH)
    methods = {m.loop.split(" (")[0]: m.parameters["jacobian"] for m in modes}
    assert methods == {
        "demonstration": "AutoDiffXd",
        "assisted release_right": "AutoDiffXd",
    }
    text, ok = check.lyapunov_report(storages)
    assert ok and "fields and tank, release_right" in text
    written = check.write_results(tmp_path, verdicts, storages, check.MARGIN, True)
    document = json.loads((tmp_path / "stability.json").read_text())
    assert written == ["stability.json", "lyapunov_storage.png"]
    assert document["stable"] and document["lyapunov"]["non_increasing"]
    assert (
        len(document["lyapunov"]["runs"]) == 3
        and (tmp_path / "lyapunov_storage.png").stat().st_size > 1000
    )


def test_a_mode_oscillates_at_most_at_nyquist_and_a_fast_decay_is_not_an_oscillation():
    """A step map at h = 1 ms: a real λ = 0.01 is a decay of 4605 /s (natural frequency 733 Hz,
    above the 500 Hz Nyquist frequency) that does not oscillate; λ = −0.5 flips sign each step:
    the Nyquist frequency itself; a complex pair oscillates below it."""
    from lfd_drake.analysis.stability import LoopModes

    pair = 0.9 * np.exp(1j * np.pi / 4)
    modes = LoopModes(
        "toy", 0.0, 0.9, np.array([0.01, -0.5, pair, np.conj(pair)]), [], 1e-3
    ).modes()
    assert modes[0]["frequency_Hz"] == pytest.approx(np.log(100.0) / 1e-3 / (2 * np.pi))
    assert modes[0]["frequency_Hz"] > 500.0 and modes[0]["oscillation_Hz"] == 0.0
    assert modes[0]["damping"] == pytest.approx(1.0)
    assert modes[1]["oscillation_Hz"] == pytest.approx(500.0)
    assert modes[2]["oscillation_Hz"] == pytest.approx(125.0)  # π/4 per step
    assert all(m["oscillation_Hz"] <= 500.0 + 1e-9 for m in modes)


def test_check_names_each_mode_as_a_discrete_loop_has_it():
    """A real λ in (0, 1) is a decay with its time constant, a real negative λ flips sign
    every step (at the 500 Hz Nyquist frequency of a 1 ms loop, never above), a complex pair
    oscillates below Nyquist; none is called a frequency above 500 Hz."""
    from lfd_drake.analysis.check import MODE_LEGEND, _mode
    from lfd_drake.analysis.stability import LoopModes

    pair = 0.9 * np.exp(1j * np.pi / 4)
    modes = LoopModes("toy", 0.0, 0.9, np.array([0.01, -0.5, pair, 0.99, 0.0]), [], 1e-3).modes()
    words = [_mode(m, 1e-3) for m in modes]
    assert words[0] == "real λ=0.01: decays, τ=0.217 ms"  # −h/ln 0.01
    assert words[1] == "real λ=-0.5: flips sign each step (500 Hz)"
    assert words[2] == "|λ|=0.9: oscillates 125 Hz, ζ=0.13"
    assert words[3] == "real λ=0.99: decays, τ=99.5 ms"
    assert words[4] == "λ = 0: gone in one step"
    assert "Nyquist frequency 1/2h" in MODE_LEGEND
