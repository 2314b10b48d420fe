"""Passivity checked by simulation, in step with the discrete plant (thesis 5.28–5.31;
docs/passivity_and_safety.md, "Passivity of the discrete loop").

The plant holds the joint torque τ_k of the humans and the environment over step k, so the
work the robot received from them is ``W_k = τ_kᵀ (q_{k+1} − q_k)`` with ``τ_k = J(q_k)ᵀ F_k``:
exactly the work of the plant's own update, not a quadrature of ẋᵀF. The storage at each step
is ``V_k = ½ v_kᵀ M(q_k) v_k`` (the plant's kinetic energy) ``+ U(x_k) + S_k``, all taken at the
same instant as the positions the work is measured between. Passivity is ``Σ W ≥ V_k − V_0``:
``margin`` = Σ W − (V_k − V_0) must stay ≥ −tol.
"""

from __future__ import annotations

import sys

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake.scalar import SCALARS, as_vector, value
from lfd_drake.systems.ports import StateGroups, StateOutputs
from lfd_drake.systems.task_space import ContextKinematics, FrameKinematics
from lfd_drake.systems.templates import float_system

_Q = 7  # where q_k starts in the state, after V, W, margin, V_0, KE, U, S


@TemplateSystem.define("PassivityMonitor_", T_list=SCALARS, scope=sys.modules[__name__])
def PassivityMonitor_(T):
    class Impl(LeafSystem_[T]):
        """Inputs ``plant_state`` [q; v], ``port_force`` F_pa + F_ext (n, world, on the end
        effector whose ``kinematics`` are given: p, J and M(q) are evaluated here, inside the
        update, on the monitor's own scratch plant Context), ``tank_level`` S (1), ``field``
        (abstract: the potential field in use, anything with ``potential_and_force(x)``), whose U it
        books at the true end-effector position, and ``potential_at`` [x; U(x)] (n + 1, the
        potential-field system's): U is taken from there when x is the true position (the
        reading was true), computed otherwise. Outputs ``energy`` = [V, W, margin] and
        ``storage_terms`` = [kinetic energy, U, S] (J) at the last plant step, updated every
        ``period`` (the plant's step). Scalar-convertible: a monitor, it books values (its
        state carries no derivative and feeds nothing back)."""

        def _construct(
            self,
            plant: MultibodyPlant,
            kinematics: FrameKinematics,
            period: float,
            converter=None,
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            self._plant, self.period = plant, period
            self._kinematics = kinematics
            nq, nv = plant.num_positions(), plant.num_velocities()
            self._nq = nq
            # p, J at the plant state, computed inside the update on a scratch Context (no
            # call from Drake of its own); a converted copy books the same float values.
            self._at_state = ContextKinematics(self, kinematics, "entry")
            self.plant_state_port = self._at_state.plant_state_port
            self.port_force_port = self.DeclareVectorInputPort("port_force", len(kinematics.axes))
            self.tank_level_port = self.DeclareVectorInputPort("tank_level", 1)
            self.field_port = self.DeclareAbstractInputPort("field", AbstractValue.Make(None))
            self.potential_at_port = self.DeclareVectorInputPort(
                "potential_at", len(kinematics.axes) + 1
            )
            # State: V, W, margin, V_0, [KE, U, S], then q_k (nq) and τ_k (nv) of the last step;
            # in groups, the two outputs' state output ports.
            layout = (("energy", 3), ("initial_storage", 1), ("storage_terms", 3))
            self._state = StateGroups(
                self,
                (*layout, ("positions", nq), ("torques", nv)),
                np.zeros(_Q + nq + nv),
                ("energy", "storage_terms"),
            )
            self.DeclareInitializationDiscreteUpdateEvent(self._start)
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)

        def _construct_copy(self, other, converter=None):
            Impl._construct(
                self,
                other._plant,
                other._kinematics,
                other.period,
                converter=converter,
            )

        def _values(self, port, context) -> np.ndarray:
            values = port.Eval(context)
            return values if T is float else np.array([value(v) for v in values])

        def _booked(self, context, state) -> tuple[list[float], np.ndarray]:
            """[kinetic energy, U, S] at the plant ``state`` (V is their sum) and τ = Jᵀ F
            there, the kinematics evaluated once."""
            position, jacobian, _ = self._at_state.evaluate(context, state)
            kinetic = self._plant.CalcKineticEnergy(self._at_state.scratch(context))
            terms = [
                float(kinetic),
                self._potential(context, position),
                float(value(self.tank_level_port.Eval(context)[0])),
            ]
            return terms, jacobian.T @ self._values(self.port_force_port, context)

        def _potential(self, context, position) -> float:
            evaluated = self._values(self.potential_at_port, context)
            if np.array_equal(evaluated[:-1], position):
                return float(evaluated[-1])
            return float(self.field_port.Eval(context).potential_and_force(position)[0])

        def _start(self, context, discrete_state) -> None:
            state = self._values(self.plant_state_port, context)
            terms, torque = self._booked(context, state)
            storage = sum(terms)
            values = np.concatenate(
                [[storage, 0.0, 0.0, storage, *terms], state[: self._nq], torque]
            )
            self._state.write(discrete_state, as_vector(T, values))

        def _update(self, context, discrete_state) -> None:
            stored = self._state.read(context)
            previous = np.array(stored if T is float else [value(v) for v in stored])
            nq = self._nq
            state = self._values(self.plant_state_port, context)
            q = state[:nq]
            work = previous[1] + float(previous[_Q + nq :] @ (q - previous[_Q : _Q + nq]))
            terms, torque = self._booked(context, state)
            storage, initial = sum(terms), previous[3]
            values = np.concatenate(
                [[storage, work, work - (storage - initial), initial, *terms], q, torque]
            )
            self._state.write(discrete_state, as_vector(T, values))

    return Impl


PassivityMonitorLaw = float_system(PassivityMonitor_)


class PassivityMonitor(StateOutputs):
    """The passivity monitor as a system to wire: :class:`PassivityMonitor_` with its inputs
    (``plant_state``, ``port_force``, ``tank_level``, ``field``, ``potential_at``) and its
    outputs ``energy`` [V, W, margin] and ``storage_terms`` [kinetic energy, U, S], split off
    its state in C++."""

    def __init__(self, plant, kinematics, period: float) -> None:
        super().__init__(PassivityMonitorLaw(plant, kinematics, period))
        self.period = period
