"""Position-indexed assistance wired onto a robot: F_c = F_pot + F_vel (5.6) as actuation, on
plausible readings of the end-effector state, and the passivity monitor on the port
(F_pa + F_ext, ẋ) (docs/passivity_and_safety.md, "Passivity of the discrete loop")."""

from __future__ import annotations

from dataclasses import dataclass

from pydrake.systems.primitives import Adder

from lfd_drake.learning.bounded_potential import BoundedPotential
from lfd_drake.learning.velocity_field import VelocityField
from lfd_drake.systems.controllers.potential_field_force import PotentialFieldForce
from lfd_drake.systems.controllers.velocity_field_controller import (
    TankParameters,
    VelocityFieldController,
)
from lfd_drake.systems.safety.fault_injection import SignalFault, faulted_reading
from lfd_drake.systems.safety.limits import ForceLimit, SafetyLimits
from lfd_drake.systems.safety.passivity_monitor import PassivityMonitor
from lfd_drake.systems.safety.plausibility import PlausibleReading, ReadingBounds


@dataclass
class FieldAssistance:
    potential: PotentialFieldForce
    velocity: VelocityFieldController
    monitor: PassivityMonitor | None  # None: built without one (a controller alone)
    reading: PlausibleReading
    command: object  # the task-space force → joint torque adapter


def bounded_field(potential_field, safety: SafetyLimits) -> BoundedPotential:
    """The learned potential bounded by ``safety.field_force_bound`` over the checked
    workspace (a field already bounded is kept as it is)."""
    if isinstance(potential_field, BoundedPotential):
        return potential_field
    return BoundedPotential(
        potential_field, safety.field_force_bound, safety.checked_lower, safety.checked_upper
    )


def add_field_assistance(
    builder,
    rig,
    potential_field,
    velocity_field: VelocityField,
    tank: TankParameters,
    port_force,
    limit: ForceLimit = ForceLimit(),
    safety: SafetyLimits = SafetyLimits(),
    faults: tuple[SignalFault, ...] = (),
    monitor: bool = True,
) -> FieldAssistance:
    """Potential and velocity fields on ``rig`` (with ``state_port``,
    ``plant_state_port``, ``end_effector``, ``plant``, ``time_step`` and ``command_force``,
    as a :class:`~lfd_drake.station.quanser_rig.QuanserRig` has them), reading the
    end-effector state through a plausibility check (after any injected ``faults`` of its
    position or velocity), and (unless ``monitor`` is false: the controller alone, as a robot
    would run it) the passivity monitor fed the humans' and environment's force
    ``port_force``."""
    n = velocity_field.dimension
    field = bounded_field(potential_field, safety)
    measured = faulted_reading(
        builder,
        rig.state_port,
        faults,
        {"end_effector_position": slice(0, n), "end_effector_velocity": slice(n, 2 * n)},
        "end_effector_faults",
        rig.time_step,
    )
    # Where the robot can be at all: leaving the workspace is a state of the robot (the
    # fields act there too and return it), not a fault of its position reading.
    reach_lower, reach_upper = rig.end_effector.kinematics.reachable_box()
    bounds = ReadingBounds.end_effector_state(
        reach_lower - safety.margin, reach_upper + safety.margin, safety.max_speed
    )
    reading = builder.AddNamedSystem(
        "end_effector_reading",
        PlausibleReading(
            bounds,
            safety.hold_time,
            rig.time_step,
            fallback=True,
            # checked against the plant's own joints: a wrong but plausible-looking reading
            consistency=(safety.position_consistency,) * n + (safety.velocity_consistency,) * n,
            # and against each other: a position jump its velocity does not explain
            rate=safety.velocity_consistency,
        ),
    )
    builder.Connect(measured, reading.measured_port)
    builder.Connect(rig.state_port, reading.fallback_port)  # J q̇ from the joints, un-faulted
    potential = builder.AddNamedSystem("potential_field", PotentialFieldForce(field, limit))
    velocity = builder.AddNamedSystem(
        "velocity_field", VelocityFieldController(velocity_field, tank, limit, rig.time_step)
    )
    # While a reading is faulted the joint path stands in for it: the potential acts on that
    # estimate (off only while the guard is blind, with none), the velocity field damps first
    # and does not track, and the tank books every step, so KE + U + S stays the storage.
    for system in (potential, velocity):
        builder.Connect(reading.reading_port, system.end_effector_state_port)
    builder.Connect(reading.blind_port, potential.sensor_fault_port)
    builder.Connect(reading.fault_port, velocity.sensor_fault_port)
    builder.Connect(potential.potential_port, velocity.potential_port)
    builder.Connect(potential.force_port, velocity.potential_force_port)
    total = builder.AddNamedSystem("assistance_force", Adder(2, n))
    builder.Connect(potential.force_port, total.get_input_port(0))
    builder.Connect(velocity.force_port, total.get_input_port(1))
    command = rig.command_force(builder, total.get_output_port(), limit)
    if not monitor:
        return FieldAssistance(potential, velocity, None, reading, command)
    monitor = builder.AddNamedSystem(
        "passivity_monitor",
        PassivityMonitor(
            rig.plant,
            rig.end_effector.kinematics,
            rig.time_step,
        ),
    )
    builder.Connect(rig.plant_state_port, monitor.plant_state_port)
    builder.Connect(port_force, monitor.port_force_port)
    builder.Connect(velocity.tank_level_port, monitor.tank_level_port)
    builder.Connect(potential.field_port, monitor.field_port)
    builder.Connect(potential.potential_at_port, monitor.potential_at_port)
    return FieldAssistance(potential, velocity, monitor, reading, command)
