"""A system's state in one group, its named parts split off in C++: the parts read as the
state they are, each read costs no Python call, and the update reads and writes one group."""

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import LeafSystem

from lfd_drake.analysis.bench import python_callbacks
from lfd_drake.systems.ports import StateGroups, StateOutputs


class Counter(LeafSystem):
    """State [a (2), b (3), c (1)]; each update adds [1, 2, …, 6]; outputs a and c."""

    def __init__(self):
        super().__init__()
        self.DeclareVectorInputPort("unused", 1)
        self._state = StateGroups(self, (("a", 2), ("b", 3), ("c", 1)), np.zeros(6), ("a", "c"))
        self.DeclarePeriodicDiscreteUpdateEvent(1e-3, 0.0, self._update)

    def _update(self, context, discrete_state):
        flat = self._state.read(context)
        self._state.write(discrete_state, [v + i + 1.0 for i, v in enumerate(flat)])


def test_named_parts_are_the_state_and_cost_one_call_per_step():
    system = StateOutputs(Counter(), parts=(("a0", "a", slice(0, 1)),))
    assert [system.get_output_port(i).get_name() for i in range(3)] == ["a", "c", "a0"]
    assert system.GetInputPort("unused").size() == 1
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    system.GetInputPort("unused").FixValue(context, [0.0])
    assert system.law.num_output_ports() == 1  # the whole state, in C++
    assert context.num_discrete_state_groups() == 1

    def run():
        simulator.AdvanceTo(context.get_time() + 0.01)  # 10 updates
        for name in ("a", "c", "a0"):
            system.GetOutputPort(name).Eval(context)

    assert python_callbacks(run) == 10  # the updates alone: reading the parts calls no Python
    steps = round(context.get_time() / 1e-3)
    np.testing.assert_array_equal(system.GetOutputPort("a").Eval(context), [steps, 2 * steps])
    np.testing.assert_array_equal(system.GetOutputPort("c").Eval(context), [6 * steps])
    np.testing.assert_array_equal(system.GetOutputPort("a0").Eval(context), [steps])
