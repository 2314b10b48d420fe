"""The thesis's findings beside this project's: per experiment, each finding in words, the
thesis's own value, the criterion of ``result.json`` that checks it, and what the criterion
gave over seeds (``lfd-drake sweep``); the criteria and the per-trial metrics in words.

``OVER_SEEDS`` holds measured figures (the sweep each came from is named beside it); the
report shows them next to a run's own value.
"""

from __future__ import annotations

from dataclasses import dataclass

from lfd_drake.results import RunResult


@dataclass(frozen=True)
class Finding:
    """``criterion`` is a key of ``result["criteria"]`` (or a prefix of several keys), and the
    key of its figures over seeds; ``covers``, further keys or prefixes the finding needs."""

    criterion: str
    words: str
    thesis: str
    covers: tuple[str, ...] = ()

    @property
    def prefixes(self) -> tuple[str, ...]:
        return (self.criterion, *self.covers)


FINDINGS: dict[str, tuple[Finding, ...]] = {
    "ch3_pick_and_place": (
        Finding(
            "child_alone_fails",
            "The child (spring array) alone cannot bring the token to box B (fig. 3.7).",
            "fails (one trial)",
        ),
        Finding(
            "t_lt_n_scale_1_misses_b",
            "With T<N and S = 1 the assistance is too weak in T: the child does not reach B "
            "(fig. 3.10).",
            "does not reach B",
        ),
        Finding(
            "t_lt_n_scale_2_reaches_b",
            "With T<N and S = 2 (the set the thesis chose) the child reaches B (fig. 3.10).",
            "reaches B",
        ),
        Finding(
            "T<N: larger S",
            "A larger S gives less deviation in the stiffer direction (Table 3.1, fig. 3.10).",
            "deviation falls as S rises",
            covers=("N<T: larger S",),
        ),
        Finding(
            "S=",
            "N<T, against T<N at the same S: more normal and less tangential deviation.",
            "more freedom in the softer direction",
        ),
        Finding(
            "transparency_position_error",
            "Direct force reflection is transparent: the master follows the slave in contact "
            "and the reflected force equals the wall's (§3.3).",
            "transparent teleoperation",
            covers=("transparency_force",),
        ),
        Finding(
            "gmm_k",
            "BIC chooses the number of Gaussian components K (fig. 3.3).",
            "K = 5",
        ),
    ),
    "ch4_tnvic_gaps": (
        Finding(
            "patient_alone_fails",
            "The patient alone (TENS, aiming at B') fails in every trial (fig. 4.7a).",
            "fails in all 3 trials",
        ),
        Finding(
            "assisted_all_succeed",
            "With TNVIC the patient passes both gaps without a contact and reaches B in every "
            "assisted trial (fig. 4.9).",
            "3 of 3 succeed",
        ),
        Finding(
            "worst_case_total_wall_contacts_within_limit",
            "Under the patient's maximum force along the four T–N diagonals, at most one trial "
            "touches a wall (fig. 4.10).",
            "1 contact in 4 trials, the (+,+) one, at gap D",
        ),
        Finding(
            "gmm_k",
            "BIC chooses the number of Gaussian components K (fig. 4.5).",
            "K = 7",
        ),
    ),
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

# What the criteria gave over seeds: experiment -> finding criterion -> (words, the runs).
_CH4_RUNS = "lfd-drake sweep diagrams/ch4_tnvic_gaps.yaml --seeds 20 --workers 2 (17 min)"
_CH3_RUNS = "lfd-drake sweep diagrams/ch3_pick_and_place.yaml --seeds 20 --workers 1 (27 min)"
_CH5_RUNS = "lfd-drake sweep diagrams/ch5_exp3_tens.yaml --seeds 20 --workers 1 (9 min)"
_NO_SEED = (
    "the same in every seed: without a tremor nothing in the experiment is random "
    "(tests/scenarios/test_ch5_seeds.py), so every seed runs seed 0's trials",
    "",
)
OVER_SEEDS: dict[str, dict[str, tuple[str, str]]] = {
    "ch3_pick_and_place": {
        "child_alone_fails": ("holds in 20 of 20 seeds (ends 98 mm outside B)", _CH3_RUNS),
        "t_lt_n_scale_1_misses_b": (
            "holds in 20 of 20 seeds (stays 3.0–5.3 mm outside B)",
            _CH3_RUNS,
        ),
        "t_lt_n_scale_2_reaches_b": (
            "holds in 20 of 20 seeds (enters B by 1.7–3.7 mm)",
            _CH3_RUNS,
        ),
        "T<N: larger S": (
            "holds in 20 of 20 seeds (each doubling of S at least halves it: ×1.93 or more)",
            _CH3_RUNS,
        ),
        "S=": ("holds in 20 of 20 seeds at S = 1, 2 and 4 (by ×1.88 or more)", _CH3_RUNS),
        "transparency_position_error": ("holds in 20 of 20 seeds", _CH3_RUNS),
        "gmm_k": ("K = 5 in 17, K = 8 in 2, K = 10 in 1 (K ≤ 8: 19 of 20)", _CH3_RUNS),
    },
    "ch4_tnvic_gaps": {
        "patient_alone_fails": ("holds in 20 of 20 seeds", _CH4_RUNS),
        "assisted_all_succeed": ("holds in 20 of 20 seeds", _CH4_RUNS),
        "worst_case_total_wall_contacts_within_limit": (
            "a rate: 17 of 80 worst-case trials touch a wall "
            "(21 %; the thesis: 1 in 4); "
            "(+,+) 10, (+,−) 0, (−,+) 0, (−,−) 7 of 20; at most 2 contacts in a seed in 20 of 20",
            _CH4_RUNS,
        ),
        "gmm_k": ("K = 6 in 2, K = 7 in 14, K = 8 in 4 (K ≤ 8: 20 of 20)", _CH4_RUNS),
    },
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
            _CH5_RUNS,
        ),
        "tank_fills_in_section_1": (
            "holds in 20 of 20 seeds (rises by 1.28–1.50 J and 0.40–0.55 J)",
            _CH5_RUNS,
        ),
        "tank_drains_in_section_2": (
            "holds in 20 of 20 seeds in both trials (falls by 41–54 mJ and 34–43 mJ; "
            "the criterion: > 10 mJ)",
            _CH5_RUNS,
        ),
    },
}


