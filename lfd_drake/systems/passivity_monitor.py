"""Passivity checked by simulation (thesis 5.28–5.31; docs §6.5).

Integrates the port power ẋᵀ(F_pa + F_ext) as continuous state W and evaluates the storage
V = ½ ẋᵀMẋ (the plant's kinetic energy) + U(x) + S. Passivity is W(t) ≥ V(t) − V(0): the
output ``margin`` = W − (V − V(0)) must stay ≥ −tol.
"""

from __future__ import annotations

from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import BasicVector, LeafSystem


class PassivityMonitor(LeafSystem):
    """Inputs ``plant_state``, ``end_effector_state`` [x; ẋ] (2n), ``port_force``
    F_pa + F_ext (n), ``potential`` U (1), ``tank_level`` S (1).
    Output ``energy`` = [V, W, margin] (J)."""

    def __init__(self, plant: MultibodyPlant, dimension: int) -> None:
        super().__init__()
        self._plant = plant
        self._plant_context = plant.CreateDefaultContext()
        self._n = dimension
        self.plant_state_port = self.DeclareVectorInputPort(
            "plant_state", plant.num_multibody_states()
        )
        self.end_effector_state_port = self.DeclareVectorInputPort(
            "end_effector_state", 2 * dimension
        )
        self.port_force_port = self.DeclareVectorInputPort("port_force", dimension)
        self.potential_port = self.DeclareVectorInputPort("potential", 1)
        self.tank_level_port = self.DeclareVectorInputPort("tank_level", 1)
        self.DeclareContinuousState(1)  # W = ∫ ẋᵀ(F_pa + F_ext) dt
        self._initial = self.DeclareDiscreteState(1)  # V(0)
        self.DeclareInitializationDiscreteUpdateEvent(self._latch_initial_storage)
        self.energy_port = self.DeclareVectorOutputPort(
            "energy",
            3,
            self._calc_energy,
            prerequisites_of_calc={self.all_input_ports_ticket(), self.all_state_ticket()},
        )

    def storage(self, context) -> float:
        """V = kinetic energy + U + S."""
        self._plant.SetPositionsAndVelocities(
            self._plant_context, self.plant_state_port.Eval(context)
        )
        kinetic = self._plant.CalcKineticEnergy(self._plant_context)
        return float(
            kinetic + self.potential_port.Eval(context)[0] + self.tank_level_port.Eval(context)[0]
        )

    def _latch_initial_storage(self, context, discrete_state) -> None:
        discrete_state.get_mutable_vector(self._initial).SetAtIndex(0, self.storage(context))

    def DoCalcTimeDerivatives(self, context, derivatives) -> None:  # noqa: N802 (Drake's name)
        velocity = self.end_effector_state_port.Eval(context)[self._n :]
        derivatives.get_mutable_vector().SetAtIndex(
            0, float(velocity @ self.port_force_port.Eval(context))
        )

    def _calc_energy(self, context, output: BasicVector) -> None:
        storage = self.storage(context)
        work = context.get_continuous_state_vector().GetAtIndex(0)
        initial = context.get_discrete_state(self._initial).GetAtIndex(0)
        output.SetFromVector([storage, work, work - (storage - initial)])
