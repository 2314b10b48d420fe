"""The chapter 3 set-up in one MultibodyPlant: the Quanser robot as the master (held by the
child) and the Phantom Premium as the slave (in the play environment), linked by
teleoperation, with the humans' forces entering by τ = Jᵀ F."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.systems.primitives import Adder, ConstantVectorSource

from lfd_drake.robots import PHANTOM, QUANSER, EndEffectorRobot, RobotDescription
from lfd_drake.scenarios.quanser_rig import configured_simulator
from lfd_drake.scenarios.station import Station
from lfd_drake.systems.position_controller import PidGains, TaskSpacePositionController
from lfd_drake.systems.safety import ForceLimit
from lfd_drake.systems.task_space import CartesianForceToJointTorque, EndEffectorState
from lfd_drake.systems.teleoperation import DirectForceReflection, MasterToSlave

SLAVE_AXES = (0, 1, 2)


@dataclass
class TeleoperationRig:
    plant: object
    scene_graph: object
    master: EndEffectorRobot  # the Quanser, or the experiment's robot
    slave: EndEffectorRobot  # the Phantom
    master_state: EndEffectorState  # [x; ẋ] of the master handle (4)
    slave_state: EndEffectorState  # [x; ẋ] of the slave stylus in its play plane (4)
    link: MasterToSlave
    time_step: float
    _human_torques: list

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
    ) -> TeleoperationRig:
        """Both robots in one plant, and the slave tracking the master in its play plane
        (3.30). ``master``: the child's robot (the Quanser when not given), welded, one
        actuator per joint, its end-effector moving in the world x–y plane. ``plant_config``:
        Drake's ``MultibodyPlantConfig`` for the plant (its ``time_step`` in place of
        ``time_step``)."""
        station = Station.add_to(
            builder, {"master": master or QUANSER, "slave": PHANTOM}, time_step, plant_config
        )
        plant, scene_graph, time_step = station.plant, station.scene_graph, station.time_step
        master, slave = station.robots["master"], station.robots["slave"]
        master_state, slave_state = station.end_effector["master"], station.end_effector["slave"]
        link = builder.AddNamedSystem("master_to_slave", MasterToSlave(offset, plane_height))
        builder.Connect(master_state.state_port, link.master_state_port)
        slave_controller = builder.AddNamedSystem(
            "slave_controller",
            TaskSpacePositionController(
                plant,
                slave.end_effector,
                slave_gains,
                force_limit,
                SLAVE_AXES,
                slave.model,
                gravity_compensation=True,
            ),
        )
        builder.Connect(plant.get_state_output_port(), slave_controller.GetInputPort("plant_state"))
        builder.Connect(
            link.slave_desired_state_port, slave_controller.GetInputPort("desired_state")
        )
        builder.Connect(
            slave_controller.GetOutputPort("actuation"),
            plant.get_actuation_input_port(slave.model),
        )
        return cls(
            plant, scene_graph, master, slave, master_state, slave_state, link, time_step, []
        )

    def _human_torque(self, builder, state, force_port):
        torque = builder.AddSystem(
            CartesianForceToJointTorque(
                self.plant, state.kinematics.frame, limit=None, shared_kinematics=True
            )
        )
        builder.Connect(self.plant.get_state_output_port(), torque.plant_state_port)
        builder.Connect(state.kinematics_port, torque.kinematics_port)
        builder.Connect(force_port, torque.force_port)
        self._human_torques.append(torque.torque_port)

    def child_acts_on_master(self, builder, force_port) -> None:
        self._human_torque(builder, self.master_state, force_port)

    def acts_on_slave(self, builder, force_port) -> None:
        """A force in the slave's play plane (the therapist's, or the environment's)."""
        self._human_torque(builder, self.slave_state, force_port)

    def finish_human_forces(self, builder) -> None:
        """Sum every force added above into the plant's applied generalized force."""
        nv = self.plant.num_velocities()
        total = builder.AddNamedSystem("human_forces", Adder(len(self._human_torques), nv))
        for i, port in enumerate(self._human_torques):
            builder.Connect(port, total.get_input_port(i))
        builder.Connect(
            total.get_output_port(), self.plant.get_applied_generalized_force_input_port()
        )

    def master_passive(self, builder) -> None:
        zero = builder.AddNamedSystem(
            "master_passive",
            ConstantVectorSource(np.zeros(self.plant.num_actuators(self.master.model))),
        )
        builder.Connect(
            zero.get_output_port(), self.plant.get_actuation_input_port(self.master.model)
        )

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
                shared_kinematics=True,
            ),
        )
        builder.Connect(self.plant.get_state_output_port(), torque.plant_state_port)
        builder.Connect(self.master_state.kinematics_port, torque.kinematics_port)
        builder.Connect(reflection.master_force_port, torque.force_port)
        builder.Connect(torque.torque_port, self.plant.get_actuation_input_port(self.master.model))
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
        builder.Connect(self.master_state.state_port, controller.GetInputPort("end_effector_state"))
        builder.Connect(self.master_state.kinematics_port, controller.GetInputPort("kinematics"))
        builder.Connect(desired_state_port, controller.GetInputPort("desired_state"))
        builder.Connect(
            controller.GetOutputPort("actuation"),
            self.plant.get_actuation_input_port(self.master.model),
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
