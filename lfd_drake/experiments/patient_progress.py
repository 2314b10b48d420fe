"""Patients across repetitions: how a simulated patient changes from one repetition of a task
to the next (docs/adaptation.md), as typed configuration beside today's humans.

A patient's state after each repetition gives the next repetition's ``impairment`` m (the
factor on its wrong intent and tremor: 1 is the patient as configured; m₀ at the start) and
``effort`` e (the factor on its own voluntary force towards the learned movement, 1 its full
strength):

- ``learner``: motor learning from the error it experiences (the trial-to-trial model of
  Emken et al. 2007: x⁺ = a x + b e): skill z⁺ = a z + b (1 − z) min(ε, 1), ε the repetition's
  error in deadbands; m = m₀ (1 − z). A robot that removes every error stops the learning.
- ``tiring``: fatigue φ⁺ = φ + κ per repetition, a fraction of it recovered by each rest
  (every ``rest_every`` repetitions); m = m₀ (1 + φ) and e = e₀/(1 + φ).
- ``slacker``: effort falls as the assistance it receives rises (Wolbrecht et al. 2008):
  e⁺ = e + η (1 − λ A/A₀ − e), clipped to [0, 1], A the repetition's assistance and A₀ the
  first repetition's.
- ``steady``: neither changes.

The constants are chosen, not fitted: they give the qualitative behaviour the anchors report
(learning over tens of repetitions, fatigue over a session, slacking under steady help); the
defaults and where each comes from are in docs/adaptation.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

KINDS = ("learner", "tiring", "slacker", "steady")


@dataclass(frozen=True)
class PatientProgress:
    """A patient's change across repetitions (see the module). ``kind`` is one of
    :data:`KINDS`; each kind reads its own constants and ignores the others."""

    kind: str = "steady"
    impairment: float = 1.0  # m₀: the factor on the wrong intent and tremor at the start
    initial_effort: float = 1.0  # e₀
    retention: float = 0.98  # a (learner)
    learning_rate: float = 0.3  # b (learner)
    fatigue_per_repetition: float = 0.06  # κ (tiring)
    rest_every: int = 0  # repetitions between rests; 0: no rest (tiring)
    recovery: float = 0.6  # share of the fatigue a rest removes (tiring)
    slacking: float = 0.6  # λ (slacker)
    effort_rate: float = 0.3  # η (slacker)

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"kind must be one of {', '.join(KINDS)}, got {self.kind!r}")
        for name in ("initial_effort", "retention", "learning_rate", "recovery", "effort_rate"):
            value = getattr(self, name)
            if not (math.isfinite(value) and 0.0 <= value <= 1.0):
                raise ValueError(f"{name} must be in [0, 1], got {value}")
        for name in ("impairment", "fatigue_per_repetition", "slacking"):
            value = getattr(self, name)
            if not (math.isfinite(value) and 0.0 <= value <= 10.0):
                raise ValueError(f"{name} must be in [0, 10], got {value}")
        if isinstance(self.rest_every, bool) or not isinstance(self.rest_every, int):
            raise ValueError(f"rest_every must be a whole number ≥ 0, got {self.rest_every!r}")
        if self.rest_every < 0:
            raise ValueError(f"rest_every must be ≥ 0, got {self.rest_every}")

    def initial(self) -> dict:
        """The state before the first repetition."""
        return {"skill": 0.0, "fatigue": 0.0, "effort": self.initial_effort}

    def applied(self, state: dict) -> tuple[float, float]:
        """(impairment m, effort e) of a repetition done in ``state``."""
        m = self.impairment
        if self.kind == "learner":
            return m * (1.0 - state["skill"]), state["effort"]
        if self.kind == "tiring":
            return m * (1.0 + state["fatigue"]), state["effort"] / (1.0 + state["fatigue"])
        return m, state["effort"]

    def after(
        self, state: dict, repetition: int, error: float, assistance: float, first_assistance: float
    ) -> dict:
        """The state after repetition ``repetition`` (1, 2, …), done in ``state``, with its
        ``error`` (in deadbands, ≥ 0) and ``assistance`` (the first repetition's
        ``first_assistance``)."""
        new = dict(state)
        if self.kind == "learner":
            experienced = min(max(error, 0.0), 1.0) if math.isfinite(error) else 0.0
            z = state["skill"]
            new["skill"] = self.retention * z + self.learning_rate * (1.0 - z) * experienced
        elif self.kind == "tiring":
            fatigue = state["fatigue"] + self.fatigue_per_repetition
            if self.rest_every and repetition % self.rest_every == 0:
                fatigue *= 1.0 - self.recovery
            new["fatigue"] = fatigue
        elif self.kind == "slacker":
            relative = assistance / first_assistance if first_assistance > 0.0 else 1.0
            wanted = 1.0 - self.slacking * relative
            effort = state["effort"] + self.effort_rate * (wanted - state["effort"])
            new["effort"] = min(max(effort, 0.0), 1.0)
        return new
