"""The learned potential field as a task-space force on the robot: F_pot = −∇U(x) (5.7).

Given a :class:`~lfd_drake.learning.bounded_potential.BoundedPotential`, the force stays
within its bound over the workspace without clipping, so U stays its exact storage
(docs/passivity_and_safety.md, "Force limits and storage"); the clamp to ``limit`` remains as a last
resort, and the tank pays for whatever it removes.
"""

from __future__ import annotations

import sys

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake.learning.bounded_potential import BoundedPotential
from lfd_drake.scalar import SCALARS
from lfd_drake.systems.context_parameters import ContextParameters
from lfd_drake.systems.safety.limits import ForceLimit, is_finite
from lfd_drake.systems.templates import float_system


@TemplateSystem.define("PotentialFieldForce_", T_list=SCALARS, scope=sys.modules[__name__])
def PotentialFieldForce_(T):
    class Impl(LeafSystem_[T]):
        """Inputs ``end_effector_state`` [x; ẋ] (2n) and ``sensor_fault`` (1); outputs
        ``force`` F_pot (n), ``potential`` U(x) (1), ``fault`` (1), ``potential_and_force``
        [U; −∇U] before the limit and fault (1 + n), ``potential_at`` [x; U(x)] (n + 1) and
        ``field`` (abstract: the field in use, a Context parameter), the last two for the
        passivity monitor.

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
            state_only = {self.end_effector_state_port.ticket(), self.all_parameters_ticket()}
            # [U, F_pot (n)], a function of the position alone: computed once per step.
            self._value_port = self.DeclareVectorOutputPort(
                "potential_and_force", 1 + n, self._calc_value, prerequisites_of_calc=state_only
            )
            inputs = {self._value_port.cache_entry().ticket(), self.sensor_fault_port.ticket()}
            self.force_port = self.DeclareVectorOutputPort(
                "force", n, self._calc_force, prerequisites_of_calc=inputs
            )
            self.potential_port = self.DeclareVectorOutputPort(
                "potential",
                1,
                lambda context, output: output.SetAtIndex(0, self._value_port.Eval(context)[0]),
                prerequisites_of_calc={self._value_port.cache_entry().ticket()},
            )
            self.fault_port = self.DeclareVectorOutputPort(
                "fault", 1, self._calc_fault, prerequisites_of_calc=inputs
            )
            # [x; U(x)] at the position it was evaluated at, for a monitor to reuse.
            self.potential_at_port = self.DeclareVectorOutputPort(
                "potential_at",
                n + 1,
                lambda context, output: output.SetFromVector(
                    np.concatenate(
                        [
                            self.end_effector_state_port.Eval(context)[:n],
                            self._value_port.Eval(context)[:1],
                        ]
                    )
                ),
                prerequisites_of_calc={
                    self.end_effector_state_port.ticket(),
                    self._value_port.cache_entry().ticket(),
                },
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

        def _calc_value(self, context, output) -> None:
            x = self.end_effector_state_port.Eval(context)[: self._n]
            if not is_finite(x):
                output.SetFromVector(np.zeros(1 + self._n))
                return
            potential, force = self._field.get(context).potential_and_force(x)
            output.SetFromVector(np.concatenate([[potential], force]))

        def _faulted(self, context) -> bool:
            x = self.end_effector_state_port.Eval(context)[: self._n]
            return self.sensor_fault_port.Eval(context)[0] != 0.0 or not is_finite(x)

        def _calc_force(self, context, output) -> None:
            if self._faulted(context):
                output.SetFromVector(np.zeros(self._n))
                return
            output.SetFromVector(self.limit.clamp(self._value_port.Eval(context)[1:]))

        def _calc_fault(self, context, output) -> None:
            output.SetAtIndex(0, 1.0 if self._faulted(context) else 0.0)

    return Impl


PotentialFieldForce = float_system(PotentialFieldForce_)
