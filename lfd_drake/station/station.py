"""One rehabilitation station for any robots, the sub-Diagram every experiment's rig starts
from (Drake's ``MakeHardwareStation`` idiom: a Diagram with named exported ports).

Each robot is data (:class:`~lfd_drake.station.robots.RobotDescription`: a URDF or SDFormat file or
a ``package://`` URL and its end-effector frame), loaded into one MultibodyPlant configured by
Drake's ``MultibodyPlantConfig``. The station checks that each is welded with one actuator per joint
and gives each, by name, its end-effector state [x; ẋ] and kinematics (p, J, v) from the plant: no
length or base is written in Python. Its ports, for a robot named ``r``:

- inputs ``r.actuation`` (the robot's actuators) and ``r.applied_force`` (a task-space force
  on its end effector, world frame, N: the humans' and the environment's, applied by τ = Jᵀ F);
- outputs ``r.end_effector_state`` [x; ẋ], ``r.end_effector_kinematics`` (p, J, v),
  ``r.joint_state`` [q; q̇], and ``plant_state``, ``query_object`` (for visualizers) and,
  with joint friction, ``friction_power`` (q̇ᵀτ_f, W).
"""

from __future__ import annotations

from dataclasses import dataclass

from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder

from lfd_drake.io.config_file import drake_config_copy
from lfd_drake.station.robots import EndEffectorRobot, RobotDescription
from lfd_drake.systems.environment.friction import FrictionParameters, JointFriction
from lfd_drake.systems.ports import selector
from lfd_drake.systems.task_space import (
    PLANE,
    CartesianForceToJointTorque,
    EndEffectorKinematics,
    EndEffectorState,
    FrameKinematics,
)


def plant_configured(
    plant_config: MultibodyPlantConfig | None,
    time_step: float,
    sampled_output_ports: bool | None = None,
) -> MultibodyPlantConfig:
    """A copy of ``plant_config`` (a default one at ``time_step`` without it), with
    ``use_sampled_output_ports`` set when ``sampled_output_ports`` is given."""
    if plant_config is None:
        configured = MultibodyPlantConfig(time_step=time_step)
    else:
        configured = drake_config_copy(plant_config)
    if sampled_output_ports is not None:
        configured.use_sampled_output_ports = sampled_output_ports
    return configured


def sum_into(builder, name: str, ports, into):
    """Connect the sum of ``ports`` (an Adder named ``name`` for more than one) into the input
    port ``into``; return the port carrying that sum."""
    if len(ports) == 1:
        builder.Connect(ports[0], into)
        return ports[0]
    total = builder.AddNamedSystem(name, Adder(len(ports), into.size()))
    for i, port in enumerate(ports):
        builder.Connect(port, total.get_input_port(i))
    builder.Connect(total.get_output_port(), into)
    return total.get_output_port()


def _plane_part(builder, name: str, axes: tuple[int, ...], state_port):
    """[x₁, x₂; ẋ₁, ẋ₂] of a state [p; ṗ] on ``axes``, split off in C++."""
    if not set(PLANE) <= set(axes):
        raise ValueError(f"axes[{name!r}] must hold the plane's axes {PLANE}, got {axes}")
    n, rows = len(axes), [axes.index(a) for a in PLANE]
    plane = builder.AddNamedSystem(
        f"{name}_plane_state", selector([2 * n], [[(0, i) for i in rows + [n + r for r in rows]]])
    )
    builder.Connect(state_port, plane.get_input_port(0))
    return plane.get_output_port(0)


