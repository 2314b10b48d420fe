"""A corpus of bad inputs: experiment files, model files, demonstration logs and command-line
paths and options. Each must end, within seconds, in one line on stderr that says what is
wrong, and exit code 2: never a traceback, a hang or a silent run."""

from __future__ import annotations

import faulthandler
import fcntl
import io
import json
import sys
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest
import yaml

from lfd_drake.cli import main
from lfd_drake.experiments import DIAGRAMS
from lfd_drake.io import save_model
from lfd_drake.learning.learned_models import TimedDemonstration, learn_field_model, learn_gmr_model
from lfd_drake.learning.potential_field import PotentialFieldParameters

NAN, INF = float("nan"), float("inf")


def _set(data, dotted: str, value) -> None:
    *parents, last = dotted.split(".")
    for key in parents:
        data = data[int(key)] if isinstance(data, list) else data[key]
    if isinstance(data, list):
        data[int(last)] = value
    else:
        data[last] = value


SCHEME = "simulation.simulator_config.integration_scheme"
# (experiment file, dotted key, value, what the message must say)
EXPERIMENT_VALUES = [
    ("ch5_exp1_reaching", "simulation.plant_config.time_step", INF, "time_step: inf is not a"),
    ("ch5_exp1_reaching", "simulation.plant_config.time_step", 1e-9, "time_step: 1e-09 is outside"),
    ("ch5_exp1_reaching", "simulation.plant_config.time_step", 0.5, "time_step: 0.5 is outside"),
    ("ch5_exp1_reaching", "simulation.plant_config.time_step", 0.0, "time_step"),
    ("ch5_exp1_reaching", "simulation.plant_config.time_step", -0.001, "time_step"),
    ("ch5_exp1_reaching", "simulation.plant_config.time_step", "fast", "expected a number"),
    (
        "ch5_exp1_reaching",
        "simulation.plant_config.time_stp",
        0.001,
        "Drake's MultibodyPlantConfig",
    ),
    ("ch5_exp1_reaching", "simulation.plant_config", 0.001, "plant_config: expected a mapping"),
    ("ch5_exp1_reaching", "simulation.time_step", 0.001, "now simulation.plant_config.time_step"),
    ("ch5_exp1_reaching", "simulation.integrator", "euler", "now simulation.simulator_config"),
    ("ch5_exp1_reaching", "simulation.simulator_config.start_time", 1.0, "start_time: 1 is out"),
    ("ch5_exp1_reaching", "simulation.simulator_config.max_step_size", 0.0, "max_step_size: 0"),
    ("ch5_exp1_reaching", "simulation.simulator_config.use_error_control", 1, "true or false"),
    (
        "ch5_exp1_reaching",
        "simulation.visualization_config.publish_periode",
        0.1,
        "did you mean 'publish_period'",
    ),
    (
        "ch5_exp1_reaching",
        "simulation.visualization_config.publish_period",
        0.0,
        "publish_period: 0 is outside",
    ),
    (
        "ch5_exp1_reaching",
        "simulation.visualization_config.publish_contacts",
        "no",
        "true or false",
    ),
    (
        "ch5_exp1_reaching",
        "simulation.visualization_config.default_illustration_color",
        {"rgba": [2.0, 0, 0, 1]},
        "default_illustration_color.rgba: Rgba values must be within",
    ),
    (
        "ch5_exp1_reaching",
        "simulation.visualization_config.default_illustration_color",
        {"rgb": [1, 0, 0]},
        "not a key of Drake's Rgba",
    ),
    ("ch5_exp1_reaching", "simulation.trial_duration", 1e9, "trial_duration: 1e+09 is outside"),
    ("ch5_exp1_reaching", "simulation.trial_duration", INF, "trial_duration"),
    ("ch5_exp1_reaching", "simulation.trial_duration", NAN, "trial_duration"),
    ("ch5_exp1_reaching", "simulation.trial_duration", 0.0, "trial_duration"),
    ("ch5_exp1_reaching", SCHEME, "rk45", "unknown integrator 'rk45'"),
    ("ch5_exp1_reaching", SCHEME, 3, "integration_scheme: expected a string"),
    ("ch5_exp1_reaching", "tank.capacity", 1e12, "tank.capacity: 1e+12 is outside"),
    ("ch5_exp1_reaching", "tank.capacity", 0.0, "capacity"),
    ("ch5_exp1_reaching", "tank.initial_level", 30.0, "initial_level"),
    ("ch5_exp1_reaching", "tank.tangential_damping", -1.0, "damping"),
    ("ch5_exp1_reaching", "tank.normal_damping", NAN, "normal_damping: nan is not a finite"),
    ("ch5_exp1_reaching", "tank.tank_band", INF, "tank_band"),
    ("ch5_exp1_reaching", "tank.gamma_law", "exact", "gamma_law"),
    ("ch5_exp1_reaching", "trials.0.environment_damping", NAN, "trials[0].environment_damping"),
    ("ch5_exp1_reaching", "compare_without_friction", ["release_B"], "no trial named 'release_B'"),
    ("ch5_exp1_reaching", "friction", None, "compare_without_friction: needs friction"),
    ("ch5_exp1_reaching", "friction.static", 0.01, "friction static (0.01) must be ≥ coulomb"),
    ("ch5_exp1_reaching", "friction.smoothing_speed", 0.0, "friction smoothing_speed must be > 0"),
    ("ch5_exp1_reaching", "criteria.final_speed_within", 1.5, "final_speed_within must be in"),
    ("ch5_exp1_reaching", "trials.0.environment_damping", -5.0, "environment_damping: -5 is"),
    ("ch5_exp1_reaching", "demonstration_environment_damping", -1.0, "outside the allowed"),
    ("ch5_exp1_reaching", "patient.springs.0.stiffness", -1.5, "springs[0].stiffness: -1.5"),
    ("ch5_exp1_reaching", "patient.springs.0.stiffness", 0.0, "springs[0].stiffness: 0 is"),
    ("ch5_exp1_reaching", "patient.springs.0.rest_length", -0.1, "springs[0].rest_length"),
    ("ch5_exp1_reaching", "patient.springs.0.anchor", [5.0, 0.0], "anchor[0]: 5 is outside"),
    ("ch5_exp1_reaching", "patient.springs.0.anchor", [0.0], "anchor: expected 2 values"),
    ("ch5_exp1_reaching", "patient.arm_damping", -2.0, "patient.arm_damping: -2"),
    ("ch5_exp1_reaching", "patient.springs", [], "springs"),
    ("ch5_exp1_reaching", "goal_radius", -0.01, "goal_radius: -0.01 is outside"),
    ("ch5_exp1_reaching", "goal_radius", NAN, "goal_radius: nan is not a finite"),
    ("ch5_exp1_reaching", "goal_radius", 0.0, "goal_radius: 0 is outside"),
    ("ch5_exp1_reaching", "learning.samples", 10**9, "learning.samples: 1e+09 is outside"),
    ("ch5_exp1_reaching", "learning.samples", 1, "learning.samples: 1 is outside"),
    ("ch5_exp1_reaching", "learning.samples", 2.5, "learning.samples: expected an integer"),
    ("ch5_exp1_reaching", "learning.sigma", 0.0, "learning.sigma: 0 is outside"),
    ("ch5_exp1_reaching", "learning.min_stiffness", -200.0, "learning.min_stiffness: -200"),
    ("ch5_exp1_reaching", "learning.min_stiffness", 700.0, "above learning.max_stiffness"),
    ("ch5_exp1_reaching", "learning.lim", -0.03, "learning.lim: -0.03 is outside"),
    ("ch5_exp1_reaching", "therapist.stiffness", -2500.0, "therapist.stiffness: -2500"),
    ("ch5_exp1_reaching", "therapist.damping", -100.0, "therapist.damping: -100"),
    ("ch5_exp1_reaching", "therapist.max_force", 0.0, "therapist.max_force: 0 is outside"),
    ("ch5_exp1_reaching", "therapist.cruise_speed", 50.0, "cruise_speed: 50 is outside"),
    ("ch5_exp1_reaching", "trials.1.name", "release_A", "'release_A' is used twice"),
    ("ch5_exp1_reaching", "trials", [], "give at least one trial"),
    ("ch5_exp1_reaching", "trials.0.start", [0.1], "trials[0].start: expected 2 values"),
    ("ch5_exp1_reaching", "trials.0.start", [0.1, "far"], "trials[0].start[1]: expected a"),
    ("ch5_exp1_reaching", "trials.0.stiffness_scale", 0.0, "stiffness_scale: 0 is outside"),
    ("ch5_exp1_reaching", "trials.0.tangential_damping", -1.0, "tangential_damping: -1"),
    ("ch5_exp1_reaching", "seed", -1, "seed: -1 is outside"),
    ("ch5_exp1_reaching", "seed", True, "seed: expected an integer"),
    ("ch5_exp1_reaching", "path_waypoints", [[0.0, 0.0]], "at least two points"),
    ("ch5_exp1_reaching", "path_waypoints.0", [100.0, 0.0], "path_waypoints[0][0]: 100 is"),
    ("ch5_exp1_reaching", "criteria.passivity_tolerance_J", -1.0, "passivity_tolerance_J"),
    ("ch5_exp1_reaching", "criteria.all_reach_goal", "yes", "expected true or false"),
    ("ch5_exp1_reaching", "experiment", "ch9", "unknown experiment 'ch9'"),
    ("ch5_exp1_reaching", "tank.capcity", 20.0, "tank.capcity: unknown key"),
    ("ch5_exp1_reaching", "simulation", [1, 2], "simulation: expected a mapping"),
    ("ch5_exp2_wire_loop", "wire_loop_radius", -0.01, "wire_loop_radius: -0.01 is outside"),
    ("ch5_exp3_tens", "patient.tremor.frequency", NAN, "tremor.frequency: nan is not a finite"),
    ("ch5_exp3_tens", "patient.tremor.direction", [0.0, 0.0], "must not be the zero vector"),
    ("ch5_exp3_tens", "patient.tremor.amplitude", -1.0, "tremor.amplitude: -1 is outside"),
    ("ch5_exp3_tens", "patient.tremor.active_below_x1", INF, "active_below_x1: inf"),
    ("ch4_tnvic_gaps", "tnvic.max_stiffness", -1.0, "max_stiffness"),
    ("ch4_tnvic_gaps", "tnvic.time_constant", 0.0, "time_constant"),
    ("ch4_tnvic_gaps", "tnvic.max_patient_force", NAN, "max_patient_force"),
    ("ch4_tnvic_gaps", "learning.k_min", 13, "learning.k_min: 13 is above learning.k_max"),
    ("ch4_tnvic_gaps", "learning.k_max", 1000, "learning.k_max: 1000 is outside"),
    ("ch4_tnvic_gaps", "learning.k_min", 0, "learning.k_min: 0 is outside"),
    ("ch4_tnvic_gaps", "learning.sample_period", 0.0, "learning.sample_period: 0 is outside"),
    ("ch4_tnvic_gaps", "game.goal_radius", -1.0, "game.goal_radius: -1 is outside"),
    ("ch4_tnvic_gaps", "game.gaps.C.width", 0.0, "game.gaps.C.width: 0 is outside"),
    ("ch4_tnvic_gaps", "game.gaps.C.wall_angle_deg", 1e6, "wall_angle_deg: 1e+06 is outside"),
    ("ch4_tnvic_gaps", "game.gaps.C.centre", [NAN, 0.0], "game.gaps.C.centre[0]: nan"),
    ("ch4_tnvic_gaps", "demonstrations", 10**6, "demonstrations: 1e+06 is outside"),
    ("ch4_tnvic_gaps", "assisted_trials", 0, "assisted_trials: 0 is outside"),
    ("ch4_tnvic_gaps", "patient.tremor.frequency", INF, "patient.tremor.frequency: inf"),
    ("ch4_tnvic_gaps", "patient.tremor.direction", [0.0, 0.0], "must not be the zero vector"),
    ("ch4_tnvic_gaps", "controller.pid.proportional", -1.0, "proportional must be ≥ 0"),
    ("ch4_tnvic_gaps", "worst_case_force", -10.0, "worst_case_force: -10 is outside"),
    ("ch4_tnvic_gaps", "patient.max_force", 1e9, "patient.max_force: 1e+09 is outside"),
    ("ch4_tnvic_gaps", "therapist.variability.free", 5.0, "variability.free: 5 is outside"),
    ("ch4_tnvic_gaps", "learning.covariance", "approx", "learning.covariance"),
    ("ch5_exp1_reaching", "safety", {"force_sensor_range": 1e9}, "force_sensor_range: 1e+09"),
    ("ch5_exp1_reaching", "safety", {"hold_time": 1e6}, "safety.hold_time: 1e+06 is outside"),
    (
        "ch5_exp1_reaching",
        "faults",
        [{"signal": "end_effector_velocity", "start": 1.0, "duration": 1e9, "value": 0.0}],
        "faults[0].duration: 1e+09 is outside",
    ),
    (
        "ch5_exp1_reaching",
        "faults",
        [{"signal": "end_effector_velocity", "start": 25.0, "duration": 0.1, "value": 0.0}],
        "faults[0].start: 25 s is not inside the trial",
    ),
    (
        "ch5_exp1_reaching",
        "faults",
        [{"signal": "end_effector_velocity", "start": 1.0, "duration": 0.1, "kind": "drift"}],
        "faults[0]: kind must be one of",
    ),
    (
        "ch5_exp1_reaching",
        "faults",
        [
            {
                "signal": "end_effector_position",
                "start": 1.0,
                "duration": 0.1,
                "value": 5.0,
                "kind": "delayed",
            }
        ],
        "faults[0]: a delayed reading's value is its delay in s",
    ),
    (
        "ch4_tnvic_gaps",
        "faults",
        [
            {
                "signal": "patient_force",
                "start": 1.0,
                "duration": 0.1,
                "value": float("nan"),
                "kind": "offset",
            }
        ],
        "faults[0]: an offset's value must be finite",
    ),
    (
        "ch4_tnvic_gaps",
        "faults",
        [
            {"signal": "patient_force", "start": 0.001 * i, "duration": 0.001, "value": 0.0}
            for i in range(10_000)
        ],
        "faults: 10000 faults; a file may inject at most 100",
    ),
    (
        "ch5_exp1_reaching",
        "simulation.simulator_config.target_realtime_rate",
        1e-6,
        "target_realtime_rate: 1e-06 is neither 0",
    ),
    (
        "ch4_tnvic_gaps",
        "simulation.simulator_config.target_realtime_rate",
        100.0,
        "target_realtime_rate: 100 is neither 0",
    ),
    ("ch3_pick_and_place", "teleoperation.max_force", -1.0, "teleoperation.max_force: -1"),
    ("ch3_pick_and_place", "transparency.duration", 1e9, "transparency.duration: 1e+09"),
    ("ch3_pick_and_place", "child.springs.0.stiffness", -14.0, "child.springs[0].stiffness"),
    ("ch3_pick_and_place", "table_3_1.scales", [0.0], "table_3_1.scales must be > 0"),
    ("ch3_pick_and_place", "game.box_half_size", 0.0, "game.box_half_size: 0 is outside"),
    ("ch3_pick_and_place", "transparency.wall_stiffness", -5.0, "wall_stiffness: -5 is"),
    # Positions the robot cannot reach, refused when the file is read, naming the key (before,
    # 10 s into the run: "position [np.float64(-0.1), np.float64(1.0)] is outside ...").
    ("ch5_exp1_reaching", "trials.1.start", [-0.1, 1.0], "trials[1].start: (-0.1, 1) m is"),
    ("ch5_exp1_reaching", "path_waypoints.0", [0.9, 0.0], "path_waypoints[0]: (0.9, 0) m"),
    ("ch4_tnvic_gaps", "game.goal", [0.0, -1.5], "game.goal: (0, -1.5) m is outside the reach"),
]

