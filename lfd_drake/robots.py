"""The rehabilitation robots of the thesis as MultibodyPlant models (files in ``models/``)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Frame, ModelInstanceIndex

MODELS = Path(__file__).resolve().parent.parent / "models"


@dataclass(frozen=True)
class QuanserRehabRobot:
    """The Quanser rehabilitation robot in a plant: its model instance and handle frame."""

    model: ModelInstanceIndex
    end_effector: Frame
    base_xy: NDArray[np.float64]
    link_lengths: tuple[float, float]

    @classmethod
    def add_to(cls, plant: MultibodyPlant) -> QuanserRehabRobot:
        """Parse ``models/quanser_rehab.urdf`` into ``plant`` (before ``Finalize``)."""
        (model,) = Parser(plant).AddModels(str(MODELS / "quanser_rehab.urdf"))
        return cls(
            model=model,
            end_effector=plant.GetFrameByName("handle", model),
            base_xy=np.array([0.0, -0.45]),
            link_lengths=(0.35, 0.35),
        )

    def joint_positions_for(self, position: NDArray[np.float64]) -> NDArray[np.float64]:
        """Shoulder and elbow angles that put the handle at ``position`` (2,), elbow positive."""
        upper, fore = self.link_lengths
        x, y = np.asarray(position, dtype=float) - self.base_xy
        cos_elbow = (x * x + y * y - upper**2 - fore**2) / (2.0 * upper * fore)
        if not -1.0 < cos_elbow < 1.0:
            raise ValueError(f"position {position} is outside the robot's reach")
        elbow = np.arccos(cos_elbow)
        shoulder = np.arctan2(y, x) - np.arctan2(fore * np.sin(elbow), upper + fore * np.cos(elbow))
        return np.array([shoulder, elbow])
