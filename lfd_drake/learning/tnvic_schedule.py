"""TNVIC stiffness and damping from the GMR covariance (thesis 4.9–4.12; SPEC §5)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray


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