# (name, YAML text or bytes, what the message must say)
_BOMB = "\n".join(
    ['a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    + [
        f"{n}: &{n} [" + ",".join([f"*{p}"] * 9) + "]"
        for p, n in zip("abcdefgh", "bcdefghi", strict=True)
    ]
)
_CH5 = (DIAGRAMS / "ch5_exp1_reaching.yaml").read_text()
EXPERIMENT_TEXTS = [
    ("duplicate_top_key", _CH5.replace("seed: 0\n", "seed: 0\nseed: 1\n"), "key 'seed' appears"),
    (
        "duplicate_nested_key",
        _CH5.replace("  capacity: 20.0\n", "  capacity: 20.0\n  capacity: 30.0\n"),
        "key 'capacity' appears twice",
    ),
    ("alias_bomb", _BOMB + "\nexperiment: ch5_exp1_reaching\n", "expand to more than"),
    ("unclosed_list", "experiment: ch5_exp1_reaching\nseed: [1, 2\n", "not valid YAML"),
    ("top_level_list", "- 1\n- 2\n", "expected a mapping at the top level"),
    ("empty", "", "expected a mapping at the top level"),
    ("exponent_as_text", _CH5.replace("time_step: 0.001", "time_step: 1e-3"), "exponent"),
    ("latin1", "experiment: caf\xe9\n".encode("latin-1"), "not a UTF-8 text file"),
    ("huge", "# " + "x" * 1_100_000 + "\n", "an experiment file is at most"),
    ("no_experiment_key", "seed: 0\n", "unknown experiment None"),
    ("recursive_alias", _CH5.replace("seed: 0", "seed: &s [*s]"), "seed: expected an integer"),
    ("python_tag", _CH5.replace("seed: 0", "seed: !!python/object:os.system x"), "not valid"),
]


