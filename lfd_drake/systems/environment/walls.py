"""The play environment's physical contacts, as forces on an end-effector (scalar-convertible:
float and AutoDiffXd)."""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake.scalar import SCALARS, value
from lfd_drake.systems.context_parameters import ContextParameters, TunedSystem
from lfd_drake.systems.ports import declare_state_to_force
from lfd_drake.systems.templates import float_system


@TemplateSystem.define("StiffWall_", T_list=SCALARS, scope=sys.modules[__name__])
def StiffWall_(T):
    class Impl(LeafSystem_[T]):
        """A wall in the play plane, ``n · x ≤ offset`` free: past it a spring–damper pushes
        back.

        Input ``end_effector_state`` [x; ẋ] (4, play plane); output ``force`` (2) on the
        end-effector: ``−(k d + b ḋ) n`` while the penetration ``d = n · x − offset > 0``
        (and never pulling).
        """

        def _construct(
            self,
            normal,
            offset: float,
            stiffness: float = 5000.0,
            damping: float = 20.0,
            converter=None,
        ):
            LeafSystem_[T].__init__(self, converter)
            normal = np.asarray(normal, dtype=float)
            self.normal = normal / np.linalg.norm(normal)
            self.offset = float(offset)
            self.stiffness = stiffness
            self.damping = damping
            declare_state_to_force(self, self._calc_force)

        def _construct_copy(self, other, converter=None):
            Impl._construct(
                self, other.normal, other.offset, other.stiffness, other.damping, converter
            )

        def _calc_force(self, context, output) -> None:
            state = self.end_effector_state_port.Eval(context)
            depth = self.normal @ state[:2] - self.offset
            push = self.stiffness * depth + self.damping * (self.normal @ state[2:])
            if not (value(depth) > 0.0 and value(push) > 0.0):
                push = 0.0 * depth
            output.SetFromVector(-push * self.normal)

    return Impl


StiffWall = float_system(StiffWall_)


@dataclass(frozen=True)
class EnvironmentDamping:
    """b (N·s/m) and, for experiment 3's section 2, ``section_2 = (split, b₂)``: b₂ where
    x₁ ≥ split."""

    damping: float
    section_2: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        if not self.damping >= 0.0 or (self.section_2 is not None and not self.section_2[1] >= 0.0):
            raise ValueError(
                f"damping must be ≥ 0, got {self.damping}, section 2: {self.section_2}"
            )


@TemplateSystem.define("ViscousEnvironment_", T_list=SCALARS, scope=sys.modules[__name__])
def ViscousEnvironment_(T):
    class Impl(TunedSystem, LeafSystem_[T]):
        """Environment damping on the end-effector: F_ext = −b ẋ (thesis §5.4, experiment 1);
        with ``section_2 = (split, b₂)``, b = b₂ where x₁ ≥ split (experiment 3's section 2).
        b and section 2 are an :class:`EnvironmentDamping` parameter in the Context.

        Input ``end_effector_state`` [x; ẋ] (2n); output ``force`` (n).
        """

        def _construct(
            self, damping: float, dimension: int = 2, section_2=None, converter=None
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            self._n = dimension
            self._tuned = ContextParameters(
                self,
                EnvironmentDamping(
                    damping, None if section_2 is None else tuple(map(float, section_2))
                ),
            )
            declare_state_to_force(
                self,
                lambda context, output: output.SetFromVector(
                    self._force(
                        self.end_effector_state_port.Eval(context), self._tuned.get(context)
                    )
                ),
                dimension,
            )

        def _force(self, state, p: EnvironmentDamping):
            damping = p.damping
            if p.section_2 is not None and value(state[0]) >= p.section_2[0]:
                damping = p.section_2[1]
            return -damping * state[self._n :]

        def _construct_copy(self, other, converter=None):
            p = other.parameters
            Impl._construct(self, p.damping, other._n, p.section_2, converter)

    return Impl


ViscousEnvironment = float_system(ViscousEnvironment_)
