"""The thesis's findings beside this project's: the :class:`Finding` type, each run's findings
as its experiment states them (``experiments/<name>/findings.py``: each finding in words, the
thesis's own value, the criterion of ``result.json`` that checks it, and what the criterion
gave over seeds), and the shared criteria and per-trial metrics in words.
"""

from __future__ import annotations

from dataclasses import dataclass

from lfd_drake.reporting.results import RunResult


@dataclass(frozen=True)
class Finding:
    """``criterion`` is a key of ``result["criteria"]`` (or a prefix of several keys), and the
    key of its figures over seeds; ``covers``, further keys or prefixes the finding needs."""

    criterion: str
    words: str
    thesis: str
    covers: tuple[str, ...] = ()
    value: float | None = None  # the thesis's own number, where the finding is one (K)

    @property
    def prefixes(self) -> tuple[str, ...]:
        return (self.criterion, *self.covers)


CRITERIA_WORDS: dict[str, str] = {  # criteria every experiment may have; each adds its own
    "no_faults": "no sensor fault was flagged in any trial",
    "k_at_most_max_k": "BIC's K is at most criteria.max_k (the thesis's neighbourhood; "
    "checked when the run learns from its own simulated demonstrations)",
    "no_chatter": "in every trial the commanded and the human forces change sign in fewer "
    "than criteria.max_force_sign_flip_fraction of the steps (no chatter)",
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

# Metrics measured against the learned path: on a trial that never reached B they measure
# how far it strayed before the trial ended, and are shown with that said (as Table 3.1 gives
# them, one number in both tables).
PATH_METRICS = ("max_normal_deviation_m", "max_tangential_deviation_m")


def criterion_words(name: str, experiment: str) -> str:
    """A criterion of ``result.json`` in words, the experiment's own or the shared ones (the
    ones built from parameter sets, such as ``"S=2: N<T more normal, less tangential deviation
    than T<N"``, are words already)."""
    from lfd_drake.experiments import experiment_for

    own = experiment_for(experiment).criteria_words
    return own.get(name, CRITERIA_WORDS.get(name, name))


def findings_for(result: RunResult) -> list[dict]:
    """Per finding of the run's experiment: words, thesis value, this run's value (its
    criteria), and the value over seeds where measured."""
    from lfd_drake.experiments import experiment_for

    criteria = result.criteria
    findings, measured = experiment_for(result.experiment).findings(result.experiment)
    # The figures over seeds are the shipped experiment's: a run on a model of one's own
    # (run --model) has none of its own.
    sources = [str(s) for s in result.details.get("learned_from", [])]
    own_model = not all(s.startswith("simulated demonstration") for s in sources)
    rows = []
    for finding in findings:
        if finding.criterion == "gmm_k":
            run = _k_against_the_thesis(result.chosen_k, finding.value, criteria)
        else:
            checked = {**criteria, **result.observations}
            held = [v for k, v in checked.items() if k.startswith(finding.prefixes)]
            run = ("holds" if all(held) else "does not hold") if held else "not checked"
        over, sweep = measured.get(finding.criterion, ("not measured", ""))
        if own_model:
            over, sweep = "not measured for this model (the shipped experiment's are)", ""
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


def _k_against_the_thesis(k: int | None, thesis: float | None, criteria) -> str:
    """K by BIC against the thesis's K: "holds" only when it is the thesis's value; K within
    the thesis's neighbourhood (the ``k_at_most_max_k`` criterion) is said as that."""
    if k is None:
        return "—"
    if thesis is not None and k == thesis:
        return f"K = {k}: holds (the thesis's value)"
    near = criteria.get("k_at_most_max_k")
    said = "" if near is None else f"; {'within' if near else 'outside'} criteria.max_k"
    return f"K = {k}: not the thesis's {thesis:g}{said}" if thesis is not None else f"K = {k}"
