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
