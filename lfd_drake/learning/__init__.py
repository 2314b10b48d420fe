"""The mathematics of learning from demonstration: numpy, scipy, scikit-learn, no Drake."""

from lfd_drake.lazy import lazy_exports
from lfd_drake.learning.frames import hold_tangent_angle, rotation, tangent_angles

# tnvic_schedule() shares its module's name, so it is imported now (the module is light): a
# lazy name would be shadowed by the module once anything imports it.
from lfd_drake.learning.tnvic_schedule import TnvicParameters, TnvicSchedule, tnvic_schedule

_EXPORTS = {  # scikit-learn's import is the cost put off
    "Gmm": "lfd_drake.learning.gmm",
    "Gmr": "lfd_drake.learning.gmr",
    "fit_gmm": "lfd_drake.learning.gmm",
}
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
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
