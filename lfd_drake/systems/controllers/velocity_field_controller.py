"""Velocity-field controller with a variable dissipative field and an energy tank
(thesis 5.20–5.27; docs §6.3–6.4).

``F_vel = −D(x) ẋ + γ c_T ẋ_d(x)``, ``D = Q C Qᵀ`` with Q's first column ẋ_d/‖ẋ_d‖ (5.20–5.23);
c_T is scaled by the velocity field's s_c(x) ∈ [0, 1] where an adaptation law has relaxed it
(1 as learned; docs/adaptation.md).
The tank S is continuous state: ``Ṡ = α ẋᵀDẋ − β c_T Z``, ``Z = ẋᵀẋ_d`` (5.24–5.26).
docs §6.4 fixes the sign error of (5.27): γ = β when Z ≥ 0 and γ = 1 ≥ β when Z < 0, so
that (γ − β) c_T Z ≤ 0 always. ``gamma_law="thesis"`` reproduces the printed law (γ = β for
Z ≤ 0, γ = 1 for Z > 0), which is not passive; it exists to show that.

The switches are smooth over small stated bands (``tank_band`` in J, ``power_band`` in m²/s²)
as in the reference implementation, keeping α, β, γ in [0, 1] and (γ − β) Z ≤ 0, and β = 0
exactly when the tank is empty and Z ≥ 0 (or full and Z ≤ −power_band).

The tank's flows are the energy the controller actually delivered over each plant step
(docs/passivity_and_safety.md, "Passivity of the discrete loop"): with x_k and the delivered
forces recorded at step k, and Δx = x_{k+1} − x_k, the dissipative part harvested −F_D·Δx, the
tracking part cost F_γ·Δx, and the potential's own storage error U(x_{k+1}) − U(x_k) + F_pot·Δx
(a clamped or sampled conservative force) is paid too; gains are scaled by α and the level is
kept in [0, S̄] by discarding what would overfill it. The rate is held over the step, so the
integrated level is exact whatever the integrator.
"""

from __future__ import annotations

import math
import operator
import sys
from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.primitives import Integrator, ZeroOrderHold
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake import scalar
from lfd_drake.learning.velocity_field import VelocityField
from lfd_drake.systems.context_parameters import (
    ContextParameters,
    FieldLaw,
    TunedLaw,
    TunedSystem,
)
from lfd_drake.systems.controllers.energy_tank import TankFlows, record_size
from lfd_drake.systems.ports import OutputGroups, StateOutputs, split
from lfd_drake.systems.safety.limits import ForceLimit, is_finite
from lfd_drake.systems.templates import float_system


@dataclass(frozen=True)
class TankParameters:
    """Table 5.1: c_T, c_N (N·s/m), S̄ (J); the initial level S₀ and the smoothing bands."""

    tangential_damping: float = 20.0
    normal_damping: float = 20.0
    capacity: float = 20.0
    initial_level: float = 20.0
    tank_band: float = 0.05
    power_band: float = 1e-4
    speed_band: float = 1e-3  # ‖ẋ_d‖ (m/s) below which D blends to c_N I
    gamma_law: str = "corrected"

    def __post_init__(self) -> None:
        if self.tangential_damping < 0 or self.normal_damping < 0:
            raise ValueError("damping must be ≥ 0")
        if not self.capacity > 0.0:
            raise ValueError(f"capacity S̄ must be > 0, got {self.capacity}")
        if not 0.0 <= self.initial_level <= self.capacity:
            raise ValueError(f"initial_level must be in [0, S̄], got {self.initial_level}")
        if not (
            0.0 < self.tank_band < 0.5 * self.capacity
            and self.power_band > 0
            and self.speed_band > 0
        ):
            raise ValueError("bands must be > 0 (tank_band < S̄/2)")
        if self.gamma_law not in ("corrected", "thesis"):
            raise ValueError(f"gamma_law must be 'corrected' or 'thesis', got {self.gamma_law!r}")


def _step(x: float, low: float, high: float) -> float:
    """Smooth step: 0 for x ≤ low, 1 for x ≥ high, C¹ in between."""
    u = min(max((x - low) / (high - low), 0.0), 1.0)
    return u * u * (3.0 - 2.0 * u)


