"""Port helpers shared by the LeafSystems."""

from __future__ import annotations

from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Demultiplexer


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


class StateGroups:
    """A system's discrete state as consecutive named parts held in one Drake state group, and
    the whole of it as a state output port ``state`` that Drake computes in C++. One group
    because each costs its update ≈ 4 µs to read and write from Python (six groups: 24 µs per
    step); :class:`StateOutputs` splits the named parts off ``state`` in C++. The update
    reads and writes the whole state as one flat list in the parts' order."""

    def __init__(self, system, layout, initial, outputs=()) -> None:
        """``layout``: (name, size) of each part in order; ``initial``: the flat initial
        state; ``outputs``: the names of the parts that are outputs (:class:`StateOutputs`)."""
        self.layout, self.outputs, self.slices = tuple(layout), tuple(outputs), {}
        offset = 0
        for name, size in self.layout:
            self.slices[name] = slice(offset, offset + size)
            offset += size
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


class StateOutputs(Diagram):
    """``law`` (a LeafSystem whose state is a :class:`StateGroups` at ``law._state``) with
    its inputs exported by name and each named output part of its state an output of this
    Diagram, split off ``state`` by Drake's ``Demultiplexer``: reading them costs no Python
    call. ``parts`` adds outputs that are sub-slices of one part: (name, part, slice).

    Every port is also an attribute ``<name>_port``. The law's methods take the law's
    Context: :meth:`law_context` finds it in this Diagram's Context (what
    ``GetMyMutableContextFromRoot`` gives for this system)."""

    def __init__(self, law, parts=()) -> None:
        super().__init__()
        groups = law._state
        builder = DiagramBuilder()
        builder.AddNamedSystem("law", law)
        for i in range(law.num_input_ports()):
            port = law.get_input_port(i)
            builder.ExportInput(port, port.get_name())
        split = builder.AddNamedSystem(
            "state_parts", Demultiplexer([size for _, size in groups.layout])
        )
        builder.Connect(groups.port, split.get_input_port())
        exported = {}
        for i, (name, _) in enumerate(groups.layout):
            if name in groups.outputs:
                exported[name] = split.get_output_port(i)
                builder.ExportOutput(exported[name], name)
        for name, part, indices in parts:
            size = exported[part].size()
            pieces = [len(range(*indices.indices(size)))]
            pieces += [size - pieces[0]] if pieces[0] < size else []
            piece = builder.AddNamedSystem(f"{name}_part", Demultiplexer(pieces))
            builder.Connect(exported[part], piece.get_input_port())
            builder.ExportOutput(piece.get_output_port(0), name)
        builder.BuildInto(self)
        self.law = law
        for port in [self.get_input_port(i) for i in range(self.num_input_ports())] + [
            self.get_output_port(i) for i in range(self.num_output_ports())
        ]:
            setattr(self, f"{port.get_name()}_port", port)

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
