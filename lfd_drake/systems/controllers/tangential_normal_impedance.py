"""Tangential–normal impedance: a virtual mass–spring–damper per T–N axis (thesis 3.23–3.29).

``m_ς ẍ̃_ς + c_ς ẋ̃_ς + k_ς x̃_ς = F_pa,ς`` with F_pa the force the patient applies to the robot
in T–N (docs §4 uses this sign), and ``x_des = μ̂ + Rᵀ x̃`` (3.29). Each axis is discretised
exactly (zero-order hold on the force) at the update period.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem
from scipy.linalg import expm

from lfd_drake.scalar import SCALARS, value
from lfd_drake.systems.context_parameters import ContextParameters, TunedSystem
from lfd_drake.systems.controllers.desired_state import DesiredStateController
from lfd_drake.systems.ports import StateGroups, halves, layout_slices
from lfd_drake.systems.safety.limits import FORCE_RATE, WorkspaceBox, is_finite
from lfd_drake.systems.safety.plausibility import (
    PATIENT_FORCE_HELD,
    patient_force_plausibility,
)
from lfd_drake.systems.tangential_normal import to_tangential_normal, to_world
from lfd_drake.systems.templates import float_system


@dataclass(frozen=True)
class ImpedanceParameters:
    """Virtual mass (kg), damping (N·s/m) and stiffness (N/m), each as (T, N)."""

    mass: tuple[float, float]
    damping: tuple[float, float]
    stiffness: tuple[float, float]

    def __post_init__(self) -> None:
        for name in ("mass", "damping", "stiffness"):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != (2,) or not np.all(np.isfinite(value)) or not np.all(value > 0):
                raise ValueError(f"ImpedanceParameters.{name} must be two positive numbers (T, N)")

    @classmethod
    def table_3_1(cls, ordering: str, scale: float) -> ImpedanceParameters:
        """Table 3.1: "T<N" (stiffer normal) or "N<T" (stiffer tangent), scale S."""
        soft, stiff = (50.0, 140.0, 200.0), (100.0, 280.0, 400.0)
        if ordering == "T<N":
            tangential, normal = soft, stiff
        elif ordering == "N<T":
            tangential, normal = stiff, soft
        else:
            raise ValueError(f"ordering must be 'T<N' or 'N<T', got {ordering!r}")
        return cls(*((scale * t, scale * n) for t, n in zip(tangential, normal, strict=True)))

    @property
    def damping_ratio(self) -> np.ndarray:
        """ζ = c / (2√(m k)) (3.31)."""
        return np.asarray(self.damping) / (2.0 * np.sqrt(np.multiply(self.mass, self.stiffness)))

    @property
    def natural_frequency(self) -> np.ndarray:
        """ω_n = √(k / m) (docs §4 fixes the typo in 3.32)."""
        return np.sqrt(np.divide(self.stiffness, self.mass))


# The state's parts, in order, and those that are outputs.
LAYOUT = (
    ("deviation", 2),
    ("deviation_rate", 2),
    ("desired_state", 4),
    ("fault", 1),
    ("start", 1),
    ("plausibility", PATIENT_FORCE_HELD),  # the patient force's rule's state
)
OUTPUTS = ("deviation", "desired_state", "fault")
_PART = layout_slices(LAYOUT)
_DEVIATION, _RATE = _PART["deviation"], _PART["deviation_rate"]
_POSITION, _VELOCITY = halves(_PART["desired_state"])
_FAULT, _START, _PLAUSIBILITY = _PART["fault"].start, _PART["start"].start, _PART["plausibility"]
_SIZE = _PLAUSIBILITY.stop


def _zero_order_hold(mass: float, damping: float, stiffness: float, period: float):
    """Exact discretisation of one axis: [x̃, ẋ̃]⁺ = A [x̃, ẋ̃] + B F."""
    continuous = np.array([[0.0, 1.0], [-stiffness / mass, -damping / mass]])
    discrete = expm(continuous * period)
    input_gain = np.linalg.solve(continuous, (discrete - np.eye(2)) @ np.array([0.0, 1.0 / mass]))
    return discrete, input_gain


@TemplateSystem.define("TangentialNormalImpedance_", T_list=SCALARS, scope=sys.modules[__name__])
def TangentialNormalImpedance_(T):
    class Impl(TunedSystem, LeafSystem_[T]):
        """The T–N impedance's LeafSystem (:class:`TangentialNormalImpedance` is the system to
        use: this with its named outputs). Inputs ``patient_force`` (2, world), ``target``
        (2), ``frame`` [cos θ, sin θ]; output ``state`` (17, in C++): x̃_TN (2), its rate (2),
        [x_des; ẋ_des] (4), fault (1), whether the deviation is still to be set from a start
        position (1) and the patient force's plausibility state (7) (:data:`LAYOUT`). Faults
        and the workspace clamp: see :class:`TangentialNormalImpedance`.
        """

        def _construct(
            self,
            parameters: ImpedanceParameters,
            period: float = 1e-3,
            workspace: WorkspaceBox = WorkspaceBox(),
            force_range: float = 200.0,
            hold_time: float = 0.05,
            force_rate: float = FORCE_RATE,
            converter=None,
        ):
            LeafSystem_[T].__init__(self, converter)
            if not period > 0.0:
                raise ValueError(f"period must be > 0, got {period}")
            self.period, self.force_range, self.hold_time = period, force_range, hold_time
            self.force_rate = force_rate
            self._plausibility = patient_force_plausibility(
                force_range, hold_time, period, force_rate
            )
            self.workspace = workspace
            # m, c, k per axis in the Context; each axis's exact discretisation derived from them.
            self._tuned = ContextParameters(self, parameters, self._discretised)
            self.patient_force_port = self.DeclareVectorInputPort("patient_force", 2)
            self.target_port = self.DeclareVectorInputPort("target", 2)
            self.frame_port = self.DeclareVectorInputPort("frame", 2)
            # State (LAYOUT): x̃_TN, ẋ̃_TN, x_des, ẋ_des, fault, whether the deviation is still
            # to be set from a start position, and the patient force's plausibility.
            self._state = StateGroups(self, LAYOUT, np.zeros(_SIZE), OUTPUTS)
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)

        def _discretised(self, parameters: ImpedanceParameters) -> list:
            return [
                _zero_order_hold(m, c, k, self.period)
                for m, c, k in zip(
                    parameters.mass, parameters.damping, parameters.stiffness, strict=True
                )
            ]

        def _construct_copy(self, other, converter=None):
            Impl._construct(
                self,
                other.parameters,
                other.period,
                other.workspace,
                other.force_range,
                other.hold_time,
                other.force_rate,
                converter,
            )

        def set_initial_position(self, context, position) -> None:
            """Start with the desired position at ``position``: the first step sets the
            deviation x̃ = R (position − μ̂) at rest, so a start away from the target is
            approached along the virtual mass–spring–damper instead of snapped to."""
            state = np.zeros(_SIZE)
            state[_POSITION] = position
            state[_START] = 1.0
            self._state.set(context, state)

        def _update(self, context, discrete_state):
            force = self.patient_force_port.Eval(context)
            target = self.target_port.Eval(context)
            cos, sin = self.frame_port.Eval(context)
            state = context.get_discrete_state(self._state.index).CopyToVector()
            new = state.copy()
            finite = is_finite(target) and is_finite([cos, sin])
            held = list(state[_PLAUSIBILITY])
            judged = self._plausibility.judge(list(force), None, held, finite)
            new[_PLAUSIBILITY] = judged.held
            if judged.fault:
                new[_VELOCITY] = 0.0
                new[_FAULT] = 1.0
                self._state.write(discrete_state, new)
                return
            if value(state[_START]) != 0.0:  # start: x̃ = R (x_start − μ̂), at rest
                state[_DEVIATION] = to_tangential_normal(state[_POSITION] - target, cos, sin)
            new[_START] = 0.0  # consumed (a constant: no derivative through the flag)
            force_tn = to_tangential_normal(force, cos, sin)
            deviation, rate = state[_DEVIATION], state[_RATE]
            for i, (a, b) in enumerate(self._tuned.derived(context)):  # axis i: [x̃_i, ẋ̃_i]
                axis = a @ [deviation[i], rate[i]] + b * force_tn[i]
                new[_DEVIATION.start + i], new[_RATE.start + i] = axis
            new[_POSITION] = self.workspace.clamp(target + to_world(new[_DEVIATION], cos, sin))
            new[_VELOCITY] = (new[_POSITION] - state[_POSITION]) / self.period
            new[_FAULT] = 0.0
            self._state.write(discrete_state, new)

    return Impl


ImpedanceLaw = float_system(TangentialNormalImpedance_)


class TangentialNormalImpedance(DesiredStateController):
    """The T–N impedance (3.23–3.29) as a system to wire: :class:`TangentialNormalImpedance_`
    with its inputs ``patient_force``, ``target``, ``frame`` and its outputs
    ``desired_position`` (2), ``desired_state`` [x_des; ẋ_des] (4), ``deviation`` x̃_TN (2)
    and ``fault`` (1), split off its state in C++. A patient-force reading outside
    ±``force_range`` (N per axis), one that changed by more than ``force_rate`` (N/s) since
    the last reading within range (the plausibility guard's rule,
    :func:`~lfd_drake.systems.safety.plausibility.patient_force_plausibility`, judged in the
    law's own update), or a non-finite input holds the last good desired position
    (zero desired velocity, the deviation frozen) and sets ``fault`` until ``hold_time``
    after the last bad reading; the desired position is clamped to ``workspace``."""

    def __init__(
        self,
        parameters: ImpedanceParameters,
        period: float = 1e-3,
        workspace: WorkspaceBox = WorkspaceBox(),
        force_range: float = 200.0,
        hold_time: float = 0.05,
        force_rate: float = FORCE_RATE,
    ) -> None:
        super().__init__(
            ImpedanceLaw(parameters, period, workspace, force_range, hold_time, force_rate)
        )
