"""Backend readings as ROS messages: joint states, odometry, laser, images, camera info, microphone audio and
a simulator's ground truth (message classes only, no rclpy)."""
from __future__ import annotations

import array
import math
import time
from typing import Callable, Optional, Sequence

import numpy as np
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, Imu, JointState, LaserScan, Range
from std_msgs.msg import Header

from dec_common.geometry import yaw_quaternion
from dec_common.pepper import CameraModel, LaserGeometry
from dec_common.robot_backend import CameraFrame, Contact, GroundTruth, ImageFace, ImuReading
from dec_common.robot_backend import Odometry as OdometryReading
from dec_common.time_stamps import to_stamp
from dec_interfaces.msg import Face, FaceDetection, Person, PersonDetection
from naoqi_bridge_msgs.msg import AudioBuffer


def header(frame: str, t: Optional[float] = None) -> Header:
    """A header in ``frame`` at ``t`` (time.time(); now when None)."""
    return Header(stamp=to_stamp(t if t is not None else time.time()), frame_id=frame)


def joint_state(names: Sequence[str], positions: Sequence[float], velocities: Sequence[float],
                efforts: Optional[dict[str, float]] = None) -> JointState:
    """``efforts`` (a real robot's motor currents by joint name, as naoqi_driver2) fill the effort field."""
    msg = JointState(header=header("base_link"), name=list(names), position=[float(p) for p in positions],
                     velocity=[float(v) for v in velocities])
    if efforts:
        msg.effort = [float(efforts.get(n, 0.0)) for n in names]
    return msg


def _pose_msg(frame: str, child: str, x: float, y: float, theta: float, stamp: Optional[float] = None) -> Odometry:
    msg = Odometry(header=header(frame, stamp), child_frame_id=child)
    msg.pose.pose.position.x, msg.pose.pose.position.y = float(x), float(y)
    o = msg.pose.pose.orientation
    o.x, o.y, o.z, o.w = yaw_quaternion(theta)
    return msg


def odometry(odom: OdometryReading) -> Odometry:
    """odom -> base_footprint with the body-frame velocity, stamped with the reading's instant where the
    backend knows it (now otherwise)."""
    msg = _pose_msg("odom", "base_footprint", odom.x, odom.y, odom.theta, odom.stamp)
    msg.twist.twist.linear.x, msg.twist.twist.linear.y = float(odom.vx), float(odom.vy)
    msg.twist.twist.angular.z = float(odom.wz)
    return msg


def laser_scan(ranges: Sequence[float], geometry: LaserGeometry, rate: float,
               stamp: Optional[float] = None) -> LaserScan:
    """The scan in base_footprint at ``stamp`` (time.time() of the instant it describes; now when None)."""
    msg = LaserScan(header=header("base_footprint", stamp), range_min=float(geometry.range_min),
                    range_max=float(geometry.range_max))
    msg.angle_min, msg.angle_max = float(geometry.angle_min), float(geometry.angle_max)
    msg.angle_increment = float(geometry.increment)
    msg.scan_time = 1.0 / max(rate, 1e-3)
    msg.ranges = [float(r) for r in ranges]
    return msg


def byte_array(values: np.ndarray) -> array.array:
    """A message's uint8[] field from an array's bytes, copied once (the field takes an array.array as is)."""
    out = array.array("B")
    out.frombytes(np.ascontiguousarray(values).reshape(-1).view(np.uint8).data)
    return out


class PayloadCache:
    """The last frame's image payloads, by the identity of its arrays: a simulator hands out the very same
    arrays while nothing in view moved, and their conversion (a copy of the pixels, depth in millimetres) is
    reused. The arrays are only read (CameraFrame's contract)."""

    def __init__(self) -> None:
        self._entries: dict[str, tuple[np.ndarray, array.array]] = {}

    def get(self, kind: str, source: np.ndarray, make: Callable[[np.ndarray], array.array]) -> array.array:
        entry = self._entries.get(kind)
        if entry is not None and entry[0] is source:
            return entry[1]
        data = make(source)
        self._entries[kind] = (source, data)
        return data


