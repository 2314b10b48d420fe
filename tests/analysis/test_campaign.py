"""A campaign of seeded adversarial patients on the chapter 5 loop (the Quanser robot, the
bounded potential field, the velocity field and its tank), at 0.5, 1 and 2 ms.

The energy is booked here, independently of the monitor: from the logged plant state and the
logged force of the humans and the environment, W_k = (J(q_k)ᵀ F_k)ᵀ (q_k+1 − q_k), and
V_k = kinetic energy (the plant's) + U_b(x_k) + S_k. Passivity is Σ W ≥ V_k − V_0 over the
whole case: a reading out of bounds (a push past 2 m/s) or inconsistent with the joints is a
fault, the joint path stands in for it and the storage stays valid. Only a blind step (no
finite estimate) would end the booking; the station never has one.
"""

import numpy as np
import pytest

from lfd_drake.analysis.campaign import (
    FAULT_TOLERANCE_J,
    booked_fraction,
    independent_margin,
    learned_fields,
    plausible_fault_case,
    run_case,
    time_indexed_case,
)
from lfd_drake.systems.safety.fault_injection import PLAUSIBLE_KINDS

STEPS = (5e-4, 1e-3, 2e-3)
CASES_PER_STEP = 100
ROUNDING = 1e-9  # J: the bookkeeping is exact; what is left is floating-point rounding


@pytest.fixture(scope="module")
def loop_fields():
    return learned_fields()


@pytest.mark.slow
@pytest.mark.parametrize("time_step", STEPS)
def test_campaign_of_adversarial_patients(loop_fields, time_step):
    worst, tank_range, booked, peak_speed, faulted = [], [np.inf, -np.inf], [], 0.0, 0
    for case in range(CASES_PER_STEP):
        seed = int(1000 * time_step * 1e3) + case
        kind, rig, data, tank = run_case(loop_fields, seed, time_step)
        booked.append(booked_fraction(data))
        faulted += bool(np.any(data["fault"] > 0.0))
        peak_speed = max(peak_speed, np.linalg.norm(data["state"][:, 2:], axis=1).max())
        assert np.all(np.isfinite(data["tank"])) and np.all(np.isfinite(data["monitor"]))
        level = data["tank"][:, 0]
        tank_range = [min(tank_range[0], level.min()), max(tank_range[1], level.max())]
        assert level.min() >= -1e-9 and level.max() <= tank.capacity + 1e-9, (kind, seed)
        margin, _ = independent_margin(rig, loop_fields[0], data)
        worst.append((margin, kind, seed))
        assert margin >= -ROUNDING, (kind, seed, margin)
        # The delivered assistance stays within the 40 N limit without the last clamp.
        assistance = data["potential_force"] + data["velocity_force"]
        assert np.linalg.norm(assistance, axis=1).max() <= 40.0 + 1e-9, (kind, seed)
    assert min(worst)[0] >= -ROUNDING
    assert tank_range[1] > tank_range[0]  # the tank did move: the campaign exercised it
    # The booking covers every step of every case, faults included (measured: 2–4 cases per
    # step have a velocity reading past 2 m/s; before the joint path stood in for every
    # faulted reading, the booking stopped at the first fault: 96.7–98.3 % of the steps).
    assert faulted >= 1  # the campaign does reach faults
    assert min(booked) == 1.0
    # The speed limit holds the robot back: no case passes 3 m/s (measured 2.48–2.93 at
    # 0.5–2 ms; 4.1–4.6 without the speed limit).
    assert peak_speed < 3.0


FAULT_CASES = 4 * 2 * len(PLAUSIBLE_KINDS)  # four of each kind on each reading


