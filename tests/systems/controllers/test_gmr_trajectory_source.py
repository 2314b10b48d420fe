import numpy as np
import pytest
from fixtures.synthetic import straight_reach_gmr
from pydrake.systems.analysis import Simulator

from lfd_drake.learning import Gmr
from lfd_drake.systems.controllers.gmr_trajectory_source import (
    GmrTrajectorySource,
    held_tangent_angles,
)


def output_at(source, t):
    """Outputs after the periodic update at ``t`` (the state holds until the next tick)."""
    context = source.CreateDefaultContext()
    Simulator(source, context).AdvanceTo(t + 0.5e-3)
    return {
        name: source.GetOutputPort(name).Eval(context)
        for name in ("target", "target_derivative", "covariance", "frame")
    }


def test_outputs_follow_the_gmr_inside_the_time_range():
    gmr = straight_reach_gmr()
    source = GmrTrajectorySource(gmr, (0.0, 11.0))
    values = output_at(source, 3.0)
    np.testing.assert_allclose(values["target"], gmr.mean(3.0), atol=1e-12)
    np.testing.assert_allclose(values["target_derivative"], gmr.mean_derivative(3.0), atol=1e-12)
    np.testing.assert_allclose(values["covariance"], gmr.covariance(3.0).ravel(), atol=1e-15)
    angle = np.arctan2(*gmr.mean_derivative(3.0)[::-1])
    np.testing.assert_allclose(values["frame"], [np.cos(angle), np.sin(angle)], atol=1e-12)


def test_end_values_are_held_outside_the_time_range():
    gmr = straight_reach_gmr()
    source = GmrTrajectorySource(gmr, (0.0, 11.0))
    values = output_at(source, 13.0)
    np.testing.assert_allclose(values["target"], gmr.mean(11.0), atol=1e-12)
    np.testing.assert_array_equal(values["target_derivative"], [0.0, 0.0])
    # The frame is the last one while moving: along +x₁.
    np.testing.assert_allclose(values["frame"], [1.0, 0.0], atol=1e-3)


def test_frame_is_held_where_the_mean_path_rests():
    # Two components: the target moves up (+x₂) until t ≈ 2, then rests; a tiny sideways
    # drift at rest must not turn the frame.
    gmr = Gmr(
        [0.5, 0.5],
        [[0.0, 0.0, 1.0], [0.0, 0.1, 4.0]],
        [
            [[1e-4, 0.0, 0.0], [0.0, 1e-4 + 0.05**2, 0.05], [0.0, 0.05, 1.0]],
            [[1e-4, 1e-5, 1e-4], [1e-5, 1e-4, 0.0], [1e-4, 0.0, 1.0]],
        ],
    )
    times = np.linspace(0.0, 6.0, 601)
    angles = held_tangent_angles(gmr, (0.0, 6.0), times)
    np.testing.assert_allclose(angles[times > 4.5], np.pi / 2, atol=0.1)
    source = GmrTrajectorySource(gmr, (0.0, 6.0))
    np.testing.assert_allclose(output_at(source, 5.5)["frame"], [0.0, 1.0], atol=0.1)


@pytest.mark.parametrize(
    "time_range, message", [((1.0, 1.0), "start < end"), ((0.0, np.inf), "finite")]
)
def test_bad_time_range_is_rejected(time_range, message):
    with pytest.raises(ValueError, match=message):
        GmrTrajectorySource(straight_reach_gmr(), time_range)
