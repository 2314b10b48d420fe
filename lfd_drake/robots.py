"""Robots in a MultibodyPlant: the thesis's two (``package://lfd_drake/…``) and any planar
robot an experiment names (:class:`RobotDescription`, :class:`EndEffectorRobot`)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Frame, JacobianWrtVariable, ModelInstanceIndex
from pydrake.solvers import Solve

from lfd_drake.resources import model_url, parser


@dataclass(frozen=True)
class RobotDescription:
    """A robot for an experiment: its model (URDF or SDFormat file, or a ``package://`` URL)
    and the name of its end-effector frame."""

    model: str
    end_effector_frame: str

    def __post_init__(self) -> None:
        if "://" not in self.model and not Path(self.model).is_file():
            raise ValueError(f"model: {self.model}: no such file")


@dataclass(frozen=True)
class EndEffectorRobot:
    """Any welded, fully actuated robot in a plant, known by its end-effector frame; every
    kinematic quantity comes from the plant, start poses from Drake's InverseKinematics."""

    plant: MultibodyPlant
    model: ModelInstanceIndex
    end_effector: Frame

    @classmethod
    def add_to(cls, plant: MultibodyPlant, robot: RobotDescription) -> EndEffectorRobot:
        """Parse ``robot.model`` into ``plant`` (before Finalize) and find its frame."""
        try:
            if "://" in robot.model:
                models = parser(plant).AddModels(url=robot.model)
            else:
                models = parser(plant).AddModels(robot.model)
        except RuntimeError as error:
            raise ValueError(f"robot.model: {robot.model}: {error}") from None
        found = [m for m in models if plant.HasFrameNamed(robot.end_effector_frame, m)]
        if len(found) != 1:
            names = sorted(
                {plant.get_frame(i).name() for m in models for i in plant.GetFrameIndices(m)}
            )
            raise ValueError(
                f"robot.end_effector_frame: {len(found)} frames named "
                f"{robot.end_effector_frame!r} in {robot.model} (its frames: {', '.join(names)})"
            )
        return cls(plant, found[0], plant.GetFrameByName(robot.end_effector_frame, found[0]))

    def joint_positions_for(self, position: NDArray[np.float64]) -> NDArray[np.float64]:
        """Joint positions, within their limits, that put the end-effector at ``position``
        (world x–y; z free): Drake's InverseKinematics from mid-range joint angles, then
        Newton steps on the plant's Jacobian."""
        position = np.asarray(position, dtype=float)
        ik = InverseKinematics(self.plant)
        lower, upper = np.full(3, -np.inf), np.full(3, np.inf)
        lower[: len(position)] = upper[: len(position)] = position
        world = self.plant.world_frame()
        ik.AddPositionConstraint(self.end_effector, np.zeros(3), world, lower, upper)
        low, high = self.plant.GetPositionLowerLimits(), self.plant.GetPositionUpperLimits()
        guess = np.where(np.isfinite(low) & np.isfinite(high), 0.5 * (low + high), 0.0)
        result = Solve(ik.prog(), guess)
        if not result.is_success():
            raise ValueError(f"position {list(np.round(position, 4))} is outside the robot's reach")
        q, axes = result.GetSolution(ik.q()), slice(0, len(position))
        context = self.plant.CreateDefaultContext()
        for _ in range(3):  # Newton steps from the solver's tolerance to rounding error
            self.plant.SetPositions(context, q)
            p = self.plant.CalcPointsPositions(context, self.end_effector, np.zeros(3), world)
            jacobian = self.plant.CalcJacobianTranslationalVelocity(
                context, JacobianWrtVariable.kQDot, self.end_effector, np.zeros(3), world, world
            )
            q = q + np.linalg.lstsq(jacobian[axes], position - p[axes, 0], rcond=None)[0]
        return self.plant.GetPositionsFromArray(self.model, q)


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
