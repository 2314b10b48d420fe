"""The chapter 5 assistance reads the end-effector state through the plausibility guard, with
the station's own (un-faulted) joint-path state as the guard's stand-in."""

from lfd_drake.analysis.campaign import FieldCaseDiagram, learned_fields


def test_the_guard_stands_in_the_stations_state_for_an_implausible_reading():
    case = FieldCaseDiagram.build(learned_fields(), 1e-3)
    guard = case.assistance.reading
    connections = case.diagram.connection_map()
    station, port = connections[(guard, guard.fallback_port.get_index())]
    assert port == case.rig.state_port.get_index() and station is case.rig.state_port.get_system()
