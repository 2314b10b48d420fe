"""What ch4_adaptation sets out to show (the thesis's future work, with its anchors), each
beside the criterion that checks it, what the criteria gave over seeds (``lfd-drake sweep``)
and its criteria in words."""

from __future__ import annotations

from lfd_drake.reporting.findings import Finding

_RUNS = (
    "lfd-drake sweep diagrams/ch4_adaptation.yaml --seed 1 --seeds 12 --workers 2 --out "
    "results/sweep (60 min), beside the first 8 seeds of a --seed 0 sweep"
)

FINDINGS: dict[str, tuple[Finding, ...]] = {
    "ch4_adaptation": (
        Finding(
            "learner_assistance_falls",
            "As the patient learns, the assistance fades: the last five repetitions need at "
            "most half the first five's.",
            "future work (conclusion, items 2–3); Emken et al. 2007: assistance fades to zero "
            "despite natural variability with a forgetting factor and an error deadband",
        ),
        Finding(
            "learner_succeeds",
            "While the assistance fades, at least 95 % of the learner's repetitions pass "
            "both gaps without a contact and reach B.",
            "the assist-as-needed aim: less help, the task still done",
        ),
        Finding(
            "tiring_assistance_rises_again",
            "For a patient who tires, the assistance rises again as the impairment grows.",
            "future work (conclusion, item 3): a patient who gets tired",
        ),
        Finding(
            "slacking_only_under_the_slower_law",
            "A law that relaxes slower than the patient slacks lets the slacker's effort "
            "fall; one that relaxes faster keeps it higher.",
            "Emken et al. 2007: the robot must relax faster than the human learns; "
            "Wolbrecht et al. 2008: patients slack when the robot does the work",
        ),
    ),
}

# experiment -> finding criterion -> (words, the runs)
OVER_SEEDS: dict[str, dict[str, tuple[str, str]]] = {
    "ch4_adaptation": {
        "learner_assistance_falls": (
            "holds in 12 of 12 seeds, and in 8 of 8 of an earlier sweep: the last five need "
            "13–14 % of the first five's (median 35.0 → 4.8 N s); at the learned stiffness the "
            "same learner keeps 37–41 %",
            _RUNS,
        ),
        "learner_succeeds": ("holds in 12 of 12 seeds: 20 of 20 repetitions in each", _RUNS),
        "tiring_assistance_rises_again": (
            "holds in 12 of 12 seeds (and in the earlier 8): the last five at 1.19–1.24 × the "
            "least five, against 1.09–1.13 × asked (half the impairment's rise); a fixed 1.2 × "
            "failed 2 of the 12; it then fails repetitions (success 15–100 %, median 85 %) "
            "where the law has relaxed segments: at the learned stiffness it succeeded in "
            "every repetition (2 seeds)",
            _RUNS,
        ),
        "slacking_only_under_the_slower_law": (
            "holds in 12 of 12 seeds: effort over the last five 0.415 (slower law) and 0.70 "
            "(faster), medians; the difference 0.26–0.30",
            _RUNS,
        ),
    }
}

CRITERIA_WORDS: dict[str, str] = {
    "learner_assistance_falls": "the learner's assistance (∫|F_c| dt) over the last five "
    "repetitions is at most adaptation_criteria.max_assistance_ratio of the first five's",
    "learner_succeeds": "at least adaptation_criteria.min_success_rate of the learner's "
    "repetitions succeed",
    "tiring_assistance_rises_again": "the tiring patient's assistance over the last five "
    "repetitions is above its least over any five running repetitions × (1 + "
    "adaptation_criteria.min_rise_share × the rise of its mean impairment between the same "
    "two windows)",
    "slacking_only_under_the_slower_law": "the slacker's effort over the last five "
    "repetitions is higher under the faster-relaxing law, by at least "
    "adaptation_criteria.min_slacking_difference",
    "assistance_within_force_limit": "the robot's commanded force stays within "
    "controller.max_force in every repetition",
}
