"""Port helpers shared by the LeafSystems."""

from __future__ import annotations

from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Selector, SelectorParams, ZeroOrderHold


def selector(inputs, outputs) -> Selector:
    """Drake's ``Selector`` (C++) with input ports of the sizes ``inputs`` and output ports
    made of ``outputs``: for each, a list of (input port, offset) elements. Unlike
    ``Demultiplexer`` and ``Multiplexer``, whose outputs Drake declares on all sources (time
    and continuous state among them), its outputs depend on its inputs alone: a Python system
    downstream is not evaluated again at each integrator stage."""
    params = SelectorParams()
    ports = []
    for i, size in enumerate(inputs):
        port = SelectorParams.InputPortParams()
        port.name, port.size = f"u{i}", size
        ports.append(port)
    params.inputs = ports
    made = []
    for k, elements in enumerate(outputs):
        port = SelectorParams.OutputPortParams()
        port.name = f"y{k}"
        chosen = []
        for index, offset in elements:
            selection = SelectorParams.OutputSelection()
            selection.input_port_index, selection.input_offset = index, offset
            chosen.append(selection)
        port.selections = chosen
        made.append(port)
    params.outputs = made
    return Selector(params)


def split(sizes) -> Selector:
    """One input of ``sum(sizes)`` split into consecutive outputs of ``sizes`` (a
    ``Demultiplexer`` whose outputs depend on its input alone: :func:`selector`)."""
    outputs, offset = [], 0
    for size in sizes:
        outputs.append([(0, offset + i) for i in range(size)])
        offset += size
    return selector([sum(sizes)], outputs)


def declare_state_slice_output(system, name: str, state_index, indices: slice):
    """An output port copying ``indices`` of a discrete state group; it depends on state only."""
    size = len(range(*indices.indices(indices.stop)))
    return system.DeclareVectorOutputPort(
        name,
        size,
        lambda context, output: output.SetFromVector(
            context.get_discrete_state(state_index).CopyToVector()[indices]
        ),
        prerequisites_of_calc={system.xd_ticket()},
    )


def layout_slices(layout) -> dict[str, slice]:
    """Each named part's slice of a flat vector laid out as ``layout``: (name, size) in order."""
    slices, offset = {}, 0
    for name, size in layout:
        slices[name] = slice(offset, offset + size)
        offset += size
    return slices


def halves(part: slice) -> tuple[slice, slice]:
    """The first and second half of ``part`` (a state [x; ẋ]: its x and its ẋ)."""
    middle = (part.start + part.stop) // 2
    return slice(part.start, middle), slice(middle, part.stop)


class StateGroups:
    """A system's discrete state as consecutive named parts held in one Drake state group, and
    the whole of it as a state output port ``state`` that Drake computes in C++. One group
    because each costs its update ≈ 4 µs to read and write from Python (six groups: 24 µs per
    step); :class:`StateOutputs` splits the named parts off ``state`` in C++. The update
    reads and writes the whole state as one flat list in the parts' order."""

    def __init__(self, system, layout, initial, outputs=()) -> None:
        """``layout``: (name, size) of each part in order; ``initial``: the flat initial
        state; ``outputs``: the names of the parts that are outputs (:class:`StateOutputs`)."""
        self.layout, self.outputs = tuple(layout), tuple(outputs)
        self.slices = layout_slices(self.layout)
        self.index = system.DeclareDiscreteState(list(initial))
        self.port = system.DeclareStateOutputPort("state", self.index)

    def read(self, context) -> list:
        """The flat state in ``context``."""
        return context.get_discrete_state(self.index).CopyToVector().tolist()

    def write(self, discrete_state, flat) -> None:
        """Write the flat state ``flat`` into an update's ``discrete_state``."""
        discrete_state.set_value(self.index, flat)

    def set(self, context, flat) -> None:
        """Set the flat state ``flat`` in ``context``."""
        context.SetDiscreteState(self.index, flat)


