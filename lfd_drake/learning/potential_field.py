"""A potential field learned from demonstration by convex optimisation (thesis 5.7–5.17;
docs §6.1).

``U(x) = Σ w̃_i(x) u^i(x)``, ``u^i(x) = u0^i + ½ (x − x^i)ᵀ K^i (x − x^i)``; ``F_pot = −∇U``.
K^i is diagonal in sample i's T–N frame, its normal entries mapped from the demonstrated
normal force (5.13). u0 is chosen so that −∇U reproduces the assistive tangential force
(5.14–5.17). ∇U is affine in u0, which makes the problem convex.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sparse
from numpy.typing import ArrayLike, NDArray

from lfd_drake.learning import field_kernels
from lfd_drake.learning.arc_length import Demonstration, resample_by_arc_length
from lfd_drake.learning.frames import tangent_normal_bases
from lfd_drake.learning.kernel import normalised_weights, weights_any_scalar

if TYPE_CHECKING:
    import cvxpy


@dataclass(frozen=True)
class PotentialFieldParameters:
    """Table 5.1 defaults: K_min, K_max (N/m), σ (m); samples per demonstration (M).

    ``tangential_stiffness`` (K_T) is not given in the thesis: K_min unless set (docs §6.1).
    Kernel weights below ``exp(−cutoff_sigmas²/2)`` of the largest are dropped while
    learning (sparse formulation). ``target_slack`` relaxes the stage-2 bound on the
    residual force at the target; ``shift_tolerance`` (m) is when to warn about the
    equilibrium shift that residual implies. ``max_knots``: past this many samples per
    demonstration, u0 is solved for at ``max_knots`` knots evenly spaced in arc length and
    interpolated linearly between them (monotone knots give a monotone u0), which keeps the
    optimisation's size fixed as M grows; up to it, u0 has one value per sample.
    """

    min_stiffness: float = 200.0
    max_stiffness: float = 600.0
    sigma: float = 0.02
    samples: int = 100
    tangential_stiffness: float | None = None
    cutoff_sigmas: float = 6.0
    target_slack: float = 0.01
    shift_tolerance: float = 1e-3
    max_knots: int = 100

    def __post_init__(self) -> None:
        if not self.sigma > 0.0:
            raise ValueError(f"sigma must be > 0, got {self.sigma}")
        if not self.min_stiffness > 0.0:
            raise ValueError(f"K_min must be > 0, got {self.min_stiffness}")
        if self.min_stiffness > self.max_stiffness:
            raise ValueError(f"K_min ({self.min_stiffness}) > K_max ({self.max_stiffness})")
        if self.samples < 2:
            raise ValueError(f"samples must be ≥ 2, got {self.samples}")
        if self.max_knots < 2:
            raise ValueError(f"max_knots must be ≥ 2, got {self.max_knots}")
        if self.tangential_stiffness is not None and not self.tangential_stiffness > 0.0:
            raise ValueError(f"tangential_stiffness must be > 0, got {self.tangential_stiffness}")

    @property
    def k_tangential(self) -> float:
        return (
            self.min_stiffness if self.tangential_stiffness is None else self.tangential_stiffness
        )


def normal_stiffness(normal_force: ArrayLike, k_min: float, k_max: float) -> NDArray[np.float64]:
    """(5.13): |F_in,N_j| mapped linearly from [F_min, F_max] (per normal direction j, over
    the samples) onto [K_min, K_max]; a direction whose force never changes gets K_min."""
    magnitude = np.abs(np.asarray(normal_force, dtype=float))
    low, high = magnitude.min(axis=0), magnitude.max(axis=0)
    span = np.where(high > low, high - low, 1.0)
    return k_min + (k_max - k_min) * np.where(high > low, (magnitude - low) / span, 0.0)


class PotentialField:
    """A learned field: ``samples (M, n)``, ``stiffness (M, n, n)``, ``u0 (M,)``, σ."""

    def __deepcopy__(self, memo):
        # Immutable once built: the Contexts that hold it as a parameter share it (a new
        # field is set by replacing it, never by changing this one).
        return self

    def __init__(self, samples, stiffness, u0, sigma: float, target) -> None:
        self.samples = np.ascontiguousarray(samples, dtype=float)
        self.stiffness = np.ascontiguousarray(stiffness, dtype=float)
        self.u0 = np.ascontiguousarray(u0, dtype=float)
        self.sigma = float(sigma)
        self.target = np.asarray(target, dtype=float)
        self.dimension = self.samples.shape[1]
        self._one_point_shape = (self.dimension,)
        nearest = int(np.argmin(np.linalg.norm(self.samples - self.target, axis=1)))
        self.residual_force = float(np.linalg.norm(self.force(self.target)))
        # Near x*, F ≈ F(x*) − K*(x − x*): the equilibrium moves by K*⁻¹ F(x*).
        self.equilibrium_shift = float(
            np.linalg.norm(np.linalg.solve(self.stiffness[nearest], self.force(self.target)))
        )

    def _points(self, x) -> tuple[NDArray[np.float64], bool]:
        points = np.asarray(x, dtype=float)
        single = points.ndim == 1
        points = np.ascontiguousarray(np.atleast_2d(points))
        if points.shape[1] != self.dimension:
            raise ValueError(f"x must have {self.dimension} columns, got shape {points.shape}")
        return points, single

    def potential_and_force(self, x) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """U(x) (5.9) and F_pot(x) = −∇U(x) (5.16) for ``x (n,)`` or ``(N, n)``."""
        if type(x) is np.ndarray and x.shape == self._one_point_shape and x.dtype == float:
            return self._at_one_point(x)  # a controller's query, as fast as it goes
        if type(x) is np.ndarray and x.shape == self._one_point_shape and x.dtype == object:
            return self._at_one_point_any_scalar(x)
        points, single = self._points(x)
        if single:
            return self._at_one_point(points[0])
        rows = field_kernels.kernels().potential_and_force_rows(
            points, self.samples, self.stiffness, self.u0, self.sigma
        )
        return rows[:, 0], rows[:, 1:]

    def _at_one_point(self, x: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
        """The same at one float ``x``, compiled (:mod:`~lfd_drake.learning.field_kernels`)."""
        result = field_kernels.kernels().potential_and_force(
            x, self.samples, self.stiffness, self.u0, self.sigma
        )
        return float(result[0]), result[1:]

    def _at_one_point_any_scalar(self, x):
        """U and F_pot at one ``x`` of AutoDiffXd entries (a scalar-converted controller)."""
        weights, total, _ = weights_any_scalar(x, self.samples, self.sigma)
        weights = weights / total
        offsets = x[None, :] - self.samples  # (M, n)
        spring = np.array([k @ d for k, d in zip(self.stiffness, offsets, strict=True)])
        u = self.u0 + 0.5 * (offsets * spring).sum(axis=1)
        potential = weights @ u
        gradient = weights @ spring - ((weights * (u - potential)) @ offsets) / self.sigma**2
        return potential, -gradient

    def potential(self, x):
        return self.potential_and_force(x)[0]

    def force(self, x):
        return self.potential_and_force(x)[1]


def _affine_gradient(points, samples, stiffness, sigma, cutoff_sigmas):
    """∇U(x_j) = a_j + B_j u0 at ``points (P, n)``: a ``(P·n,)``, sparse B ``(P·n, M)``.

    With x̄ = Σ w̃_i x^i: ∂∇U/∂u0^i = (w̃_i/σ²)(x^i − x̄). Weights below the cutoff are dropped.
    """
    weights, squared = normalised_weights(points, samples, sigma)
    weights = np.where(
        squared - squared.min(axis=1, keepdims=True) <= (cutoff_sigmas * sigma) ** 2, weights, 0.0
    )
    weights /= weights.sum(axis=1, keepdims=True)
    offsets = points[:, None, :] - samples[None]
    spring = np.einsum("mij,nmj->nmi", stiffness, offsets)
    q = 0.5 * np.einsum("nmi,nmi->nm", offsets, spring)
    q_mean = np.sum(weights * q, axis=1, keepdims=True)
    a = (
        np.einsum("nm,nmi->ni", weights, spring)
        - np.einsum("nm,nmi->ni", weights * (q - q_mean), offsets) / sigma**2
    )
    centroid = weights @ samples  # (P, n)
    rows, cols = np.nonzero(weights)
    n = samples.shape[1]
    values = (weights[rows, cols, None] / sigma**2) * (samples[cols] - centroid[rows])  # (nnz, n)
    matrix = sparse.csr_matrix(
        (values.ravel(), ((rows[:, None] * n + np.arange(n)).ravel(), np.repeat(cols, n))),
        shape=(len(points) * n, len(samples)),
    )
    return a.ravel(), matrix


def learn_potential_field(
    demonstrations: list[Demonstration], parameters: PotentialFieldParameters
) -> PotentialField:
    """Solve (5.14–5.17) for u0 with an open-source conic solver (Clarabel), two-stage:
    first the smallest residual force at the target r* under the monotone-u0 constraints,
    then the tangential-force error with the residual held at r* (1 + slack) (docs §6.1).

    Raises ValueError for bad demonstrations and when the solver finds no solution.
    """
    import cvxpy as cp  # here, not at import: cvxpy takes 0.6 s to import

    if not demonstrations:
        raise ValueError("give at least one demonstration")
    dimension = demonstrations[0].positions.shape[1]
    resampled, last = [], []
    for k, demonstration in enumerate(demonstrations):
        if demonstration.positions.shape[1] != dimension:
            raise ValueError(
                f"demonstration {k} has dimension "
                f"{demonstration.positions.shape[1]}, not {dimension}"
            )
        try:
            resampled.append(resample_by_arc_length(demonstration, parameters.samples))
        except ValueError as error:
            raise ValueError(f"demonstration {k}: {error}") from None
        last.append(resampled[-1].positions[-1])
    target = np.mean(last, axis=0)
    if np.max(np.linalg.norm(np.asarray(last) - target, axis=1)) > parameters.sigma:
        raise ValueError("the demonstrations must end at the same target (within σ)")

    samples = np.vstack([d.positions for d in resampled])
    tangents = np.vstack([np.gradient(d.positions, axis=0) for d in resampled])
    bases = tangent_normal_bases(tangents)  # (M, n, n), columns [t̂, n̂_1 …]
    forces = np.vstack([d.forces for d in resampled])
    force_tn = np.einsum("mji,mj->mi", bases, forces)  # [F_T, F_N1 …] per sample
    stiffness_tn = np.column_stack(
        [
            np.full(len(samples), parameters.k_tangential),
            normal_stiffness(force_tn[:, 1:], parameters.min_stiffness, parameters.max_stiffness),
        ]
    )
    stiffness = np.einsum("mij,mj,mkj->mik", bases, stiffness_tn, bases)  # Q diag Qᵀ (5.12)
    assistive = np.maximum(force_tn[:, 0], 0.0)[:, None] * bases[:, :, 0]  # F⁺_T t̂ (5.17)

    a, b = _affine_gradient(samples, samples, stiffness, parameters.sigma, parameters.cutoff_sigmas)
    a_target, b_target = _affine_gradient(
        target[None], samples, stiffness, parameters.sigma, parameters.cutoff_sigmas
    )
    knots = min(parameters.samples, parameters.max_knots)
    interpolation = sparse.block_diag(
        [_knot_interpolation(len(d.positions), knots) for d in resampled]
    )
    knot_values = cp.Variable(interpolation.shape[1])
    ends = np.cumsum([knots] * len(resampled)) - 1
    starts = np.concatenate([[0], ends[:-1] + 1])
    steps = np.concatenate([np.arange(s, e) for s, e in zip(starts, ends, strict=True)])
    constraints = [knot_values[steps + 1] <= knot_values[steps], knot_values[ends] >= 0.0]
    b, b_target = b @ interpolation, b_target @ interpolation
    target_residual = cp.norm(a_target + b_target @ knot_values, 2)
    error = cp.sum(
        cp.norm(
            cp.reshape(
                a + b @ knot_values + assistive.ravel(), (len(samples), dimension), order="C"
            ),
            2,
            axis=1,
        )
    )

    stage_one = cp.Problem(cp.Minimize(target_residual), constraints)
    _solve(stage_one, "stage 1 (residual force at the target)")
    bound = float(target_residual.value) * (1.0 + parameters.target_slack) + 1e-9
    stage_two = cp.Problem(cp.Minimize(error), [*constraints, target_residual <= bound])
    _solve(stage_two, "stage 2 (tangential force)")

    # ∇U does not change when u0 shifts by a constant (Σ_i ∂∇U/∂u0^i = 0): put U(x*) near 0.
    u0 = interpolation @ knot_values.value
    field = PotentialField(
        samples, stiffness, u0 - knot_values.value[ends].min(), parameters.sigma, target
    )
    if field.equilibrium_shift > parameters.shift_tolerance:
        warnings.warn(
            f"the learned field's residual force at the target ({field.residual_force:.3g} N) "
            f"shifts its equilibrium by {1000 * field.equilibrium_shift:.2f} mm",
            stacklevel=2,
        )
    return field


def _knot_interpolation(samples: int, knots: int) -> sparse.csr_matrix:
    """``(samples, knots)``: linear interpolation from knots evenly spaced over the samples
    (the identity when they are as many)."""
    if knots >= samples:
        return sparse.identity(samples, format="csr")
    position = np.linspace(0.0, knots - 1.0, samples)
    left = np.minimum(np.floor(position).astype(int), knots - 2)
    fraction = position - left
    rows = np.repeat(np.arange(samples), 2)
    cols = np.column_stack([left, left + 1]).ravel()
    values = np.column_stack([1.0 - fraction, fraction]).ravel()
    return sparse.csr_matrix((values, (rows, cols)), shape=(samples, knots))


def _solve(problem: cvxpy.Problem, stage: str) -> None:
    import cvxpy as cp

    try:
        problem.solve(solver=cp.CLARABEL)
    except cp.error.SolverError as error:
        raise ValueError(
            f"potential-field optimisation {stage}: the solver failed: {error}"
        ) from None
    if problem.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
        raise ValueError(
            f"potential-field optimisation {stage} is {problem.status}; no field learned"
        )
