"""Master–slave teleoperation (thesis §3.2–3.3, figs. 3.2 and 3.5; docs §4).

The master (Quanser, planar, held by the child) and the slave (Phantom, in the play
environment) are linked by position: the slave tracks the master, ``x_des,s = x_m`` (3.30),
mapped into the slave's play plane. In demonstration, direct force reflection (DFR) also
sends the force that the therapist and the environment apply to the slave back to the master,
so the child feels it; in assistance the link is unilateral and nothing is reflected. Both
systems are scalar-convertible (float, AutoDiffXd).
"""

from __future__ import annotations

import sys

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake.scalar import SCALARS
from lfd_drake.systems.safety.limits import ForceLimit, is_finite
from lfd_drake.systems.templates import float_system


@TemplateSystem.define("MasterToSlave_", T_list=SCALARS, scope=sys.modules[__name__])
def MasterToSlave_(T):
    class Impl(LeafSystem_[T]):
        """Input ``master_state`` [x_m; ẋ_m] (4); output ``slave_desired_state`` (6):
        [x_m + offset, plane_height; ẋ_m, 0] (3.30) in the slave's world frame."""

        def _construct(self, offset, plane_height: float, converter=None) -> None:
            LeafSystem_[T].__init__(self, converter)
            self.offset = np.asarray(offset, dtype=float)
            self.plane_height = float(plane_height)
            self.master_state_port = self.DeclareVectorInputPort("master_state", 4)
            self.slave_desired_state_port = self.DeclareVectorOutputPort(
                "slave_desired_state",
                6,
                self._calc,
                prerequisites_of_calc={self.master_state_port.ticket()},  # once per reading
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.offset, other.plane_height, converter)

        def _calc(self, context, output) -> None:
            master = self.master_state_port.Eval(context)
            x, y = master[:2] + self.offset
            output.SetFromVector(np.array([x, y, self.plane_height, master[2], master[3], 0.0]))

        def to_master(self, slave_xy) -> np.ndarray:
            """Slave play-plane coordinates back to the master's."""
            return np.asarray(slave_xy, dtype=float) - self.offset

    return Impl


MasterToSlave = float_system(MasterToSlave_)


@TemplateSystem.define("DirectForceReflection_", T_list=SCALARS, scope=sys.modules[__name__])
def DirectForceReflection_(T):
    class Impl(LeafSystem_[T]):
        """Input ``slave_force`` (2): the force the therapist and the environment apply to
        the slave in its play plane (a force sensor); output ``master_force`` (2): the same
        force, to be applied by the master's actuators so the child feels it (fig. 3.2).

        It commands the master: the force is clamped to ``limit`` and a non-finite reading
        gives zero force and ``fault`` = 1.
        """

        def _construct(
            self, limit: ForceLimit = ForceLimit(), scale: float = 1.0, converter=None
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            if not scale > 0.0:
                raise ValueError(f"scale must be > 0, got {scale}")
            self.limit = limit
            self.scale = scale
            self.slave_force_port = self.DeclareVectorInputPort("slave_force", 2)
            reading = {self.slave_force_port.ticket()}  # each output once per reading
            self.master_force_port = self.DeclareVectorOutputPort(
                "master_force", 2, self._calc_force, prerequisites_of_calc=reading
            )
            self.fault_port = self.DeclareVectorOutputPort(
                "fault", 1, self._calc_fault, prerequisites_of_calc=reading
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other.limit, other.scale, converter)

        def _calc_force(self, context, output) -> None:
            force = self.slave_force_port.Eval(context)
            if not is_finite(force):
                output.SetFromVector(np.zeros(2))
                return
            output.SetFromVector(self.limit.clamp(self.scale * force))

        def _calc_fault(self, context, output) -> None:
            output.SetAtIndex(0, 0.0 if is_finite(self.slave_force_port.Eval(context)) else 1.0)

    return Impl


DirectForceReflection = float_system(DirectForceReflection_)
