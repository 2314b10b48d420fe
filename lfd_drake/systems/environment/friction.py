"""Joint friction of a robot as a Drake system: the f(ẋ) of the robot dynamics (5.1).

Per joint j, with joint speed q̇_j (a smooth Stribeck law plus viscous friction)::

    τ_j = −[F_C + (F_S − F_C) exp(−(q̇_j / v_S)²)] tanh(q̇_j / v_ε) − b q̇_j

``F_C`` is the Coulomb (sliding) torque, ``F_S ≥ F_C`` the static (breakaway) torque reached
near rest, ``v_S`` the Stribeck speed over which the one falls to the other, ``v_ε`` the
speed below which the sign is smoothed (so that the discrete plant does not chatter at rest),
``b`` the viscous coefficient. Every term has the sign of −q̇_j, so the friction power
``q̇ᵀτ ≤ 0``: friction only dissipates (a passive element of the robot, §5.3).

:class:`JointFriction` evaluates the law in Drake's C++ (its output feeds the plant and a
logger, never a Python system's integrator stage): one Python call per step fewer.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from pydrake.symbolic import Expression, MakeVectorVariable
from pydrake.systems.framework import Diagram, DiagramBuilder

from lfd_drake.systems.ports import split
from lfd_drake.systems.task_space import expression_system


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


class JointFriction(Diagram):
    """Joint friction as a system to wire, in Drake's C++: the law's τ and q̇ᵀτ as Drake
    expressions of the plant state, evaluated by a ``SymbolicVectorSystem`` each step (no
    Python call; float and AutoDiffXd). Input ``plant_state`` [q; q̇] of a plant with ``nq``
    positions and ``nv`` velocities; outputs ``torque`` τ (nv), to be summed into the plant's
    generalized forces, and ``power`` q̇ᵀτ (1, W, never positive) for energy accounting."""

    def __init__(self, parameters: FrictionParameters, num_positions: int, num_velocities: int):
        super().__init__()
        self.parameters = parameters
        state = MakeVectorVariable(num_positions + num_velocities, "x")
        speeds = np.array([Expression(v) for v in state[num_positions:]])
        with np.errstate(all="ignore"):  # numpy reads stray floating-point flags after
            torque = parameters.torque(speeds)  # its object loops: no number is computed here
        power = sum(v * t for v, t in zip(speeds, torque, strict=True))
        builder = DiagramBuilder()
        law = builder.AddNamedSystem("law", expression_system(state, [*torque, power]))
        parts = builder.AddNamedSystem("parts", split([num_velocities, 1]))
        builder.Connect(law.get_output_port(), parts.get_input_port())
        builder.ExportInput(law.get_input_port(), "plant_state")
        builder.ExportOutput(parts.get_output_port(0), "torque")
        builder.ExportOutput(parts.get_output_port(1), "power")
        builder.BuildInto(self)
        self.plant_state_port = self.get_input_port(0)
        self.torque_port, self.power_port = self.get_output_port(0), self.get_output_port(1)

    @classmethod
    def for_plant(cls, plant, parameters: FrictionParameters):
        return cls(parameters, plant.num_positions(), plant.num_velocities())