@pytest.fixture(scope="module")
def models(tmp_path_factory, reach):
    """A potential and a gmr model file, small, learned once."""
    folder = tmp_path_factory.mktemp("models")
    demonstration = reach(samples=400)
    times = np.linspace(0.0, 4.0, len(demonstration.positions))
    field = learn_field_model(
        [TimedDemonstration(times, demonstration)], PotentialFieldParameters(samples=30), 0.03
    )
    t = np.linspace(0.0, 2.0, 101)
    rng = np.random.default_rng(0)
    trials = [
        (t, np.column_stack([np.sin(t), np.cos(t)]) + 0.01 * rng.standard_normal((len(t), 2)))
        for _ in range(3)
    ]
    gmr = learn_gmr_model(trials, range(1, 3), 0.02)
    return {
        "field": save_model(field, folder / "field.npz"),
        "gmr": save_model(gmr, folder / "gmr.npz"),
    }


def _negated_first(a, key):
    a[key] = a[key].copy()
    a[key][0] = -a[key][0]


def _asymmetric_first(a, key):
    a[key] = a[key].copy()
    a[key][0, 0, 1] += 1.0


def _scaled(a, key, factor):
    a[key] = a[key] * factor


def _scaled_positions(a, key, factor):
    """Positions (every column but time's) ×``factor``: metres written as millimetres."""
    a[key] = a[key].copy()
    a[key][:, :-1] *= factor