@dataclass
class Station:
    """The station sub-Diagram (``diagram``, named ``station``) and what is inside it:
    ``plant``, ``scene_graph``, ``robots[name]``, ``end_effector[name]`` (the
    :class:`EndEffectorState` system, to read in a Context) and ``friction`` (the
    :class:`JointFriction` system, or None)."""

    diagram: object
    plant: object
    scene_graph: object
    time_step: float
    robots: dict[str, EndEffectorRobot]
    end_effector: dict[str, EndEffectorState]
    friction: JointFriction | None = None

    @classmethod
    def add_to(
        cls,
        builder,
        robots: dict[str, RobotDescription],
        time_step: float = 1e-3,
        plant_config: MultibodyPlantConfig | None = None,
        sampled_output_ports: bool | None = None,
        state_names: dict[str, str] | None = None,
        friction: FrictionParameters | None = None,
        visualizer=None,
        axes: dict[str, tuple[int, ...]] | None = None,
    ) -> Station:
        """The robots (by name) in one discrete plant — configured by ``plant_config``, or at
        ``time_step`` without it; ``sampled_output_ports``, when given, overrides its
        ``use_sampled_output_ports`` — each with its end-effector state system (named
        ``state_names[name]``, ``"{name}_state"`` by default) and its applied-force path;
        with ``friction``, a :class:`JointFriction` on every joint (the f(ẋ) of (5.1)); with
        a ``visualizer`` (a :class:`~lfd_drake.station.visualization.TrialVisualizer`), its
        Drake ``VisualizationConfig`` applied to the plant. ``axes[name]``: the world axes a
        robot's end-effector state system is on (x–y unless given; the Phantom's controller
        needs x–y–z): its ``{name}.end_effector_state`` output is still the x–y part, split
        off in C++, and ``{name}.end_effector_state_on_axes`` the whole, so one Python call per
        step serves both. The station is added to ``builder`` as one sub-Diagram named
        ``station``."""
        inner = DiagramBuilder()
        plant, scene_graph = AddMultibodyPlant(
            plant_configured(plant_config, time_step, sampled_output_ports), inner
        )
        added = {name: EndEffectorRobot.add_to(plant, robot) for name, robot in robots.items()}
        plant.Finalize()
        for name, robot in added.items():
            joints, actuators = plant.num_velocities(robot.model), plant.num_actuators(robot.model)
            if joints != actuators:
                raise ValueError(
                    f"robot.model ({name}, {robots[name].model}): {joints} joint velocities but "
                    f"{actuators} actuators; a welded robot with one actuator per joint is "
                    "needed (a URDF <transmission> per joint)"
                )
        names = state_names or {}
        states, torques = {}, []
        for name, robot in added.items():
            frame = robot.end_effector
            kinematics = FrameKinematics(plant, frame)
            on_axes = tuple((axes or {}).get(name, PLANE))
            state = inner.AddNamedSystem(
                names.get(name, f"{name}_state"),
                EndEffectorState(plant, frame, on_axes, kinematics if on_axes == PLANE else None),
            )
            at_state = inner.AddNamedSystem(
                f"{name}_kinematics", EndEffectorKinematics(plant, frame, kinematics=kinematics)
            )
            torque = inner.AddNamedSystem(
                f"{name}_applied_torque",
                CartesianForceToJointTorque(plant, frame, limit=None, kinematics=kinematics),
            )
            for system in (state, at_state, torque):
                inner.Connect(plant.get_state_output_port(), system.plant_state_port)
            inner.ExportInput(plant.get_actuation_input_port(robot.model), f"{name}.actuation")
            inner.ExportInput(torque.force_port, f"{name}.applied_force")
            plane_state = state.state_port
            if on_axes != PLANE:
                inner.ExportOutput(state.state_port, f"{name}.end_effector_state_on_axes")
                plane_state = _plane_part(inner, name, on_axes, state.state_port)
            inner.ExportOutput(plane_state, f"{name}.end_effector_state")
            inner.ExportOutput(at_state.kinematics_port, f"{name}.end_effector_kinematics")
            inner.ExportOutput(plant.get_state_output_port(robot.model), f"{name}.joint_state")
            states[name] = state
            torques.append(torque.torque_port)
        joint_friction = None
        if friction is not None:
            joint_friction = inner.AddNamedSystem(
                "joint_friction", JointFriction.for_plant(plant, friction)
            )
            inner.Connect(plant.get_state_output_port(), joint_friction.plant_state_port)
            inner.ExportOutput(joint_friction.power_port, "friction_power")
            torques.append(joint_friction.torque_port)
        sum_into(
            inner, "applied_torques", torques, plant.get_applied_generalized_force_input_port()
        )
        if visualizer is not None:
            visualizer.apply(inner, plant, scene_graph)
        inner.ExportOutput(plant.get_state_output_port(), "plant_state")
        inner.ExportOutput(scene_graph.get_query_output_port(), "query_object")
        diagram = builder.AddNamedSystem("station", inner.Build())
        return cls(diagram, plant, scene_graph, plant.time_step(), added, states, joint_friction)

    def input(self, name: str):
        """The station's input port ``name`` (the module's list)."""
        return self._port(name, self.diagram.num_input_ports(), self.diagram.get_input_port)

    def output(self, name: str):
        """The station's output port ``name`` (the module's list)."""
        return self._port(name, self.diagram.num_output_ports(), self.diagram.get_output_port)

    def _port(self, name, count, get):
        ports = [get(i) for i in range(count)]
        for port in ports:
            if port.get_name() == name:
                return port
        known = ", ".join(port.get_name() for port in ports)
        raise KeyError(f"the station has no port {name!r}; it has: {known}")


class StationRig:
    """Mixin for a rig built on a :class:`Station` (its ``station`` attribute): the plant,
    the scene graph and the station's robot-independent ports."""

    station: Station

    @property
    def plant(self):
        return self.station.plant

    @property
    def scene_graph(self):
        return self.station.scene_graph

    @property
    def plant_state_port(self):
        return self.station.output("plant_state")

    @property
    def query_object_port(self):
        """SceneGraph's query object, for a visualizer."""
        return self.station.output("query_object")
