"""The mathematics of learning from demonstration: numpy, scipy, scikit-learn, no Drake."""

from lfd_drake.lazy import lazy_exports

_EXPORTS = {
    "Gmm": "lfd_drake.learning.gmm",
    "Gmr": "lfd_drake.learning.gmr",
    "TnvicParameters": "lfd_drake.learning.tnvic_schedule",
    "TnvicSchedule": "lfd_drake.learning.tnvic_schedule",
    "fit_gmm": "lfd_drake.learning.gmm",
    "hold_tangent_angle": "lfd_drake.learning.frames",
    "rotation": "lfd_drake.learning.frames",
    "tangent_angles": "lfd_drake.learning.frames",
    "tnvic_schedule": "lfd_drake.learning.tnvic_schedule",
}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