def _nan_first(a, key):
    a[key] = a[key].astype(float).copy()
    a[key].flat[0] = np.nan


# (model kind, change of its arrays, what the message must say)
MODEL_CHANGES = [
    ("field", lambda a: _nan_first(a, "potential_u0"), "potential_u0 has 1 NaN"),
    ("field", lambda a: _nan_first(a, "potential_samples"), "potential_samples has 1 NaN"),
    ("field", lambda a: a.update(potential_sigma=np.array(-0.02)), "potential_sigma must be > 0"),
    ("field", lambda a: a.update(potential_sigma=np.array(0.0)), "potential_sigma must be > 0"),
    ("field", lambda a: a.update(velocity_sigma=np.array(-1.0)), "velocity_sigma must be > 0"),
    ("field", lambda a: a.update(velocity_lim=np.array(0.0)), "velocity_lim must be > 0"),
    ("field", lambda a: _negated_first(a, "potential_stiffness"), "not positive definite"),
    ("field", lambda a: _asymmetric_first(a, "potential_stiffness"), "is not symmetric"),
    ("field", lambda a: a.update(potential_stiffness=np.ones((3, 2, 2))), "must have shape"),
    ("field", lambda a: a.update(potential_target=np.zeros(3)), "potential_target must have"),
    ("field", lambda a: _nan_first(a, "velocity_velocities"), "velocity_velocities has 1 NaN"),
    ("field", lambda a: _nan_first(a, "demonstration_0_positions"), "positions has 1 NaN"),
    (
        "field",
        lambda a: a.update(demonstration_0_times=a["demonstration_0_times"][::-1].copy()),
        "demonstration_0_times must increase",
    ),
    ("field", lambda a: a.update(demonstrations=np.array(0)), "demonstrations must be a count"),
    ("field", lambda a: a.update(demonstrations=np.array(1.5)), "demonstrations must be a count"),
    ("field", lambda a: a.update(demonstrations=np.array(2)), "missing 'demonstration_1_times'"),
    ("field", lambda a: a.update(format_version=np.array(1.9)), "format_version must be an int"),
    ("field", lambda a: a.update(format_version=np.array("1")), "format_version must be an int"),
    ("field", lambda a: a.update(format_version=np.array([1, 1])), "format_version must be an"),
    ("field", lambda a: a.update(format_version=np.array(2)), "model format version 2"),
    ("field", lambda a: a.pop("format_version"), "model format version -1"),
    ("field", lambda a: a.update(kind=np.array("spline")), "unknown model kind 'spline'"),
    ("field", lambda a: a.update(kind=np.array("gmr")), ("incomplete gmr model", "is a 'gmr'")),
    ("field", lambda a: a.update(parameters=np.array("{not json")), "inconsistent potential"),
    ("field", lambda a: a.update(parameters=np.array("[1, 2]")), "must be a JSON object"),
    ("field", lambda a: a.update(parameters=np.array("[" * 100_000)), "nested too deeply"),
    ("field", lambda a: a.pop("potential_u0"), "incomplete potential model, missing"),
    ("field", lambda a: a.update(potential_u0=np.array(["a"] * 30)), "potential_u0 must be num"),
    ("field", lambda a: a.pop("format"), "not an lfd_drake model file"),
    ("field", lambda a: a.update(potential_sigma=np.array(1e-300)), "potential_sigma: 1e-300 m"),
    ("field", lambda a: a.update(velocity_sigma=np.array(2e4)), "velocity_sigma: 20000 m is"),
    ("field", lambda a: a.update(velocity_lim=np.array(1e-9)), "velocity_lim: 1e-09 m is"),
    ("field", lambda a: _scaled(a, "potential_stiffness", 1e6), "potential_stiffness: "),
    ("field", lambda a: _scaled(a, "potential_samples", 1e3), "potential_samples: "),
    ("field", lambda a: _scaled(a, "potential_u0", 1e12), "potential_u0: "),
    ("field", lambda a: _scaled(a, "velocity_velocities", 1e3), "velocity_velocities (speed)"),
    ("field", lambda a: _scaled(a, "velocity_target", 1e3), "velocity_target: "),
    ("field", lambda a: _scaled(a, "demonstration_0_times", 1e3), "times (its span)"),
    ("field", lambda a: _scaled(a, "demonstration_0_forces", 1e6), "forces (magnitude)"),
    ("field", lambda a: _scaled(a, "demonstration_0_positions", 1e3), "_positions: "),
    ("gmr", lambda a: a.update(weights=a["weights"] * 2.0), "weights must be ≥ 0 and sum to 1"),
    ("gmr", lambda a: a.update(weights=-a["weights"]), "weights must be ≥ 0 and sum to 1"),
    ("gmr", lambda a: _negated_first(a, "covariances"), "covariances[0] is not positive"),
    ("gmr", lambda a: _nan_first(a, "covariances"), "covariances has 1 NaN"),
    ("gmr", lambda a: a.update(means=np.zeros((7, 3))), "means must have shape"),
    ("gmr", lambda a: a.update(time_range=np.array([2.0, 1.0])), "start < end"),
    ("gmr", lambda a: a.update(time_range=np.array([0.0, np.nan])), "time_range has 1 NaN"),
    ("gmr", lambda a: a.update(covariance=np.array("approx")), "covariance must be 'exact'"),
    ("gmr", lambda a: _nan_first(a, "data"), "data has 1 NaN"),
    ("gmr", lambda a: a.update(bic_value=np.zeros(9)), "bic_value must have shape"),
    ("gmr", lambda a: a.pop("weights"), "incomplete gmr model, missing 'weights'"),
    ("gmr", lambda a: a.update(weights=np.array([])), "the mixture has no component"),
    ("gmr", lambda a: a.update(time_range=np.array([0.0, 1e6])), "time_range (its span)"),
    ("gmr", lambda a: _scaled_positions(a, "means", 1e3), "means: "),
    ("gmr", lambda a: _scaled_positions(a, "data", 1e3), "data: "),
    ("gmr", lambda a: _scaled(a, "covariances", 1e12), "covariances (position spread)"),
]


