"""The sessions' criteria from their summaries: each can fail."""

from dataclasses import replace
from pathlib import Path

import pytest

from lfd_drake.experiments import load_experiment
from lfd_drake.experiments.therapy_sessions import session_criteria, session_summary

FILE = Path(__file__).resolve().parents[3] / "diagrams" / "ch4_adaptation.yaml"


def _rows(assistance, success=True, effort=1.0, impairment=1.0):
    return [
        {
            "success": success if isinstance(success, bool) else success[i],
            "assistance_impulse_Ns": a,
            "assistance_energy_J": 0.1,
            "rms_normal_error_m": 0.003,
            "effort": effort if isinstance(effort, float) else effort[i],
            "impairment": impairment if isinstance(impairment, float) else impairment[i],
            "least_scale": 0.5,
        }
        for i, a in enumerate(assistance)
    ]


def _sessions(learner=None, tiring=None, slow=None, fast=None):
    falling = [50.0 - 2.0 * i for i in range(20)]
    return {
        "learner": session_summary(learner or _rows(falling)),
        "learner_fixed": session_summary(_rows([50.0] * 20)),
        "tiring": session_summary(
            tiring or _rows([50.0 - 2 * i for i in range(10)] + [40.0 + 3 * i for i in range(10)])
        ),
        "slacker_slow_law": session_summary(slow or _rows([14.0] * 20, effort=0.42)),
        "slacker_fast_law": session_summary(fast or _rows([7.5] * 20, effort=0.69)),
    }


@pytest.fixture(scope="module")
def config():
    return load_experiment(FILE)[0]


def test_the_criteria_of_a_session_that_went_as_wanted_hold(config):
    criteria = session_criteria(config, _sessions())
    assert criteria == {
        "learner_assistance_falls": True,
        "learner_succeeds": True,
        "tiring_assistance_rises_again": True,
        "slacking_only_under_the_slower_law": True,
    }  # the control (learner_fixed, adapt: false) has none


def test_each_criterion_fails_when_its_finding_does_not_hold(config):
    flat = _rows([50.0] * 20)
    assert not session_criteria(config, _sessions(learner=flat))["learner_assistance_falls"]
    one_in_ten_fails = _rows([50.0 - 2 * i for i in range(20)], [i % 10 != 0 for i in range(20)])
    assert not session_criteria(config, _sessions(learner=one_in_ten_fails))["learner_succeeds"]
    still_falling = _rows([50.0 - 2 * i for i in range(20)])
    assert not session_criteria(config, _sessions(tiring=still_falling))[
        "tiring_assistance_rises_again"
    ]
    same_effort = _rows([7.5] * 20, effort=0.5)
    assert not session_criteria(config, _sessions(fast=same_effort, slow=same_effort))[
        "slacking_only_under_the_slower_law"
    ]


def test_which_slacker_law_is_the_slower_comes_from_its_forgetting_factor(config):
    swapped = replace(config, sessions=(*config.sessions[:3], *config.sessions[3:][::-1]))
    # The same summaries under swapped names: the slower law is still the one with f = 0.99.
    sessions = _sessions(slow=_rows([7.5] * 20, effort=0.69), fast=_rows([14.0] * 20, effort=0.42))
    assert session_criteria(swapped, sessions)["slacking_only_under_the_slower_law"] is False


@pytest.mark.parametrize("rise, holds", [(1.15, False), (1.25, True)])
def test_the_tiring_patients_rise_is_judged_against_its_impairments(config, rise, holds):
    """The impairment rises from 1.0 (the five of least assistance) to 1.4 (the last five): at
    min_rise_share 0.5 the assistance must rise by at least 1 + 0.5 × 0.4 = 1.2 ×. A rise of
    1.15 × holds against a fixed 1.0 but not against the impairment's."""
    assert config.adaptation_criteria.min_rise_share == 0.5
    assistance = [40.0] * 15 + [40.0 * rise] * 5
    impairment = [1.0] * 15 + [1.4] * 5
    summary = session_summary(_rows(assistance, impairment=impairment))
    assert summary["least_five_impairment"] == 1.0 and summary["last_five_impairment"] == 1.4
    sessions = {**_sessions(), "tiring": summary}
    assert session_criteria(config, sessions)["tiring_assistance_rises_again"] is holds
