"""The rehabilitation robots of the thesis as MultibodyPlant models (``package://lfd_drake/…``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Frame, ModelInstanceIndex

from lfd_drake.resources import model_url, parser


@dataclass(frozen=True)
class QuanserRehabRobot:
    """The Quanser rehabilitation robot in a plant: its model instance and handle frame."""

    model: ModelInstanceIndex
    end_effector: Frame
    base_xy: NDArray[np.float64]
    link_lengths: tuple[float, float]

    @classmethod
    def add_to(cls, plant: MultibodyPlant) -> QuanserRehabRobot:
        """Parse ``package://lfd_drake/quanser_rehab.urdf`` into ``plant`` (before Finalize)."""
        (model,) = parser(plant).AddModels(url=model_url("quanser_rehab.urdf"))
        return cls(
            model=model,
            end_effector=plant.GetFrameByName("handle", model),
            base_xy=np.array([0.0, -0.45]),
            link_lengths=(0.35, 0.35),
        )

    def joint_positions_for(self, position: NDArray[np.float64]) -> NDArray[np.float64]:
        """Shoulder and elbow angles that put the handle at ``position`` (2,), elbow positive."""
        x, y = np.asarray(position, dtype=float) - self.base_xy
        return _two_link_inverse_kinematics(
            x, y, *self.link_lengths, elbow_sign=1.0, where=position
        )


@dataclass(frozen=True)
class PhantomPremium:
    """The Phantom Premium in a plant: model instance, stylus frame, shoulder position."""

    model: ModelInstanceIndex
    end_effector: Frame
    shoulder: NDArray[np.float64]
    link_lengths: tuple[float, float]

    @classmethod
    def add_to(cls, plant: MultibodyPlant) -> PhantomPremium:
        """Parse ``package://lfd_drake/phantom_premium.urdf`` into ``plant`` (before Finalize)."""
        (model,) = parser(plant).AddModels(url=model_url("phantom_premium.urdf"))
        return cls(
            model=model,
            end_effector=plant.GetFrameByName("stylus", model),
            shoulder=np.array([1.0, -0.25, 0.0]),
            link_lengths=(0.21, 0.21),
        )

    def joint_positions_for(self, position: NDArray[np.float64]) -> NDArray[np.float64]:
        """Yaw, shoulder and elbow angles that put the stylus at ``position`` (3,), elbow up."""
        x, y, z = np.asarray(position, dtype=float) - self.shoulder
        # After the yaw, the arm is planar in (horizontal reach, −z); positive pitch lowers it.
        pitch = _two_link_inverse_kinematics(
            np.hypot(x, y), -z, *self.link_lengths, elbow_sign=1.0, where=position
        )
        return np.array([np.arctan2(y, x), *pitch])


def _two_link_inverse_kinematics(x, y, upper, fore, elbow_sign, where):
    cos_elbow = (x * x + y * y - upper**2 - fore**2) / (2.0 * upper * fore)
    if not -1.0 < cos_elbow < 1.0:
        raise ValueError(f"position {list(np.round(where, 4))} is outside the robot's reach")
    elbow = elbow_sign * np.arccos(cos_elbow)
    shoulder = np.arctan2(y, x) - np.arctan2(fore * np.sin(elbow), upper + fore * np.cos(elbow))
    return np.array([shoulder, elbow])
