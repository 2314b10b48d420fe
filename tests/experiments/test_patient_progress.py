import math

import numpy as np
import pytest

from lfd_drake.experiments.patient_progress import PatientProgress


def _session(progress, errors, assistance):
    state, seen = progress.initial(), []
    for r, (error, help_) in enumerate(zip(errors, assistance, strict=True), start=1):
        seen.append(progress.applied(state))
        state = progress.after(state, r, error, help_, assistance[0])
    return seen


def test_a_learner_learns_from_the_error_it_experiences_and_not_without_it():
    learner = PatientProgress("learner", retention=0.98, learning_rate=0.3)
    with_error = _session(learner, [0.5] * 20, [1.0] * 20)
    impairment = [m for m, _ in with_error]
    assert impairment[0] == 1.0 and all(np.diff(impairment) < 0)
    assert impairment[-1] < 0.3  # z* = b ε / (1 − a + b ε) = 0.88
    # A robot that removes every error stops the learning (Emken et al. 2007).
    assert all(m == 1.0 for m, _ in _session(learner, [0.0] * 20, [1.0] * 20))
    # More error than a deadband teaches no faster than one deadband.
    assert _session(learner, [5.0] * 5, [1.0] * 5) == _session(learner, [1.0] * 5, [1.0] * 5)
    # An error not measured teaches nothing.
    assert _session(learner, [math.nan] * 3, [1.0] * 3)[-1][0] == 1.0


def test_a_tiring_patient_grows_worse_with_repetitions_and_recovers_with_rest():
    tiring = PatientProgress("tiring", fatigue_per_repetition=0.1, rest_every=5, recovery=0.5)
    seen = _session(tiring, [0.5] * 11, [1.0] * 11)
    impairment, effort = [m for m, _ in seen], [e for _, e in seen]
    assert impairment[:5] == pytest.approx([1.0, 1.1, 1.2, 1.3, 1.4])
    assert impairment[5] == pytest.approx(1.25)  # the rest after the fifth halves 0.5
    assert effort[4] == pytest.approx(1.0 / 1.4)
    no_rest = PatientProgress("tiring", fatigue_per_repetition=0.1)
    assert _session(no_rest, [0.5] * 11, [1.0] * 11)[-1][0] == pytest.approx(2.0)


def test_a_slacker_gives_less_under_steady_help_and_not_when_the_help_fades():
    slacker = PatientProgress("slacker", slacking=0.6, effort_rate=0.3)
    steady = [e for _, e in _session(slacker, [0.5] * 20, [10.0] * 20)]
    assert steady[0] == 1.0 and steady[-1] == pytest.approx(0.4, abs=1e-3)
    fading = [e for _, e in _session(slacker, [0.5] * 20, [10.0 * 0.7**r for r in range(20)])]
    assert fading[-1] > 0.9
    assert all(0.0 <= e <= 1.0 for e in steady + fading)


def test_a_steady_patient_never_changes():
    seen = _session(PatientProgress(), [3.0] * 5, [1.0, 9.0, 0.1, 5.0, 2.0])
    assert seen == [(1.0, 1.0)] * 5


@pytest.mark.parametrize(
    "changes, named",
    [
        ({"kind": "sleepy"}, "kind"),
        ({"retention": 1.5}, "retention"),
        ({"learning_rate": -0.1}, "learning_rate"),
        ({"initial_effort": math.nan}, "initial_effort"),
        ({"fatigue_per_repetition": -1.0}, "fatigue_per_repetition"),
        ({"rest_every": -2}, "rest_every"),
        ({"rest_every": 2.5}, "rest_every"),
        ({"slacking": 11.0}, "slacking"),
    ],
)
def test_a_patient_out_of_range_is_refused_by_name(changes, named):
    with pytest.raises(ValueError, match=named):
        PatientProgress(**changes)


def test_every_kind_starts_from_its_initial_impairment():
    for kind in ("learner", "tiring", "slacker", "steady"):
        assert PatientProgress(kind, impairment=0.3).applied(PatientProgress().initial())[0] == 0.3
    with pytest.raises(ValueError, match="impairment"):
        PatientProgress(impairment=-0.5)