def _huge_array_file(path: Path) -> None:
    """A small file whose one array decompresses to 272 MiB of zeros."""
    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        header, {"descr": "<f8", "fortran_order": False, "shape": (34 * 2**20,)}
    )
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        with archive.open("format.npy", "w", force_zip64=True) as stream:
            stream.write(header.getvalue())
            chunk = bytes(2**24)
            for _ in range(17):
                stream.write(chunk)


def _forged_shape_file(path: Path) -> None:
    """An array whose header claims 8 GB but which holds a few bytes."""
    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        header, {"descr": "<f8", "fortran_order": False, "shape": (10**9,)}
    )
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("format.npy", header.getvalue() + bytes(64))


# (name, how to write the file, what the message must say)
MODEL_FILES = [
    ("huge_array", _huge_array_file, "too large"),
    ("forged_shape", _forged_shape_file, "the file is damaged"),
    ("text", lambda p: p.write_text("hello"), "not a readable model file"),
    ("empty", lambda p: p.write_bytes(b""), "not a readable model file"),
    (
        "pickled",
        lambda p: np.savez(p, format=np.array([{"a": 1}], dtype=object)),
        "holds Python objects",
    ),
    ("foreign", lambda p: np.savez(p, a=np.zeros(3)), "no format marker"),
]

