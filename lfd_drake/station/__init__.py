"""What a Drake user wires into their own Diagram: the rehabilitation station (one
MultibodyPlant for any robots, with named exported ports), the rigs built on it (the Quanser
robot with its assistance, master–slave teleoperation), the robots as data, the shipped
resources, Meshcat visualisation and live tuning."""

from lfd_drake.station.field_assistance import FieldAssistance, add_field_assistance, bounded_field
from lfd_drake.station.live_tuning import LiveTuning, StoppedFromMeshcat
from lfd_drake.station.quanser_rig import ImpedanceAssistance, QuanserRig, TnvicAssistance
from lfd_drake.station.robots import (
    EndEffectorRobot,
    PhantomPremium,
    QuanserRehabRobot,
    RobotDescription,
)
from lfd_drake.station.station import Station, StationRig
from lfd_drake.station.teleoperation_rig import TeleoperationRig
from lfd_drake.station.visualization import TrialVisualizer, start_meshcat

__all__ = [
    "EndEffectorRobot",
    "FieldAssistance",
    "ImpedanceAssistance",
    "LiveTuning",
    "PhantomPremium",
    "QuanserRehabRobot",
    "QuanserRig",
    "RobotDescription",
    "Station",
    "StationRig",
    "StoppedFromMeshcat",
    "TeleoperationRig",
    "TnvicAssistance",
    "TrialVisualizer",
    "add_field_assistance",
    "bounded_field",
    "start_meshcat",
]
