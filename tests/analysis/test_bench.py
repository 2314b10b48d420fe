"""The bench command's output shape (speed itself is judged by the bench, never by a test)."""

import json

from lfd_drake.analysis import bench
from lfd_drake.cli import main


def test_figures_compare_against_their_targets():
    assert bench.Figure.at_most("a", 1.0, "s", 2.0).met
    assert not bench.Figure.at_most("a", 3.0, "s", 2.0).met
    assert bench.Figure.at_least("b", 30.0, "×", 25.0).met
    assert not bench.Figure.at_least("b", 5.0, "×", 25.0).met
    text = bench.table([bench.Figure.at_most("speed", 3.0, "s", 2.0)])
    assert "speed" in text and "<= 2" in text and "NO" in text


def test_bench_json_has_value_unit_target_and_met(capsys):
    main(["bench", "--only", "gmr", "--repeats", "1", "--json"])
    figures = json.loads(capsys.readouterr().out)
    assert len(figures) == 3
    for figure in figures.values():
        assert set(figure) == {"value", "unit", "target", "met"}
        assert figure["value"] > 0 and isinstance(figure["met"], bool)


def test_python_callbacks_counts_each_entry_from_drake_once():
    """An update that evaluates another system's Python output: two entries from C++ per
    step; a generator or a sort key inside a callback is Python's own call, not counted."""
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder, LeafSystem

    class Source(LeafSystem):
        def __init__(self):
            super().__init__()
            self.DeclareVectorOutputPort("y", 1, self._calc)

        def _calc(self, context, output):
            output.SetAtIndex(0, sorted([3.0, 1.0], key=lambda a: -a)[0] + context.get_time())

    class Reader(LeafSystem):
        def __init__(self):
            super().__init__()
            self.u = self.DeclareVectorInputPort("u", 1)
            self.x = self.DeclareDiscreteState(1)
            self.DeclarePeriodicDiscreteUpdateEvent(0.1, 0.0, self._update)

        def _update(self, context, discrete_state):
            discrete_state.set_value(self.x, [sum(v for v in self.u.Eval(context))])

    builder = DiagramBuilder()
    source, reader = builder.AddSystem(Source()), builder.AddSystem(Reader())
    builder.Connect(source.get_output_port(), reader.u)
    simulator = Simulator(builder.Build())
    simulator.Initialize()
    assert bench.python_callbacks(lambda: simulator.AdvanceTo(0.95)) == 2 * 10
    assert (
        bench.python_callbacks(
            lambda: source.get_output_port().Eval(
                source.GetMyContextFromRoot(simulator.get_context())
            )
        )
        == 0
    )  # not advancing
