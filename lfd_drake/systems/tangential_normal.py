"""Vectors between the world and a T–N frame given as [cos θ, sin θ] (thesis 3.21, 3.29).

Written element by element so that they work for float and AutoDiffXd alike, as tuples (a
controller's update at 1 kHz pays numpy's per-call cost on every 2-vector).
"""

from __future__ import annotations


def to_tangential_normal(vector, cos, sin) -> tuple:
    """v_TN = R v (3.21)."""
    return (cos * vector[0] + sin * vector[1], -sin * vector[0] + cos * vector[1])


def to_world(vector_tn, cos, sin) -> tuple:
    """v = Rᵀ v_TN (3.29, 4.13)."""
    return (cos * vector_tn[0] - sin * vector_tn[1], sin * vector_tn[0] + cos * vector_tn[1])
