"""Tangential–normal varying impedance controller, TNVIC (thesis 4.5–4.13; docs §5).

Per T–N axis a spring–damper ``c_ς(t) ẋ̃_ς + k_ς(t) x̃_ς = F_pa,ς`` (first order: docs §5 fixes
the ``c ẍ̃`` typo of 4.5–4.6), with k_ς(t), c_ς(t) from the GMR covariance by
:func:`~lfd_drake.learning.tnvic_schedule`; ``x_des = μ̂ + Rᵀ x̃`` (4.13). Each step is the exact
zero-order-hold solution, x̃⁺ = a x̃ + (1 − a) F/k with a = exp(−Δt k/c).
"""

from __future__ import annotations

import math
import sys

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake.learning import TnvicParameters
from lfd_drake.learning.adaptation import ScaleSchedule
from lfd_drake.learning.tnvic_schedule import one_schedule_values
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

# The law's state, in order, and the parts that are outputs.
OUTPUTS = ("deviation", "desired_state", "standard_deviation", "stiffness", "fault")
LAYOUT = (
    ("deviation", 2),  # x̃_TN
    ("desired_state", 4),  # [x_des; ẋ_des]
    ("standard_deviation", 2),  # σ_TN
    ("stiffness", 2),  # k_TN
    ("fault", 1),
    ("start", 1),  # whether the deviation is still to be set from a start position
    ("plausibility", PATIENT_FORCE_HELD),  # the patient force's rule's state
)
_PART = layout_slices(LAYOUT)
_DEVIATION, _SIGMA, _STIFFNESS = _PART["deviation"], _PART["standard_deviation"], _PART["stiffness"]
_POSITION, _VELOCITY = halves(_PART["desired_state"])
_FAULT, _START, _PLAUSIBILITY = _PART["fault"].start, _PART["start"].start, _PART["plausibility"]
_SIZE = _PLAUSIBILITY.stop


