"""The humans as typed configuration: one type per kind of human, shared by the chapters, each
field used (a tremor block means the same in chapter 4 and chapter 5)."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from lfd_drake.experiments import DIAGRAMS, ConfigError, load_experiment
from lfd_drake.experiments.ch4_tnvic_gaps.trial_diagram import tens_patient_arguments
from lfd_drake.experiments.human_configs import (
    SpringArrayPatientConfig,
    TensPatientConfig,
    TherapistConfig,
    TremorConfig,
    VaryingTherapistConfig,
)


def written(tmp_path, data) -> Path:
    path = tmp_path / "variant.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_each_experiment_reads_its_humans_as_their_kind(tmp_path):
    kinds = {
        "ch3_pick_and_place": ("child", SpringArrayPatientConfig, VaryingTherapistConfig),
        "ch4_tnvic_gaps": ("patient", TensPatientConfig, VaryingTherapistConfig),
        "ch5_exp3_tens": ("patient", SpringArrayPatientConfig, TherapistConfig),
    }
    for experiment, (block, patient, therapist) in kinds.items():
        config, _ = load_experiment(DIAGRAMS / f"{experiment}.yaml")
        assert type(getattr(config, block)) is patient
        assert type(config.therapist) is therapist
    # A chapter 5 therapist block is a plain therapist: the variability is not its key.
    data = yaml.safe_load((DIAGRAMS / "ch5_exp1_reaching.yaml").read_text())
    data["therapist"]["gap_speed_ratio"] = 0.5
    with pytest.raises(ConfigError, match=r"therapist\.gap_speed_ratio: unknown key"):
        load_experiment(written(tmp_path, data))


def test_a_tremor_draws_its_frequency_within_its_spread_then_its_phase():
    tremor = TremorConfig(amplitude=2.0, frequency=4.0, frequency_spread=0.1)
    drawn = tremor.drawn(np.random.default_rng(3))
    rng = np.random.default_rng(3)
    spread, phase = rng.uniform(-1, 1), rng.uniform(0.0, 2.0 * np.pi)
    assert drawn.frequency == 4.0 * (1.0 + 0.1 * spread) and drawn.phase == phase
    assert 3.6 <= drawn.frequency <= 4.4
    # Without a spread only the phase is drawn (the one draw a chapter 5 seed enters).
    still = TremorConfig(amplitude=8.0, frequency=1.5).drawn(np.random.default_rng(3))
    assert still.frequency == 1.5 and still.phase == np.random.default_rng(3).uniform(0, 2 * np.pi)
    configured = tremor.drawn(None)
    assert (configured.frequency, configured.phase) == (4.0, 0.0)


def test_a_tens_patient_tremor_keeps_to_its_section():
    """``active_below_x1`` reaches the chapter 4 patient as it does the chapter 5 one."""
    config, _ = load_experiment(DIAGRAMS / "ch4_tnvic_gaps.yaml")
    patient = config.patient
    limited = type(patient)(
        **{**patient.__dict__, "tremor": TremorConfig(2.0, active_below_x1=0.0)}
    )
    law = tens_patient_arguments(type(config)(**{**config.__dict__, "patient": limited}), None)
    tremor = law["tremor"]
    t = 1.0 / 16.0  # a quarter period at 4 Hz: the sine at its peak
    np.testing.assert_allclose(tremor.force(t, np.array([-0.05, 0.0])), [0.0, 2.0])
    np.testing.assert_allclose(tremor.force(t, np.array([0.05, 0.0])), [0.0, 0.0])


def test_the_chapter_3_child_has_no_tremor(tmp_path):
    data = yaml.safe_load((DIAGRAMS / "ch3_pick_and_place.yaml").read_text())
    data["child"]["tremor"] = {"amplitude": 1.0}
    with pytest.raises(
        ConfigError, match="child.tremor.amplitude: the chapter 3 child has no tremor"
    ):
        load_experiment(written(tmp_path, data))