CSV = "t,x1,x2,f1,f2\n" + "".join(
    f"{0.1 * k:g},{0.01 * k:g},{0.005 * k:g},1,0\n" for k in range(10)
)
# (name, contents, extra learn options, what the message must say)
LOGS = [
    ("units_row_only.csv", "t [s],x1,x2\ns,m,m\n", [], "no data rows under the header"),
    ("inch.csv", CSV.replace("x1,", "x1 [inch],"), [], "unknown unit 'inch' for column 'x1'"),
    ("trial_unit.csv", "t,x1,x2,trial [s]\n0,0,0,a\n1,1,1,a\n2,2,2,a\n", [], "takes no unit"),
    (
        "two_units.csv",
        CSV.replace("\n", "\ns,cm,m,N,N\n", 1).replace("x1,", "x1 [mm],"),
        [],
        "keep one",
    ),
    ("mm.csv", CSV.replace(",0.01", ",10").replace("t,", "t,"), [], "declare it in the header"),
    (
        "mm_positions.csv",
        "t,x1,x2\n" + "".join(f"{k},{100 * k},{50 * k}\n" for k in range(10)),
        [],
        "column 'x1' spans 900 m, too wide",
    ),
    (
        "ms_times.csv",
        "t,x1,x2\n" + "".join(f"{1000 * k},{0.01 * k},0\n" for k in range(10)),
        [],
        "if it is in ms, declare it in the header (t [ms])",
    ),
    (
        "fast.csv",
        "t,x1,x2,v1,v2\n" + "".join(f"{k},{0.01 * k},0,100,0\n" for k in range(10)),
        [],
        "column 'v1' reaches 100 m/s",
    ),
    (
        "derived_fast.csv",
        "t,x1,x2\n" + "".join(f"{0.001 * k:g},{0.1 * k:g},0\n" for k in range(10)),
        [],
        "move at up to 100 m/s",
    ),
    (
        "strong.csv",
        "t,x1,x2,f1,f2\n" + "".join(f"{k},{0.01 * k},0,5000,0\n" for k in range(10)),
        [],
        "column 'f1' reaches 5000 N",
    ),
    (
        "stacked.csv",
        "t,x1,x2\n" + "".join(f"{k % 5},{0.01 * k},0\n" for k in range(10)),
        [],
        "add a 'trial' column",
    ),
    ("semicolon_text.csv", "t;x1;x2\n0;0,1a;0\n1;1;1\n2;2;2\n", [], "'0,1a' is not a number"),
    ("comma_decimal.csv", 't,x1,x2\n0,0,0\n1,"0,5",1\n2,2,2\n', [], "separate the columns with"),
    ("unnamed.csv", "t,,x2\n0,0,0\n1,1,1\n2,2,2\n", [], "a column has no name"),
    ("alias_unknown.csv", "time,xx,y\n0,0,0\n1,1,1\n2,2,2\n", [], "unknown column 'xx'"),
    ("trailing_data.csv", "t,x1,x2,\n0,0,0,5\n1,1,1,5\n2,2,2,5\n", [], "line 2 has 4 fields"),
    ("good_q.csv", CSV, ["--units", "q=mm"], "give QUANTITY=UNIT items"),
    ("good_furlong.csv", CSV, ["--units", "x=furlong"], "unknown unit 'furlong'"),
    ("good_sigma.csv", CSV, ["--sigma", "-1"], "--sigma: -1 is outside"),
    ("good_samples.csv", CSV, ["--samples", "1000000000"], "--samples: 1e+09 is outside"),
    ("good_nan.csv", CSV, ["--min-stiffness", "nan"], "--min-stiffness: nan is outside"),
    ("good_order.csv", CSV, ["--min-stiffness", "900"], "--min-stiffness (900) is above"),
    ("no_forces.csv", "t,x1,x2\n0,0,0\n1,0.1,0\n2,0.2,0\n", [], "no force columns"),
]


def _check_one_line(argv, capsys, message, seconds: float = 10.0):
    """One error line naming ``message``, exit code 2, within ``seconds``. A command still
    running at 3 × ``seconds`` ends the test process (faulthandler's watchdog, which a
    simulation paced in C++ cannot hold up): a bound that let a run start fails the suite
    there and then, instead of hanging it."""
    faulthandler.dump_traceback_later(3.0 * seconds, exit=True, file=sys.__stderr__)
    start = time.monotonic()
    try:
        code = main([str(a) for a in argv])
    finally:
        faulthandler.cancel_dump_traceback_later()
    elapsed = time.monotonic() - start
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2, err
    errors = [line for line in err if line.startswith("lfd-drake: error:")]
    assert len(errors) == 1, err
    assert message in errors[0], errors[0]
    assert "Traceback" not in errors[0] and "np.float64" not in errors[0]
    assert len(errors[0]) < 400, errors[0]
    assert elapsed < seconds, f"took {elapsed:.1f} s"


