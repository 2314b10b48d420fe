"""The thesis's findings for ch4_tnvic_gaps, each beside the criterion that checks it,
and what the criteria gave over seeds (``lfd-drake sweep``; the sweep each figure came from
is named); its criteria in words."""

from __future__ import annotations

from lfd_drake.reporting.findings import Finding

_RUNS = "lfd-drake sweep diagrams/ch4_tnvic_gaps.yaml --seeds 20 --workers 2 (17 min)"

FINDINGS: dict[str, tuple[Finding, ...]] = {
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
            value=7,
        ),
    ),
}

# experiment -> finding criterion -> (words, the runs)
OVER_SEEDS: dict[str, dict[str, tuple[str, str]]] = {
    "ch4_tnvic_gaps": {
        "patient_alone_fails": ("holds in 20 of 20 seeds", _RUNS),
        "assisted_all_succeed": ("holds in 20 of 20 seeds", _RUNS),
        "worst_case_total_wall_contacts_within_limit": (
            "a rate: 17 of 80 worst-case trials touch a wall "
            "(21 %; the thesis: 1 in 4); "
            "(+,+) 10, (+,−) 0, (−,+) 0, (−,−) 7 of 20; at most 2 contacts in a seed in 20 of 20",
            _RUNS,
        ),
        "gmm_k": ("K = 6 in 2, K = 7 in 14, K = 8 in 4 (K ≤ 8: 20 of 20)", _RUNS),
    },
}

CRITERIA_WORDS: dict[str, str] = {
    "patient_alone_fails": "the patient alone fails in every trial",
    "assisted_all_succeed": "every TNVIC-assisted trial passes both gaps and reaches B",
    "worst_case_total_wall_contacts_within_limit": (
        "under the worst-case forces, wall contacts in total within the limit"
    ),
}
