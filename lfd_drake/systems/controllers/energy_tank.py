"""The energy tank's flows over a plant step (thesis 5.24–5.26; docs/passivity_and_safety.md,
"Passivity of the discrete loop").

The velocity-field controller records, at step k, x_k, the forces it delivers over the step
(F_D, F_γ and F_pot), U_k, S_k, α(S_k), whether the step books and the room S̄ − S_k. With
Δx = x_{k+1} − x_k, the dissipative part harvested −F_D·Δx, the tracking part cost F_γ·Δx, and
the potential's own storage error U(x_{k+1}) − U(x_k) + F_pot·Δx is paid too; gains are scaled
by α and the level is kept in [0, S̄] by discarding what would overfill it.
"""

from __future__ import annotations

import operator
import sys

from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake.scalar import SCALARS
from lfd_drake.systems.safety.limits import is_finite
from lfd_drake.systems.templates import float_system


def record_size(n: int) -> int:
    """The size of a step's record for an n-D task space."""
    return 4 * n + 5


@TemplateSystem.define("TankFlows_", T_list=SCALARS, scope=sys.modules[__name__])
def TankFlows_(T):
    class Impl(LeafSystem_[T]):
        """Inputs ``record`` (the step's record, held over the step), ``end_effector_state``
        [x; ẋ] (2n: x_{k+1}, the reading, or its safe value while faulted) and ``potential``
        U(x_{k+1}) (1); output ``flows`` [α·harvested, spent, Ṡ] (3, W), zero while the step
        does not book (a record that says so, or a record or reading not finite). A function
        of its inputs alone, not of time: one Python call per step for every integrator
        stage. Scalar-convertible.
        """

        def _construct(self, dimension: int, period: float, converter=None) -> None:
            LeafSystem_[T].__init__(self, converter)
            self.dimension, self.period = dimension, period
            n = dimension
            self.record_port = self.DeclareVectorInputPort("record", record_size(n))
            self.end_effector_state_port = self.DeclareVectorInputPort("end_effector_state", 2 * n)
            self.potential_port = self.DeclareVectorInputPort("potential", 1)
            self.flows_port = self.DeclareVectorOutputPort(
                "flows",
                3,
                lambda context, output: output.SetFromVector(self.flows(context)),
                prerequisites_of_calc={self.all_input_ports_ticket()},
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.dimension, other.period, converter)

        def flows(self, context) -> list:
            """(α·harvested, spent, Ṡ) over the current plant step, in W (the module note)."""
            n = self.dimension
            record = self.record_port.Eval(context).tolist()
            x_k = record[:n]
            dissipative, tracking = record[n : 2 * n], record[2 * n : 3 * n]
            potential_force = record[3 * n : 4 * n]
            u_k, level, alpha, valid, room = record[4 * n :]
            state = self.end_effector_state_port.Eval(context)
            if valid == 0.0 or not is_finite(state):
                return [0.0, 0.0, 0.0]
            dx = [a - b for a, b in zip(state[:n].tolist(), x_k, strict=True)]
            e_d = -sum(map(operator.mul, dissipative, dx))
            e_t = sum(map(operator.mul, tracking, dx))
            e_p = (
                self.potential_port.Eval(context)[0]
                - u_k
                + sum(map(operator.mul, potential_force, dx))
            )
            gain = max(e_d, 0.0) + max(-e_t, 0.0) + max(-e_p, 0.0)
            cost = max(-e_d, 0.0) + max(e_t, 0.0) + max(e_p, 0.0)
            change = min(max(alpha * gain - cost, -level), room)
            h = self.period
            return [alpha * gain / h, cost / h, change / h]

    return Impl


TankFlows = float_system(TankFlows_)
