"""Per-segment scales of chapter 5's learned assistance: of the potential field's force and of
c_T (docs/adaptation.md, "The chapter 5 fields").

Each demonstration's arc-length samples (M each, in path order) are cut into S equal
segments. The potential falls along the path (u0 is non-increasing, 5.14–5.17), so its level
says how far along the path a point is. Segment j's scale s_j of the force is applied as a
function of that level:

    U_s = φ(U),  F_s = −∇U_s = φ'(U) F_pot,  φ'(ℓ_j) = s_j

with ℓ_j the potential at segment j's middle sample (averaged over the demonstrations), φ'
linear in the level between the middles and held beyond them, and φ its exact integral
(:class:`~lfd_drake.learning.bounded_potential.ReshapedPotential`, as the force bound is).
So F_s is exactly the gradient of a potential (the loop's energy booking stays exact), it is
never larger than the learned force (|F_s| = φ' |F_pot| ≤ |F_pot|), and it vanishes where the
learned force does: the target stays the field's equilibrium at any scale. Off the path the
level still decides: a point in a bowl near the end of the path, as high as an earlier
segment's middle, gets that segment's scale.

The scale of c_T is the velocity field's ``damping_scale``: each sample gets its segment's
scale, geometric between the segments' middle samples (:func:`sample_scales`), and the
controller uses c_T Σ w̃_i(x) s_i (:class:`~lfd_drake.learning.velocity_field.VelocityField`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from lfd_drake.learning.bounded_potential import ReshapedPotential
from lfd_drake.learning.velocity_field import VelocityField

POTENTIAL, DAMPING = 0, 1  # the columns of a (S, 2) scale: F_pot's and c_T's


def sample_segments(chain_length: int, chains: int, segments: int) -> NDArray[np.int64]:
    """The segment (0 … ``segments`` − 1) of every sample of ``chains`` demonstrations of
    ``chain_length`` arc-length samples each, stacked in order (where a law measures the
    error that sets that segment's scale)."""
    if chain_length < 1 or chains < 1 or segments < 1:
        raise ValueError("chain_length, chains and segments must be ≥ 1")
    own = np.minimum(np.arange(chain_length) * segments // chain_length, segments - 1)
    return np.tile(own, chains)


def sample_scales(scales: ArrayLike, chain_length: int, chains: int) -> NDArray[np.float64]:
    """Every sample's scale from ``scales (S,)``, one per segment, for ``chains``
    demonstrations of ``chain_length`` arc-length samples each, stacked in order: segment j's
    scale at its middle sample, geometric in between (ln s linear in the sample index, as the
    TNVIC's :class:`~lfd_drake.learning.adaptation.ScaleSchedule` is in time), held before
    the first middle and after the last."""
    scales = _checked(scales)
    if chain_length < 1 or chains < 1:
        raise ValueError("chain_length and chains must be ≥ 1")
    middles = _middles(len(scales), chain_length)
    own = np.exp(np.interp(np.arange(chain_length), middles, np.log(scales)))
    return np.tile(own, chains)


def _checked(scales: ArrayLike) -> NDArray[np.float64]:
    """``scales`` as one scale in (0, 1] per segment."""
    scales = np.asarray(scales, dtype=float)
    if scales.ndim != 1 or not len(scales):
        raise ValueError(f"give one scale per segment, got shape {scales.shape}")
    if not np.all((scales > 0.0) & (scales <= 1.0)):
        raise ValueError(f"every scale must be in (0, 1], got {scales.tolist()}")
    return scales


def _middles(count: int, chain_length: int) -> NDArray[np.float64]:
    """The (fractional) sample index of each of ``count`` equal segments' middles."""
    return (np.arange(count) + 0.5) * chain_length / count - 0.5


def _chains(field, chain_length: int) -> int:
    chains, rest = divmod(len(field.samples), chain_length)
    if rest or not chains:
        raise ValueError(
            f"the field's {len(field.samples)} samples are not demonstrations of {chain_length}"
        )
    return chains


def scaled_potential(field, scales: ArrayLike, chain_length: int):
    """``field`` with segment j's force scaled by ``scales[j]`` (see the module); its samples
    are demonstrations of ``chain_length`` each. Every scale 1: ``field`` itself."""
    chains, scales = _chains(field, chain_length), _checked(scales)
    if np.all(scales == 1.0):
        return field
    count = len(scales)
    along = np.mean(field.potential(field.samples).reshape(chains, chain_length), axis=0)
    levels = np.interp(_middles(count, chain_length), np.arange(chain_length), along)
    if count == 1:  # one scale everywhere: F_s = s F_pot
        return ReshapedPotential(field, [levels[0], levels[0] + 1.0], [scales[0]] * 2, scales[0])
    if not np.all(np.diff(levels) < 0.0):
        raise ValueError(
            "per-segment scales of the potential need a potential that falls through every "
            f"segment of the path; at the segments' middles it is {levels.tolist()}"
        )
    return ReshapedPotential(field, levels[::-1], scales[::-1], below=scales[-1])


def scaled_velocity_field(
    field: VelocityField, scales: ArrayLike, chain_length: int
) -> VelocityField:
    """``field`` with segment j's c_T scaled by ``scales[j]``."""
    chains = _chains(field, chain_length)
    return field.with_damping_scale(sample_scales(scales, chain_length, chains))


def scaled_fields(model, scales: ArrayLike) -> tuple:
    """A learned :class:`~lfd_drake.learning.learned_models.FieldModel`'s potential and
    velocity fields at ``scales (S, 2)``: column 0 F_pot's scale, column 1 c_T's."""
    scales = np.asarray(scales, dtype=float)
    if scales.ndim != 2 or scales.shape[1] != 2:
        raise ValueError(f"scales must be (segments, 2) [F_pot, c_T], got shape {scales.shape}")
    m = int(model.parameters["samples"])
    return (
        scaled_potential(model.potential, scales[:, POTENTIAL], m),
        scaled_velocity_field(model.velocity, scales[:, DAMPING], m),
    )
