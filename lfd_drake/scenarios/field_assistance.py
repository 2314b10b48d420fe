"""Position-indexed assistance wired onto a robot: F_c = F_pot + F_vel (5.6) as actuation,
and the passivity monitor on the port (F_pa + F_ext, ẋ) (docs §6.5)."""

from __future__ import annotations

from dataclasses import dataclass

from pydrake.systems.primitives import Adder

from lfd_drake.learning.potential_field import PotentialField
from lfd_drake.learning.velocity_field import VelocityField
from lfd_drake.systems.passivity_monitor import PassivityMonitor
from lfd_drake.systems.potential_field_force import PotentialFieldForce
from lfd_drake.systems.safety import ForceLimit
from lfd_drake.systems.velocity_field_controller import TankParameters, VelocityFieldController


@dataclass
class FieldAssistance:
    potential: PotentialFieldForce
    velocity: VelocityFieldController
    monitor: PassivityMonitor


def add_field_assistance(
    builder,
    rig,
    potential_field: PotentialField,
    velocity_field: VelocityField,
    tank: TankParameters,
    port_force,
    limit: ForceLimit = ForceLimit(),
) -> FieldAssistance:
    """Potential and velocity fields on ``rig`` (a QuanserRig-like object with
    ``end_effector``, ``plant`` and ``command_force``), and the passivity monitor fed the
    humans' and environment's force ``port_force``."""
    n = potential_field.dimension
    potential = builder.AddNamedSystem(
        "potential_field", PotentialFieldForce(potential_field, limit)
    )
    velocity = builder.AddNamedSystem(
        "velocity_field", VelocityFieldController(velocity_field, tank, limit)
    )
    total = builder.AddNamedSystem("assistance_force", Adder(2, n))
    for i, system in enumerate((potential, velocity)):
        builder.Connect(rig.end_effector.state_port, system.end_effector_state_port)
        builder.Connect(system.force_port, total.get_input_port(i))
    rig.command_force(builder, total.get_output_port(), limit)
    monitor = builder.AddNamedSystem("passivity_monitor", PassivityMonitor(rig.plant, n))
    builder.Connect(rig.plant.get_state_output_port(), monitor.plant_state_port)
    builder.Connect(rig.end_effector.state_port, monitor.end_effector_state_port)
    builder.Connect(port_force, monitor.port_force_port)
    builder.Connect(potential.potential_port, monitor.potential_port)
    builder.Connect(velocity.tank_level_port, monitor.tank_level_port)
    return FieldAssistance(potential, velocity, monitor)
