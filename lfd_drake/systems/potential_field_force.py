"""The learned potential field as a task-space force on the robot: F_pot = −∇U(x) (5.7)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from lfd_drake.learning.potential_field import PotentialField
from lfd_drake.systems.safety import ForceLimit, is_finite


class PotentialFieldForce(LeafSystem):
    """Input ``end_effector_state`` [x; ẋ] (2n); outputs ``force`` F_pot (n), ``potential``
    U(x) (1) and ``fault`` (1).

    It commands the robot: the force is clamped to ``limit``; a non-finite state gives zero
    force and ``fault`` = 1.
    """

    def __init__(self, field: PotentialField, limit: ForceLimit = ForceLimit()) -> None:
        super().__init__()
        self.field = field
        self.limit = limit
        n = field.dimension
        self._n = n
        self._last_key, self._last_value = None, None
        self.end_effector_state_port = self.DeclareVectorInputPort("end_effector_state", 2 * n)
        # Functions of the input alone: not recomputed when only time or other state moves.
        state_only = {self.end_effector_state_port.ticket()}
        self.force_port = self.DeclareVectorOutputPort(
            "force", n, self._calc_force, prerequisites_of_calc=state_only
        )
        self.potential_port = self.DeclareVectorOutputPort(
            "potential", 1, self._calc_potential, prerequisites_of_calc=state_only
        )
        self.fault_port = self.DeclareVectorOutputPort(
            "fault", 1, self._calc_fault, prerequisites_of_calc=state_only
        )

    def set_field(self, field: PotentialField) -> None:
        """Use ``field`` from the next evaluation on (live tuning of K_min, K_max); the stored
        energy U changes with it, which the passivity monitor will see. Outputs already
        computed in a context keep their value until its state changes (see
        :meth:`LiveTuning.advance`)."""
        if field.dimension != self._n:
            raise ValueError(f"the new field is {field.dimension}-D, this system is {self._n}-D")
        self.field = field
        self._last_key, self._last_value = None, None

    def _position(self, context):
        return self.end_effector_state_port.Eval(context)[: self._n]

    def _potential_and_force(self, x):
        """(U, F_pot) at ``x``; both outputs need them each step, so the last pair is reused."""
        key = x.tobytes()
        if key != self._last_key:
            self._last_key, self._last_value = key, self.field.potential_and_force(x)
        return self._last_value

    def _calc_force(self, context, output: BasicVector) -> None:
        x = self._position(context)
        if not is_finite(x):
            output.SetFromVector(np.zeros(self._n))
            return
        output.SetFromVector(self.limit.clamp(self._potential_and_force(x)[1]))

    def _calc_potential(self, context, output: BasicVector) -> None:
        x = self._position(context)
        output.SetAtIndex(0, float(self._potential_and_force(x)[0]) if is_finite(x) else np.nan)

    def _calc_fault(self, context, output: BasicVector) -> None:
        output.SetAtIndex(0, 0.0 if is_finite(self._position(context)) else 1.0)
