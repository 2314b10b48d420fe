"""A campaign of seeded adversarial patients on the chapter 5 loop (the Quanser robot, the
bounded potential field, the velocity field and its tank), at 0.5, 1 and 2 ms.

The energy is booked here, independently of the monitor: from the logged plant state and the
logged force of the humans and the environment, W_k = (J(q_k)ᵀ F_k)ᵀ (q_k+1 − q_k), and
V_k = kinetic energy (the plant's) + U_b(x_k) + S_k. Passivity is Σ W ≥ V_k − V_0 up to the
first step at which a reading left its stated bounds (a fault: from then on the loop holds its
safe output, and the claim is safety, checked separately: finite states, bounded speed).
"""

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import LogVectorOutput

from lfd_drake.learning.arc_length import resample_by_arc_length
from lfd_drake.learning.potential_field import PotentialFieldParameters, learn_potential_field
from lfd_drake.learning.velocity_field import VelocityField
from lfd_drake.scenarios.field_assistance import add_field_assistance, bounded_field
from lfd_drake.scenarios.quanser_rig import QuanserRig
from lfd_drake.systems.environment import ViscousEnvironment
from lfd_drake.systems.safety import SafetyLimits
from lfd_drake.systems.velocity_field_controller import TankParameters

STEPS = (5e-4, 1e-3, 2e-3)
CASES_PER_STEP = int(__import__("os").environ.get("CAMPAIGN_CASES", 100))
DURATION = 0.6  # s per case
ROUNDING = 1e-9  # J: the bookkeeping is exact; what is left is floating-point rounding
KINDS = ("multisine", "impulses", "push", "bang_bang", "spring", "far_start")


class AdversarialPatient(LeafSystem):
    """One seeded nasty patient: a force on the end effector (N, world)."""

    def __init__(self, kind: str, rng: np.random.Generator, path: np.ndarray):
        super().__init__()
        self.kind = kind
        direction = rng.normal(size=2)
        self.direction = direction / np.linalg.norm(direction)
        if kind == "multisine":  # up to 20 N in all and 15 Hz
            self.amplitude = rng.uniform(0.0, 20.0 / 4, size=(4, 2))
            self.frequency = rng.uniform(0.5, 15.0, size=4)
            self.phase = rng.uniform(0.0, 2 * np.pi, size=4)
        elif kind == "impulses":  # 150 N for 1–5 ms at random times
            self.times = np.sort(rng.uniform(0.0, DURATION, size=3))
            self.widths = rng.uniform(1e-3, 5e-3, size=3)
            self.peak = rng.uniform(50.0, 150.0)
        elif kind == "push":  # against the limits: 25–60 N away from the path
            self.magnitude = rng.uniform(25.0, 60.0)
        elif kind == "bang_bang":  # ±20 N switched at random
            self.switches = np.sort(rng.uniform(0.0, DURATION, size=8))
            self.magnitude = rng.uniform(5.0, 20.0)
        elif kind == "spring":  # a stiff spring to a point off the path
            self.anchor = path[rng.integers(len(path))] + rng.uniform(0.03, 0.1) * self.direction
            self.stiffness = rng.uniform(300.0, 2000.0)
        self.state_port = self.DeclareVectorInputPort("end_effector_state", 4)
        self.DeclareVectorOutputPort("force", 2, self._calc)

    def _calc(self, context, output):
        t = context.get_time()
        if self.kind == "multisine":
            force = np.sin(2 * np.pi * self.frequency * t + self.phase) @ self.amplitude
        elif self.kind == "impulses":
            on = np.any((self.times <= t) & (t < self.times + self.widths))
            force = self.peak * self.direction * float(on)
        elif self.kind == "push":
            force = self.magnitude * self.direction
        elif self.kind == "bang_bang":
            sign = 1.0 if np.searchsorted(self.switches, t) % 2 == 0 else -1.0
            force = sign * self.magnitude * self.direction
        elif self.kind == "spring":
            x = self.state_port.Eval(context)[:2]
            force = self.stiffness * (self.anchor - x)
        else:
            force = np.zeros(2)
        output.SetFromVector(force)


@pytest.fixture(scope="module")
def loop_fields(reach):
    demo = reach()
    potential = learn_potential_field([demo], PotentialFieldParameters(samples=100))
    velocity = VelocityField.from_demonstrations([resample_by_arc_length(demo, 100)], 0.02, 0.03)
    return bounded_field(potential, SafetyLimits()), velocity


