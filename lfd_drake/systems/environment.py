"""The play environment's physical contacts, as forces on an end-effector (scalar-convertible:
float and AutoDiffXd)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake.scalar import SCALARS, value
from lfd_drake.systems.ports import declare_state_to_force


@TemplateSystem.define("StiffWall_", T_list=SCALARS)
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


StiffWall = StiffWall_[None]


@TemplateSystem.define("ViscousEnvironment_", T_list=SCALARS)
def ViscousEnvironment_(T):
    class Impl(LeafSystem_[T]):
        """Environment damping on the end-effector: F_ext = −b ẋ (thesis §5.4, experiment 1);
        with ``section_2 = (split, b₂)``, b = b₂ where x₁ ≥ split (experiment 3's section 2).

        Input ``end_effector_state`` [x; ẋ] (2n); output ``force`` (n).
        """

        def _construct(
            self, damping: float, dimension: int = 2, section_2=None, converter=None
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            if damping < 0.0 or (section_2 is not None and section_2[1] < 0.0):
                raise ValueError(f"damping must be ≥ 0, got {damping}, section 2: {section_2}")
            self.damping, self._n, self.section_2 = damping, dimension, section_2
            declare_state_to_force(
                self,
                lambda context, output: output.SetFromVector(
                    self._force(self.end_effector_state_port.Eval(context))
                ),
                dimension,
            )

        def _force(self, state):
            damping = self.damping
            if self.section_2 is not None and value(state[0]) >= self.section_2[0]:
                damping = self.section_2[1]
            return -damping * state[self._n :]

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.damping, other._n, other.section_2, converter)

    return Impl


ViscousEnvironment = ViscousEnvironment_[None]