CRITERIA_WORDS: dict[str, str] = {
    "child_alone_fails": "the child alone does not reach box B",
    "t_lt_n_scale_1_misses_b": "with T<N, S = 1 the child does not reach box B",
    "t_lt_n_scale_2_reaches_b": "with T<N, S = 2 the child reaches box B with the token",
    "transparency_position_error": "DFR in contact: steady master–slave position error small",
    "transparency_force": "DFR in contact: reflected force equals the slave's contact force",
    "no_faults": "no sensor fault was flagged in any trial",
    "k_at_most_max_k": "BIC's K is at most criteria.max_k (the thesis's neighbourhood; "
    "checked when the run learns from its own simulated demonstrations)",
    "no_chatter": "in every trial the commanded and the human forces change sign in fewer "
    "than criteria.max_force_sign_flip_fraction of the steps (no chatter)",
    "field_force_within_limit": "the reshaped field's largest force in the workspace stays "
    "within the 40 N force limit",
    "patient_alone_fails": "the patient alone fails in every trial",
    "assisted_all_succeed": "every TNVIC-assisted trial passes both gaps and reaches B",
    "worst_case_total_wall_contacts_within_limit": (
        "under the worst-case forces, wall contacts in total within the limit"
    ),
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

METRIC_DEFINITIONS: dict[str, str] = {
    "success": "the trial's task done: token in B (ch. 3), B reached through both gaps without "
    "a wall contact (ch. 4), B reached without a wire touch (ch. 5)",
    "wall_contacts": "number of separate contacts with a gap wall or the wire",
    "reached_b": "the end-effector reached box B",
    "b_clearance_m": "how far the slave stayed outside box B at its closest (L∞, the box's "
    "own measure: min over t of ‖x − c_B‖∞ − half side); negative, how deep it entered B",
    "max_normal_deviation_m": "largest distance, normal to the learned path, from it: the GMR "
    "mean μ̂(t) in its T–N frame (ch. 3–4), the demonstrated path (ch. 5)",
    "max_tangential_deviation_m": "largest lag or lead along the learned path: along T from "
    "μ̂(t) (ch. 3–4), in arc length from the demonstration at the same time (ch. 5)",
    "final_distance_to_goal_m": "distance from B at the end of the trial",
    "peak_patient_force_N": "largest magnitude of the force the patient (and environment) put "
    "on the robot",
    "velocity_tracking_error_mps": "RMS of ‖ẋ − ẋ_d(x)‖ where the velocity field is non-zero",
    "speed_ratio_third_1": "speed against the demonstration's over the first third of the "
    "reach (from A to Lim before B; from the release point when that is further on): the "
    "demonstration's time over it / the trial's; < 1 slower",
    "speed_ratio_third_2": "the same over the middle third of the reach",
    "speed_ratio_third_3": "the same over the last third of the reach",
    "velocity_force_along_third_1_N": "mean F_vel along the motion over the first third "
    "(ẋᵀF_vel/‖ẋ‖): > 0 assists, < 0 resists",
    "velocity_force_along_third_2_N": "the same over the middle third",
    "velocity_force_along_third_3_N": "the same over the last third",
    "tank_min_J": "lowest energy-tank level S",
    "tank_max_J": "highest energy-tank level S",
    "tank_rise_section_1_J": "the tank's rise in section 1 (tremor on): its peak there − S(0)",
    "tank_drop_section_2_J": "the tank's drop in section 2 (tremor off): its section-1 peak "
    "− its lowest level in section 2",
    "passivity_margin_J": "min over t of ∫ẋᵀ(F_pa + F_ext) − (V(t) − V(0)), V = kinetic "
    "energy + U + S (5.28)–(5.31)",
    "faults": "sensor samples the controllers flagged as faulty",
    "commanded_force_sign_flip_fraction": "fraction of the steps at which the commanded "
    "force's increment turns round (ΔF_k ΔF_k−1 < 0, both above 0.1 mN), the largest over its "
    "components: ≈ 1 is a limit cycle at the step rate, a smooth force ≈ 0",
    "human_force_sign_flip_fraction": "the same for the forces the patient and the therapist "
    "put on the robot",
}

# Metrics measured against the learned path: undefined on a trial that never reached B.
PATH_METRICS = ("max_normal_deviation_m", "max_tangential_deviation_m")


def criterion_words(name: str) -> str:
    """A criterion of ``result.json`` in words (the ones built from parameter sets, such as
    ``"S=2: N<T more normal, less tangential deviation than T<N"``, are words already)."""
    return CRITERIA_WORDS.get(name, name)


def findings_for(result: RunResult) -> list[dict]:
    """Per finding of the run's experiment: words, thesis value, this run's value (its
    criteria), and the value over seeds where measured."""
    experiment, criteria = result.experiment, result.criteria
    measured = OVER_SEEDS.get(experiment, {})
    rows = []
    for finding in FINDINGS.get(experiment, ()):
        if finding.criterion == "gmm_k":
            run = "—" if result.chosen_k is None else f"K = {result.chosen_k}"
        else:
            checked = {**criteria, **result.observations}
            held = [v for k, v in checked.items() if k.startswith(finding.prefixes)]
            run = ("holds" if all(held) else "does not hold") if held else "not checked"
        over, sweep = measured.get(finding.criterion, ("not measured", ""))
        rows.append(
            {
                "finding": finding.words,
                "thesis": finding.thesis,
                "this_run": run,
                "over_seeds": over,
                "sweep": sweep,
            }
        )
    return rows
