"""The mathematics of learning from demonstration: numpy, scipy, scikit-learn, no Drake."""

from lfd_drake.learning.frames import hold_tangent_angle, rotation, tangent_angles
from lfd_drake.learning.gmm import Gmm, fit_gmm
from lfd_drake.learning.gmr import Gmr
from lfd_drake.learning.tnvic_schedule import TnvicParameters, TnvicSchedule, tnvic_schedule

__all__ = [
    "Gmm",
    "Gmr",
    "TnvicParameters",
    "TnvicSchedule",
    "fit_gmm",
    "hold_tangent_angle",
    "rotation",
    "tangent_angles",
    "tnvic_schedule",
]