def tank_gains(level: float, z: float, p: TankParameters) -> tuple[float, float, float]:
    """α(S) (5.25), β(Z, S) (5.26) and γ(Z, S) (5.27, corrected or as printed).

    The tank cannot pay when empty and Z ≥ 0, nor store when full and Z ≤ −``power_band``;
    each switch is smoothed over ``power_band`` on its own side of Z = 0. The corrected γ is
    1 but where the tank cannot pay (there γ = β): γ never rises with Z, so the switching adds
    no negative damping to the loop (docs §6.4).
    """
    alpha = 1.0 - _step(level, p.capacity - p.tank_band, p.capacity)
    empty = 1.0 - _step(level, 0.0, p.tank_band)
    full = _step(level, p.capacity - p.tank_band, p.capacity)
    cannot_pay = empty * _step(z, -p.power_band, 0.0)
    cannot_store = full * _step(-z, 0.0, p.power_band)
    beta = min(max(1.0 - cannot_pay - cannot_store, 0.0), 1.0)
    if p.gamma_law == "corrected":
        gamma = 1.0 - cannot_pay  # = β where Z ≥ 0; 1 ≥ β where Z < 0
    else:
        gamma = beta + (1.0 - beta) * _step(z, 0.0, p.power_band)  # as printed: not passive
    return alpha, beta, gamma


