"""What a Drake user wires into their own Diagram: the rehabilitation station (one
MultibodyPlant for any robots, with named exported ports), the rigs built on it (the Quanser
robot with its assistance, master–slave teleoperation), the robots as data, the shipped
resources, Meshcat visualisation and live tuning."""

from lfd_drake.lazy import lazy_exports

_EXPORTS = {
    "EndEffectorRobot": "lfd_drake.station.robots",
    "FieldAssistance": "lfd_drake.station.field_assistance",
    "ImpedanceAssistance": "lfd_drake.station.quanser_rig",
    "LiveTuning": "lfd_drake.station.live_tuning",
    "PhantomPremium": "lfd_drake.station.robots",
    "QuanserRehabRobot": "lfd_drake.station.robots",
    "QuanserRig": "lfd_drake.station.quanser_rig",
    "RobotDescription": "lfd_drake.station.robots",
    "Station": "lfd_drake.station.station",
    "StationRig": "lfd_drake.station.station",
    "StoppedFromMeshcat": "lfd_drake.station.live_tuning",
    "TeleoperationRig": "lfd_drake.station.teleoperation_rig",
    "TnvicAssistance": "lfd_drake.station.quanser_rig",
    "TrialVisualizer": "lfd_drake.station.visualization",
    "add_field_assistance": "lfd_drake.station.field_assistance",
    "bounded_field": "lfd_drake.station.field_assistance",
    "start_meshcat": "lfd_drake.station.visualization",
}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