def run_case(fields, seed: int, time_step: float):
    rng = np.random.default_rng(seed)
    kind = KINDS[seed % len(KINDS)]
    potential, velocity = fields
    path = potential.samples
    start = path[rng.integers(len(path))] + rng.normal(0.0, 0.005, size=2)
    if kind == "far_start":
        start = path[rng.integers(len(path))] + rng.uniform(0.05, 0.12) * np.array([0.0, 1.0])
    tank = TankParameters(
        tangential_damping=rng.uniform(0.0, 40.0),
        normal_damping=rng.uniform(0.0, 40.0),
        capacity=2.0,
        initial_level=rng.uniform(0.0, 2.0),
    )
    builder = DiagramBuilder()
    rig = QuanserRig.add_to(builder, time_step, sampled_output_ports=False)
    patient = builder.AddSystem(AdversarialPatient(kind, rng, path))
    builder.Connect(rig.end_effector.state_port, patient.state_port)
    environment = builder.AddSystem(ViscousEnvironment(rng.uniform(0.0, 10.0)))
    builder.Connect(rig.end_effector.state_port, environment.end_effector_state_port)
    port = rig.connect_human_forces(builder, patient.get_output_port(), environment.force_port)
    assistance = add_field_assistance(builder, rig, potential, velocity, tank, port)
    logs = {
        "plant": LogVectorOutput(rig.plant.get_state_output_port(), builder, time_step),
        "force": LogVectorOutput(port, builder, time_step),
        "tank": LogVectorOutput(assistance.velocity.tank_level_port, builder, time_step),
        "fault": LogVectorOutput(assistance.reading.fault_port, builder, time_step),
        "state": LogVectorOutput(rig.end_effector.state_port, builder, time_step),
        "monitor": LogVectorOutput(assistance.monitor.energy_port, builder, time_step),
        "command": LogVectorOutput(assistance.command.torque_port, builder, time_step),
        "potential_force": LogVectorOutput(assistance.potential.force_port, builder, time_step),
        "velocity_force": LogVectorOutput(assistance.velocity.force_port, builder, time_step),
    }
    simulator = rig.simulator(builder.Build(), start, "runge_kutta2")
    simulator.AdvanceTo(DURATION)
    context = simulator.get_context()
    data = {key: log.FindLog(context).data().T for key, log in logs.items()}
    return kind, rig, data, tank


def independent_margin(rig, potential, data):
    """min_k Σ W − (V_k − V_0) up to the first fault, booked from the logs alone."""
    plant, kinematics = rig.plant, rig.end_effector.kinematics
    plant_context = plant.CreateDefaultContext()
    states, forces, tank = data["plant"], data["force"], data["tank"][:, 0]
    faulted = np.flatnonzero(data["fault"][:, 0] > 0.0)
    end = int(faulted[0]) if len(faulted) else len(states)
    work, margins, initial = 0.0, [0.0], None
    for k in range(end):
        plant.SetPositionsAndVelocities(plant_context, states[k])
        position, jacobian, _ = kinematics.at(states[k])
        storage = plant.CalcKineticEnergy(plant_context) + potential.potential(position) + tank[k]
        if initial is None:
            initial = storage
        else:
            margins.append(work - (storage - initial))
        if k + 1 < end:
            work += float((jacobian.T @ forces[k]) @ (states[k + 1][:2] - states[k][:2]))
    return min(margins), end


@pytest.mark.slow
@pytest.mark.parametrize("time_step", STEPS)
def test_campaign_of_adversarial_patients(loop_fields, time_step):
    worst, tank_range = [], [np.inf, -np.inf]
    for case in range(CASES_PER_STEP):
        seed = int(1000 * time_step * 1e3) + case
        kind, rig, data, tank = run_case(loop_fields, seed, time_step)
        assert np.all(np.isfinite(data["tank"])) and np.all(np.isfinite(data["monitor"]))
        level = data["tank"][:, 0]
        tank_range = [min(tank_range[0], level.min()), max(tank_range[1], level.max())]
        assert level.min() >= -1e-9 and level.max() <= tank.capacity + 1e-9, (kind, seed)
        margin, _ = independent_margin(rig, loop_fields[0], data)
        worst.append((margin, kind, seed))
        assert margin >= -ROUNDING, (kind, seed, margin)
        # The delivered assistance stays within the 40 N limit without the last clamp.
        assistance = data["potential_force"] + data["velocity_force"]
        assert np.linalg.norm(assistance, axis=1).max() <= 40.0 + 1e-9, (kind, seed)
    assert min(worst)[0] >= -ROUNDING
    assert tank_range[1] > tank_range[0]  # the tank did move: the campaign exercised it
