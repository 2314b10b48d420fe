"""Robots in a MultibodyPlant: the thesis's two (``package://lfd_drake/…``) and any robot an
experiment names (:class:`RobotDescription`, :class:`EndEffectorRobot`). Every length, base
and limit comes from the robot's model file through the plant; start poses from Drake's
InverseKinematics."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Frame, JacobianWrtVariable, ModelInstanceIndex
from pydrake.solvers import Solve

from lfd_drake.station.resources import model_url, parser


@dataclass(frozen=True)
class RobotDescription:
    """A robot for an experiment: its model (URDF or SDFormat file, or a ``package://`` URL),
    the name of its end-effector frame and, optionally, the joint positions inverse
    kinematics starts from (which picks the branch: elbow up or down; default mid-range)."""

    model: str
    end_effector_frame: str
    ik_start: tuple[float, ...] | None = None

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
    ik_start: tuple[float, ...] | None = None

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
        frame = plant.GetFrameByName(robot.end_effector_frame, found[0])
        return cls(plant, found[0], frame, robot.ik_start)

    def joint_positions_for(self, position: NDArray[np.float64]) -> NDArray[np.float64]:
        """Joint positions, within their limits, that put the end-effector at ``position``
        (world x–y, z free; or x–y–z): Drake's InverseKinematics from ``ik_start`` (default
        mid-range joint angles), then Newton steps on the plant's Jacobian."""
        position = np.asarray(position, dtype=float)
        ik = InverseKinematics(self.plant)
        lower, upper = np.full(3, -np.inf), np.full(3, np.inf)
        lower[: len(position)] = upper[: len(position)] = position
        world = self.plant.world_frame()
        ik.AddPositionConstraint(self.end_effector, np.zeros(3), world, lower, upper)
        low, high = self.plant.GetPositionLowerLimits(), self.plant.GetPositionUpperLimits()
        guess = np.where(np.isfinite(low) & np.isfinite(high), 0.5 * (low + high), 0.0)
        if self.ik_start is not None:
            if len(self.ik_start) != self.plant.num_positions(self.model):
                raise ValueError(
                    f"robot.ik_start: {len(self.ik_start)} values for "
                    f"{self.plant.num_positions(self.model)} joint positions"
                )
            self.plant.SetPositionsInArray(self.model, np.asarray(self.ik_start, float), guess)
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


QUANSER = RobotDescription(model_url("quanser_rehab.urdf"), end_effector_frame="handle")
PHANTOM = RobotDescription(  # elbow up, as the Phantom is held
    model_url("phantom_premium.urdf"), end_effector_frame="stylus", ik_start=(0.0, -0.5, 1.5)
)


class QuanserRehabRobot:
    """The Quanser rehabilitation robot: data (:data:`QUANSER`), nothing written again here."""

    @staticmethod
    def add_to(plant: MultibodyPlant) -> EndEffectorRobot:
        """Parse ``package://lfd_drake/quanser_rehab.urdf`` into ``plant`` (before Finalize)."""
        return EndEffectorRobot.add_to(plant, QUANSER)


class PhantomPremium:
    """The Phantom Premium: data (:data:`PHANTOM`), nothing written again here."""

    @staticmethod
    def add_to(plant: MultibodyPlant) -> EndEffectorRobot:
        """Parse ``package://lfd_drake/phantom_premium.urdf`` into ``plant`` (before Finalize)."""
        return EndEffectorRobot.add_to(plant, PHANTOM)
