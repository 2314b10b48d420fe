"""A short therapy session of the adapted chapter 5 fields, end to end (slow: ~40 s)."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from lfd_drake.experiments import load_experiment
from lfd_drake.experiments.ch5_adaptation import run as adaptation
from lfd_drake.experiments.ch5_adaptation.figures import write_figures
from lfd_drake.experiments.common import run_and_write_experiment
from lfd_drake.experiments.patient_progress import PatientProgress
from lfd_drake.learning.adaptation import AdaptationLaw
from lfd_drake.learning.field_scaling import scaled_fields
from lfd_drake.reporting.results import RunResult
from lfd_drake.station.field_assistance import bounded_field

FILE = Path(__file__).resolve().parents[3] / "diagrams" / "ch5_adaptation.yaml"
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
    out = tmp_path_factory.mktemp("ch5_adaptation")
    result, summary = run_and_write_experiment(adaptation.run, write_figures, config, out)
    return config, result, summary, out


def test_each_repetition_is_a_row_with_its_scales_safety_and_the_patient_it_met(session):
    config, result, summary, out = session
    rows = summary["trials"]
    assert [row["name"] for row in rows] == ["learner_01", "learner_02", "learner_03"]
    assert all(row["kind"] == "repetition" and row["session"] == "learner" for row in rows)
    assert rows[0]["scale_potential"] == [1.0] * 4 and rows[0]["scale_damping"] == [1.0] * 4
    assert rows[2]["least_scale"] < 1.0  # the law relaxed something
    impairment = [row["impairment"] for row in rows]
    assert impairment[0] == 1.0 and impairment[1] < 1.0 and impairment[2] < impairment[1]
    for row in rows:  # safety in every repetition
        assert row["passivity_margin_J"] >= -config.criteria.passivity_tolerance_J
        assert 0.0 <= row["tank_min_J"] and row["tank_max_J"] <= config.tank.capacity + 1e-6
    assert summary["criteria"]["passive_in_every_repetition"]
    assert summary["worst_passivity_margin_J"] == min(r["passivity_margin_J"] for r in rows)
    RunResult.from_json(summary)  # the schema every reader relies on
    assert (out / "result.json").exists()
    assert set(summary["figures"]) == {
        "adaptation_repetitions.png",
        "adaptation_field_scale.png",
    }


def test_the_next_scale_is_the_law_applied_to_the_errors_measured(session):
    config, result, summary, _ = session
    rows, model = summary["trials"], result.model
    errors = adaptation.repetition_errors(result.logs["learner_01"], model, LAW, config.goal_radius)
    deadband = LAW.deadband(adaptation.segment_sigma(model, LAW))
    given = adaptation.potential_answers_lag(errors, deadband)
    expected = LAW.update(LAW.initial(), given, deadband)
    second = np.column_stack([rows[1]["scale_potential"], rows[1]["scale_damping"]])
    np.testing.assert_allclose(second, expected, rtol=1e-12)
    within = given < deadband
    assert within.any() and np.allclose(second[within], LAW.forgetting)
    # The row keeps the errors measured, not what the law was given.
    assert rows[0]["rms_normal_error_m"] == pytest.approx(np.sqrt(np.nanmean(errors[:, 0] ** 2)))


def test_the_last_repetition_ran_with_its_scaled_potential(session):
    config, result, summary, _ = session
    row, log = summary["trials"][2], result.logs["learner_03"]
    scale = np.column_stack([row["scale_potential"], row["scale_damping"]])
    potential = bounded_field(scaled_fields(result.model, scale)[0], config.safety)
    learned = bounded_field(result.model.potential, config.safety)
    x = log.position
    np.testing.assert_allclose(
        log.series["potential_force"], potential.force(x), rtol=1e-9, atol=1e-12
    )
    assert not np.allclose(log.series["potential_force"], learned.force(x), rtol=1e-3)


def test_a_repetition_is_the_same_for_the_same_seed(session):
    config, result, _, _ = session
    patient = adaptation.practising_patient(config, result.model, 0.5, 0.8)
    scale = np.full((LAW.segments, 2), 0.4)
    runs = [
        adaptation.repetition(config, result.model, scale, patient, np.random.default_rng(3))
        for _ in range(2)
    ]
    np.testing.assert_array_equal(runs[0].position, runs[1].position)
    np.testing.assert_array_equal(runs[0].series["tank"], runs[1].series["tank"])


def test_one_demonstration_gives_no_deadband(session):
    _, result, _, _ = session
    one = replace(result.model, demonstrations=result.model.demonstrations[:1])
    with pytest.raises(ValueError, match="at least two demonstrations"):
        adaptation.segment_sigma(one, LAW)


def test_the_report_page_shows_each_session_first_and_last_five(session):
    from lfd_drake.reporting.report import write_report

    _, _, summary, out = session
    write_report(out)
    page = (out / "index.html").read_text()
    s = summary["sessions"]["learner"]
    assert "<h2>Sessions</h2>" in page
    first, last = s["first_five_assistance_impulse_Ns"], s["last_five_assistance_impulse_Ns"]
    assert f"{first:.1f} → {last:.1f}" in page


def test_a_reach_that_stops_short_is_an_error_where_it_stopped(session):
    config, result, _, _ = session
    log, model = result.logs["learner_01"], result.model
    path = model.resampled.positions
    progress = np.argmin(np.linalg.norm(log.position[:, None, :] - path[None], axis=2), axis=1)
    stop = int(np.argmax(progress >= int(0.7 * len(path))))  # 70 % along, then it stays
    frozen = {
        key: np.vstack([v[:stop], np.repeat(v[stop - 1 : stop], 2000, 0)])
        for key, v in {"position": log.position, "velocity": log.velocity}.items()
    }
    desired = np.vstack(
        [log.series["desired_velocity"][:stop]]
        + [log.series["desired_velocity"][stop - 1 : stop]] * 1
        + [np.zeros((1999, 2))]
    )
    short = replace(
        log,
        times=np.arange(len(frozen["position"])) * 1e-3,
        position=frozen["position"],
        velocity=frozen["velocity"],
        series={**log.series, "desired_velocity": desired},
    )
    errors = adaptation.repetition_errors(short, model, LAW, config.goal_radius)
    whole = adaptation.repetition_errors(log, model, LAW, config.goal_radius)
    left = np.linalg.norm(short.position[-1] - model.potential.target)
    stalled = int(0.7 * LAW.segments)  # 70 % along the path: the segment it stopped in
    assert errors[stalled, 0] == pytest.approx(left) and left > 0.05
    assert np.all(np.isnan(errors[stalled + 1 :, 0]))  # never reached: what was learned
    np.testing.assert_allclose(errors[:stalled, 0], whole[:stalled, 0], rtol=0.2)


def test_every_segment_has_a_deadband_even_where_the_demonstrations_start_from_rest(session):
    _, result, _, _ = session
    fine = AdaptationLaw(segments=40)  # the first segments hold only the start from rest
    sigma = adaptation.segment_sigma(result.model, fine)
    assert sigma.shape == (40, 2) and np.all(np.isfinite(sigma)) and np.all(sigma > 0.0)
    fine.update(fine.initial(), np.full((40, 2), 0.001), fine.deadband(sigma))  # accepted
