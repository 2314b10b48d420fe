"""Velocity-field controller with a variable dissipative field and an energy tank
(thesis 5.20–5.27; docs §6.3–6.4).

``F_vel = −D(x) ẋ + γ c_T ẋ_d(x)``, ``D = Q C Qᵀ`` with Q's first column ẋ_d/‖ẋ_d‖ (5.20–5.23).
The tank S is continuous state: ``Ṡ = α ẋᵀDẋ − β c_T Z``, ``Z = ẋᵀẋ_d`` (5.24–5.26).
docs §6.4 fixes the sign error of (5.27): γ = β when Z ≥ 0 and γ = 1 ≥ β when Z < 0, so
that (γ − β) c_T Z ≤ 0 always. ``gamma_law="thesis"`` reproduces the printed law (γ = β for
Z ≤ 0, γ = 1 for Z > 0), which is not passive; it exists to show that.

The switches are smooth over small stated bands (``tank_band`` in J, ``power_band`` in m²/s²)
as in the reference implementation, keeping α, β, γ in [0, 1] and (γ − β) Z ≤ 0, and β = 0
exactly when the tank is empty and Z ≥ 0 (or full and Z ≤ 0), so S stays in [0, S̄].
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from lfd_drake.learning.velocity_field import VelocityField
from lfd_drake.systems.safety import ForceLimit, is_finite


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
    """α(S) (5.25), β(Z, S) (5.26) and γ(Z, S) (5.27, corrected or as printed)."""
    alpha = 1.0 - _step(level, p.capacity - p.tank_band, p.capacity)
    empty = 1.0 - _step(level, 0.0, p.tank_band)
    full = _step(level, p.capacity - p.tank_band, p.capacity)
    beta = 1.0 - empty * _step(z, -p.power_band, 0.0) - full * _step(-z, -p.power_band, 0.0)
    beta = min(max(beta, 0.0), 1.0)
    if p.gamma_law == "corrected":
        gamma = beta + (1.0 - beta) * _step(-z, 0.0, p.power_band)  # γ = 1 only where Z < 0
    else:
        gamma = beta + (1.0 - beta) * _step(z, 0.0, p.power_band)  # as printed: not passive
    return alpha, beta, gamma


class VelocityFieldController(LeafSystem):
    """Input ``end_effector_state`` [x; ẋ] (2n); continuous state S (the tank).

    Outputs ``force`` F_vel (n), ``tank_level`` S (1), ``tank_flows`` [α ẋᵀDẋ, β c_T Z] (2:
    the power stored from dissipation and the power spent on tracking), ``desired_velocity``
    ẋ_d (n) and ``fault`` (1). The force is clamped to ``limit``; a non-finite state gives
    zero force, a frozen tank and ``fault`` = 1.
    """

    def __init__(
        self,
        field: VelocityField,
        parameters: TankParameters = TankParameters(),
        limit: ForceLimit = ForceLimit(),
    ) -> None:
        super().__init__()
        self.field, self.parameters, self.limit = field, parameters, limit
        n = field.dimension
        self._n = n
        self.end_effector_state_port = self.DeclareVectorInputPort("end_effector_state", 2 * n)
        self._last_key, self._last_terms = None, None
        self._last_position, self._last_desired = None, None
        self._tank = self.DeclareContinuousState(BasicVector([parameters.initial_level]))
        # Functions of the input and the tank level alone (not of time).
        terms = {self.end_effector_state_port.ticket(), self.xc_ticket()}
        self.force_port = self.DeclareVectorOutputPort(
            "force", n, self._calc_force, prerequisites_of_calc=terms
        )
        self.tank_level_port = self.DeclareVectorOutputPort(
            "tank_level",
            1,
            lambda context, output: output.SetAtIndex(0, self._level(context)),
            prerequisites_of_calc={self.xc_ticket()},
        )
        self.tank_flows_port = self.DeclareVectorOutputPort(
            "tank_flows", 2, self._calc_flows, prerequisites_of_calc=terms
        )
        self.desired_velocity_port = self.DeclareVectorOutputPort(
            "desired_velocity", n, self._calc_desired, prerequisites_of_calc=terms
        )
        self.fault_port = self.DeclareVectorOutputPort(
            "fault",
            1,
            lambda context, output: output.SetAtIndex(
                0, 0.0 if is_finite(self.end_effector_state_port.Eval(context)) else 1.0
            ),
            prerequisites_of_calc={self.end_effector_state_port.ticket()},
        )

    def set_parameters(self, parameters: TankParameters) -> None:
        """Use ``parameters`` from the next evaluation on (live tuning of c_T, c_N …)."""
        self.parameters = parameters
        self._last_key, self._last_terms = None, None

    def set_initial_level(self, context, level: float) -> None:
        context.get_mutable_continuous_state_vector().SetAtIndex(0, level)

    def _level(self, context) -> float:
        return context.get_continuous_state_vector().GetAtIndex(0)

    def _terms(self, context):
        """(F_vel, α ẋᵀDẋ, β c_T Z, ẋ_d), or None for a non-finite state.

        Four outputs and the derivative need them at each step; they are a pure function of
        the input state and S, so the last result is reused when both are unchanged.
        """
        state = self.end_effector_state_port.Eval(context)
        key = (state.tobytes(), self._level(context))
        if key == self._last_key:
            return self._last_terms
        terms = self._compute_terms(state, key[1]) if is_finite(state) else None
        self._last_key, self._last_terms = key, terms
        return terms

    def _compute_terms(self, state, level: float):
        # Scalar arithmetic: at 1 kHz (twice per step with RK2), numpy's per-call cost on
        # n-vectors is most of the work.
        p, n = self.parameters, self._n
        desired = self._desired_velocity(state[:n])
        velocity, wanted = state[n:].tolist(), desired.tolist()
        speed = math.sqrt(sum(d * d for d in wanted))
        # D = c_N I + (c_T − c_N) t̂t̂ᵀ = Q C Qᵀ (5.20–5.22), blended to c_N I where ẋ_d ≈ 0.
        extra = _step(speed, 0.0, p.speed_band) * (p.tangential_damping - p.normal_damping)
        tangent = [d / speed for d in wanted] if speed > 0.0 else [0.0] * n
        along = sum(map(operator.mul, tangent, velocity))
        damped = [
            p.normal_damping * v + extra * along * t for v, t in zip(velocity, tangent, strict=True)
        ]
        z = sum(map(operator.mul, velocity, wanted))
        alpha, beta, gamma = tank_gains(level, z, p)
        # D ẋ_d = c_T ẋ_d where the blend is complete; the blend keeps D ẋ_d consistent.
        tracking = p.normal_damping + extra
        force = np.array([gamma * tracking * d - f for d, f in zip(wanted, damped, strict=True)])
        stored = alpha * sum(map(operator.mul, velocity, damped))
        return force, stored, beta * tracking * z, desired

    def _desired_velocity(self, x):
        """ẋ_d(x), reused while x is unchanged (the integrator's stages within one plant
        step change only the tank level)."""
        key = x.tobytes()
        if key != self._last_position:
            self._last_position, self._last_desired = key, self.field.desired_velocity(x)
        return self._last_desired

    def _calc_force(self, context, output: BasicVector) -> None:
        terms = self._terms(context)
        output.SetFromVector(np.zeros(self._n) if terms is None else self.limit.clamp(terms[0]))

    def _calc_flows(self, context, output: BasicVector) -> None:
        terms = self._terms(context)
        output.SetFromVector([0.0, 0.0] if terms is None else [terms[1], terms[2]])

    def _calc_desired(self, context, output: BasicVector) -> None:
        terms = self._terms(context)
        output.SetFromVector(np.zeros(self._n) if terms is None else terms[3])

    def DoCalcTimeDerivatives(self, context, derivatives) -> None:  # noqa: N802 (Drake's name)
        terms = self._terms(context)
        derivatives.get_mutable_vector().SetAtIndex(
            0, 0.0 if terms is None else terms[1] - terms[2]
        )
