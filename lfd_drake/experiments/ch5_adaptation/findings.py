"""What ch5_adaptation sets out to show (the thesis's future work, with its anchors), each
beside the criterion that checks it, what the criteria gave over seeds (``lfd-drake sweep``)
and its criteria in words."""

from __future__ import annotations

from lfd_drake.experiments.ch4_adaptation.findings import CRITERIA_WORDS as _SESSION_WORDS
from lfd_drake.reporting.findings import Finding

FINDINGS: dict[str, tuple[Finding, ...]] = {
    "ch5_adaptation": (
        Finding(
            "learner_assistance_falls",
            "As the patient learns, the fields' help fades: the last five repetitions need at "
            "most half the first five's.",
            "future work (conclusion, items 2–3); Emken et al. 2007: assistance fades to zero "
            "despite natural variability with a forgetting factor and an error deadband",
        ),
        Finding(
            "learner_succeeds",
            "While the help fades, at least 95 % of the learner's reaches end at B.",
            "the assist-as-needed aim: less help, the task still done",
        ),
        Finding(
            "tiring_assistance_rises_again",
            "For a patient who tires, the help rises again as the impairment grows.",
            "future work (conclusion, item 3): a patient who gets tired",
        ),
        Finding(
            "slacking_only_under_the_slower_law",
            "A law that relaxes slower than the patient slacks lets the slacker's effort "
            "fall; one that relaxes faster keeps it higher.",
            "Emken et al. 2007: the robot must relax faster than the human learns; "
            "Wolbrecht et al. 2008: patients slack when the robot does the work",
        ),
        Finding(
            "passive_in_every_repetition",
            "Every repetition is passive, whatever the scales: the scaled potential is the "
            "exact storage of its force and the tank pays for c_T.",
            "thesis §5.3 (passivity of the velocity-field controller with its tank), for "
            "scaled fields (docs/adaptation.md)",
        ),
    ),
}

# experiment -> finding criterion -> (words, the runs)
_RUNS = (
    "lfd-drake sweep diagrams/ch5_adaptation.yaml --seed 0 --seeds 20 --workers 2 --out "
    "results/sweep, stopped after 6 seeds (53 min)"
)
OVER_SEEDS: dict[str, dict[str, tuple[str, str]]] = {
    "ch5_adaptation": {
        "learner_assistance_falls": (
            "holds in 6 of 6 seeds: the last five need 11–26 % of the first five's "
            "(median 8.8 → 2.1 N s)",
            _RUNS,
        ),
        "learner_succeeds": ("holds in 6 of 6 seeds: 20 of 20 repetitions in each", _RUNS),
        "tiring_assistance_rises_again": (
            "observed, not a pass criterion: holds in 4 of 6 seeds (the last five at "
            "1.15–1.17 × the least five, against 1.11 × asked); in the other 2 the patient "
            "stops 42–50 mm short and the least five are the last five",
            _RUNS,
        ),
        "slacking_only_under_the_slower_law": (
            "holds in 6 of 6 seeds: effort over the last five 0.41–0.43 (slower law) and "
            "0.68–0.88 (faster)",
            _RUNS,
        ),
        "passive_in_every_repetition": (
            "holds in 6 of 6 seeds: the worst margin over every repetition 0 J; the tank "
            "within 19.94–20 J",
            _RUNS,
        ),
    }
}

CRITERIA_WORDS: dict[str, str] = {
    **_SESSION_WORDS,
    "assistance_within_force_limit": "the fields' commanded force stays within the force "
    "limit (40 N) in every repetition",
    "passive_in_every_repetition": "every repetition's passivity margin is at least "
    "−criteria.passivity_tolerance_J",
    "tank_within_bounds": "the tank stays within [0, S̄] in every repetition",
    "tiring_assistance_rises_again": "(observed, not a pass criterion) "
    + _SESSION_WORDS["tiring_assistance_rises_again"],
}
