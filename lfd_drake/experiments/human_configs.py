"""The simulated humans of the experiments as typed configuration, one type per kind of human
(docs §5), read from an experiment file's ``patient``, ``child`` and ``therapist`` blocks:

- :class:`SpringArrayPatientConfig`: springs to fixed anchors and arm damping, with an
  optional tremor (the chapter 3 child, the chapter 5 patient);
- :class:`TensPatientConfig`: aims at a wrong goal, with a TENS tremor (chapter 4);
- :class:`TherapistConfig`: a spring–damper grip dragging the robot along a reference at a
  cruise speed (chapter 5); :class:`VaryingTherapistConfig` adds the trial-to-trial
  variability, smaller at the gaps, and the slower passage through them (chapters 3 and 4);
- :class:`TremorConfig`: the tremor any patient may have.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lfd_drake.systems.humans import Spring, Tremor


@dataclass(frozen=True)
class TremorConfig:
    """A sinusoidal involuntary force A sin(2π f t + φ) along ``direction`` (§4.3.1,
    §5.4.2), only while x₁ < ``active_below_x1`` when that is given; none by default. Each
    trial draws its phase and, with a ``frequency_spread``, its frequency within
    f (1 ± spread)."""

    amplitude: float = 0.0
    frequency: float = 4.0
    frequency_spread: float = 0.0  # relative, drawn per trial
    direction: tuple[float, float] = (0.0, 1.0)
    active_below_x1: float | None = None

    def law(self, phase: float = 0.0, frequency: float | None = None) -> Tremor:
        """The tremor at ``phase`` (rad) and ``frequency`` (Hz; the configured one without)."""
        return Tremor(
            self.amplitude,
            self.frequency if frequency is None else frequency,
            phase,
            self.direction,
            self.active_below_x1,
        )

    def drawn(self, rng: np.random.Generator | None) -> Tremor:
        """One trial's tremor: its frequency (with a spread) and then its phase drawn from
        ``rng``; the configured one at phase 0 without ``rng``."""
        spread, phase = 0.0, 0.0
        if rng is not None:
            if self.frequency_spread > 0.0:
                spread = rng.uniform(-1, 1)
            phase = rng.uniform(0.0, 2.0 * np.pi)
        return self.law(phase, self.frequency * (1.0 + self.frequency_spread * spread))


@dataclass(frozen=True)
class SpringArrayPatientConfig:
    """A patient (or child) as springs from fixed anchors to the end-effector and arm
    damping (§3.4, §5.4): it settles at the springs' equilibrium; with a tremor besides."""

    springs: tuple[Spring, ...]
    arm_damping: float = 5.0
    tremor: TremorConfig = field(default_factory=TremorConfig)


@dataclass(frozen=True)
class TensPatientConfig:
    """The chapter 4 TENS patient (§4.3.1): pulled towards a wrong goal B' (saturated),
    damped by the arm, held by muscle stiffness to the rest posture, its force limited to
    F_P,max, with a TENS tremor (2 N at 4 Hz ± 10 % by default)."""

    wrong_goal: tuple[float, float]
    intent_gain: float = 60.0
    max_intent_force: float = 6.0
    arm_damping: float = 8.0
    muscle_stiffness: float = 0.0
    max_force: float = 10.0
    tremor: TremorConfig = field(
        default_factory=lambda: TremorConfig(amplitude=2.0, frequency=4.0, frequency_spread=0.1)
    )


@dataclass(frozen=True)
class VariabilityConfig:
    """Standard deviation (m) of the therapist's normal offset from the corrective path."""

    free: float = 0.012
    gaps: float = 0.0015
    after_last_gap: float = 0.002
    gap_width: float = 0.025  # arc length (m) over which the therapist is careful at a gap
    timing: float = 0.05  # relative spread of the therapist's speed


@dataclass(frozen=True)
class TherapistConfig:
    """The therapist's grip (a spring–damper towards a reference moving at ``cruise_speed``
    along the path, its force limited to ``max_force``)."""

    stiffness: float = 2500.0
    damping: float = 100.0
    max_force: float = 40.0
    cruise_speed: float = 0.06


@dataclass(frozen=True)
class VaryingTherapistConfig(TherapistConfig):
    """A therapist whose corrective path varies from one demonstration to the next (less at
    the gaps and after the last) and who slows through the gaps (§4.3.2)."""

    gap_speed_ratio: float = 0.4
    variability: VariabilityConfig = field(default_factory=VariabilityConfig)
