"""The learned potential field as a task-space force on the robot: F_pot = −∇U(x) (5.7).

Given a :class:`~lfd_drake.learning.bounded_potential.BoundedPotential`, the force stays
within its bound over the workspace without clipping, so U stays its exact storage
(docs/passivity_and_safety.md, "Force limits and storage"); the clamp to ``limit`` remains as a last
resort, and the tank pays for whatever it removes.
"""

from __future__ import annotations

import sys

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake.learning.bounded_potential import BoundedPotential
from lfd_drake.scalar import SCALARS
from lfd_drake.systems.context_parameters import ContextParameters, FieldLaw
from lfd_drake.systems.ports import OutputGroups, StateOutputs
from lfd_drake.systems.safety.limits import ForceLimit, is_finite
from lfd_drake.systems.templates import float_system


@TemplateSystem.define("PotentialFieldForce_", T_list=SCALARS, scope=sys.modules[__name__])
def PotentialFieldForce_(T):
    class Impl(LeafSystem_[T]):
        """Inputs ``end_effector_state`` [x; ẋ] (2n) and ``sensor_fault`` (1); one output
        ``outputs`` whose parts are ``force`` F_pot (n), ``potential`` U(x) (1), ``fault``
        (1), ``potential_and_force`` [U; −∇U] before the limit and fault (1 + n) and
        ``potential_at`` [x; U(x)] (n + 1), and the output ``field`` (abstract: the field in
        use, a Context parameter), the last two for the passivity monitor.

        ``field`` is anything with ``potential_and_force(x)`` and ``dimension`` (a learned
        :class:`~lfd_drake.learning.potential_field.PotentialField` or its bounded form).
        While ``sensor_fault`` is set, or the state is not finite, the force is zero (no
        assistance energy injected) and ``fault`` = 1. Scalar-convertible (float,
        AutoDiffXd): the learned fields evaluate in either.
        """

        def _construct(self, field, limit: ForceLimit = ForceLimit(), converter=None) -> None:
            LeafSystem_[T].__init__(self, converter)
            self._field = ContextParameters(self, field)  # the learned field, in the Context
            self.limit = limit
            n = field.dimension
            self._n = n
            self.end_effector_state_port = self.DeclareVectorInputPort("end_effector_state", 2 * n)
            self.sensor_fault_port = self.DeclareVectorInputPort("sensor_fault", 1)
            # One Python call per step computes every output (split in C++ by the Diagram).
            n1 = 1 + n
            self._state = OutputGroups(
                self,
                (
                    ("force", n),
                    ("potential", 1),
                    ("fault", 1),
                    ("potential_and_force", n1),
                    ("potential_at", n1),
                ),
                self._calc_outputs,
                {
                    self.end_effector_state_port.ticket(),
                    self.sensor_fault_port.ticket(),
                    self.all_parameters_ticket(),
                },
                ("force", "potential", "fault", "potential_and_force", "potential_at"),
            )
            self.field_port = self.DeclareAbstractOutputPort(  # the field in use, for monitors
                "field",
                lambda: AbstractValue.Make(field),
                lambda context, output: output.set_value(self._field.get(context)),
                prerequisites_of_calc={self.all_parameters_ticket()},
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.field, other.limit, converter)

        @property
        def field(self):
            """The default field (each Context holds its own: :meth:`get_field`)."""
            return self._field.default

        def get_field(self, context):
            return self._field.get(context)

        def set_field(self, context, field) -> None:
            """Use ``field`` in ``context`` from the next evaluation on (live tuning of K_min,
            K_max), bounded as the current one is; the stored energy U changes with it, which
            the passivity monitor will see."""
            if field.dimension != self._n:
                raise ValueError(
                    f"the new field is {field.dimension}-D, this system is {self._n}-D"
                )
            current = self._field.get(context)
            if isinstance(current, BoundedPotential) and not isinstance(field, BoundedPotential):
                field = current.reshaped(field)
            self._field.set(context, field)

        def _calc_outputs(self, context) -> list:
            """[F_pot, U, fault, U, −∇U, x, U]: the force is zero while faulted (5.7)."""
            n = self._n
            x = self.end_effector_state_port.Eval(context)[:n]
            if not is_finite(x):
                return [0.0] * (n + 1) + [1.0] + [0.0] * (n + 1) + x.tolist() + [0.0]
            potential, force = self._field.get(context).potential_and_force(x)
            faulted = self.sensor_fault_port.Eval(context)[0] != 0.0
            applied = [0.0] * n if faulted else self.limit.clamp(force)
            return [
                *applied,
                potential,
                1.0 if faulted else 0.0,
                potential,
                *force,
                *x.tolist(),
                potential,
            ]

    return Impl


PotentialFieldForceLaw = float_system(PotentialFieldForce_)


class PotentialFieldForce(FieldLaw, StateOutputs):
    """The potential-field force as a system to wire: :class:`PotentialFieldForce_` with its
    inputs ``end_effector_state`` and ``sensor_fault``, its outputs ``force``, ``potential``,
    ``fault``, ``potential_and_force`` and ``potential_at`` split in C++ off one Python
    output, and ``field``."""

    def __init__(self, field, limit: ForceLimit = ForceLimit()) -> None:
        super().__init__(PotentialFieldForceLaw(field, limit))
        self.limit = limit

    def _wire(self, builder, law, parts) -> None:
        builder.ExportOutput(law.field_port, "field")

    @property
    def field(self):
        """The default field (each Context holds its own: :meth:`get_field`)."""
        return self.law.field