def rgb_image(hdr: Header, rgb: np.ndarray, cache: Optional[PayloadCache] = None) -> Image:
    h, w = rgb.shape[:2]
    data = cache.get("rgb", rgb, byte_array) if cache is not None else byte_array(rgb)
    return _image(hdr, h, w, "rgb8", w * 3, data)


def jpeg_image(hdr: Header, rgb: np.ndarray, quality: int) -> Optional[CompressedImage]:
    """The colour image as JPEG, or None when OpenCV cannot encode it."""
    import cv2
    ok, jpeg = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, quality])
    return CompressedImage(header=hdr, format="jpeg", data=jpeg.tobytes()) if ok else None


def _millimetres(depth_m: np.ndarray) -> array.array:
    mm = np.empty(depth_m.shape, dtype=np.uint16)
    np.clip(depth_m * 1000.0, 0, 65535, out=mm, casting="unsafe")    # truncated, as astype would
    return byte_array(mm)


def depth_image(hdr: Header, depth_m: np.ndarray, cache: Optional[PayloadCache] = None) -> Image:
    """16UC1 in millimetres (0: no return)."""
    h, w = depth_m.shape
    data = cache.get("depth", depth_m, _millimetres) if cache is not None else _millimetres(depth_m)
    return _image(hdr, h, w, "16UC1", w * 2, data)


def _image(hdr: Header, height: int, width: int, encoding: str, step: int, data: array.array) -> Image:
    # with checked fields the data setter keeps an array.array as it is (unchecked, the constructor and the
    # setter each copy it): the pixels are copied once more only when published
    msg = Image(header=hdr, height=int(height), width=int(width), encoding=encoding, step=int(step),
                check_fields=True)
    msg.data = data
    return msg


