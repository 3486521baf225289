"""Head pose, iris position and the mutual-gaze decision (numpy only, no rclpy, no mediapipe).

Head pose from FaceMesh's 3D landmarks: the face's axes are x = point 263 - point 33 (outer eye corners,
image left to right on a frontal face), y = point 152 - point 10 (forehead to chin), z = x cross y (into
the image on a frontal face). The axes are orthonormalised and read as angles:

* yaw   = atan2(z_x, z_z): 0 facing the camera, positive when the face turns towards the image's left
          side (the visitor's right); a mirrored image gives the opposite sign;
* pitch = asin(-z_y) minus a constant bias: positive when the visitor looks down (nose down, the ROS
          sense). FaceMesh's landmarks give a frontal face about +9 to +10 degrees of raw pitch;
          ``PITCH_BIAS_DEG`` removes it;
* roll  = atan2(x_y, x_x): the tilt of the eye line, positive clockwise on the screen.

Iris position: landmark 468 (iris centre) between eye corners 33 and 133, landmark 473 between 362 and
263, as a fraction 0..1 along each eye in image order; about 0.45-0.52 for people looking at the camera.

SixDRepNet's 6D output and Euler angles (``rotation_from_6d``, ``euler_from_rotation``) follow the
SixDRepNet paper: Gram-Schmidt on the two predicted columns, angles (pitch, yaw, roll) of R.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: raw FaceMesh pitch of a frontal face (degrees), measured on frontal photos; subtracted
PITCH_BIAS_DEG = 9.5

RIGHT_EYE_OUTER, RIGHT_EYE_INNER = 33, 133       # the visitor's right eye: image left on a frontal face
LEFT_EYE_INNER, LEFT_EYE_OUTER = 362, 263
FOREHEAD, CHIN = 10, 152
RIGHT_IRIS, LEFT_IRIS = 468, 473
GAZE_MODES = ("pose_and_iris", "pose")


@dataclass
class HeadPose:
    """Angles in radians; ``iris`` the mean horizontal iris position (NaN without iris landmarks)."""
    yaw: float
    pitch: float
    roll: float
    iris: float = math.nan


def face_axes(points: np.ndarray) -> np.ndarray:
    """The face's orthonormal axes as the columns of a 3x3 matrix from FaceMesh points (N x 3, one scale
    on all three axes)."""
    p = np.asarray(points, dtype=np.float64)
    x = p[LEFT_EYE_OUTER] - p[RIGHT_EYE_OUTER]
    y = p[CHIN] - p[FOREHEAD]
    x = x / max(np.linalg.norm(x), 1e-12)
    z = np.cross(x, y)
    z = z / max(np.linalg.norm(z), 1e-12)
    y = np.cross(z, x)
    return np.stack([x, y, z], axis=1)


def angles_from_axes(axes: np.ndarray, pitch_bias_deg: float = PITCH_BIAS_DEG) -> tuple[float, float, float]:
    """(yaw, pitch, roll) in radians from ``face_axes``; the pitch bias (degrees) is subtracted."""
    x, z = axes[:, 0], axes[:, 2]
    yaw = math.atan2(z[0], z[2])
    pitch = math.asin(float(np.clip(-z[1], -1.0, 1.0))) - math.radians(pitch_bias_deg)
    roll = math.atan2(x[1], x[0])
    return yaw, pitch, roll


def _fraction(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b[:2] - a[:2]
    return float(np.dot(p[:2] - a[:2], ab) / max(float(np.dot(ab, ab)), 1e-12))


def iris_position(points: np.ndarray) -> float:
    """Mean horizontal iris position inside both eyes (0 = image-left corner, 1 = image-right corner);
    NaN when the points have no iris landmarks (fewer than 478)."""
    p = np.asarray(points, dtype=np.float64)
    if len(p) <= LEFT_IRIS:
        return math.nan
    right = _fraction(p[RIGHT_IRIS], p[RIGHT_EYE_OUTER], p[RIGHT_EYE_INNER])
    left = _fraction(p[LEFT_IRIS], p[LEFT_EYE_INNER], p[LEFT_EYE_OUTER])
    return 0.5 * (right + left)


def head_pose_from_landmarks(points: np.ndarray, pitch_bias_deg: float = PITCH_BIAS_DEG) -> HeadPose:
    """Head pose and iris position from FaceMesh landmarks in pixels (N x 3; z in the x scale)."""
    yaw, pitch, roll = angles_from_axes(face_axes(points), pitch_bias_deg)
    return HeadPose(yaw, pitch, roll, iris_position(points))


def mutual_gaze(pose: HeadPose, headpose_angle_deg: float = 10.0, gaze_mode: str = "pose_and_iris",
                iris_tolerance: float = 0.1) -> bool:
    """True when the head faces the camera (|yaw| and |pitch| below the angle) and, in ``pose_and_iris``
    mode, the irises are centred (within ``iris_tolerance`` of 0.5); without iris data the pose decides."""
    if gaze_mode not in GAZE_MODES:
        raise ValueError(f"gaze_mode must be one of {', '.join(GAZE_MODES)}, not '{gaze_mode}'")
    limit = math.radians(headpose_angle_deg)
    if not (abs(pose.yaw) < limit and abs(pose.pitch) < limit):
        return False
    if gaze_mode == "pose" or not math.isfinite(pose.iris):
        return True
    return abs(pose.iris - 0.5) <= iris_tolerance


# ---------------------------------------------------------------------- SixDRepNet
def rotation_from_6d(six: np.ndarray) -> np.ndarray:
    """3x3 rotation from SixDRepNet's 6 numbers (two raw columns, Gram-Schmidt)."""
    v = np.asarray(six, dtype=np.float64).reshape(6)
    x = v[:3] / max(np.linalg.norm(v[:3]), 1e-12)
    z = np.cross(x, v[3:])
    z = z / max(np.linalg.norm(z), 1e-12)
    y = np.cross(z, x)
    return np.stack([x, y, z], axis=1)


def euler_from_rotation(r: np.ndarray) -> tuple[float, float, float]:
    """(pitch, yaw, roll) in radians of a rotation matrix, SixDRepNet's decomposition."""
    sy = math.hypot(r[0, 0], r[1, 0])
    if sy > 1e-6:
        return math.atan2(r[2, 1], r[2, 2]), math.atan2(-r[2, 0], sy), math.atan2(r[1, 0], r[0, 0])
    return math.atan2(-r[1, 2], r[1, 1]), math.atan2(-r[2, 0], sy), 0.0


def head_pose_from_6d(six: np.ndarray, pitch_bias_deg: float = 0.0) -> HeadPose:
    """HeadPose from SixDRepNet's output (no iris information)."""
    pitch, yaw, roll = euler_from_rotation(rotation_from_6d(six))
    return HeadPose(yaw, pitch - math.radians(pitch_bias_deg), roll)


def rotation_to_6d(r: np.ndarray) -> np.ndarray:
    """The 6D representation of a rotation (its first two columns): the inverse of ``rotation_from_6d``."""
    return np.concatenate([np.asarray(r)[:, 0], np.asarray(r)[:, 1]])


def rotation_from_euler(pitch: float, yaw: float, roll: float) -> np.ndarray:
    """R = Rz(roll) Ry(yaw) Rx(pitch): the matrix ``euler_from_rotation`` decomposes."""
    cx, sx, cy, sy, cz, sz = (math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw),
                              math.cos(roll), math.sin(roll))
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return rz @ ry @ rx

