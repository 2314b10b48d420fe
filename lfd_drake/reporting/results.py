"""The result of a run — what ``result.json`` holds — as one typed schema that ``lfd-drake
run``, ``report`` and ``sweep`` all read (docs/experiments.md, "What result.json holds").

A run: its ``experiment`` and ``seed``; ``passed`` (every criterion held); ``criteria``
(name → held); ``trials`` in the order they ran; ``chosen_k`` (the K that BIC chose) for the
experiments that learn a GMM; ``observations`` (findings reported but not judged); and
``details``, the experiment's other keys (the learned field, the BIC curve, figures, replays,
the configuration used …). A trial: its ``name``, ``kind`` and ``success``, and ``metrics``,
its other keys, named with their unit (``max_normal_deviation_m``); a metric that could not
be computed is ``None`` or ``{"reason": …}``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

TRIAL_KEYS = ("name", "kind", "success")
RUN_KEYS = ("experiment", "seed", "passed", "criteria", "trials")


class ResultError(ValueError):
    """A result that does not fit the schema (the key is named)."""


def _required(data: Mapping, keys, where: str, types: dict) -> None:
    if not isinstance(data, Mapping):
        raise ResultError(f"{where}: expected a mapping, got {type(data).__name__}")
    for key in keys:
        if key not in data:
            raise ResultError(f"{where}.{key}: missing")
        if not isinstance(data[key], types[key]) or (
            types[key] is int and isinstance(data[key], bool)
        ):
            raise ResultError(
                f"{where}.{key}: expected {types[key].__name__}, got {data[key]!r:.60}"
            )


@dataclass(frozen=True)
class TrialResult:
    name: str
    kind: str
    success: bool
    metrics: Mapping[str, Any] = field(default_factory=dict)

    @classmethod
    def from_json(cls, data: Mapping, where: str = "trial") -> TrialResult:
        _required(data, TRIAL_KEYS, where, {"name": str, "kind": str, "success": bool})
        metrics = {k: v for k, v in data.items() if k not in TRIAL_KEYS}
        return cls(data["name"], data["kind"], data["success"], metrics)

    def to_json(self) -> dict:
        return {"name": self.name, "kind": self.kind, "success": self.success, **self.metrics}

    def get(self, key: str, default=None):
        """A metric by name (or ``name``, ``kind``, ``success``)."""
        if key in TRIAL_KEYS:
            return getattr(self, key)
        return self.metrics.get(key, default)

    def numbers(self) -> dict[str, bool | int | float]:
        """``success`` and every metric that is one number (what a sweep row carries)."""
        values = {"success": self.success, **self.metrics}
        return {k: v for k, v in values.items() if isinstance(v, bool | int | float)}


@dataclass(frozen=True)
class RunResult:
    experiment: str
    seed: int
    passed: bool
    criteria: Mapping[str, bool]
    trials: tuple[TrialResult, ...]
    chosen_k: int | None = None
    observations: Mapping[str, bool] = field(default_factory=dict)
    details: Mapping[str, Any] = field(default_factory=dict)

    @classmethod
    def from_json(cls, data: Mapping, where: str = "result") -> RunResult:
        """A run from its ``result.json`` mapping (or the summary a runner returns)."""
        types = {"experiment": str, "seed": int, "passed": bool, "criteria": dict, "trials": list}
        _required(data, RUN_KEYS, where, types)
        for name, held in data["criteria"].items():
            if not isinstance(held, bool):
                raise ResultError(f"{where}.criteria.{name}: expected true or false, got {held!r}")
        chosen_k = data.get("chosen_k")
        if chosen_k is not None and (isinstance(chosen_k, bool) or not isinstance(chosen_k, int)):
            raise ResultError(f"{where}.chosen_k: expected an integer, got {chosen_k!r}")
        trials = tuple(
            TrialResult.from_json(t, f"{where}.trials[{i}]") for i, t in enumerate(data["trials"])
        )
        known = (*RUN_KEYS, "chosen_k", "observations")
        return cls(
            data["experiment"],
            data["seed"],
            data["passed"],
            dict(data["criteria"]),
            trials,
            chosen_k,
            dict(data.get("observations", {})),
            {k: v for k, v in data.items() if k not in known},
        )

    def to_json(self) -> dict:
        """The ``result.json`` mapping."""
        data = {
            "experiment": self.experiment,
            "seed": self.seed,
            **({} if self.chosen_k is None else {"chosen_k": self.chosen_k}),
            **self.details,
            "trials": [t.to_json() for t in self.trials],
            "criteria": dict(self.criteria),
            **({"observations": dict(self.observations)} if self.observations else {}),
            "passed": self.passed,
        }
        return data

    def trial(self, name: str) -> TrialResult:
        for t in self.trials:
            if t.name == name:
                return t
        raise KeyError(f"no trial named {name!r} (trials: {[t.name for t in self.trials]})")
