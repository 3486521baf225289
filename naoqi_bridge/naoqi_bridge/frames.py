"""The robot's coordinate frames as the bridge publishes them on tf (no rclpy).

One tree, rooted at ``odom`` (``map`` -> ``odom`` comes from localization)::

    odom -> base_footprint                       wheel odometry, at the odometry rate
    base_footprint -> base_link                  the torso (Pepper's URDF root); moves with HipRoll, HipPitch
                                                 and KneePitch
    base_link -> Head                            the neck; moves with HeadYaw and HeadPitch
    Head -> CameraTop_frame -> CameraTop_optical_frame          fixed mounts (dec_common.pepper_body)
    Head -> CameraBottom_frame -> CameraBottom_optical_frame
    Head -> CameraDepth_frame -> CameraDepth_optical_frame
    Head -> camera_link -> camera_color_optical_frame           a RealSense on the head, where the top camera is

The dynamic part (``joint_frames``) is published from the joint states at ``tf_rate``, the mounts once on
tf_static (``mount_frames``). The laser scan is given in ``base_footprint`` (naoqi_driver's convention for
Pepper's three segments combined), so the laser needs no frame of its own. Body frames: x forward, y left,
z up; optical frames: x right, y down, z along the optical axis (REP 103).
"""
from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from dec_common import pepper_body
from dec_common.transforms import Transform

FrameEdge = tuple[str, str, Transform]        # parent, child, parent_T_child

#: body (x forward, y left, z up) -> optical (x right, y down, z forward)
BODY_T_OPTICAL = Transform((0.0, 0.0, 0.0), (-0.5, 0.5, -0.5, 0.5))

#: camera mounts on Head: (body frame, optical frame, pepper_body camera whose mount it is)
CAMERA_MOUNTS = (("CameraTop_frame", "CameraTop_optical_frame", "top"),
                 ("CameraBottom_frame", "CameraBottom_optical_frame", "bottom"),
                 ("CameraDepth_frame", "CameraDepth_optical_frame", "depth"),
                 ("camera_link", "camera_color_optical_frame", "top"))


def rotation_quaternion(r: np.ndarray) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a 3 x 3 rotation matrix."""
    m = np.asarray(r, dtype=float)
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0.0:
        s = 2.0 * np.sqrt(trace + 1.0)
        q = ((m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s)
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = (0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s)
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = ((m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s)
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = ((m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s, (m[1, 0] - m[0, 1]) / s)
    q = np.asarray(q, dtype=float)
    q /= np.linalg.norm(q)
    return tuple(float(v) for v in q)


def _transform(position: np.ndarray, rotation: np.ndarray) -> Transform:
    return Transform(tuple(float(v) for v in position), rotation_quaternion(rotation))


def odom_frame(x: float, y: float, theta: float) -> FrameEdge:
    """odom -> base_footprint for an odometry pose (m, rad)."""
    return "odom", "base_footprint", Transform.planar(x, y, theta)


def joint_frames(angles: Mapping[str, float]) -> list[FrameEdge]:
    """The frames that move with the joints: base_footprint -> base_link (legs) and base_link -> Head
    (HeadYaw, HeadPitch; NAOqi signs: positive pitch looks down). Missing joints count as 0."""
    torso_p, torso_r = pepper_body.torso_in_base(angles)
    head_r = (pepper_body.rot_z(float(angles.get("HeadYaw", 0.0)))
              @ pepper_body.rot_y(float(angles.get("HeadPitch", 0.0))))
    return [("base_footprint", "base_link", _transform(torso_p, torso_r)),
            ("base_link", "Head", _transform(pepper_body.NECK_OFFSET, head_r))]


def mount_frames() -> list[FrameEdge]:
    """The fixed camera mounts on Head and their optical frames."""
    edges: list[FrameEdge] = []
    for body, optical, camera in CAMERA_MOUNTS:
        edges.append(("Head", body, _transform(pepper_body.CAMERA_OFFSETS[camera],
                                               pepper_body.rot_y(pepper_body.CAMERA_PITCH[camera]))))
        edges.append((body, optical, BODY_T_OPTICAL))
    return edges


def tf_message(edges: Sequence[FrameEdge], stamp: float):
    """A tf2_msgs/TFMessage of ``edges`` stamped ``stamp`` (time.time() seconds)."""
    from geometry_msgs.msg import TransformStamped

    from dec_common.time_stamps import to_stamp
    from tf2_msgs.msg import TFMessage
    msg = TFMessage()
    ros_stamp = to_stamp(stamp)
    for parent, child, value in edges:
        ts = TransformStamped(child_frame_id=child)
        ts.header.frame_id, ts.header.stamp = parent, ros_stamp
        t, q = ts.transform.translation, ts.transform.rotation
        t.x, t.y, t.z = value.translation
        q.x, q.y, q.z, q.w = value.rotation
        msg.transforms.append(ts)
    return msg