@pytest.mark.parametrize(
    "experiment, key, value, message",
    EXPERIMENT_VALUES,
    ids=[f"{e}:{k}={v!r}"[:90] for e, k, v, _ in EXPERIMENT_VALUES],
)
def test_a_bad_experiment_value_is_refused_naming_it(
    tmp_path, capsys, experiment, key, value, message
):
    data = yaml.safe_load((DIAGRAMS / f"{experiment}.yaml").read_text())
    _set(data, key, value)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    _check_one_line(["run", path, "--out", tmp_path / "out"], capsys, message)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    "name, text, message", EXPERIMENT_TEXTS, ids=[case[0] for case in EXPERIMENT_TEXTS]
)
def test_a_malformed_experiment_file_is_refused(tmp_path, capsys, name, text, message):
    path = tmp_path / f"{name}.yaml"
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text)
    _check_one_line(["run", path, "--out", tmp_path / "out"], capsys, message)


@pytest.mark.parametrize(
    "kind, change, message", MODEL_CHANGES, ids=[f"{c[0]}:{c[2]}" for c in MODEL_CHANGES]
)
def test_a_damaged_model_file_is_refused_before_use(
    tmp_path, capsys, models, kind, change, message
):
    with np.load(models[kind]) as archive:
        arrays = {name: archive[name] for name in archive.files}
    change(arrays)
    path = tmp_path / "bad.npz"
    np.savez(path, **arrays)
    inspected, run = message if isinstance(message, tuple) else (message, message)
    _check_one_line(["inspect", path], capsys, inspected)
    config = DIAGRAMS / ("ch5_exp1_reaching.yaml" if kind == "field" else "ch4_tnvic_gaps.yaml")
    _check_one_line(["run", config, "--model", path, "--out", tmp_path / "out"], capsys, run)


@pytest.mark.parametrize("name, write, message", MODEL_FILES, ids=[c[0] for c in MODEL_FILES])
def test_a_file_that_is_not_a_model_is_refused_without_decompressing(
    tmp_path, capsys, name, write, message
):
    path = tmp_path / f"{name}.npz"
    write(path)
    _check_one_line(["inspect", path], capsys, message, seconds=5.0)


@pytest.mark.parametrize("name, contents, options, message", LOGS, ids=[case[0] for case in LOGS])
def test_a_bad_log_or_learn_option_is_refused_with_how_to_fix_it(
    tmp_path, capsys, name, contents, options, message
):
    path = tmp_path / name
    path.write_text(contents)
    out = tmp_path / "model.npz"
    _check_one_line(["learn", "potential", path, "-o", out, *options], capsys, message)
    assert not out.exists()


PROFILES = [  # recorded patient forces for `run --patient-forces` (the trial lasts 1 s)
    ("newton_million.csv", "t,f1,f2\n0,1e6,0\n1,0,0\n", [], "too strong"),
    ("kilonewton_as_n.csv", "t,f1,f2\n0,1500,0\n1,0,0\n", [], "too strong"),
    ("huge.csv", "t,f1,f2\n0,1e300,0\n1,0,0\n", [], "too strong"),
    ("times_in_ms.csv", "t,f1,f2\n0,1,0\n1000,0,0\n", [], "spans 1000 s, too long"),
    ("ms_undeclared.csv", "t,f1,f2\n0,1,0\n20000,0,0\n", [], "if it is in ms"),
    ("late_start.csv", "t,f1,f2\n5,1,0\n6,0,0\n", [], "starts at t = 5 s"),
    ("one_row.csv", "t,f1,f2\n0,1,0\n", [], "needs at least two"),
    ("short.csv", "t,f1,f2\n0,1,0\n0.5,0,0\n", [], "ends at t = 0.5 s"),
    ("positions.csv", "t,x1,x2\n0,1,0\n1,0,0\n", [], "a force profile has the columns"),
    ("third_axis.csv", "t,f1,f2,f3\n0,1,0,0\n1,0,0,0\n", [], "a force profile has"),
    ("bad_unit.csv", "t,f1 [lbf],f2\n0,1,0\n1,0,0\n", [], "unknown unit 'lbf'"),
    ("bad_option.csv", "t,f1,f2\n0,1,0\n1,0,0\n", ["--units", "f=lbf"], "unknown unit"),
    ("not_csv.txt", "t,f1,f2\n0,1,0\n1,0,0\n", [], "a force profile is a .csv file"),
    ("backwards.csv", "t,f1,f2\n0,1,0\n1,0,0\n0.5,0,0\n", [], "must increase strictly"),
    ("latin1.csv", "t,f1,f2\n0,1,0\n1,0,0\n# caf\xe9\n", [], "not a UTF-8 text file"),
]


