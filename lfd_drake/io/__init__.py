"""Files users bring and keep: demonstration logs (CSV, NPZ, LASA) and learned models."""

from lfd_drake.io.demonstrations import (
    DemonstrationFileError,
    DemonstrationLog,
    read_demonstration_file,
    read_demonstrations,
)
from lfd_drake.io.lasa import lasa_shapes, read_lasa
from lfd_drake.io.model_file import ModelFileError, load_model, save_model

__all__ = [
    "DemonstrationFileError",
    "DemonstrationLog",
    "ModelFileError",
    "lasa_shapes",
    "load_model",
    "read_demonstration_file",
    "read_demonstrations",
    "read_lasa",
    "save_model",
]
