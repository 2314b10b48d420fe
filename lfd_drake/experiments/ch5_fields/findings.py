"""The thesis's findings for ch5_fields, each beside the criterion that checks it,
and what the criteria gave over seeds (``lfd-drake sweep``; the sweep each figure came from
is named); its criteria in words."""

from __future__ import annotations

from lfd_drake.reporting.findings import Finding

_RUNS = "lfd-drake sweep diagrams/ch5_exp3_tens.yaml --seeds 20 --workers 1 (9 min)"
_NO_SEED = (
    "the same in every seed: without a tremor nothing in the experiment is random "
    "(tests/experiments/ch5_fields/test_seeds.py), so every seed runs seed 0's trials",
    "",
)

FINDINGS: dict[str, tuple[Finding, ...]] = {
    "ch5_exp1_reaching": (
        Finding(
            "all_reach_goal",
            "From each of five release points, with damping absent in the demonstration, "
            "the robot brings the spring array to B (fig. 5.8).",
            "5 of 5 reach B",
        ),
        Finding(
            "velocity_approaches_demonstration",
            "Against that damping the velocity field brings the speed close to the "
            "demonstrated one by the end of the reach (fig. 5.9a).",
            "converges slowly to the demonstrated velocity",
        ),
        Finding(
            "passive",
            "The controller with its energy tank stays passive (5.28)–(5.31).",
            "passive",
        ),
    ),
    "ch5_exp2_wire_loop": (
        Finding(
            "no_wire_touch",
            "The loop goes from A to B without touching the wire in all four trials (fig. 5.11).",
            "4 of 4 without a touch",
        ),
        Finding(
            "velocity_error_falls_with_tangential_damping",
            "The higher c_T, the closer the velocity follows the demonstration (figs. 5.12–5.13).",
            "error falls as c_T rises",
        ),
        Finding(
            "slower_then_faster",
            "Slower than demonstrated first (inertia, static friction) with F_vel assisting, "
            "then faster with F_vel resisting (figs. 5.12–5.13).",
            "slower, then faster",
        ),
    ),
    "ch5_exp3_tens": (
        Finding(
            "first_touches_last_does_not",
            "With K_min/K_max = 200/600 the tremor pushes the loop onto the wire; with 3× "
            "(600/1800) it does not (fig. 5.17).",
            "200/600 touches, 600/1800 does not",
        ),
        Finding(
            "tank_fills_in_section_1",
            "The tank stores the tremor's energy in section 1 (fig. 5.18).",
            "fills in section 1",
        ),
        Finding(
            "tank_drains_in_section_2",
            "The tank spends energy on velocity tracking in section 2 (fig. 5.18).",
            "drains in section 2",
        ),
    ),
}

# experiment -> finding criterion -> (words, the runs)
OVER_SEEDS: dict[str, dict[str, tuple[str, str]]] = {
    "ch5_exp1_reaching": {
        "all_reach_goal": _NO_SEED,
        "passive": _NO_SEED,
        "velocity_approaches_demonstration": _NO_SEED,
    },
    "ch5_exp2_wire_loop": {
        "no_wire_touch": _NO_SEED,
        "velocity_error_falls_with_tangential_damping": _NO_SEED,
        "slower_then_faster": _NO_SEED,
    },
    "ch5_exp3_tens": {
        "first_touches_last_does_not": (
            "holds in 20 of 20 seeds (200/600: 1–5 touches, 16.0–18.0 mm from the wire; "
            "600/1800: none, 8.6–10.0 mm; the loop's radius is 15 mm)",
            _RUNS,
        ),
        "tank_fills_in_section_1": (
            "holds in 20 of 20 seeds (rises by 1.28–1.50 J and 0.40–0.55 J)",
            _RUNS,
        ),
        "tank_drains_in_section_2": (
            "holds in 20 of 20 seeds in both trials (falls by 41–54 mJ and 34–43 mJ; "
            "the criterion: > 10 mJ)",
            _RUNS,
        ),
    },
}

CRITERIA_WORDS: dict[str, str] = {
    "field_force_within_limit": "the reshaped field's largest force in the workspace stays "
    "within the 40 N force limit",
    "passive": "passivity margin ≥ −tolerance in every trial",
    "tank_within_bounds": "the energy tank stays within [0, S̄] in every trial",
    "all_reach_goal": "every trial ends within the goal radius of B",
    "no_wire_touch": "the loop never touches the wire",
    "velocity_error_falls_with_tangential_damping": "velocity error falls as c_T rises",
    "velocity_approaches_demonstration": "in every trial the speed over the last third of the "
    "reach is within criteria.final_speed_within of the demonstrated one",
    "slower_then_faster": "(observed, not a pass criterion) with c_T > 0: slower than "
    "demonstrated in the first third, F_vel assisting; faster in a later third, F_vel resisting",
    "first_touches_last_does_not": "the first stiffness touches the wire, the last does not",
    "tank_fills_in_section_1": "in every trial the tank rises in section 1 (tremor on) by more "
    "than criteria.min_tank_rise_J",
    "tank_drains_in_section_2": "in every trial the tank falls from its section-1 peak in "
    "section 2 by more than criteria.min_tank_drop_J",
}
