"""What the chapter 5 law is given: the force answers the larger of the path and velocity
errors, each in its own deadbands; c_T its own."""

import numpy as np

from lfd_drake.experiments.ch5_adaptation.run import potential_answers_lag


def test_the_force_answers_a_lag_as_much_as_a_path_error():
    deadband = np.array([[0.004, 0.01], [0.004, 0.01], [0.004, 0.01], [0.004, 0.01]])
    errors = np.array(
        [
            [0.002, 0.005],  # both within: half a deadband each
            [0.002, 0.030],  # lagging: three velocity deadbands
            [0.012, 0.005],  # off the path: three path deadbands
            [0.002, np.nan],  # no velocity measured there: the path error alone
        ]
    )
    given = potential_answers_lag(errors, deadband)
    np.testing.assert_allclose(given[:, 0] / deadband[:, 0], [0.5, 3.0, 3.0, 0.5])
    np.testing.assert_array_equal(given[:, 1], errors[:, 1])  # c_T: its own error
    nothing = potential_answers_lag(np.full((1, 2), np.nan), deadband[:1])
    assert np.isnan(nothing[0, 0])  # nothing measured: the law gives what was learned
