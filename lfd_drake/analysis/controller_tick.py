"""``lfd-drake bench``'s controller tick: the assistance systems alone, run as a robot's 1 kHz
loop would run them (issue 27, item 5).

A trial is simulated once in closed loop and the robot's state [q; v] (and, for the TNVIC, the
measured patient force) recorded at every step (:func:`recorded`). The same experiment's
assistance systems (each experiment's ``bench`` module builds its own: the TNVIC chain of
chapter 4, the fields of chapter 5) are then built with no plant, no human and no passivity
monitor (:class:`ReplayRig` stands in for the station's ports) and driven by the recording, one
tick per recorded step, as a robot's loop runs (:func:`drive`): write the readings, read the
actuation to send, advance one period (the discrete updates, and the tank over the step). Fed
the same readings, the replayed controller commands what the closed loop commanded
(``tests/experiments/*/test_bench.py``).
Each tick is timed with ``time.perf_counter_ns``. Python's garbage collector runs as it would
on a robot: enabled, with its default thresholds, after ``gc.collect()`` and ``gc.freeze()``
have moved the set-up's objects out of its generations (what a runner does before its loop).
"""

from __future__ import annotations

import gc
import time

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.primitives import PassThrough

from lfd_drake.station.quanser_rig import QuanserRig
from lfd_drake.station.robots import QUANSER, EndEffectorRobot
from lfd_drake.systems.task_space import EndEffectorState


class ReplayRig(QuanserRig):
    """A :class:`QuanserRig`'s ports without its plant: ``plant_state`` is an input of the
    Diagram (the robot's joint readings, replayed), the end-effector state is computed from it
    as the station does, and the actuation is an output of the Diagram. The robot's model is
    loaded into a plant that is not simulated: its kinematics are the controllers'."""

    def __init__(self, builder, robot=None, time_step: float = 1e-3) -> None:
        plant = MultibodyPlant(time_step)
        model = EndEffectorRobot.add_to(plant, robot or QUANSER)
        plant.Finalize()
        sensors = builder.AddNamedSystem(
            "joint_readings", PassThrough(plant.num_multibody_states())
        )
        builder.ExportInput(sensors.get_input_port(), "plant_state")
        state = builder.AddNamedSystem("end_effector", EndEffectorState(plant, model.end_effector))
        builder.Connect(sensors.get_output_port(), state.plant_state_port)
        actuation = builder.AddNamedSystem("actuation", PassThrough(plant.num_actuators()))
        builder.ExportOutput(actuation.get_output_port(), "actuation")
        super().__init__(None, model, state, time_step)
        self._plant, self._sensors, self._actuation = plant, sensors, actuation

    @property
    def plant(self):
        return self._plant

    @property
    def plant_state_port(self):
        return self._sensors.get_output_port()

    @property
    def state_port(self):
        return self.end_effector.state_port

    @property
    def actuation_port(self):
        return self._actuation.get_input_port()


def recorded(simulate, force_system=None) -> dict[str, np.ndarray]:
    """Run ``simulate(probe)`` (a trial that hands its Diagram and Simulator to ``probe``) and
    record at every step (before its updates): the plant's state output [q; v]
    (``plant_state``, as the controllers read it: sampled or not, as the plant is set), the
    actuation the plant receives (``actuation``) and, with ``force_system`` (a system's name),
    that system's ``force`` output (``patient_force``)."""
    states, forces, actuation = [], [], []

    def probe(diagram, simulator):
        station = diagram.GetSubsystemByName("station")
        plant = station.GetSubsystemByName("plant")
        command = station.GetInputPort("robot.actuation")
        human = diagram.GetSubsystemByName(force_system) if force_system else None

        def record(root):
            own = plant.GetMyContextFromRoot(root)  # what the controllers read (sampled or not)
            states.append(plant.get_state_output_port().Eval(own).copy())
            actuation.append(command.Eval(station.GetMyContextFromRoot(root)))
            if human is not None:
                forces.append(human.GetOutputPort("force").Eval(human.GetMyContextFromRoot(root)))

        record(simulator.get_context())
        simulator.set_monitor(lambda root: record(root) or None)

    simulate(probe)
    found = {"plant_state": np.array(states), "actuation": np.array(actuation)}
    if forces:
        found["patient_force"] = np.array(forces)
    return found


def drive(diagram, simulator, readings: dict[str, np.ndarray], time_step: float):
    """Drive ``diagram``'s inputs from ``readings`` (name → (N, n)), one tick per row; return
    each tick's wall time (µs) and the actuation commanded at each."""
    context = simulator.get_mutable_context()
    fixed = {
        name: diagram.GetInputPort(name).FixValue(context, values[0])
        for name, values in readings.items()
    }
    actuation = diagram.GetOutputPort("actuation")
    simulator.Initialize()
    count = min(len(values) for values in readings.values())
    ticks, commanded = np.empty(count), np.empty((count, actuation.size()))
    gc.collect()
    gc.freeze()
    try:
        for k in range(count):
            start = time.perf_counter_ns()
            for name, port in fixed.items():
                port.GetMutableData().set_value(readings[name][k])
            commanded[k] = actuation.Eval(context)
            simulator.AdvanceTo((k + 1) * time_step)
            ticks[k] = (time.perf_counter_ns() - start) / 1e3
    finally:
        gc.unfreeze()
    return ticks, commanded


def percentiles(ticks: np.ndarray) -> dict[str, float]:
    """Median, 99th and 99.9th percentiles and the maximum of ``ticks`` (µs)."""
    return {
        "median": float(np.median(ticks)),
        "99th percentile": float(np.percentile(ticks, 99.0)),
        "99.9th percentile": float(np.percentile(ticks, 99.9)),
        "maximum": float(np.max(ticks)),
    }
