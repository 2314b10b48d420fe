"""Seeded adversarial patients for the safety campaign (:mod:`lfd_drake.analysis.campaign`):
a force law of one of :data:`KINDS`, drawn from a seed, and the LeafSystem that applies it."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem

from lfd_drake.systems.context_parameters import ContextParameters, TunedSystem

DURATION = 0.6  # s per campaign case: the patients' events fall inside it
SPRING_MAX_FORCE = 60.0  # N: a stiff arm still pulls no harder than this
KINDS = ("multisine", "impulses", "push", "bang_bang", "spring", "far_start")


class AdversarialForce:
    """One seeded nasty patient's law: a force on the end effector (N, world) of a ``kind``
    (:data:`KINDS`), its values drawn by :meth:`draw`. Immutable: Contexts that hold it
    share it."""

    def __init__(self, kind: str = "none", direction=(1.0, 0.0), **values) -> None:
        self.kind, self.direction = kind, np.asarray(direction, dtype=float)
        for name, value in values.items():
            setattr(self, name, value)

    def __deepcopy__(self, memo):
        return self

    @classmethod
    def draw(cls, kind: str, rng: np.random.Generator, path: np.ndarray) -> AdversarialForce:
        """A patient of ``kind`` with its values drawn from ``rng`` (a path point from ``path``
        for a spring's anchor)."""
        direction = rng.normal(size=2)
        direction = direction / np.linalg.norm(direction)
        values = {}
        if kind == "multisine":  # up to 20 N in all and 15 Hz
            values["amplitude"] = rng.uniform(0.0, 20.0 / 4, size=(4, 2))
            values["frequency"] = rng.uniform(0.5, 15.0, size=4)
            values["phase"] = rng.uniform(0.0, 2 * np.pi, size=4)
        elif kind == "impulses":  # 150 N for 1–5 ms at random times
            values["times"] = np.sort(rng.uniform(0.0, DURATION, size=3))
            values["widths"] = rng.uniform(1e-3, 5e-3, size=3)
            values["peak"] = rng.uniform(50.0, 150.0)
        elif kind == "push":  # against the limits: 25–60 N away from the path
            values["magnitude"] = rng.uniform(25.0, 60.0)
        elif kind == "bang_bang":  # ±20 N switched at random
            values["switches"] = np.sort(rng.uniform(0.0, DURATION, size=8))
            values["magnitude"] = rng.uniform(5.0, 20.0)
        elif kind == "spring":  # a stiff spring to a point off the path
            values["anchor"] = path[rng.integers(len(path))] + rng.uniform(0.03, 0.1) * direction
            values["stiffness"] = rng.uniform(300.0, 2000.0)
        return cls(kind, direction, **values)

    def force(self, t: float, position) -> np.ndarray:
        """At time ``t``; ``position()`` gives the end-effector position when a law needs it."""
        if self.kind == "multisine":
            return np.sin(2 * np.pi * self.frequency * t + self.phase) @ self.amplitude
        if self.kind == "impulses":
            on = np.any((self.times <= t) & (t < self.times + self.widths))
            return self.peak * self.direction * float(on)
        if self.kind == "push":
            return self.magnitude * self.direction
        if self.kind == "bang_bang":
            sign = 1.0 if np.searchsorted(self.switches, t) % 2 == 0 else -1.0
            return sign * self.magnitude * self.direction
        if self.kind == "spring":
            force = self.stiffness * (self.anchor - position())
            norm = float(np.linalg.norm(force))
            return force * (min(1.0, SPRING_MAX_FORCE / norm) if norm > 0.0 else 1.0)
        return np.zeros(2)


class AdversarialPatient(TunedSystem, LeafSystem):
    """One seeded nasty patient: its :class:`AdversarialForce` a parameter in the Context
    (``set_parameters``), its force the output (N, world)."""

    def __init__(self, law: AdversarialForce | None = None):
        super().__init__()
        self._tuned = ContextParameters(self, law or AdversarialForce())
        self.state_port = self.DeclareVectorInputPort("end_effector_state", 4)
        self.DeclareVectorOutputPort("force", 2, self._calc)

    def _calc(self, context, output):
        law = self._tuned.get(context)
        output.SetFromVector(
            law.force(context.get_time(), lambda: self.state_port.Eval(context)[:2])
        )
