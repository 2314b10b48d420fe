"""TNVIC stiffness and damping from the GMR covariance (thesis 4.9–4.12; docs §5)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from lfd_drake.scalar import sqrt


@dataclass(frozen=True)
class TnvicParameters:
    """Table 4.1: τ (s), k_max (N/m), F_P,max (N)."""

    time_constant: float = 0.15
    max_stiffness: float = 1800.0
    max_patient_force: float = 10.0

    def __post_init__(self) -> None:
        for name in ("time_constant", "max_stiffness", "max_patient_force"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0.0):
                raise ValueError(f"TnvicParameters.{name} must be finite and > 0, got {value}")


@dataclass(frozen=True)
class TnvicSchedule:
    """Per time, columns [T, N]: σ_ς (4.11), k_ς (4.9), c_ς (4.12) and whether k_ς was capped."""

    standard_deviation: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    damping: NDArray[np.float64]
    capped: NDArray[np.bool_]


def tnvic_schedule(
    covariance: ArrayLike, rotation: ArrayLike, parameters: TnvicParameters
) -> TnvicSchedule:
    """Σ_TN = R Σ̂ Rᵀ (4.10); σ_ς = √(1 − ρ²) σ_ς' (4.11); k_ς = min(F_P,max / 3σ_ς, k_max) (4.9);
    c_ς = τ k_ς (4.12).

    ``covariance`` and ``rotation`` are ``(2, 2)`` or ``(N, 2, 2)``. A degenerate covariance
    (σ_ς = 0, e.g. perfectly correlated axes) gets the cap k_max.
    """
    covariance = np.asarray(covariance, dtype=np.float64)
    rotation = np.asarray(rotation, dtype=np.float64)
    if covariance.shape == (2, 2) and rotation.shape == (2, 2):
        return _one_schedule(covariance, rotation, parameters)
    tn = rotation @ covariance @ np.swapaxes(rotation, -1, -2)
    variance = np.stack([tn[..., 0, 0], tn[..., 1, 1]], axis=-1).clip(min=0.0)
    product = variance[..., 0] * variance[..., 1]
    rho_squared = np.divide(
        tn[..., 0, 1] ** 2, product, out=np.ones_like(product), where=product > 0.0
    ).clip(max=1.0)
    sigma = np.sqrt((1.0 - rho_squared)[..., None] * variance)
    uncapped = np.divide(
        parameters.max_patient_force,
        3.0 * sigma,
        out=np.full_like(sigma, np.inf),
        where=sigma > 0.0,
    )
    capped = uncapped > parameters.max_stiffness
    stiffness = np.minimum(uncapped, parameters.max_stiffness)
    return TnvicSchedule(
        standard_deviation=sigma,
        stiffness=stiffness,
        damping=parameters.time_constant * stiffness,
        capped=capped,
    )


def _one_schedule(covariance, rotation, parameters: TnvicParameters) -> TnvicSchedule:
    """The same for one time (a 1 kHz controller calls it each step)."""
    sigma, stiffness, capped = one_schedule_values(
        covariance.ravel().tolist(), rotation.ravel().tolist(), parameters
    )
    return TnvicSchedule(
        standard_deviation=np.array(sigma),
        stiffness=np.array(stiffness),
        damping=parameters.time_constant * np.array(stiffness),
        capped=np.array(capped),
    )


def one_schedule_values(covariance, rotation, parameters: TnvicParameters):
    """:func:`tnvic_schedule` at one time in scalar arithmetic: ``covariance`` and
    ``rotation`` as row-major lists of 4 floats; returns ([σ_T, σ_N], [k_T, k_N],
    [capped_T, capped_N]) (damping is τ k). The entries may be AutoDiffXd."""
    a, b, c, d = covariance
    r00, r01, r10, r11 = rotation
    symmetric = 0.5 * (b + c)
    variance_t = max(r00 * r00 * a + 2.0 * r00 * r01 * symmetric + r01 * r01 * d, 0.0)
    variance_n = max(r10 * r10 * a + 2.0 * r10 * r11 * symmetric + r11 * r11 * d, 0.0)
    covariance_tn = r00 * r10 * a + (r00 * r11 + r01 * r10) * symmetric + r01 * r11 * d
    product = variance_t * variance_n
    rho_squared = min(covariance_tn * covariance_tn / product, 1.0) if product > 0.0 else 1.0
    sigma = [sqrt((1.0 - rho_squared) * v) for v in (variance_t, variance_n)]
    uncapped = [parameters.max_patient_force / (3.0 * s) if s > 0.0 else math.inf for s in sigma]
    stiffness = [min(k, parameters.max_stiffness) for k in uncapped]
    return sigma, stiffness, [k > parameters.max_stiffness for k in uncapped]
