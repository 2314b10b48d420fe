"""The controller tick harness's percentiles (each experiment's tick is tested beside it:
``tests/experiments/*/test_bench.py``)."""

import numpy as np
import pytest

from lfd_drake.analysis.controller_tick import percentiles


def test_percentiles_are_ordered_and_name_the_tail():
    ticks = np.concatenate([np.full(998, 10.0), [200.0, 900.0]])
    found = percentiles(ticks)
    assert found["median"] == 10.0 and found["maximum"] == 900.0
    assert found["median"] <= found["99th percentile"] <= found["99.9th percentile"] <= 900.0
    assert found["99.9th percentile"] == pytest.approx(200.7)  # numpy's linear interpolation
