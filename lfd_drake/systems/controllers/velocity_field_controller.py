"""Velocity-field controller with a variable dissipative field and an energy tank
(thesis 5.20–5.27; docs §6.3–6.4).

``F_vel = −D(x) ẋ + γ c_T ẋ_d(x)``, ``D = Q C Qᵀ`` with Q's first column ẋ_d/‖ẋ_d‖ (5.20–5.23).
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
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector_, LeafSystem_, ValueProducer
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake import scalar
from lfd_drake.learning.velocity_field import VelocityField
from lfd_drake.systems.context_parameters import ContextParameters, TunedSystem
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
        ``potential`` U(x) (1) and ``potential_force`` F_pot (n, as delivered); continuous state
        S (the tank).

        Outputs ``force`` F_vel (n), ``tank_level`` S (1), ``tank_flows`` [harvested, spent] (2,
        W, over the last step), ``desired_velocity`` ẋ_d (n) and ``fault`` (1). F_vel is scaled
        down so that |F_pot + F_vel| ≤ ``limit`` (the tank's flows use what was delivered). While
        ``sensor_fault`` is set or the state is not finite, F_vel = −c_N ẋ (damping kept, on the
        measured velocity's safe value), the tank is frozen and ``fault`` = 1.
        Scalar-convertible (float, AutoDiffXd).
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
            self._tank = self.DeclareContinuousState(
                BasicVector_[T](scalar.as_vector(T, [parameters.initial_level]))
            )
            # The last step: x_k, F_D, F_γ, F_pot (n each), U_k, S_k, α_k, valid.
            self._step = self.DeclareDiscreteState(4 * n + 4)
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._record_step)
            # [F_vel, F_D, F_γ, ẋ_d] (4n) and [fault]: functions of the inputs and S, not of time;
            # a private cache entry that the outputs read.
            inputs = {
                self.end_effector_state_port.ticket(),
                self.sensor_fault_port.ticket(),
                self.potential_force_port.ticket(),
                self.xc_ticket(),
                self.all_parameters_ticket(),
            }
            self._terms_cache = self.DeclareCacheEntry(
                "F_vel, F_D, F_γ, ẋ_d and the fault",
                ValueProducer(
                    allocate=lambda: AbstractValue.Make(np.zeros(4 * n + 1)),
                    calc=lambda context, value: value.set_value(self._calc_terms(context)),
                ),
                inputs,
            )
            terms = {self._terms_cache.ticket()}
            self.force_port = self.DeclareVectorOutputPort(
                "force",
                n,
                lambda c, o: o.SetFromVector(self._terms(c)[:n]),
                prerequisites_of_calc=terms,
            )
            self.tank_level_port = self.DeclareStateOutputPort("tank_level", self._tank)  # C++
            # (α·harvested, spent, Ṡ) over the current step: not of time nor of S, so one
            # evaluation serves every integrator stage, the derivative and the output.
            self._flows_cache = self.DeclareCacheEntry(
                "the tank's flows over the step",
                ValueProducer(
                    allocate=lambda: AbstractValue.Make((0.0, 0.0, 0.0)),
                    calc=lambda context, value: value.set_value(self._flows(context)),
                ),
                {
                    self.xd_ticket(),
                    self.end_effector_state_port.ticket(),
                    self.sensor_fault_port.ticket(),
                    self.potential_port.ticket(),
                    self.all_parameters_ticket(),
                },
            )
            self.tank_flows_port = self.DeclareVectorOutputPort(
                "tank_flows",
                2,
                lambda c, o: o.SetFromVector(self._flows_cache.Eval(c)[:2]),
                prerequisites_of_calc={self._flows_cache.ticket()},
            )
            self.desired_velocity_port = self.DeclareVectorOutputPort(
                "desired_velocity",
                n,
                lambda c, o: o.SetFromVector(self._terms(c)[3 * n : 4 * n]),
                prerequisites_of_calc=terms,
            )
            self.fault_port = self.DeclareVectorOutputPort(
                "fault",
                1,
                lambda c, o: o.SetAtIndex(0, self._terms(c)[4 * n]),
                prerequisites_of_calc=terms,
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

        def set_initial_level(self, context, level: float) -> None:
            context.get_mutable_continuous_state_vector().SetAtIndex(0, level)

        def _level(self, context) -> float:
            return context.get_continuous_state_vector().GetAtIndex(0)

        def _terms(self, context):
            return self._terms_cache.Eval(context)

        def _calc_terms(self, context):
            n, p = self._n, self._tuned.get(context)
            state = self.end_effector_state_port.Eval(context)
            faulted = self.sensor_fault_port.Eval(context)[0] != 0.0 or not is_finite(state)
            if faulted:
                velocity = state[n:] if is_finite(state[n:]) else np.zeros(n)
                damping = -p.normal_damping * velocity
                damping *= self._budget_scale(damping, context)
                return np.concatenate([damping, damping, np.zeros(2 * n), [1.0]])
            damped, tracking, desired = self._nominal(
                state, self._level(context), p, self._field.get(context)
            )
            scale = self._budget_scale(damped + tracking, context)
            damped, tracking = scale * damped, scale * tracking
            return np.concatenate([damped + tracking, damped, tracking, desired, [0.0]])

        def _budget_scale(self, force, context) -> float:
            """The factor s ≤ 1 for which |F_pot + s F_vel| ≤ limit (|s F_vel| ≤ limit −
            |F_pot|)."""
            potential = self.potential_force_port.Eval(context)
            budget = max(self.limit.max_norm - scalar.sqrt(potential @ potential), 0.0)
            norm = scalar.sqrt(force @ force)
            return budget / norm if norm > budget else 1.0

        def _nominal(self, state, level: float, p: TankParameters, field: VelocityField):
            """−Dẋ, γ c_T ẋ_d and ẋ_d before the limit (5.20–5.23, 5.27)."""
            # Scalar arithmetic: at 1 kHz, numpy's per-call cost on n-vectors is most of the work.
            n = self._n
            desired = field.desired_velocity(state[:n])
            velocity, wanted = state[n:].tolist(), desired.tolist()
            speed = scalar.sqrt(sum(d * d for d in wanted))
            # D = c_N I + (c_T − c_N) t̂t̂ᵀ = Q C Qᵀ (5.20–5.22), blended to c_N I where ẋ_d ≈ 0.
            extra = _step(speed, 0.0, p.speed_band) * (p.tangential_damping - p.normal_damping)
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

        def _record_step(self, context, discrete_state) -> None:
            """At each plant step: x_k and the forces delivered over the step, U_k, S_k, α(S_k)."""
            n, p = self._n, self._tuned.get(context)
            terms = self._terms(context)
            level = self._level(context)
            alpha = 1.0 - _step(level, p.capacity - p.tank_band, p.capacity)  # (5.25)
            potential_force = self.potential_force_port.Eval(context)
            record = np.concatenate(
                [
                    self.end_effector_state_port.Eval(context)[:n],
                    terms[n : 3 * n],
                    potential_force,
                    [self.potential_port.Eval(context)[0], level, alpha, 1.0 - terms[4 * n]],
                ]
            )
            if not is_finite(record):
                record = np.zeros(4 * n + 4)  # not valid: no flow over this step
            discrete_state.set_value(self._step, record)

        def _flows(self, context) -> tuple[float, float, float]:
            """(α·harvested, spent, Ṡ) over the current plant step, in W (see the module note)."""
            n, p = self._n, self._tuned.get(context)
            record = context.get_discrete_state(self._step).CopyToVector().tolist()
            x_k = record[:n]
            dissipative, tracking = record[n : 2 * n], record[2 * n : 3 * n]
            potential_force = record[3 * n : 4 * n]
            u_k, level, alpha, valid = record[4 * n :]
            state = self.end_effector_state_port.Eval(context)
            if (
                valid == 0.0
                or self.sensor_fault_port.Eval(context)[0] != 0.0
                or not is_finite(state)
            ):
                return 0.0, 0.0, 0.0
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
            change = min(max(alpha * gain - cost, -level), p.capacity - level)
            h = self.period
            return alpha * gain / h, cost / h, change / h

        def DoCalcTimeDerivatives(self, context, derivatives) -> None:  # noqa: N802 (Drake's name)
            derivatives.get_mutable_vector().SetAtIndex(0, self._flows_cache.Eval(context)[2])

    return Impl


VelocityFieldController = float_system(VelocityFieldController_)
