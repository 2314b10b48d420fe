"""The chapter 5 assistance reads the end-effector state through the plausibility guard, with
the station's own (un-faulted) joint-path state as the guard's stand-in."""

from lfd_drake.analysis.campaign import FieldCaseDiagram, learned_fields


def test_the_guard_stands_in_the_stations_state_for_an_implausible_reading():
    case = FieldCaseDiagram.build(learned_fields(), 1e-3)
    guard = case.assistance.reading
    connections = case.diagram.connection_map()
    station, port = connections[(guard, guard.fallback_port.get_index())]
    assert port == case.rig.state_port.get_index() and station is case.rig.state_port.get_system()


def test_leaving_the_workspace_is_a_state_of_the_robot_and_the_fields_bring_it_back():
    """A stiff pull drags the robot 8 cm beyond the checked workspace box and lets go: no
    reading is a fault (the robot can be there), the potential field pulls back all along,
    and the robot is back inside the box with the fault count still 0."""
    import numpy as np

    from lfd_drake.systems.adversarial_patient import AdversarialForce
    from lfd_drake.systems.controllers.velocity_field_controller import TankParameters
    from lfd_drake.systems.safety.limits import SafetyLimits

    fields = learned_fields()
    case = FieldCaseDiagram.build(fields, 1e-3)
    upper_y = SafetyLimits().checked_upper[1]
    pull = AdversarialForce("spring", anchor=np.array([0.0, upper_y + 0.08]), stiffness=400.0)
    simulator = case.rig.simulator(case.diagram, fields[0].samples[50], "runge_kutta2")
    root = simulator.get_mutable_context()
    patient_context = case.patient.GetMyMutableContextFromRoot(root)
    velocity_context = case.assistance.velocity.GetMyMutableContextFromRoot(root)
    case.assistance.velocity.set_initial_level(velocity_context, TankParameters().initial_level)
    case.patient.set_parameters(patient_context, pull)
    simulator.AdvanceTo(1.5)
    case.patient.set_parameters(patient_context, AdversarialForce())  # lets go
    simulator.AdvanceTo(4.0)
    context = simulator.get_context()
    logs = {key: log.FindLog(context).data().T for key, log in case.logs.items()}
    position, fault = logs["state"][:, :2], logs["fault"][:, 0]
    outside = position[:, 1] > upper_y
    assert outside.sum() > 500  # over half a second beyond the box
    assert np.all(fault == 0.0)
    pulling_back = logs["potential_force"][outside, 1]
    assert np.all(pulling_back < -1.0)  # the field acts out there, towards the path
    assert position[-1, 1] < upper_y  # and has brought the robot back
