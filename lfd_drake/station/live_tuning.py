"""Live tuning in Meshcat: sliders for the parameters a therapist tunes act on the running
simulation, and a Stop button ends the run cleanly.

The simulation advances in short chunks of simulated time; between chunks the sliders are
read and any change is written into the running Context as the controller's parameters (a
new value acts from the next control step; the systems themselves are not changed) and
recorded with its time, so a tuned run can be told from a plain one.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import astuple, dataclass, field, replace

STOP_BUTTON = "Stop"
CHUNK = 0.02  # s of simulated time between reads of the sliders


class StoppedFromMeshcat(Exception):  # noqa: N818 (it is a request, not an error)
    """The user pressed Stop in Meshcat."""

    def __init__(self, trial: str, time: float) -> None:
        super().__init__(f"stopped from Meshcat during trial {trial!r} at t = {time:.2f} s")
        self.trial, self.time = trial, time


@dataclass
class Tunable:
    """One slider: its label, range, step, starting value and what a new value does:
    ``apply(root_context, value)`` writes it into the Diagram's Context."""

    name: str
    minimum: float
    maximum: float
    step: float
    value: float
    apply: Callable[[object, float], None]

    def __post_init__(self) -> None:
        if not self.minimum <= self.value <= self.maximum:
            raise ValueError(
                f"{self.name}: value {self.value} is outside [{self.minimum}, {self.maximum}]"
            )


@dataclass
class LiveTuning:
    """The sliders and Stop button of one trial on ``meshcat``."""

    meshcat: object
    trial: str
    tunables: list[Tunable]
    changes: list[dict] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.meshcat.DeleteAddedControls()
        for t in self.tunables:
            self.meshcat.AddSlider(t.name, t.minimum, t.maximum, t.step, t.value)
        self.meshcat.AddButton(STOP_BUTTON)
        self._stop_clicks = self.meshcat.GetButtonClicks(STOP_BUTTON)

    def poll(self, context, time: float) -> bool:
        """Apply any slider change to the root ``context`` (True if there was one); raise
        :class:`StoppedFromMeshcat` after a Stop click."""
        if self.meshcat.GetButtonClicks(STOP_BUTTON) > self._stop_clicks:
            raise StoppedFromMeshcat(self.trial, time)
        changed = False
        for t in self.tunables:
            value = self.meshcat.GetSliderValue(t.name)
            if value != t.value:
                t.apply(context, value)
                t.value = value
                self.changes.append({"time_s": round(time, 6), "parameter": t.name, "value": value})
                changed = True
        return changed

    def advance(self, simulator, end_time: float) -> None:
        """``simulator.AdvanceTo(end_time)`` in chunks, polling the controls between them."""
        time = simulator.get_context().get_time()
        while time < end_time:
            self.poll(simulator.get_mutable_context(), time)
            time = min(time + CHUNK, end_time)
            simulator.AdvanceTo(time)


def table_3_1_scale_tunable(impedance) -> list[Tunable]:
    """S of Table 3.1 on a running T–N impedance set from that table (every entry is
    proportional to S; the smaller virtual mass is 50 S kg in both orderings)."""
    base = impedance.parameters
    scale = min(base.mass) / 50.0

    def apply(root, value: float) -> None:
        ratio = value / scale
        impedance.set_parameters(
            impedance.GetMyMutableContextFromRoot(root),
            type(base)(*(tuple(ratio * v for v in pair) for pair in astuple(base))),
        )

    return [Tunable("S (Table 3.1 scale)", 0.25, 8.0, 0.25, scale, apply)]


def tnvic_tunables(tnvic) -> list[Tunable]:
    """F_P,max and k_max of a running TNVIC (Table 4.1)."""

    def setter(name):
        def apply(root, value: float) -> None:
            context = tnvic.GetMyMutableContextFromRoot(root)
            tnvic.set_parameters(context, replace(tnvic.get_parameters(context), **{name: value}))

        return apply

    p = tnvic.parameters
    return [
        Tunable("F_P,max (N)", 1.0, 30.0, 0.5, p.max_patient_force, setter("max_patient_force")),
        Tunable("k_max (N/m)", 100.0, 5000.0, 50.0, p.max_stiffness, setter("max_stiffness")),
    ]


def field_tunables(potential_force, velocity_controller, model) -> list[Tunable]:
    """K_min and K_max (the potential field is learned again from ``model``'s demonstrations
    when they change, ≈ 0.2 s at M = 100) and c_T of the velocity-field controller."""
    stiffness = {
        "min_stiffness": model.parameters["min_stiffness"],
        "max_stiffness": model.parameters["max_stiffness"],
    }

    def set_stiffness(name):
        def apply(root, value: float) -> None:
            stiffness[name] = value
            if (
                stiffness["min_stiffness"] > stiffness["max_stiffness"]
            ):  # (5.13) needs K_min ≤ K_max
                other = "max_stiffness" if name == "min_stiffness" else "min_stiffness"
                stiffness[other] = value
            potential_force.set_field(
                potential_force.GetMyMutableContextFromRoot(root),
                model.relearned(**stiffness).potential,
            )

        return apply

    def set_tangential_damping(root, value: float) -> None:
        context = velocity_controller.GetMyMutableContextFromRoot(root)
        velocity_controller.set_parameters(
            context,
            replace(velocity_controller.get_parameters(context), tangential_damping=value),
        )

    return [
        Tunable(
            "K_min (N/m)",
            50.0,
            2000.0,
            10.0,
            stiffness["min_stiffness"],
            set_stiffness("min_stiffness"),
        ),
        Tunable(
            "K_max (N/m)",
            50.0,
            6000.0,
            10.0,
            stiffness["max_stiffness"],
            set_stiffness("max_stiffness"),
        ),
        Tunable(
            "c_T (N s/m)",
            0.0,
            100.0,
            1.0,
            velocity_controller.parameters.tangential_damping,
            set_tangential_damping,
        ),
    ]