@pytest.mark.slow
def test_plausible_faults_are_found_or_reported_and_the_loop_stays_passive(loop_fields):
    """Stuck, offset, jump and delayed readings of the end effector's position and velocity,
    each in an adversarial case at 1 ms: every position fault is found (the joints, and its
    velocity, contradict it); a velocity fault within 0.1 m/s of J q̇ may not be, and is
    reported as not found, with its effect. Found or not, the case stays passive, booked
    independently over its whole length, to what a reading accepted within the tolerances
    can unbalance (the tank books on it, the plant moves by the truth: measured 3.2e-4 J at
    worst over 160 cases, a position stuck while the robot crept below 0.1 m/s)."""
    results = [plausible_fault_case(loop_fields, 7000 + i, 1e-3, i) for i in range(FAULT_CASES)]
    assert {(r.fault.kind, r.fault.signal) for r in results} == {
        (kind, f"end_effector_{signal}")
        for kind in PLAUSIBLE_KINDS
        for signal in ("position", "velocity")
    }
    for r in results:
        assert r.case.margin_J >= -FAULT_TOLERANCE_J, r
        assert r.case.booked_fraction == 1.0
        if r.fault.signal == "end_effector_position":
            assert r.detected, r
    missed = [r for r in results if not r.detected]
    assert missed  # the velocity check has a tolerance, and the campaign shows it
    assert all(r.fault.signal == "end_effector_velocity" for r in missed)


@pytest.fixture(scope="module")
def tnvic_setup():
    from dataclasses import replace

    from lfd_drake.experiments import DIAGRAMS, load_experiment
    from lfd_drake.experiments.reference_path import SmoothPath, walk
    from lfd_drake.learning.learned_models import learn_gmr_model

    config, _ = load_experiment(DIAGRAMS / "ch4_tnvic_gaps.yaml")
    path = SmoothPath.through(config.game.path_waypoints)
    times, s = walk(path.length, lambda _: 0.06, 0.01)
    rng = np.random.default_rng(0)
    trials = [(times, path.at(s, 0.004 * rng.standard_normal() * np.sin(s))) for _ in range(3)]
    model = learn_gmr_model(trials, range(1, 4))
    return replace(config, faults=()), (model.gmr, model.time_range)


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["tnvic", "impedance"])
def test_time_indexed_loops_stay_bounded_under_adversarial_patients(tnvic_setup, controller):
    results = [time_indexed_case(tnvic_setup, seed, controller, duration=1.0) for seed in range(24)]
    assert all(np.isfinite(r.peak_speed_mps) for r in results)  # no NaN or inf anywhere
    # Within the controller's 40 N authority the robot stays slow (measured ≤ 0.55 m/s);
    # a start 8 cm from the target is approached with the TNVIC's τ, not snapped to
    # (measured 0.48 m/s; 1.74 m/s when the deviation started at zero).
    within = [r for r in results if r.peak_patient_force_N <= 40.0]
    assert len(within) >= 12
    assert max(r.peak_speed_mps for r in within) < 0.6


def test_the_campaign_command_prints_the_peak_speed_against_the_speed_limit(capsys):
    from lfd_drake.cli import main

    assert main(["campaign", "--cases", "2", "--steps", "1"]) == 0
    header, row, limit = capsys.readouterr().out.strip().splitlines()
    assert "peak speed (m/s)" in header and "faulted" in header and "booked (min)" in header
    assert row.split()[0] == "1ms" and row.endswith("%")
    assert limit.startswith("speed limit 1 m/s")


def test_the_booking_covers_the_steps_before_the_first_blind_one():
    blind = np.zeros((100, 1))
    assert booked_fraction({"blind": blind}) == 1.0
    blind[30:35] = 1.0
    blind[60] = 1.0
    assert booked_fraction({"blind": blind}) == 0.3


def test_the_campaign_command_prints_each_plausible_fault_kind(capsys):
    from lfd_drake.cli import main

    assert main(["campaign", "--cases", "1", "--steps", "1", "--faults", "8"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    start = next(i for i, line in enumerate(lines) if "plausible fault" in line)
    rows = [line.split() for line in lines[start + 1 :]]
    assert sorted((row[0], row[1]) for row in rows) == sorted(
        (kind, signal) for kind in PLAUSIBLE_KINDS for signal in ("position", "velocity")
    )
    assert all(int(row[2]) == 1 and int(row[3]) + int(row[4]) == 1 for row in rows)
