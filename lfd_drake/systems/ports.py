"""Port helpers shared by the LeafSystems."""

from __future__ import annotations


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
    """A system's discrete state as consecutive named groups, each group that is an output a
    state output port Drake computes in C++ (no Python call to read it); the system's update
    reads and writes the whole state as one flat list in the groups' order."""

    def __init__(self, system, layout, initial, outputs=()) -> None:
        """``layout``: (name, size) of each group in order; ``initial``: the flat initial
        state; ``outputs``: the names of the groups that are output ports (``ports[name]``)."""
        self.indices, self.slices, self.ports, self.index = [], [], {}, {}
        offset = 0
        for name, size in layout:
            part = slice(offset, offset + size)
            index = system.DeclareDiscreteState(list(initial[part]))
            self.indices.append(index)
            self.slices.append(part)
            self.index[name] = index
            if name in outputs:
                self.ports[name] = system.DeclareStateOutputPort(name, index)
            offset += size

    def read(self, context) -> list:
        """The flat state in ``context``."""
        flat = []
        for index in self.indices:
            flat += context.get_discrete_state(index).CopyToVector().tolist()
        return flat

    def write(self, discrete_state, flat) -> None:
        """Write the flat state ``flat`` into an update's ``discrete_state``."""
        for index, part in zip(self.indices, self.slices, strict=True):
            discrete_state.set_value(index, flat[part])

    def set(self, context, flat) -> None:
        """Set the flat state ``flat`` in ``context``."""
        for index, part in zip(self.indices, self.slices, strict=True):
            context.SetDiscreteState(index, flat[part])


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
