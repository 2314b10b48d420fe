"""The learned potential reshaped so that its force is bounded over a workspace
(docs/passivity_and_safety.md, "Force limits and storage").

Far from the path the bowls of (5.8) and the kernel blending of (5.9) make |∇U| grow to many
times any force limit, and a clipped conservative force makes U a wrong storage: pushing up
the potential against a clipped force stores more in U than the human put in. Instead of
clipping the force, the potential itself is reshaped, ``U_b = ψ(U)`` with ψ increasing and
concave, so ``F_b = −∇U_b = ψ'(U) F_pot`` stays conservative and U_b is its exact storage.

ψ' comes from the field's own gradient over a grid on the workspace box: with
``G(u) = max {|∇U(x)| : x on the grid, U(x) ≤ u}`` (non-decreasing), ``ψ'(u) = min(1, F_b / G)``
on a table of levels (using G at each interval's upper end, so that ψ'(U(x)) |∇U(x)| ≤ F_b at
every grid point). Where the field is gentle, in particular on and near the demonstrated
path, ψ' = 1 and the learned assistance is unchanged.
"""

from __future__ import annotations

import bisect

import numpy as np
from numpy.typing import NDArray


def _grid(lower, upper, spacing: float, most: int) -> NDArray[np.float64]:
    """A grid of ``spacing`` (m) on the box, made coarser if it would exceed ``most`` points."""
    spacing = max(spacing, float(np.prod(upper - lower) / most) ** (1.0 / len(lower)))
    axes = [
        np.linspace(lo, hi, max(2, int(np.ceil((hi - lo) / spacing)) + 1))
        for lo, hi in zip(lower, upper, strict=True)
    ]
    return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(axes))


class ReshapedPotential:
    """``U_r = ψ(U)`` and ``F_r = −∇U_r = ψ'(U) F_pot`` of a ``field`` (anything with
    ``potential_and_force``, ``dimension``, ``target`` and ``samples``), with ψ' piecewise
    linear in the level: ``slopes`` (≥ 0) at increasing ``levels``, ``below`` under the first
    level and the last slope above the last; ψ(u) = u at the first level. ψ is the exact
    integral of ψ', so U_r is the exact storage of F_r. The interface of
    :class:`PotentialField` (``potential_and_force``, ``potential``, ``force``)."""

    def __deepcopy__(self, memo):
        # Immutable once built: the Contexts that hold it as a parameter share it (a new
        # field is set by replacing it, never by changing this one).
        return self

    def __init__(self, field, levels, slopes, below: float = 1.0) -> None:
        levels, slopes = np.asarray(levels, dtype=float), np.asarray(slopes, dtype=float)
        if levels.ndim != 1 or len(levels) < 2 or levels.shape != slopes.shape:
            raise ValueError("give at least two levels and one slope per level")
        if not (np.all(np.diff(levels) > 0.0) and np.all(slopes >= 0.0) and below >= 0.0):
            raise ValueError("levels must increase and slopes be ≥ 0")
        self.field = field
        self.dimension, self.target, self.samples = field.dimension, field.target, field.samples
        self.residual_force = field.residual_force
        self.equilibrium_shift = field.equilibrium_shift
        # ψ is the integral of the piecewise-linear ψ', with ψ(u) = u at the first level.
        widths = np.diff(levels)
        values = levels[0] + np.concatenate(
            [[0.0], np.cumsum(0.5 * (slopes[:-1] + slopes[1:]) * widths)]
        )
        self._below = float(below)
        self._levels, self._slopes, self._values = levels, slopes, values
        self._levels_list, self._slopes_list = levels.tolist(), slopes.tolist()
        self._values_list = values.tolist()

    def slope(self, u):
        """ψ'(u) for a level or an array of levels."""
        return np.interp(u, self._levels, self._slopes, left=self._below, right=self._slopes[-1])

    def _shaped(self, u: float) -> tuple[float, float]:
        """(ψ(u), ψ'(u)) at one level, in scalar arithmetic (a controller's query; u may be
        an AutoDiffXd)."""
        levels = self._levels_list
        if u <= levels[0]:
            below = self._below
            if below == 1.0:
                return u, 1.0  # ψ(u) = u exactly
            return levels[0] + below * (u - levels[0]), below
        j = min(bisect.bisect_right(levels, u) - 1, len(levels) - 2)
        if u >= levels[-1]:
            last = self._slopes_list[-1]
            return self._values_list[-1] + last * (u - levels[-1]), last
        width = levels[j + 1] - levels[j]
        s0, s1, offset = self._slopes_list[j], self._slopes_list[j + 1], u - levels[j]
        slope = s0 + (s1 - s0) * offset / width
        return self._values_list[j] + 0.5 * (s0 + slope) * offset, slope

    def potential_and_force(self, x):
        """U_r(x) and F_r(x) for ``x (n,)`` or ``(N, n)``."""
        potential, force = self.field.potential_and_force(x)
        if hasattr(potential, "value"):  # AutoDiffXd: ψ and ψ' are piecewise smooth in u
            shaped, slope = self._shaped(potential)
            return shaped, force * slope
        if np.ndim(potential) == 0:
            shaped, slope = self._shaped(float(potential))
            return shaped, force * slope
        shaped = np.array([self._shaped(u)[0] for u in potential])
        return shaped, force * self.slope(potential)[:, None]

    def potential(self, x):
        return self.potential_and_force(x)[0]

    def force(self, x):
        return self.potential_and_force(x)[1]


