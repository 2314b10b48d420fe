"""Shared checks of the trials that run on kept Diagrams (one per trial kind)."""

import numpy as np


def assert_same_log(log, other) -> None:
    """Two trial logs are bit-for-bit equal: states, human forces and every logged series."""
    np.testing.assert_array_equal(log.times, other.times)
    np.testing.assert_array_equal(log.position, other.position)
    np.testing.assert_array_equal(log.velocity, other.velocity)
    np.testing.assert_array_equal(log.patient_force, other.patient_force)
    assert log.series.keys() == other.series.keys()
    for key in log.series:
        np.testing.assert_array_equal(log.series[key], other.series[key], err_msg=key)


def kept_then_alone(kept_diagrams, run, first, second):
    """``run(*second)`` after ``run(*first)`` on the Diagram kept by ``kept_diagrams``,
    asserted equal to ``run(*second)`` alone on a Diagram built for it; ``run`` returns
    ``(log, diagram)``. Returns the second trial's log."""
    kept_diagrams.clear()
    _, kept = run(*first)
    log, diagram = run(*second)
    assert diagram is kept  # the second trial ran on the first one's Diagram
    kept_diagrams.clear()
    alone, own = run(*second)
    assert own is not kept
    assert_same_log(log, alone)
    return log
