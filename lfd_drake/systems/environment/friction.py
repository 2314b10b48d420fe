"""Joint friction of a robot as a Drake system: the f(ẋ) of the robot dynamics (5.1).

Per joint j, with joint speed q̇_j (a smooth Stribeck law plus viscous friction)::

    τ_j = −[F_C + (F_S − F_C) exp(−(q̇_j / v_S)²)] tanh(q̇_j / v_ε) − b q̇_j

``F_C`` is the Coulomb (sliding) torque, ``F_S ≥ F_C`` the static (breakaway) torque reached
near rest, ``v_S`` the Stribeck speed over which the one falls to the other, ``v_ε`` the
speed below which the sign is smoothed (so that the discrete plant does not chatter at rest),
``b`` the viscous coefficient. Every term has the sign of −q̇_j, so the friction power
``q̇ᵀτ ≤ 0``: friction only dissipates (a passive element of the robot, §5.3).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake.scalar import SCALARS
from lfd_drake.systems.ports import OutputGroups, StateOutputs
from lfd_drake.systems.templates import float_system


@dataclass(frozen=True)
class FrictionParameters:
    """Per-joint friction (the same on every joint): torques in N m, speeds in rad/s,
    ``viscous`` in N m s/rad."""

    coulomb: float = 0.0
    static: float = 0.0
    stribeck_speed: float = 0.02
    smoothing_speed: float = 0.002
    viscous: float = 0.0

    def __post_init__(self) -> None:
        for name in ("coulomb", "static", "viscous"):
            if getattr(self, name) < 0.0:
                raise ValueError(f"friction {name} must be ≥ 0, got {getattr(self, name)}")
        for name in ("stribeck_speed", "smoothing_speed"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"friction {name} must be > 0, got {getattr(self, name)}")
        if self.static and self.static < self.coulomb:
            raise ValueError(
                f"friction static ({self.static}) must be ≥ coulomb ({self.coulomb}) or 0"
            )

    def torque(self, joint_speeds: NDArray[np.float64]) -> NDArray[np.float64]:
        """τ (nv,) for joint speeds ``q̇ (nv,)``, by the law in the module's docstring (the
        speeds may be AutoDiffXd)."""
        speed = np.asarray(joint_speeds)
        if speed.dtype != object:
            speed = speed.astype(float)
        static = max(self.static, self.coulomb)
        level = self.coulomb + (static - self.coulomb) * np.exp(
            -((speed / self.stribeck_speed) ** 2)
        )
        return -level * np.tanh(speed / self.smoothing_speed) - self.viscous * speed


@TemplateSystem.define("JointFriction_", T_list=SCALARS, scope=sys.modules[__name__])
def JointFriction_(T):
    class Impl(LeafSystem_[T]):
        """Input ``plant_state`` [q; q̇] of a plant with ``nq`` positions and ``nv`` velocities;
        one output ``outputs`` whose parts are ``torque`` τ (nv), to be summed into the
        plant's generalized forces, and ``power`` q̇ᵀτ (1, W, never positive) for energy
        accounting. Scalar-convertible."""

        def _construct(
            self,
            parameters: FrictionParameters,
            num_positions: int,
            num_velocities: int,
            converter=None,
        ):
            LeafSystem_[T].__init__(self, converter)
            self.parameters = parameters
            self._nq, self._nv = num_positions, num_velocities
            self.plant_state_port = self.DeclareVectorInputPort(
                "plant_state", num_positions + num_velocities
            )
            # [τ; q̇ᵀτ]: one Python call per step, split in C++ by the Diagram.
            self._state = OutputGroups(
                self,
                (("torque", num_velocities), ("power", 1)),
                self._calc_outputs,
                {self.plant_state_port.ticket()},
                ("torque", "power"),
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.parameters, other._nq, other._nv, converter=converter)

        def _calc_outputs(self, context) -> list:
            speeds = self.plant_state_port.Eval(context)[self._nq :]
            torque = self.parameters.torque(speeds)
            return [*torque, speeds @ torque]

    return Impl


JointFrictionLaw = float_system(JointFriction_)


class JointFriction(StateOutputs):
    """Joint friction as a system to wire: :class:`JointFriction_` with its input
    ``plant_state`` and its outputs ``torque`` τ (nv) and ``power`` q̇ᵀτ (1, W, never
    positive), split in C++ off one Python output."""

    def __init__(self, parameters: FrictionParameters, num_positions: int, num_velocities: int):
        super().__init__(JointFrictionLaw(parameters, num_positions, num_velocities))
        self.parameters = parameters

    @classmethod
    def for_plant(cls, plant, parameters: FrictionParameters):
        return cls(parameters, plant.num_positions(), plant.num_velocities())
