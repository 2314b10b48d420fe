"""The chapter 3 set-up in one MultibodyPlant: the Quanser robot as the master (held by the
child) and the Phantom Premium as the slave (in the play environment), linked by
teleoperation, with the humans' forces entering by τ = Jᵀ F."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.systems.primitives import ConstantVectorSource

from lfd_drake.station.quanser_rig import configured_simulator
from lfd_drake.station.robots import PHANTOM, QUANSER, EndEffectorRobot, RobotDescription
from lfd_drake.station.station import Station, StationRig, sum_into
from lfd_drake.systems.controllers.position_controller import PidGains, TaskSpacePositionController
from lfd_drake.systems.controllers.teleoperation import DirectForceReflection, MasterToSlave
from lfd_drake.systems.safety.limits import ForceLimit
from lfd_drake.systems.task_space import CartesianForceToJointTorque, EndEffectorState

SLAVE_AXES = (0, 1, 2)


@dataclass
class TeleoperationRig(StationRig):
    """Both robots' :class:`Station` (robots ``master`` and ``slave``) and the link; the
    ports a trial connects to are attributes (``master_state_port``, ``slave_state_port``,
    ``plant_state_port``)."""

    station: Station
    master: EndEffectorRobot  # the Quanser, or the experiment's robot
    slave: EndEffectorRobot  # the Phantom
    master_state: EndEffectorState  # [x; ẋ] of the master handle (4)
    slave_state: EndEffectorState  # [x; ẋ] of the slave stylus, x–y–z (6; its plane: the port)
    link: MasterToSlave
    time_step: float
    _human_forces: dict

    @classmethod
    def add_to(
        cls,
        builder,
        offset,
        plane_height: float,
        slave_gains: PidGains,
        force_limit: ForceLimit = ForceLimit(),
        time_step: float = 1e-3,
        master: RobotDescription | None = None,
        plant_config: MultibodyPlantConfig | None = None,
        visualizer=None,
    ) -> TeleoperationRig:
        """Both robots in one plant, and the slave tracking the master in its play plane
        (3.30). ``master``: the child's robot (the Quanser when not given), welded, one
        actuator per joint, its end-effector moving in the world x–y plane. ``plant_config``:
        Drake's ``MultibodyPlantConfig`` for the plant (its ``time_step`` in place of
        ``time_step``). ``visualizer``: a ``TrialVisualizer`` to show the trial in Meshcat."""
        station = Station.add_to(
            builder,
            {"master": master or QUANSER, "slave": PHANTOM},
            time_step,
            plant_config,
            visualizer=visualizer,
            axes={"slave": SLAVE_AXES},  # one state for the slave's controller and its plane
        )
        master, slave = station.robots["master"], station.robots["slave"]
        master_state, slave_state = station.end_effector["master"], station.end_effector["slave"]
        link = builder.AddNamedSystem("master_to_slave", MasterToSlave(offset, plane_height))
        builder.Connect(station.output("master.end_effector_state"), link.master_state_port)
        slave_controller = builder.AddNamedSystem(
            "slave_controller",
            TaskSpacePositionController(
                station.plant,
                slave.end_effector,
                slave_gains,
                force_limit,
                SLAVE_AXES,
                slave.model,
                gravity_compensation=True,
                end_effector_inputs=True,
            ),
        )
        builder.Connect(station.output("plant_state"), slave_controller.GetInputPort("plant_state"))
        builder.Connect(
            station.output("slave.end_effector_state_on_axes"),
            slave_controller.GetInputPort("end_effector_state"),
        )
        builder.Connect(
            link.slave_desired_state_port, slave_controller.GetInputPort("desired_state")
        )
        builder.Connect(
            slave_controller.GetOutputPort("actuation"), station.input("slave.actuation")
        )
        forces = {"master": [], "slave": []}
        return cls(
            station, master, slave, master_state, slave_state, link, station.time_step, forces
        )

    @property
    def master_state_port(self):
        return self.station.output("master.end_effector_state")

    @property
    def slave_state_port(self):
        return self.station.output("slave.end_effector_state")

    def child_acts_on_master(self, builder, force_port) -> None:
        self._human_forces["master"].append(force_port)

    def acts_on_slave(self, builder, force_port) -> None:
        """A force in the slave's play plane (the therapist's, or the environment's)."""
        self._human_forces["slave"].append(force_port)

    def finish_human_forces(self, builder) -> None:
        """Apply the forces added above, summed on each robot (none: zero)."""
        for name, ports in self._human_forces.items():
            into = self.station.input(f"{name}.applied_force")
            if not ports:
                zero = builder.AddNamedSystem(
                    f"{name}_no_force", ConstantVectorSource(np.zeros(into.size()))
                )
                ports = [zero.get_output_port()]
            sum_into(builder, f"{name}_forces", ports, into)

    def master_passive(self, builder) -> None:
        zero = builder.AddNamedSystem(
            "master_passive",
            ConstantVectorSource(np.zeros(self.plant.num_actuators(self.master.model))),
        )
        builder.Connect(zero.get_output_port(), self.station.input("master.actuation"))

    def reflect_to_master(self, builder, slave_force_port, limit: ForceLimit = ForceLimit()):
        """Direct force reflection (fig. 3.2): the force sensed at the slave, applied by the
        master's actuators."""
        reflection = builder.AddNamedSystem("force_reflection", DirectForceReflection(limit))
        builder.Connect(slave_force_port, reflection.slave_force_port)
        torque = builder.AddNamedSystem(
            "master_reflection_torque",
            CartesianForceToJointTorque(
                self.plant,
                self.master.end_effector,
                limit,
                model_instance=self.master.model,
            ),
        )
        builder.Connect(self.plant_state_port, torque.plant_state_port)
        builder.Connect(reflection.master_force_port, torque.force_port)
        builder.Connect(torque.torque_port, self.station.input("master.actuation"))
        return reflection

    def master_position_control(self, builder, desired_state_port, gains, limit):
        """The master follows a desired [x_des; ẋ_des] (the T–N impedance's) by PID."""
        controller = builder.AddNamedSystem(
            "master_controller",
            TaskSpacePositionController(
                self.plant,
                self.master.end_effector,
                gains,
                limit,
                model_instance=self.master.model,
                end_effector_inputs=True,
            ),
        )
        builder.Connect(self.master_state_port, controller.GetInputPort("end_effector_state"))
        builder.Connect(self.plant_state_port, controller.GetInputPort("plant_state"))
        builder.Connect(desired_state_port, controller.GetInputPort("desired_state"))
        builder.Connect(
            controller.GetOutputPort("actuation"), self.station.input("master.actuation")
        )
        return controller

    def simulator(self, diagram, master_start, integrator="explicit_euler"):
        """At rest, the master at ``master_start`` and the slave at its image in the plane."""
        simulator = configured_simulator(diagram, self.time_step, integrator)
        plant_context = self.plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
        master_start = np.asarray(master_start, dtype=float)
        self.plant.SetPositions(
            plant_context, self.master.model, self.master.joint_positions_for(master_start)
        )
        slave_start = [*(master_start + self.link.offset), self.link.plane_height]
        self.plant.SetPositions(
            plant_context, self.slave.model, self.slave.joint_positions_for(slave_start)
        )
        return simulator
