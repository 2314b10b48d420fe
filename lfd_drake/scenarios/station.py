"""One rehabilitation station for any robots, the builder every experiment's rig starts from
(in a ``DiagramBuilder``, as Drake's ``MakeHardwareStation`` does for manipulation).

Each robot is data (:class:`~lfd_drake.robots.RobotDescription`: a URDF or SDFormat file or a
``package://`` URL and its end-effector frame), loaded into one MultibodyPlant configured by
Drake's ``MultibodyPlantConfig``. The station checks that each is welded with one actuator
per joint and gives each, by name, its end-effector state [x; ẋ] and kinematics (p, J, v)
from the plant: no length or base is written in Python.
"""

from __future__ import annotations

from dataclasses import dataclass

from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig

from lfd_drake.robots import EndEffectorRobot, RobotDescription
from lfd_drake.scenarios.config import drake_config_copy
from lfd_drake.systems.task_space import EndEffectorState, FrameKinematics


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


@dataclass
class Station:
    """The plant with its robots: ``robots[name]`` and ``end_effector[name]`` (the
    :class:`EndEffectorState` system, outputs ``state`` and ``kinematics``)."""

    plant: object
    scene_graph: object
    time_step: float
    robots: dict[str, EndEffectorRobot]
    end_effector: dict[str, EndEffectorState]

    @classmethod
    def add_to(
        cls,
        builder,
        robots: dict[str, RobotDescription],
        time_step: float = 1e-3,
        plant_config: MultibodyPlantConfig | None = None,
        sampled_output_ports: bool | None = None,
        state_names: dict[str, str] | None = None,
    ) -> Station:
        """The robots (by name) in one discrete plant — configured by ``plant_config``, or at
        ``time_step`` without it; ``sampled_output_ports``, when given, overrides its
        ``use_sampled_output_ports`` — and each robot's end-effector state system, named
        ``state_names[name]`` (``"{name}_state"`` by default)."""
        plant, scene_graph = AddMultibodyPlant(
            plant_configured(plant_config, time_step, sampled_output_ports), builder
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
        states = {}
        for name, robot in added.items():
            frame = robot.end_effector
            states[name] = builder.AddNamedSystem(
                names.get(name, f"{name}_state"),
                EndEffectorState(plant, frame, kinematics=FrameKinematics(plant, frame)),
            )
            builder.Connect(plant.get_state_output_port(), states[name].plant_state_port)
        return cls(plant, scene_graph, plant.time_step(), added, states)