class BoundedPotential(ReshapedPotential):
    """``U_b = ψ(U)`` and ``F_b = ψ'(U) F_pot`` of a learned ``field``, with |F_b| ≤
    ``force_bound`` (N) over the box [``lower``, ``upper``] (ψ' from the module's envelope;
    1 below the field's lowest level on the box)."""

    def __init__(
        self,
        field,
        force_bound: float,
        lower,
        upper,
        spacing: float = 0.005,
        levels: int = 256,
    ) -> None:
        if not (np.isfinite(force_bound) and force_bound > 0.0):
            raise ValueError(f"force_bound must be a finite number > 0 N, got {force_bound}")
        lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
        if lower.shape != (field.dimension,) or not np.all(lower < upper):
            raise ValueError(f"lower < upper must be {field.dimension} numbers each")
        self.force_bound = float(force_bound)
        self.lower, self.upper = lower, upper
        potential, force = field.potential_and_force(_grid(lower, upper, spacing, 100_000))
        order = np.argsort(potential)
        envelope = np.maximum.accumulate(np.linalg.norm(force, axis=1)[order])  # G(u)
        levels_u = np.linspace(potential[order[0]], potential[order[-1]], levels)
        upper_g = np.interp(levels_u[1:], potential[order], envelope)
        slopes = np.minimum(1.0, self.force_bound / np.maximum(upper_g, 1e-300))
        slopes = np.concatenate([slopes, slopes[-1:]])  # ψ' at each level, non-increasing
        super().__init__(field, levels_u, slopes)
        self.path_scaling = float(min(self.slope(field.potential(field.samples))))

    def reshaped(self, field) -> BoundedPotential:
        """Another learned ``field`` bounded as this one is (same bound and box)."""
        return BoundedPotential(field, self.force_bound, self.lower, self.upper)

    def largest_force(self, spacing: float = 0.002) -> tuple[float, NDArray[np.float64]]:
        """max |F_b| over a grid of ``spacing`` (m) on the box, and where: the check after
        learning that the bound holds between the construction grid's points too."""
        grid = _grid(self.lower, self.upper, spacing, 400_000)
        norms = np.linalg.norm(self.force(grid), axis=1)
        i = int(np.argmax(norms))
        return float(norms[i]), grid[i]
