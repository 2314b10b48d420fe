"""The play environment's physical contacts, as forces on an end-effector (scalar-convertible:
float and AutoDiffXd)."""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np
from pydrake.symbolic import MakeVectorVariable, if_then_else
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem_
from pydrake.systems.primitives import ConstantVectorSource, Multiplexer
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake.scalar import SCALARS, value
from lfd_drake.systems.ports import declare_state_to_force
from lfd_drake.systems.task_space import expression_system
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


class ViscousEnvironment(Diagram):
    """Environment damping on the end-effector: F_ext = −b ẋ (thesis §5.4, experiment 1);
    with ``section_2 = (split, b₂)``, b = b₂ where x₁ ≥ split (experiment 3's section 2).

    Input ``end_effector_state`` [x; ẋ] (2n); output ``force`` (n). In Drake's C++: the law as
    Drake expressions of the input and of [b, split, b₂], a ``ConstantVectorSource`` whose
    value is a parameter of the Context (:meth:`set_parameters` sets it from an
    :class:`EnvironmentDamping`, in that Context only; without a section 2 the split is +∞),
    evaluated by a ``SymbolicVectorSystem`` each step (no Python call; float and AutoDiffXd)."""

    def __init__(self, damping: float, dimension: int = 2, section_2=None) -> None:
        super().__init__()
        self._default = EnvironmentDamping(
            damping, None if section_2 is None else tuple(map(float, section_2))
        )
        state = MakeVectorVariable(2 * dimension, "x")
        b, split, b_2 = MakeVectorVariable(3, "damping")
        chosen = if_then_else(state[0] >= split, b_2, b)
        builder = DiagramBuilder()
        self._damping = builder.AddNamedSystem(
            "damping", ConstantVectorSource(self._values(self._default))
        )
        inputs = builder.AddNamedSystem("state_and_damping", Multiplexer([2 * dimension, 3]))
        law = builder.AddNamedSystem(
            "law",
            expression_system([*state, b, split, b_2], [-chosen * v for v in state[dimension:]]),
        )
        builder.Connect(self._damping.get_output_port(), inputs.get_input_port(1))
        builder.Connect(inputs.get_output_port(), law.get_input_port())
        builder.ExportInput(inputs.get_input_port(0), "end_effector_state")
        builder.ExportOutput(law.get_output_port(), "force")
        builder.BuildInto(self)
        self.end_effector_state_port, self.force_port = (
            self.get_input_port(),
            self.get_output_port(),
        )

    @staticmethod
    def _values(parameters: EnvironmentDamping) -> list[float]:
        split, b_2 = parameters.section_2 or (np.inf, parameters.damping)
        return [parameters.damping, split, b_2]

    @property
    def parameters(self) -> EnvironmentDamping:
        """The default damping (each Context holds its own: :meth:`get_parameters`)."""
        return self._default

    def get_parameters(self, context) -> EnvironmentDamping:
        b, split, b_2 = self._source_value(context).value()
        return EnvironmentDamping(float(b), None if split == np.inf else (float(split), float(b_2)))

    def set_parameters(self, context, parameters: EnvironmentDamping) -> None:
        """Use ``parameters`` in ``context`` (this Diagram's) from the next evaluation on."""
        self._source_value(context).SetFromVector(self._values(parameters))

    def _source_value(self, context):
        own = self.GetMutableSubsystemContext(self._damping, context)
        return self._damping.get_mutable_source_value(own)
