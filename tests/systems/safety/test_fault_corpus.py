"""A standing corpus of 51 injected faults on the chapter 5 loop (issue 26, item 7): each
end-effector reading replaced by a constant (stuck at a plausible value, out of range, NaN,
±inf) for 1, 10 or 100 ms. Every one is either detected (counted, with its signal) or, when
it is not, harmless: the robot stays slow and the monitor's margin stays ≥ −tolerance.

Measured: 47 detected, 4 not (a velocity stuck at 0 or 0.05 m/s for 1–10 ms, within 0.1 m/s
of the true one), none harmful; the fastest the robot went was 0.198 m/s, the lowest margin
0 J over the whole trial. Before the readings were checked
against the plant's own joints: 27 detected, 24 not, 10 of those harmful (up to 2.24 m/s,
and −1.12 J for a position stuck at (0, 0) for 100 ms). The plausible kinds (stuck, offset,
jump, delayed) are in test_fault_injection.py and in the campaign (tests/analysis).
"""

import itertools
from dataclasses import replace

import numpy as np
import pytest

from lfd_drake.experiments.ch5_fields import run as ch5
from lfd_drake.systems.safety.fault_injection import SignalFault

START = 0.3  # s into a 0.8 s trial from (−0.09, 0.01)
DURATIONS = (0.001, 0.01, 0.1)
POSITIONS = (0.0, 0.05, -0.05, 0.02, 0.5, 1e5, np.nan, np.inf, -np.inf)  # m, each axis
VELOCITIES = (0.0, 0.05, 0.5, 1.5, 3.0, np.nan, np.inf, -np.inf)  # m/s, each axis
CASES = [
    *itertools.product(["end_effector_position"], POSITIONS, DURATIONS),
    *itertools.product(["end_effector_velocity"], VELOCITIES, DURATIONS),
]
HARMLESS_SPEED = 0.3  # m/s: the trial's own peak is 0.16 m/s
TOLERANCE = 1e-4  # J, as the experiments' passivity criterion

pytestmark = pytest.mark.slow


def test_the_corpus_holds_fifty_cases():
    assert len(CASES) >= 50


@pytest.mark.parametrize(
    "signal, value, duration", CASES, ids=[f"{s[13:]}={v:g}x{1e3 * d:g}ms" for s, v, d in CASES]
)
def test_every_fault_is_detected_or_harmless(ch5_setup, signal, value, duration):
    config, model = ch5_setup
    config = replace(config, faults=(SignalFault(signal, START, duration, value),))
    trial = ch5.TrialConfig(name="faulted", start=(-0.09, 0.01), environment_damping=5.0)
    log = ch5.simulate_assistance(config, trial, model, np.random.default_rng(0), duration=0.8)
    speed = float(np.max(np.linalg.norm(log.velocity, axis=1)))
    margin = float(log.series["energy"][:, 2].min())
    (reported,) = log.outcome["injected_faults"]  # what result.json says of it
    detected = reported["detected"]
    assert reported["peak_speed_mps"] <= speed and reported["signal"] == signal
    assert np.all(np.isfinite(log.position)) and np.all(np.isfinite(log.series["tank"]))
    assert speed < HARMLESS_SPEED, (detected, speed)  # detected or not, the robot stays slow
    # Detected or not, the booking covers the whole trial and the loop stays passive.
    assert margin >= -TOLERANCE, (detected, speed, margin)
