import numpy as np
import pytest

from lfd_drake.experiments import DIAGRAMS, load_experiment
from lfd_drake.learning.learned_models import TimedDemonstration, learn_field_model
from lfd_drake.learning.potential_field import PotentialFieldParameters


@pytest.fixture(scope="module")
def ch5_setup(reach):
    """Chapter 5 exp. 1's configuration and a field model learned from the curved reach (60
    samples): the loop the fault tests inject into."""
    config, _ = load_experiment(DIAGRAMS / "ch5_exp1_reaching.yaml")
    demonstration = reach()
    times = np.linspace(0.0, 4.0, len(demonstration.positions))
    model = learn_field_model(
        [TimedDemonstration(times, demonstration)], PotentialFieldParameters(samples=60), 0.03
    )
    return config, model
