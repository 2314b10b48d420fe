"""A short therapy session of the adapted TNVIC, end to end (slow: ~30 s)."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from lfd_drake.experiments import load_experiment
from lfd_drake.experiments.ch4_adaptation import run as adaptation
from lfd_drake.experiments.ch4_adaptation.figures import write_figures
from lfd_drake.experiments.common import run_and_write_experiment
from lfd_drake.experiments.patient_progress import PatientProgress
from lfd_drake.learning.adaptation import AdaptationLaw, ScaleSchedule
from lfd_drake.reporting.results import RunResult

FILE = Path(__file__).resolve().parents[3] / "diagrams" / "ch4_adaptation.yaml"
LAW = AdaptationLaw(forgetting=0.7, gain=0.5, segments=4)

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    config, _ = load_experiment(FILE)
    config = replace(
        config,
        demonstrations=2,
        repetitions=3,
        law=LAW,
        sessions=(adaptation.SessionConfig("learner", PatientProgress("learner")),),
    )
    out = tmp_path_factory.mktemp("ch4_adaptation")
    result, summary = run_and_write_experiment(adaptation.run, write_figures, config, out)
    return config, result, summary, out


def test_each_repetition_is_a_row_with_its_scales_and_the_patient_it_met(session):
    config, result, summary, out = session
    rows = summary["trials"]
    assert [row["name"] for row in rows] == ["learner_01", "learner_02", "learner_03"]
    assert all(row["kind"] == "repetition" and row["session"] == "learner" for row in rows)
    assert rows[0]["scale_tangential"] == [1.0] * 4 and rows[0]["scale_normal"] == [1.0] * 4
    # The learner met an error, so it learned: its impairment fell, repetition by repetition.
    impairment = [row["impairment"] for row in rows]
    assert impairment[0] == 1.0 and impairment[1] < 1.0 and impairment[2] < impairment[1]
    RunResult.from_json(summary)  # the schema every reader relies on
    assert (out / "result.json").exists()
    assert set(summary["figures"]) == {"adaptation_repetitions.png", "adaptation_stiffness.png"}


def test_the_next_scale_is_the_law_applied_to_the_errors_measured(session):
    config, result, summary, _ = session
    rows, model = summary["trials"], result.model
    first = result.logs["learner_01"]
    errors = adaptation.repetition_errors(first, model, LAW)
    deadband = LAW.deadband(adaptation.segment_sigma(model, config, LAW))
    expected = LAW.update(LAW.initial(), errors, deadband)
    second = np.column_stack([rows[1]["scale_tangential"], rows[1]["scale_normal"]])
    np.testing.assert_allclose(second, expected, rtol=1e-12)
    # Within the deadband a segment fades by f; beyond it, it rises by g per deadband.
    within = errors < deadband
    assert within.any() and np.allclose(second[within], LAW.forgetting)


def test_the_tnvic_ran_each_repetition_at_its_scale(session):
    _, result, summary, _ = session
    first, last = result.logs["learner_01"], result.logs["learner_03"]
    row = summary["trials"][2]
    schedule = ScaleSchedule.over(
        result.model.time_range, np.column_stack([row["scale_tangential"], row["scale_normal"]])
    )
    # k_TN depends on the learned target alone, so the ratio of the two logs is the scale
    # at the time each update read (the log's sample k is the update at (k − 1) ms).
    wanted = np.array([schedule.at(max(t - 1e-3, 0.0)) for t in last.times])
    ratio = last.series["stiffness"][1:] / first.series["stiffness"][1:]  # k = 0 before
    np.testing.assert_allclose(ratio, wanted[1:], rtol=1e-9)
    assert ratio.min() < 0.75  # and it was scaled down somewhere


def test_a_repetition_is_the_same_for_the_same_seed(session):
    config, result, _, _ = session
    one = replace(config, repetitions=1)
    reference = adaptation.learned_movement(config, result.model)
    seeds = np.random.SeedSequence(7).spawn(1)
    runs = [
        adaptation.run_session(one, one.sessions[0], result.model, reference, seeds, print)[0]
        for _ in range(2)
    ]
    assert runs[0] == runs[1]


def test_the_report_page_shows_each_session_first_and_last_five(session):
    from lfd_drake.reporting.report import write_report

    _, _, summary, out = session
    write_report(out)
    page = (out / "index.html").read_text()
    s = summary["sessions"]["learner"]
    first, last = s["first_five_assistance_impulse_Ns"], s["last_five_assistance_impulse_Ns"]
    assert "<h2>Sessions</h2>" in page
    assert f"<td>learner</td><td>{first:.1f} → {last:.1f}</td>" in page
