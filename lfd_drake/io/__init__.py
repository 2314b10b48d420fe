"""Files users bring and keep: demonstration logs (CSV, NPZ, LASA) and learned models."""

from lfd_drake.lazy import lazy_exports

_EXPORTS = {
    "DemonstrationFileError": "lfd_drake.io.demonstrations",
    "DemonstrationLog": "lfd_drake.io.demonstrations",
    "ModelFileError": "lfd_drake.io.model_file",
    "lasa_shapes": "lfd_drake.io.lasa",
    "load_model": "lfd_drake.io.model_file",
    "read_demonstration_file": "lfd_drake.io.demonstrations",
    "read_demonstrations": "lfd_drake.io.demonstrations",
    "read_lasa": "lfd_drake.io.lasa",
    "save_model": "lfd_drake.io.model_file",
}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
