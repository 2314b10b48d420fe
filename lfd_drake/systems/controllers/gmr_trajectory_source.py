"""A moving target from GMR: μ̂(t), dμ̂/dt, Σ̂(t) and the T–N frame (thesis 3.16–3.19, 4.4, 4.7–4.8).

Outside the demonstrated time range the target holds its end values (docs §2); where the
mean path is at rest the frame is held (docs §3).
"""

from __future__ import annotations

import sys

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from lfd_drake import scalar
from lfd_drake.learning import Gmr, hold_tangent_angle, tangent_angles
from lfd_drake.learning.gmr import CovarianceMethod
from lfd_drake.systems.context_parameters import ContextParameters
from lfd_drake.systems.ports import StateGroups, StateOutputs
from lfd_drake.systems.templates import float_system

_GRID_POINTS = 2001
_MAX_TABLE_ROWS = 200_000  # the update times tabulated up front (200 s at 1 kHz)


def rest_speed_and_first_angle(
    gmr: Gmr, time_range: tuple[float, float], rest_fraction: float
) -> tuple[float, float]:
    """The speed below which the frame is held (a fraction of the peak speed of μ̂ over
    ``time_range``) and the first well-defined tangent angle."""
    grid_derivative = gmr.mean_derivative(np.linspace(*time_range, _GRID_POINTS))
    rest_speed = rest_fraction * float(np.max(np.linalg.norm(grid_derivative, axis=1)))
    return rest_speed, float(tangent_angles(grid_derivative, rest_speed)[0])


def held_tangent_angles(
    gmr: Gmr, time_range: tuple[float, float], times, rest_fraction: float = 0.05
) -> np.ndarray:
    """The frame angles :class:`GmrTrajectorySource` outputs at increasing ``times (N,)``."""
    rest_speed, first = rest_speed_and_first_angle(gmr, time_range, rest_fraction)
    times = np.asarray(times, dtype=float)
    derivative = gmr.mean_derivative(np.clip(times, *time_range))
    derivative[(times <= time_range[0]) | (times >= time_range[1])] = 0.0
    # A first row that moves along the first frame seeds the hold for leading rest.
    seeded = np.vstack([(1.0 + rest_speed) * np.array([np.cos(first), np.sin(first)]), derivative])
    return tangent_angles(seeded, rest_speed)[1:]


class GmrTarget:
    """What a :class:`GmrTrajectorySource` follows: a 2-D GMR over ``time_range``, and what is
    computed once from it — the rest speed, the first frame angle and μ̂, dμ̂/dt, Σ̂ at every
    update time k·``period`` up to the end of the range (past it they hold). Immutable."""

    def __init__(
        self,
        gmr: Gmr,
        time_range: tuple[float, float],
        period: float = 1e-3,
        covariance_method: CovarianceMethod = "exact",
        rest_fraction: float = 0.05,
    ) -> None:
        if gmr.n_outputs != 2:
            raise ValueError(f"GmrTrajectorySource needs a 2-D GMR, got {gmr.n_outputs} outputs")
        start, end = (float(t) for t in time_range)
        if not (np.isfinite(start) and np.isfinite(end) and start < end):
            raise ValueError(f"time_range must be finite with start < end, got {time_range}")
        if not 0.0 <= rest_fraction < 1.0:
            raise ValueError(f"rest_fraction must be in [0, 1), got {rest_fraction}")
        self.gmr, self.time_range, self.period = gmr, (start, end), period
        self.covariance_method, self.rest_fraction = covariance_method, rest_fraction
        self.rest_speed, self.initial_angle = rest_speed_and_first_angle(
            gmr, self.time_range, rest_fraction
        )
        rows = int(np.ceil(end / period)) + 1 if end > 0.0 else 0
        self._table = None
        if 0 < rows <= _MAX_TABLE_ROWS:
            grid = np.arange(rows) * period
            mean, derivative, covariance = gmr.evaluate(
                np.clip(grid, start, end), covariance_method
            )
            derivative[(grid <= start) | (grid >= end)] = 0.0
            self._table = np.column_stack([mean, derivative, covariance.reshape(rows, 4)])
            self._table.flags.writeable = False

    def __deepcopy__(self, memo):
        return self  # immutable: Contexts that hold it share it

    def target(self, t: float) -> list[float]:
        """[μ̂ (2), dμ̂/dt (2), Σ̂ (4)] at ``t``: from the table at the update times."""
        if self._table is not None and t >= 0.0:
            k = int(round(t / self.period))
            if k >= len(self._table):
                return self._table[-1].tolist()
            if abs(t - k * self.period) <= 1e-9:
                return self._table[k].tolist()
        start, end = self.time_range
        mean, derivative, covariance = self.gmr.evaluate(
            min(max(t, start), end), self.covariance_method
        )
        if not start < t < end:
            derivative = np.zeros(2)
        return [*mean.tolist(), *derivative.tolist(), *covariance.ravel().tolist()]

    def values(self, t: float, previous_angle) -> list:
        """The source's state at ``t``: [μ̂, dμ̂/dt, Σ̂, θ, cos θ, sin θ] (θ held at rest)."""
        target = self.target(t)
        angle = hold_tangent_angle(previous_angle, target[2:4], self.rest_speed)
        return [*target, angle, scalar.cos(angle), scalar.sin(angle)]

    def initial_values(self) -> list:
        return self.values(self.time_range[0], self.initial_angle)


