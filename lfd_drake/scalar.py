"""Arithmetic for float and AutoDiffXd alike, so that a system can be scalar-converted.

``math`` takes floats only; ``pydrake.math`` takes both but costs more per call on floats,
which the 1 kHz systems feel. Each function here uses ``math`` unless given an AutoDiffXd.
"""

from __future__ import annotations

import math

import numpy as np
import pydrake.math as drake_math
from pydrake.autodiffutils import AutoDiffXd

SCALARS = [float, AutoDiffXd]  # the scalar types every convertible system is defined for


def value(x) -> float:
    """The value of a float or an AutoDiffXd."""
    return x.value() if hasattr(x, "value") else float(x)


def sqrt(x):
    return drake_math.sqrt(x) if isinstance(x, AutoDiffXd) else math.sqrt(x)


def cos(x):
    return drake_math.cos(x) if isinstance(x, AutoDiffXd) else math.cos(x)


def sin(x):
    return drake_math.sin(x) if isinstance(x, AutoDiffXd) else math.sin(x)


def tanh(x):
    return drake_math.tanh(x) if isinstance(x, AutoDiffXd) else math.tanh(x)


def as_vector(scalar_type, values):
    """``values`` (floats and ``scalar_type`` entries) as a vector a ``LeafSystem_[T]`` can
    store: unchanged for float, each float made a constant AutoDiffXd otherwise."""
    if scalar_type is float:
        return values
    return np.array([v if isinstance(v, AutoDiffXd) else AutoDiffXd(float(v)) for v in values])
