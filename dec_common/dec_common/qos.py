"""QoS profiles shared by every pepper-tour node."""
from typing import Optional

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data

#: camera images, audio, laser, joint states: newest data wins, lost samples are not resent
SENSOR_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=5,
                        reliability=ReliabilityPolicy.BEST_EFFORT, durability=DurabilityPolicy.VOLATILE)

#: reliable sensor stream (joint_states, odometry: consumers that must not miss a sample)
RELIABLE_SENSOR_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                                 reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)

#: commands and events (joint angles, cmd_vel, speech, tour events): every message matters
COMMAND_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                         reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)

#: latched state (map, current mode): late joiners get the last value
LATCHED_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                         reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)

#: the registry's profile names (config/interfaces.yaml, field qos)
PROFILES = {"sensor": SENSOR_QOS, "reliable_sensor": RELIABLE_SENSOR_QOS, "command": COMMAND_QOS,
            "latched": LATCHED_QOS}


def profile(name: str, depth: Optional[int] = None) -> QoSProfile:
    """The QoS profile of a registry name, with another history depth when given."""
    base = PROFILES[name]
    if depth is None:
        return base
    return QoSProfile(history=base.history, depth=depth, reliability=base.reliability,
                      durability=base.durability)


__all__ = ["SENSOR_QOS", "RELIABLE_SENSOR_QOS", "COMMAND_QOS", "LATCHED_QOS", "PROFILES", "profile",
           "qos_profile_sensor_data"]