class OutputGroups:
    """A system's outputs as consecutive named parts of one vector output port ``outputs``,
    computed by one Python call per step however many parts are read (``calc(context)``
    returns the flat list in the parts' order); :class:`StateOutputs` splits them in C++.

    With ``held`` (a part's name) the system keeps a state without a Python update: that part
    is the state for the next step, which Drake's ``ZeroOrderHold`` samples every ``period``
    and feeds back into the input ``held`` (all zeros before the first sample, which the
    system must read as "not started")."""

    def __init__(
        self, system, layout, calc, prerequisites, outputs, held=None, period=None
    ) -> None:
        self.layout, self.outputs, self.held, self.period = (
            tuple(layout),
            tuple(outputs),
            held,
            period,
        )
        sizes = dict(self.layout)
        self.held_port = None
        needs = set(prerequisites)
        if held is not None:
            if not (period and period > 0.0):
                raise ValueError(f"a held part needs a period > 0 s, got {period!r}")
            self.held_port = system.DeclareVectorInputPort("held", sizes[held])
            needs.add(self.held_port.ticket())
        self.port = system.DeclareVectorOutputPort(
            "outputs",
            sum(sizes.values()),
            lambda context, output: output.SetFromVector(calc(context)),
            prerequisites_of_calc=needs,
        )


class StateOutputs(Diagram):
    """``law`` (a LeafSystem whose named parts are at ``law._state``: a :class:`StateGroups`,
    its state, or an :class:`OutputGroups`, one computed output) with its inputs exported by
    name (but the ``held`` input and those named in ``internal``, which :meth:`_wire`
    connects) and each named output part an output of this Diagram, split off in C++ by
    :func:`split`: reading them costs no Python call. ``parts`` adds outputs that
    are sub-slices of one part: (name, part, slice).

    Every port is also an attribute ``<name>_port``. The law's methods take the law's
    Context: :meth:`law_context` finds it in this Diagram's Context (what
    ``GetMyMutableContextFromRoot`` gives for this system)."""

    def __init__(self, law, parts=(), internal=()) -> None:
        super().__init__()
        groups = law._state
        builder = DiagramBuilder()
        builder.AddNamedSystem("law", law)
        held_port = getattr(groups, "held_port", None)
        for i in range(law.num_input_ports()):
            port = law.get_input_port(i)
            if port.get_name() not in internal and port is not held_port:
                builder.ExportInput(port, port.get_name())
        parts_of = builder.AddNamedSystem("state_parts", split([size for _, size in groups.layout]))
        builder.Connect(groups.port, parts_of.get_input_port())
        named = {name: parts_of.get_output_port(i) for i, (name, _) in enumerate(groups.layout)}
        if held_port is not None:
            hold = builder.AddNamedSystem("held", ZeroOrderHold(groups.period, held_port.size()))
            builder.Connect(named[groups.held], hold.get_input_port())
            builder.Connect(hold.get_output_port(), held_port)
        exported = {}
        for name, _ in groups.layout:
            if name in groups.outputs:
                exported[name] = named[name]
                builder.ExportOutput(exported[name], name)
        for name, part, indices in parts:
            size = exported[part].size()
            pieces = [len(range(*indices.indices(size)))]
            pieces += [size - pieces[0]] if pieces[0] < size else []
            piece = builder.AddNamedSystem(f"{name}_part", split(pieces))
            builder.Connect(exported[part], piece.get_input_port())
            builder.ExportOutput(piece.get_output_port(0), name)
        self._wire(builder, law, named)
        builder.BuildInto(self)
        self.law = law
        for port in [self.get_input_port(i) for i in range(self.num_input_ports())] + [
            self.get_output_port(i) for i in range(self.num_output_ports())
        ]:
            setattr(self, f"{port.get_name()}_port", port)

    def _wire(self, builder, law, parts) -> None:
        """Add and connect further systems before the Diagram is built (``parts``: each named
        part's output port); none by default."""

    def law_context(self, context):
        """The law's Context inside ``context`` (this Diagram's)."""
        return self.GetMutableSubsystemContext(self.law, context)


def declare_state_to_force(system, calc, dimension: int = 2, time_dependent: bool = False):
    """Declare on ``system`` the input ``end_effector_state`` [x; ẋ] (2·dimension) and the
    output ``force`` (dimension) computed by ``calc(context, output)`` from that input and the
    system's parameters (and from time, when ``time_dependent``); set them as its
    ``end_effector_state_port`` and ``force_port``."""
    system.end_effector_state_port = system.DeclareVectorInputPort(
        "end_effector_state", 2 * dimension
    )
    needs = {system.end_effector_state_port.ticket(), system.all_parameters_ticket()}
    if time_dependent:
        needs.add(system.time_ticket())
    system.force_port = system.DeclareVectorOutputPort(
        "force", dimension, calc, prerequisites_of_calc=needs
    )