@TemplateSystem.define(
    "VelocityFieldController_", T_list=scalar.SCALARS, scope=sys.modules[__name__]
)
def VelocityFieldController_(T):
    class Impl(TunedSystem, LeafSystem_[T]):
        """Inputs ``end_effector_state`` [x; ẋ] (2n, measured), ``sensor_fault`` (1),
        ``potential`` U(x) (1), ``potential_force`` F_pot (n, as delivered) and ``tank_level``
        S (1, the Diagram's Integrator: the tank).

        One output ``outputs`` whose parts are ``force`` F_vel (n), ``desired_velocity`` ẋ_d
        (n), ``fault`` (1) and ``step`` (this step's record, for the tank's flows). F_vel is scaled
        down so that |F_pot + F_vel| ≤ ``limit`` (the tank's flows use what was delivered). While
        ``sensor_fault`` is set or the state is not finite, ``fault`` = 1 and there is no
        tracking: F_vel = −D ẋ on the reading (its safe value; −c_N ẋ, or nothing, where the
        reading is not finite), first in the limit: it may take all of it, and F_vel takes back
        the part of F_pot the limit then cannot hold. The tank books the step as delivered, as
        always. Scalar-convertible (float, AutoDiffXd).
        """

        def _construct(
            self,
            field: VelocityField,
            parameters: TankParameters = TankParameters(),
            limit: ForceLimit = ForceLimit(),
            period: float = 1e-3,
            converter=None,
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            if not (math.isfinite(period) and period > 0.0):
                raise ValueError(f"period must be a finite time > 0 s, got {period}")
            self.field, self.limit, self.period = field, limit, period  # field: the default
            self._tuned = ContextParameters(self, parameters)  # c_T, c_N, S̄ … in the Context
            self._field = ContextParameters(self, field)  # ẋ_d(x), in the Context
            n = field.dimension
            self._n = n
            self.end_effector_state_port = self.DeclareVectorInputPort("end_effector_state", 2 * n)
            self.sensor_fault_port = self.DeclareVectorInputPort("sensor_fault", 1)
            self.potential_port = self.DeclareVectorInputPort("potential", 1)
            self.potential_force_port = self.DeclareVectorInputPort("potential_force", n)
            # S, the Diagram's C++ Integrator's state (the tank is continuous state).
            self.tank_level_port = self.DeclareVectorInputPort("tank_level", 1)
            # [F_vel, ẋ_d, fault] and this step's record, functions of the inputs (S among
            # them) and not of time: one Python call per step. The record, held in C++ over
            # the step, gives the tank's flows (:mod:`.energy_tank`).
            self._state = OutputGroups(
                self,
                (("force", n), ("desired_velocity", n), ("fault", 1), ("step", record_size(n))),
                self._calc_outputs,
                {
                    self.end_effector_state_port.ticket(),
                    self.sensor_fault_port.ticket(),
                    self.potential_port.ticket(),
                    self.potential_force_port.ticket(),
                    self.tank_level_port.ticket(),
                    self.all_parameters_ticket(),
                },
                ("force", "desired_velocity", "fault"),
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(
                self, other.field, other.parameters, other.limit, other.period, converter
            )

        def get_field(self, context) -> VelocityField:
            return self._field.get(context)

        def set_field(self, context, field: VelocityField) -> None:
            """Use ``field`` (ẋ_d(x), 5.18) in ``context`` from the next evaluation on."""
            if field.dimension != self._n:
                raise ValueError(
                    f"the new field is {field.dimension}-D, this system is {self._n}-D"
                )
            self._field.set(context, field)

        def _terms(self, context, p, state, level, potential_force):
            """(F_vel, F_D, F_γ, ẋ_d, fault, the share of F_pot kept) after the limit
            (5.20–5.23, 5.27)."""
            n = self._n
            field = self._field.get(context)
            if self.sensor_fault_port.Eval(context)[0] != 0.0 or not is_finite(state):
                if is_finite(state):
                    damping = self._nominal(state, level, p, field)[0]  # −D ẋ: no tracking
                elif is_finite(state[n:]):
                    damping = -p.normal_damping * state[n:]
                else:
                    damping = np.zeros(n)
                # The damping first: it may take the whole limit and the potential keeps what
                # is left (F_vel takes back the rest of F_pot), so a fault at speed never
                # brakes less than the healthy law would.
                damping = damping * self._budget_scale(damping, np.zeros(n))
                kept = self._budget_scale(potential_force, damping)
                force = damping + (kept - 1.0) * potential_force
                return force, damping, np.zeros(n), np.zeros(n), 1.0, kept
            damped, tracking, desired = self._nominal(state, level, p, field)
            scale = self._budget_scale(damped + tracking, potential_force)
            damped, tracking = scale * damped, scale * tracking
            return damped + tracking, damped, tracking, desired, 0.0, 1.0

        def _budget_scale(self, force, other) -> float:
            """The factor s ≤ 1 for which |s F| ≤ limit − |other| (so |other + s F| ≤ limit)."""
            budget = max(self.limit.max_norm - scalar.sqrt(other @ other), 0.0)
            norm = scalar.sqrt(force @ force)
            return budget / norm if norm > budget else 1.0

        def _nominal(self, state, level: float, p: TankParameters, field: VelocityField):
            """−Dẋ, γ c_T ẋ_d and ẋ_d before the limit (5.20–5.23, 5.27)."""
            # Scalar arithmetic: at 1 kHz, numpy's per-call cost on n-vectors is most of the work.
            n = self._n
            values = field.desired_velocity_and_damping_scale(state[:n])
            desired = values[:n]  # a view: no copy per step
            *wanted, damping_scale = values.tolist()
            velocity = state[n:].tolist()
            speed = scalar.sqrt(sum(d * d for d in wanted))
            # D = c_N I + (c_T − c_N) t̂t̂ᵀ = Q C Qᵀ (5.20–5.22), blended to c_N I where ẋ_d ≈ 0;
            # c_T scaled by the field's s_c(x) (1 unless adapted: docs/adaptation.md).
            tangential = p.tangential_damping * damping_scale
            extra = _step(speed, 0.0, p.speed_band) * (tangential - p.normal_damping)
            tangent = [d / speed for d in wanted] if speed > 0.0 else [0.0] * n
            along = sum(map(operator.mul, tangent, velocity))
            damped = [
                -(p.normal_damping * v + extra * along * t)
                for v, t in zip(velocity, tangent, strict=True)
            ]
            z = sum(map(operator.mul, velocity, wanted))
            _, _, gamma = tank_gains(level, z, p)
            # D ẋ_d = c_T ẋ_d where the blend is complete; the blend keeps D ẋ_d consistent.
            tracking = gamma * (p.normal_damping + extra)
            return np.array(damped), np.array([tracking * d for d in wanted]), desired

        def _calc_outputs(self, context) -> list:
            """[F_vel, ẋ_d, fault] and the record of this step: x_k, the forces delivered over
            it (F_D, F_γ, F_pot), U_k, S_k, α(S_k) (5.25), that it books (1; a record that is
            not finite is zeros, and books nothing), and S̄ − S_k."""
            n, p = self._n, self._tuned.get(context)
            state = self.end_effector_state_port.Eval(context)
            level = self.tank_level_port.Eval(context)[0]
            potential_force = self.potential_force_port.Eval(context)
            force, damped, tracking, desired, fault, kept = self._terms(
                context, p, state, level, potential_force
            )
            alpha = 1.0 - _step(level, p.capacity - p.tank_band, p.capacity)
            record = np.concatenate(
                [
                    state[:n],
                    damped,
                    tracking,
                    kept * potential_force,  # what was delivered of it
                    [
                        self.potential_port.Eval(context)[0],
                        level,
                        alpha,
                        1.0,
                        p.capacity - level,
                    ],
                ]
            )
            if not is_finite(record):
                record = np.zeros(record_size(n))  # not valid: no flow over this step
            return [*force, *desired, fault, *record]

    return Impl


VelocityFieldControllerLaw = float_system(VelocityFieldController_)


class VelocityFieldController(FieldLaw, TunedLaw, StateOutputs):
    """The velocity-field controller as a system to wire: :class:`VelocityFieldController_`
    with its inputs ``end_effector_state``, ``sensor_fault``, ``potential`` and
    ``potential_force``, its outputs ``force``, ``desired_velocity`` and ``fault`` split in
    C++ off one Python output, and the energy tank: its step record held by Drake's
    ``ZeroOrderHold``, its flows (:class:`~lfd_drake.systems.controllers.energy_tank.TankFlows`,
    one Python call per step; output ``tank_flows`` [harvested, spent]) and its level S
    (output ``tank_level``), Drake's ``Integrator``. The rate is held over the step, so the
    level is exact whatever the integrator."""

    def __init__(
        self,
        field: VelocityField,
        parameters: TankParameters = TankParameters(),
        limit: ForceLimit = ForceLimit(),
        period: float = 1e-3,
    ) -> None:
        self._initial_level = parameters.initial_level
        super().__init__(
            VelocityFieldControllerLaw(field, parameters, limit, period), internal=("tank_level",)
        )
        self.field, self.limit, self.period = field, limit, period

    def _wire(self, builder, law, parts) -> None:
        n = law._n
        record = builder.AddNamedSystem("step_record", ZeroOrderHold(law.period, record_size(n)))
        builder.Connect(parts["step"], record.get_input_port())
        flows = builder.AddNamedSystem("tank_flows", TankFlows(n, law.period))
        builder.Connect(record.get_output_port(), flows.record_port)
        for name in ("end_effector_state", "potential"):
            builder.ConnectInput(name, flows.GetInputPort(name))
        split_flows = builder.AddNamedSystem("flows_parts", split([2, 1]))
        builder.Connect(flows.get_output_port(), split_flows.get_input_port())
        tank = builder.AddNamedSystem("tank", Integrator(1))
        tank.set_default_integral_value([self._initial_level])
        builder.Connect(split_flows.get_output_port(1), tank.get_input_port())
        builder.Connect(tank.get_output_port(), law.tank_level_port)
        builder.ExportOutput(tank.get_output_port(), "tank_level")
        builder.ExportOutput(split_flows.get_output_port(0), "tank_flows")
        self._tank = tank

    def tank_rate(self, context) -> float:
        """Ṡ (W) over the current step in this system's ``context``: the Integrator's input."""
        tank_context = self.GetSubsystemContext(self._tank, context)
        return self._tank.get_input_port().Eval(tank_context)[0]

    def set_initial_level(self, context, level: float) -> None:
        """Start the tank at ``level`` (J) in this system's ``context``."""
        self._tank.set_integral_value(self.GetMutableSubsystemContext(self._tank, context), [level])
