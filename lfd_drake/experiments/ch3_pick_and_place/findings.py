"""The thesis's findings for ch3_pick_and_place, each beside the criterion that checks it,
and what the criteria gave over seeds (``lfd-drake sweep``; the sweep each figure came from
is named); its criteria in words."""

from __future__ import annotations

from lfd_drake.reporting.findings import Finding

_RUNS = "lfd-drake sweep diagrams/ch3_pick_and_place.yaml --seeds 20 --workers 1 (27 min)"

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
            value=5,
        ),
    ),
}

# experiment -> finding criterion -> (words, the runs)
OVER_SEEDS: dict[str, dict[str, tuple[str, str]]] = {
    "ch3_pick_and_place": {
        "child_alone_fails": ("holds in 20 of 20 seeds (ends 98 mm outside B)", _RUNS),
        "t_lt_n_scale_1_misses_b": (
            "holds in 20 of 20 seeds (stays 3.0–5.3 mm outside B)",
            _RUNS,
        ),
        "t_lt_n_scale_2_reaches_b": (
            "holds in 20 of 20 seeds (enters B by 1.7–3.7 mm)",
            _RUNS,
        ),
        "T<N: larger S": (
            "holds in 20 of 20 seeds (each doubling of S at least halves it: ×1.93 or more)",
            _RUNS,
        ),
        "S=": ("holds in 20 of 20 seeds at S = 1, 2 and 4 (by ×1.88 or more)", _RUNS),
        "transparency_position_error": ("holds in 20 of 20 seeds", _RUNS),
        "gmm_k": ("K = 5 in 17, K = 8 in 2, K = 10 in 1 (K ≤ 8: 19 of 20)", _RUNS),
    },
}

CRITERIA_WORDS: dict[str, str] = {
    "child_alone_fails": "the child alone does not reach box B",
    "t_lt_n_scale_1_misses_b": "with T<N, S = 1 the child does not reach box B",
    "t_lt_n_scale_2_reaches_b": "with T<N, S = 2 the child reaches box B with the token",
    "transparency_position_error": "DFR in contact: steady master–slave position error small",
    "transparency_force": "DFR in contact: reflected force equals the slave's contact force",
}
