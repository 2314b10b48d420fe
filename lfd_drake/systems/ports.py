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
