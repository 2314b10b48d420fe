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
OVER_SEEDS: dict[str, dict[str, tuple[str, str]]] = {}

CRITERIA_WORDS: dict[str, str] = {
    **_SESSION_WORDS,
    "assistance_within_force_limit": "the fields' commanded force stays within the force "
    "limit (40 N) in every repetition",
    "passive_in_every_repetition": "every repetition's passivity margin is at least "
    "−criteria.passivity_tolerance_J",
    "tank_within_bounds": "the tank stays within [0, S̄] in every repetition",
}
