"""The thesis's elements as Drake systems, with the parameters they take.

Systems that support scalar conversion have their template too (``Tnvic_[AutoDiffXd]``); the
plain name (``Tnvic``) is the ``float`` one.
"""

from lfd_drake.systems.adversarial_patient import AdversarialForce, AdversarialPatient
from lfd_drake.systems.controllers.desired_state import DesiredStateController
from lfd_drake.systems.controllers.energy_tank import TankFlows, TankFlows_
from lfd_drake.systems.controllers.gmr_trajectory_source import (
    GmrTargetLaw,
    GmrTrajectorySource,
    GmrTrajectorySource_,
)
from lfd_drake.systems.controllers.position_controller import PidGains, TaskSpacePositionController
from lfd_drake.systems.controllers.potential_field_force import (
    PotentialFieldForce,
    PotentialFieldForce_,
    PotentialFieldForceLaw,
)
from lfd_drake.systems.controllers.tangential_normal_impedance import (
    ImpedanceLaw,
    ImpedanceParameters,
    TangentialNormalImpedance,
    TangentialNormalImpedance_,
)
from lfd_drake.systems.controllers.teleoperation import (
    DirectForceReflection,
    DirectForceReflection_,
    MasterToSlave,
    MasterToSlave_,
)
from lfd_drake.systems.controllers.tnvic import Tnvic, Tnvic_, TnvicLaw
from lfd_drake.systems.controllers.velocity_field_controller import (
    TankParameters,
    VelocityFieldController,
    VelocityFieldController_,
    VelocityFieldControllerLaw,
)
from lfd_drake.systems.environment.friction import (
    FrictionParameters,
    JointFriction,
)
from lfd_drake.systems.environment.gap_game import Gap, GapGame, GapGameMonitor
from lfd_drake.systems.environment.pick_and_place import (
    Box,
    PickAndPlaceMonitor,
    PickAndPlaceMonitor_,
)
from lfd_drake.systems.environment.walls import (
    EnvironmentDamping,
    StiffWall,
    StiffWall_,
    ViscousEnvironment,
)
from lfd_drake.systems.environment.wire_loop import WireLoopMonitor, WireLoopMonitor_
from lfd_drake.systems.humans import (
    PracticingPatient,
    PracticingPatient_,
    PracticingSpringPatient,
    PracticingSpringPatient_,
    Spring,
    SpringArrayPatient,
    SpringArrayPatient_,
    TensPatient,
    TensPatient_,
    Therapist,
    Therapist_,
    Tremor,
    TremorForce,
    TremorForce_,
    WorstCasePatient,
    WorstCasePatient_,
    recorded_patient,
)
from lfd_drake.systems.ports import StateOutputs
from lfd_drake.systems.safety.fault_injection import (
    FaultInjection,
    FaultInjection_,
    SignalFault,
)
from lfd_drake.systems.safety.limits import ForceLimit, SafetyLimits, SpeedLimit, WorkspaceBox
from lfd_drake.systems.safety.passivity_monitor import (
    PassivityMonitor,
    PassivityMonitor_,
    PassivityMonitorLaw,
)
from lfd_drake.systems.safety.plausibility import (
    Plausibility,
    PlausibleReading,
    PlausibleReading_,
    PlausibleReadingLaw,
    ReadingBounds,
)
from lfd_drake.systems.task_space import (
    CartesianForceToJointTorque,
    EndEffectorKinematics,
    EndEffectorKinematics_,
    EndEffectorState,
    EndEffectorState_,
    FrameKinematics,
)

__all__ = [
    "AdversarialForce",
    "AdversarialPatient",
    "Box",
    "CartesianForceToJointTorque",
    "DesiredStateController",
    "DirectForceReflection",
    "DirectForceReflection_",
    "EndEffectorKinematics",
    "EndEffectorKinematics_",
    "EndEffectorState",
    "EndEffectorState_",
    "EnvironmentDamping",
    "FaultInjection",
    "FaultInjection_",
    "ForceLimit",
    "FrameKinematics",
    "FrictionParameters",
    "Gap",
    "GapGame",
    "GapGameMonitor",
    "GmrTargetLaw",
    "GmrTrajectorySource",
    "GmrTrajectorySource_",
    "ImpedanceLaw",
    "ImpedanceParameters",
    "JointFriction",
    "MasterToSlave",
    "MasterToSlave_",
    "PassivityMonitor",
    "PassivityMonitor_",
    "PassivityMonitorLaw",
    "PickAndPlaceMonitor",
    "PickAndPlaceMonitor_",
    "PidGains",
    "Plausibility",
    "PlausibleReading",
    "PlausibleReading_",
    "PlausibleReadingLaw",
    "PotentialFieldForce",
    "PotentialFieldForce_",
    "PotentialFieldForceLaw",
    "ReadingBounds",
    "SafetyLimits",
    "SpeedLimit",
    "SignalFault",
    "Spring",
    "SpringArrayPatient",
    "SpringArrayPatient_",
    "StiffWall",
    "StiffWall_",
    "TangentialNormalImpedance",
    "TangentialNormalImpedance_",
    "TankParameters",
    "TaskSpacePositionController",
    "PracticingPatient",
    "PracticingPatient_",
    "PracticingSpringPatient",
    "PracticingSpringPatient_",
    "TensPatient",
    "TensPatient_",
    "Therapist",
    "Therapist_",
    "StateOutputs",
    "Tnvic",
    "Tnvic_",
    "TnvicLaw",
    "TankFlows",
    "TankFlows_",
    "Tremor",
    "TremorForce",
    "TremorForce_",
    "VelocityFieldController",
    "VelocityFieldController_",
    "VelocityFieldControllerLaw",
    "ViscousEnvironment",
    "WireLoopMonitor",
    "WireLoopMonitor_",
    "WorkspaceBox",
    "WorstCasePatient",
    "WorstCasePatient_",
    "recorded_patient",
]
