"""What the two T–N controllers (the T–N impedance and the TNVIC) share as systems to wire: a
law that sets the desired state [x_des; ẋ_des] of a position controller, with its outputs
split off its state in C++ and its tunables in the Context."""

from __future__ import annotations

from lfd_drake.systems.context_parameters import TunedLaw
from lfd_drake.systems.ports import StateOutputs


class DesiredStateController(TunedLaw, StateOutputs):
    """``law`` (a T–N controller's LeafSystem) with its inputs and its named outputs, and
    ``desired_position`` (the first two of ``desired_state``); the law's ``period``,
    ``workspace``, ``force_range``, ``hold_time`` and ``force_rate``."""

    def __init__(self, law) -> None:
        super().__init__(law, parts=(("desired_position", "desired_state", slice(0, 2)),))
        self.period, self.workspace = law.period, law.workspace
        self.force_range, self.hold_time = law.force_range, law.hold_time
        self.force_rate = law.force_rate

    def set_initial_position(self, context, position) -> None:
        """Start with the desired position at ``position`` (the law's
        ``set_initial_position``), in this system's ``context``."""
        self.law.set_initial_position(self.law_context(context), position)