@TemplateSystem.define("Tnvic_", T_list=SCALARS, scope=sys.modules[__name__])
def Tnvic_(T):
    class Impl(TunedSystem, LeafSystem_[T]):
        """The TNVIC's LeafSystem (:class:`Tnvic` is the system to use: this with its named
        outputs). Inputs ``patient_force`` (2, world), ``target`` (2), ``frame``
        [cos θ, sin θ], ``covariance`` (4, row-major Σ̂); output ``state`` (19, in C++):
        x̃_TN (2), [x_des; ẋ_des] (4), σ_TN (2), k_TN (2), fault (1), whether the deviation
        is still to be set from a start position (1) and the patient force's plausibility
        state (7, :func:`~lfd_drake.systems.safety.plausibility.patient_force_plausibility`).
        Scalar-convertible (float, AutoDiffXd).

        Faults and the workspace clamp: see :class:`Tnvic`.
        """

        def _construct(
            self,
            parameters: TnvicParameters = TnvicParameters(),
            period: float = 1e-3,
            workspace: WorkspaceBox = WorkspaceBox(),
            force_range: float = 200.0,
            hold_time: float = 0.05,
            force_rate: float = FORCE_RATE,
            converter=None,
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            if not period > 0.0:
                raise ValueError(f"period must be > 0, got {period}")
            self.period, self.force_range, self.hold_time = period, force_range, hold_time
            self.force_rate = force_rate
            self._plausibility = patient_force_plausibility(
                force_range, hold_time, period, force_rate
            )
            self._tuned = ContextParameters(self, parameters)  # k_max, F_P,max, τ
            # Each segment's scale of k_T, k_N (adaptation across repetitions), fixed in a trial.
            self._scale = ContextParameters(self, ScaleSchedule())
            self.workspace = workspace
            self.patient_force_port = self.DeclareVectorInputPort("patient_force", 2)
            self.target_port = self.DeclareVectorInputPort("target", 2)
            self.frame_port = self.DeclareVectorInputPort("frame", 2)
            self.covariance_port = self.DeclareVectorInputPort("covariance", 4)
            self._state = StateGroups(self, LAYOUT, np.zeros(_SIZE), OUTPUTS)
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)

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

        def set_stiffness_scale(self, context, schedule: ScaleSchedule) -> None:
            """Scale k_T, k_N by ``schedule`` at each time, in ``context``, keeping the learned
            damping c = τ k (4.12): a repetition's adapted assistance
            (:mod:`lfd_drake.learning.adaptation`; docs/adaptation.md)."""
            self._scale.set(context, schedule)

        def set_initial_position(self, context, position) -> None:
            """Start with the desired position at ``position``: the first step sets the
            deviation x̃ = R (position − μ̂), which then decays with τ, so a start away from
            the target is approached gently instead of snapped to."""
            state = np.zeros(_SIZE)
            state[_POSITION] = position
            state[_START] = 1.0
            self._state.set(context, state)

        def _update(self, context, discrete_state) -> None:
            # Scalar arithmetic throughout: at 1 kHz, numpy's per-call cost on 2-vectors
            # dominates.
            f0, f1 = self.patient_force_port.Eval(context).tolist()
            target = self.target_port.Eval(context).tolist()
            cos, sin = self.frame_port.Eval(context).tolist()
            covariance = self.covariance_port.Eval(context).tolist()
            state = self._state.read(context)
            finite = (
                all(map(math.isfinite, [cos, sin, *target, *covariance]))
                if T is float
                else is_finite([cos, sin, *target, *covariance])
            )
            judged = self._plausibility.judge((f0, f1), None, state[_PLAUSIBILITY], finite)
            state[_PLAUSIBILITY] = judged.held
            if judged.fault:
                state[_VELOCITY] = [0.0, 0.0]  # hold x_des, zero ẋ_des
                state[_FAULT] = 1.0
                self._state.write(discrete_state, state)
                return
            parameters = self._tuned.get(context)
            sigma, stiffness, _ = one_schedule_values(covariance, [cos, sin, -sin, cos], parameters)
            force_tn = to_tangential_normal((f0, f1), cos, sin)  # (3.21)
            if state[_START] != 0.0:
                x0, x1 = state[_POSITION]
                state[_DEVIATION] = to_tangential_normal((x0 - target[0], x1 - target[1]), cos, sin)
            # a = exp(−Δt k/c) of each step's exact solution; k/c = 1/τ (4.12) on both axes.
            decay = math.exp(-self.period / parameters.time_constant)
            decays = (decay, decay)
            schedule = self._scale.get(context)
            if schedule.times:  # k scaled by s, c = τ k as learned: k/c = s/τ
                scales = schedule.at(value(context.get_time()))
                stiffness = [k * s for k, s in zip(stiffness, scales, strict=True)]
                decays = [math.exp(-self.period * s / parameters.time_constant) for s in scales]
            deviation = [
                a * previous + (1.0 - a) * force / k
                for previous, force, k, a in zip(
                    state[_DEVIATION], force_tn, stiffness, decays, strict=True
                )
            ]
            desired = [  # x_des = μ̂ + Rᵀ x̃ (4.13), clamped to the workspace
                min(max(mean + offset, low), high)
                for mean, offset, low, high in zip(
                    target,
                    to_world(deviation, cos, sin),
                    self.workspace.lower,
                    self.workspace.upper,
                    strict=True,
                )
            ]
            velocity = [
                (new - old) / self.period
                for new, old in zip(desired, state[_POSITION], strict=True)
            ]
            state[_DEVIATION], state[_POSITION], state[_VELOCITY] = deviation, desired, velocity
            state[_SIGMA], state[_STIFFNESS] = sigma, stiffness
            state[_FAULT] = state[_START] = 0.0
            self._state.write(discrete_state, state)

    return Impl


TnvicLaw = float_system(Tnvic_)


class Tnvic(DesiredStateController):
    """The TNVIC as a system to wire: :class:`Tnvic_`'s law with its inputs
    ``patient_force``, ``target``, ``frame``, ``covariance`` and its outputs
    ``desired_position`` (2), ``desired_state`` [x_des; ẋ_des] (4), ``deviation`` x̃_TN (2),
    ``standard_deviation`` σ_TN (2), ``stiffness`` k_TN (2) and ``fault`` (1), each split off
    the law's state in C++. A patient-force reading outside ±``force_range`` (N per axis),
    one that changed by more than ``force_rate`` (N/s) since the last reading within range
    (:func:`~lfd_drake.systems.safety.plausibility.patient_force_plausibility`, the rule of the
    plausibility guard, judged in the law's own update), or any non-finite input
    holds the last good desired position (zero desired velocity, the deviation frozen) and
    sets ``fault``, until ``hold_time`` after the last bad reading; the desired position is
    clamped to ``workspace``. Scalar-convertible (``ToAutoDiffXd``)."""

    def __init__(
        self,
        parameters: TnvicParameters = TnvicParameters(),
        period: float = 1e-3,
        workspace: WorkspaceBox = WorkspaceBox(),
        force_range: float = 200.0,
        hold_time: float = 0.05,
        force_rate: float = FORCE_RATE,
    ) -> None:
        super().__init__(
            TnvicLaw(parameters, period, workspace, force_range, hold_time, force_rate)
        )

    def set_stiffness_scale(self, context, schedule: ScaleSchedule) -> None:
        """The law's ``set_stiffness_scale``, in this system's ``context``."""
        self.law.set_stiffness_scale(self.law_context(context), schedule)