@pytest.mark.parametrize(
    "name, contents, options, message", PROFILES, ids=[case[0] for case in PROFILES]
)
def test_a_bad_force_profile_is_refused_before_the_run(
    tmp_path, capsys, name, contents, options, message
):
    data = yaml.safe_load((DIAGRAMS / "ch5_exp1_reaching.yaml").read_text())
    data["simulation"]["trial_duration"] = 1.0
    config = tmp_path / "short.yaml"
    config.write_text(yaml.safe_dump(data))
    path = tmp_path / name
    path.write_bytes(contents.encode("latin-1"))
    out = tmp_path / "out"
    _check_one_line(
        ["run", config, "--out", out, "--patient-forces", path, *options], capsys, message
    )
    assert not out.exists()


def _cli_cases(tmp_path: Path, models) -> list[tuple[list, str]]:
    config = DIAGRAMS / "ch5_exp1_reaching.yaml"
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    log = tmp_path / "log.csv"
    log.write_text(CSV)
    return [
        (["run", config, "--out", a_file], "is a file, not a folder"),
        (["run", config, "--out", a_file / "sub"], "is a file, not a folder"),
        (["learn", "potential", log, "-o", tmp_path], "is a folder; give a file name"),
        (["learn", "potential", log, "-o", tmp_path / "m.txt"], "must end in .npz"),
        (["learn", "potential", log, "-o", tmp_path / "no" / "m.npz"], "does not exist"),
        (["learn", "potential", log, "-o", "/proc/m.npz"], "cannot write in /proc"),
        (["learn", "gmr", log, "-o", tmp_path / "m.npz", "--sample-period", "0"], "outside"),
        (
            [
                "learn",
                "gmr",
                log,
                log,
                "-o",
                tmp_path / "m.npz",
                "--min-components",
                "5",
                "--max-components",
                "2",
            ],
            "--min-components (5) is above --max-components (2)",
        ),
        (["run", config, "--out", tmp_path / "o", "--realtime-rate", "1"], "needs --meshcat"),
        (["inspect", tmp_path], "no such model file"),
        (["inspect", tmp_path / "absent.npz"], "no such model file"),
        (
            ["run", config, "--model", models["gmr"], "--out", tmp_path / "o"],
            "this is a 'gmr' model, a 'potential' model is needed here",
        ),
        (
            [
                "run",
                DIAGRAMS / "ch4_tnvic_gaps.yaml",
                "--model",
                models["field"],
                "--out",
                tmp_path / "o",
            ],
            "this is a 'potential' model, a 'gmr' model is needed here",
        ),
        (["bench", "--repeats", "0"], "--repeats must be ≥ 1"),
        (["learn", "potential", tmp_path / "absent.csv", "-o", tmp_path / "m.npz"], "no such"),
    ]


CLI_COUNT = 15


@pytest.mark.parametrize("index", range(CLI_COUNT))
def test_a_bad_path_or_option_is_one_line(tmp_path, capsys, models, index):
    cases = _cli_cases(tmp_path, models)
    assert len(cases) == CLI_COUNT
    argv, message = cases[index]
    _check_one_line(argv, capsys, message)


def test_a_second_run_into_a_folder_in_use_is_refused(tmp_path, capsys):
    out = tmp_path / "out"
    with open(tmp_path / ".out.lock", "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        _check_one_line(
            ["run", DIAGRAMS / "ch5_exp1_reaching.yaml", "--out", out],
            capsys,
            "another run is writing into this folder",
        )
    assert not out.exists()


def test_an_injected_fault_may_read_nan_on_purpose(tmp_path):
    data = yaml.safe_load((DIAGRAMS / "ch5_exp1_reaching.yaml").read_text())
    data["faults"] = [
        {"signal": "end_effector_velocity", "start": 1.0, "duration": 0.1, "value": NAN}
    ]
    path = tmp_path / "fault.yaml"
    path.write_text(yaml.safe_dump(data))
    from lfd_drake.experiments import load_experiment

    config, _ = load_experiment(path)
    assert np.isnan(config.faults[0].value)


def test_a_stuck_fault_needs_no_value_and_each_kind_is_read(tmp_path):
    data = yaml.safe_load((DIAGRAMS / "ch5_exp1_reaching.yaml").read_text())
    data["faults"] = [
        {"signal": "end_effector_position", "start": 1.0, "duration": 0.1, "kind": "stuck"},
        {
            "signal": "end_effector_velocity",
            "start": 1.0,
            "duration": 0.1,
            "value": 0.02,
            "kind": "delayed",
        },
    ]
    path = tmp_path / "fault.yaml"
    path.write_text(yaml.safe_dump(data))
    from lfd_drake.experiments import load_experiment

    config, _ = load_experiment(path)
    assert [(f.kind, f.value) for f in config.faults] == [("stuck", 0.0), ("delayed", 0.02)]


def test_the_corpus_holds_over_a_hundred_bad_inputs():
    counts = {
        "experiment values": len(EXPERIMENT_VALUES),
        "experiment files": len(EXPERIMENT_TEXTS),
        "model arrays": len(MODEL_CHANGES),
        "model files": len(MODEL_FILES),
        "logs and learn options": len(LOGS),
        "force profiles": len(PROFILES),
        "paths and options": CLI_COUNT + 1,
    }
    print(json.dumps(counts))
    assert sum(counts.values()) >= 150
    # docs/own_data.md states the corpus's size: it must be this one
    stated = (Path(__file__).resolve().parents[2] / "docs" / "own_data.md").read_text()
    assert f"a corpus of {sum(counts.values())} such inputs" in stated
