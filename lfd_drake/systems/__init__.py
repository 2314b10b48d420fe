"""The thesis's elements as Drake systems, with the parameters they take.

Systems that support scalar conversion have their template too (``Tnvic_[AutoDiffXd]``); the
plain name (``Tnvic``) is the ``float`` one.
"""

from lfd_drake.systems.environment import (
    EnvironmentDamping,
    StiffWall,
    StiffWall_,
    ViscousEnvironment,
    ViscousEnvironment_,
)
from lfd_drake.systems.fault_injection import FaultInjection, FaultInjection_, SignalFault
from lfd_drake.systems.friction import FrictionParameters, JointFriction, JointFriction_
from lfd_drake.systems.gap_game import Gap, GapGame, GapGameMonitor
from lfd_drake.systems.gmr_trajectory_source import GmrTrajectorySource, GmrTrajectorySource_
from lfd_drake.systems.humans import (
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
from lfd_drake.systems.passivity_monitor import PassivityMonitor, PassivityMonitor_
from lfd_drake.systems.pick_and_place import Box, PickAndPlaceMonitor, PickAndPlaceMonitor_
from lfd_drake.systems.plausibility import PlausibleReading, PlausibleReading_, ReadingBounds
from lfd_drake.systems.position_controller import PidGains, TaskSpacePositionController
from lfd_drake.systems.potential_field_force import PotentialFieldForce, PotentialFieldForce_
from lfd_drake.systems.safety import ForceLimit, SafetyLimits, WorkspaceBox
from lfd_drake.systems.tangential_normal_impedance import (
    ImpedanceParameters,
    TangentialNormalImpedance,
    TangentialNormalImpedance_,
)
from lfd_drake.systems.task_space import (
    CartesianForceToJointTorque,
    CartesianForceToJointTorque_,
    EndEffectorState,
    EndEffectorState_,
    FrameKinematics,
)
from lfd_drake.systems.teleoperation import (
    DirectForceReflection,
    DirectForceReflection_,
    MasterToSlave,
    MasterToSlave_,
)
from lfd_drake.systems.tnvic import Tnvic, Tnvic_
from lfd_drake.systems.velocity_field_controller import (
    TankParameters,
    VelocityFieldController,
    VelocityFieldController_,
)
from lfd_drake.systems.wire_loop import WireLoopMonitor, WireLoopMonitor_

__all__ = [
    "Box",
    "CartesianForceToJointTorque",
    "CartesianForceToJointTorque_",
    "DirectForceReflection",
    "DirectForceReflection_",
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
    "GmrTrajectorySource",
    "GmrTrajectorySource_",
    "ImpedanceParameters",
    "JointFriction",
    "JointFriction_",
    "MasterToSlave",
    "MasterToSlave_",
    "PassivityMonitor",
    "PassivityMonitor_",
    "PickAndPlaceMonitor",
    "PickAndPlaceMonitor_",
    "PidGains",
    "PlausibleReading",
    "PlausibleReading_",
    "PotentialFieldForce",
    "PotentialFieldForce_",
    "ReadingBounds",
    "SafetyLimits",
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
    "TensPatient",
    "TensPatient_",
    "Therapist",
    "Therapist_",
    "Tnvic",
    "Tnvic_",
    "Tremor",
    "TremorForce",
    "TremorForce_",
    "VelocityFieldController",
    "VelocityFieldController_",
    "ViscousEnvironment",
    "ViscousEnvironment_",
    "WireLoopMonitor",
    "WireLoopMonitor_",
    "WorkspaceBox",
    "WorstCasePatient",
    "WorstCasePatient_",
    "recorded_patient",
]
