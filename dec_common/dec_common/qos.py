"""QoS profiles shared by every pepper-tour node."""
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy,
                       qos_profile_sensor_data)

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

__all__ = ["SENSOR_QOS", "RELIABLE_SENSOR_QOS", "COMMAND_QOS", "LATCHED_QOS", "qos_profile_sensor_data"]