def camera_info(hdr: Header, model: CameraModel) -> CameraInfo:
    """A pinhole CameraInfo without distortion."""
    k = model.K()
    return CameraInfo(header=hdr, width=model.width, height=model.height, distortion_model="plumb_bob",
                      d=[0.0] * 5, k=k, r=[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
                      p=[k[0], 0.0, k[2], 0.0, 0.0, k[4], k[5], 0.0, 0.0, 0.0, 1.0, 0.0])


def camera_messages(frame: CameraFrame, optical_frame: str, model: Callable[[str, int, int], CameraModel],
                    jpeg_quality: Optional[int] = None, depth: bool = True,
                    cache: Optional[PayloadCache] = None) -> dict[str, object]:
    """Everything one front camera frame is published as, keyed like the bridge's publishers: the colour
    image and its camera_info, the JPEG (with ``jpeg_quality``), the depth image and its camera_info (with
    ``depth`` and a depth image), and a simulator's ground-truth faces. ``model(which, width, height)``
    gives the intrinsics; ``cache`` reuses the payloads of a frame whose arrays were converted last time."""
    hdr = header(optical_frame, frame.stamp)
    h, w = frame.rgb.shape[:2]
    out: dict[str, object] = {"color": rgb_image(hdr, frame.rgb, cache),
                              "color_info": camera_info(hdr, model("front", w, h))}
    if frame.faces is not None:
        out["sim_faces"] = face_detection(hdr, frame.faces)
    jpeg = jpeg_image(hdr, frame.rgb, jpeg_quality) if jpeg_quality is not None else None
    if jpeg is not None:
        out["compressed"] = jpeg
    if depth and frame.depth_m is not None:
        dh, dw = frame.depth_m.shape
        dhdr = header(frame.depth_frame, frame.stamp) if frame.depth_frame else hdr
        out["depth"] = depth_image(dhdr, frame.depth_m, cache)
        out["depth_info"] = camera_info(dhdr, model("depth", dw, dh))
    return out


def audio_buffer(samples: np.ndarray, rate: int, channel_map: Sequence[int]) -> AudioBuffer:
    msg = AudioBuffer(header=header("Head"), frequency=rate, channel_map=list(channel_map))
    msg.data = array.array("h", samples.astype(np.int16).tobytes())
    return msg


def face_detection(hdr: Header, faces: Sequence[ImageFace]) -> FaceDetection:
    """Ground-truth faces in face_detection's format, with the header of the image they are in."""
    return FaceDetection(header=hdr, faces=[
        Face(label_id=f.id, centroid=Point(x=f.u, y=f.v, z=f.depth), width=float(f.width),
             height=float(f.height), confidence=1.0, mutual_gaze=f.mutual_gaze, head_yaw=float(f.head_yaw))
        for f in faces])


def ground_truth(truth: GroundTruth) -> dict[str, object]:
    """The robot's pose (Odometry in map), the visitors (PersonDetection in map) and the LEDs
    (DiagnosticStatus), keyed like the bridge's ground-truth topics."""
    people = PersonDetection(header=header("map", truth.stamp))
    for v in truth.visitors:
        people.persons.append(Person(label_id=v.id, class_name=v.view, confidence=1.0 if v.looks_at_robot else 0.5,
                                     position=Point(x=float(v.x), y=float(v.y), z=float(v.height)),
                                     centroid=Point(x=math.nan, y=math.nan, z=math.nan)))
    leds = truth.leds
    return {
        "sim_pose": _pose_msg("map", "base_footprint", *truth.robot, stamp=truth.stamp),
        "sim_visitors": people,
        "sim_leds": DiagnosticStatus(
            name="leds", message=f"{sum(1 for c in leds.values() if any(c))} of {len(leds)} lit",
            values=[KeyValue(key=k, value=" ".join(f"{c:.3f}" for c in rgb)) for k, rgb in leds.items()]),
    }


def contact(c: Contact) -> DiagnosticStatus:
    """A simulated contact of the base (WARN): what it touched, where, how fast, when (simulator seconds)."""
    return DiagnosticStatus(level=DiagnosticStatus.WARN, name="sim_contact",
                            message=f"base touched {c.what} at ({c.x:.2f}, {c.y:.2f})", hardware_id=c.what,
                            values=[KeyValue(key=k, value=f"{v:.3f}")
                                    for k, v in (("x", c.x), ("y", c.y), ("speed", c.speed), ("sim_time", c.t))])


IMU_FRAMES = {"torso": "ImuTorsoAccelerometer_frame", "base": "ImuBaseAccelerometer_frame"}
SONAR_FRAMES = {"front": "SonarFront_frame", "back": "SonarBack_frame"}


def imu(reading: ImuReading, frame: str) -> Imu:
    """sensor_msgs/Imu of an inertial reading: orientation from roll, pitch, yaw, or unknown (orientation
    covariance -1, as REP 145 says) when the unit does not estimate it; other covariances unknown: 0."""
    msg = Imu(header=header(frame))
    w = msg.angular_velocity
    w.x, w.y, w.z = (float(v) for v in reading.angular_velocity)
    msg.linear_acceleration.x, msg.linear_acceleration.y, msg.linear_acceleration.z = (
        float(v) for v in reading.linear_acceleration)
    if reading.orientation_rpy is None:
        msg.orientation_covariance[0] = -1.0
    else:
        r, p, y = (float(a) / 2.0 for a in reading.orientation_rpy)
        o = msg.orientation
        o.w = math.cos(r) * math.cos(p) * math.cos(y) + math.sin(r) * math.sin(p) * math.sin(y)
        o.x = math.sin(r) * math.cos(p) * math.cos(y) - math.cos(r) * math.sin(p) * math.sin(y)
        o.y = math.cos(r) * math.sin(p) * math.cos(y) + math.sin(r) * math.cos(p) * math.sin(y)
        o.z = math.cos(r) * math.cos(p) * math.sin(y) - math.sin(r) * math.sin(p) * math.cos(y)
    return msg


def sonar(which: str, distance: float) -> Range:
    """A Pepper sonar reading (ultrasound, 0.25 .. 2.55 m as naoqi_driver2)."""
    return Range(header=header(SONAR_FRAMES[which]), radiation_type=Range.ULTRASOUND, field_of_view=0.5236,
                 min_range=0.25, max_range=2.55, range=float(distance))