@TemplateSystem.define("GmrTrajectorySource_", T_list=scalar.SCALARS, scope=sys.modules[__name__])
def GmrTrajectorySource_(T):
    class Impl(LeafSystem_[T]):
        """The GMR target's LeafSystem (:class:`GmrTrajectorySource` is the system to use:
        this with its named outputs). Output ``state`` (11, in C++): μ̂ (2), dμ̂/dt (2), Σ̂ (4,
        row-major), θ and [cos θ, sin θ], refreshed by a periodic update (1 kHz by default).

        ``rest_fraction`` sets the rest speed below which the frame is held, as a fraction
        of the mean path's peak speed over ``time_range``. The :class:`GmrTarget` is a
        parameter in the Context (:meth:`set_target`). Scalar-convertible: μ̂, dμ̂/dt and Σ̂
        depend on time alone (constants to a state derivative); a held frame carries its
        derivative on.
        """

        def _construct(self, *target, converter=None, _target: GmrTarget | None = None, **named):
            """``target``, ``named``: :class:`GmrTarget`'s arguments (gmr, time_range, period,
            covariance_method, rest_fraction)."""
            LeafSystem_[T].__init__(self, converter)
            target = _target or GmrTarget(*target, **named)
            period = target.period
            self._tuned = ContextParameters(self, target)
            # State [μ̂ (2), dμ̂/dt (2), Σ̂ (4), θ, cos θ, sin θ].
            self._state = StateGroups(
                self,
                (
                    ("target", 2),
                    ("target_derivative", 2),
                    ("covariance", 4),
                    ("angle", 1),
                    ("frame", 2),
                ),
                target.initial_values(),
                ("target", "target_derivative", "covariance", "frame"),
            )
            self._angle = self._state.slices["angle"].start  # θ's place in the state
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, converter=converter, _target=other._tuned.default)

        @property
        def time_range(self) -> tuple[float, float]:
            return self._tuned.default.time_range

        def get_target(self, context) -> GmrTarget:
            return self._tuned.get(context)

        def set_target(self, context, gmr: Gmr, time_range: tuple[float, float]) -> None:
            """Follow ``gmr`` over ``time_range`` in ``context`` (the period, covariance method
            and rest fraction kept), from its start: for a Context at the trial's start."""
            d = self._tuned.default
            target = GmrTarget(gmr, time_range, d.period, d.covariance_method, d.rest_fraction)
            self._tuned.set(context, target)
            self._state.set(context, scalar.as_vector(T, target.initial_values()))

        def _update(self, context, discrete_state) -> None:
            previous_angle = context.get_discrete_state(self._state.index).GetAtIndex(self._angle)
            values = self._tuned.get(context).values(
                scalar.value(context.get_time()), previous_angle
            )
            self._state.write(discrete_state, scalar.as_vector(T, values))

    return Impl


GmrTargetLaw = float_system(GmrTrajectorySource_)


class GmrTrajectorySource(StateOutputs):
    """The GMR target as a system to wire: :class:`GmrTrajectorySource_` with its outputs
    ``target`` (2), ``target_derivative`` (2), ``covariance`` (4, row-major) and ``frame`` =
    [cos θ, sin θ], split off its state in C++. Arguments: :class:`GmrTarget`'s (gmr,
    time_range, period, covariance_method, rest_fraction). Scalar-convertible."""

    def __init__(self, *target, **named) -> None:
        super().__init__(GmrTargetLaw(*target, **named))

    @property
    def time_range(self) -> tuple[float, float]:
        return self.law.time_range

    def get_target(self, context) -> GmrTarget:
        """The target in ``context`` (this system's)."""
        return self.law.get_target(self.GetSubsystemContext(self.law, context))

    def set_target(self, context, gmr: Gmr, time_range: tuple[float, float]) -> None:
        """See :meth:`GmrTrajectorySource_.set_target`."""
        self.law.set_target(self.law_context(context), gmr, time_range)
