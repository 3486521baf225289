"""Head-pose angles, iris position and the mutual-gaze decision: synthetic landmarks with known angles and
real photos (scikit-image's astronaut, matplotlib's Grace Hopper) through mediapipe."""
import math
from pathlib import Path

import cv2
import numpy as np
import pytest

from face_detection.headpose import (
    HeadPose,
    euler_from_rotation,
    head_pose_from_6d,
    head_pose_from_landmarks,
    iris_position,
    mutual_gaze,
    rotation_from_6d,
    rotation_from_euler,
    rotation_to_6d,
)

#: a frontal face in pixels (x right, y down, z away from the camera): eye corners, forehead, chin, irises
FACE = {33: (-45, 0, 0), 133: (-15, 0, 5), 362: (15, 0, 5), 263: (45, 0, 0), 10: (0, -60, -5),
        152: (0, 70, -5), 468: (-30, 0, 2), 473: (30, 0, 2)}


def landmarks(yaw_deg: float = 0.0, pitch_deg: float = 0.0, roll_deg: float = 0.0, iris_shift: float = 0.0,
              mirror: bool = False) -> np.ndarray:
    """478 points of the synthetic face turned by yaw (about the image's vertical axis), pitch, roll."""
    pts = np.zeros((478, 3))
    for i, p in FACE.items():
        pts[i] = p
    pts[468, 0] += iris_shift
    pts[473, 0] += iris_shift
    y, p, r = (math.radians(a) for a in (yaw_deg, pitch_deg, roll_deg))
    # positive yaw moves the nose (towards the camera, -z) to the image's left; positive pitch moves the
    # chin away from the camera (looking down)
    ry = np.array([[math.cos(y), 0, math.sin(y)], [0, 1, 0], [-math.sin(y), 0, math.cos(y)]])
    rx = np.array([[1, 0, 0], [0, math.cos(p), -math.sin(p)], [0, math.sin(p), math.cos(p)]])
    rz = np.array([[math.cos(r), -math.sin(r), 0], [math.sin(r), math.cos(r), 0], [0, 0, 1]])
    pts = pts @ (rz @ ry @ rx).T + np.array([320, 240, 0])
    if mirror:   # a mirrored image: x flips and the visitor's left and right landmarks swap places
        pts[:, 0] = 640 - pts[:, 0]
        for a, b in ((33, 263), (133, 362), (468, 473)):
            pts[[a, b]] = pts[[b, a]]
    return pts


@pytest.mark.parametrize("yaw", [0.0, 15.0, -30.0, 60.0])
def test_yaw_of_turned_synthetic_faces(yaw):
    pose = head_pose_from_landmarks(landmarks(yaw_deg=yaw), pitch_bias_deg=0.0)
    assert math.degrees(pose.yaw) == pytest.approx(yaw, abs=0.5)
    assert abs(math.degrees(pose.pitch)) < 0.5 and abs(math.degrees(pose.roll)) < 0.5


@pytest.mark.parametrize("pitch, roll", [(20.0, 0.0), (-15.0, 0.0), (0.0, 25.0), (10.0, -10.0)])
def test_pitch_and_roll_of_synthetic_faces(pitch, roll):
    pose = head_pose_from_landmarks(landmarks(pitch_deg=pitch, roll_deg=roll), pitch_bias_deg=0.0)
    assert math.degrees(pose.pitch) == pytest.approx(pitch, abs=0.5)
    assert math.degrees(pose.roll) == pytest.approx(roll, abs=0.5)


def test_pitch_bias_is_subtracted():
    pose = head_pose_from_landmarks(landmarks(pitch_deg=9.5), pitch_bias_deg=9.5)
    assert abs(math.degrees(pose.pitch)) < 0.5


@pytest.mark.parametrize("yaw", [10.0, 35.0])
def test_mirrored_synthetic_face_gives_the_opposite_yaw(yaw):
    a = head_pose_from_landmarks(landmarks(yaw_deg=yaw), 0.0)
    b = head_pose_from_landmarks(landmarks(yaw_deg=yaw, mirror=True), 0.0)
    assert math.degrees(b.yaw) == pytest.approx(-math.degrees(a.yaw), abs=0.5)


def test_iris_position_centred_and_shifted():
    assert iris_position(landmarks()) == pytest.approx(0.5, abs=0.01)
    assert iris_position(landmarks(iris_shift=9.0)) == pytest.approx(0.8, abs=0.01)
    assert math.isnan(iris_position(landmarks()[:468]))


def test_mutual_gaze_decision():
    look = HeadPose(math.radians(3), math.radians(-4), 0.0, iris=0.52)
    assert mutual_gaze(look, 10.0)
    assert not mutual_gaze(HeadPose(math.radians(12), 0.0, 0.0, 0.5), 10.0)
    assert not mutual_gaze(HeadPose(0.0, math.radians(-11), 0.0, 0.5), 10.0)
    assert mutual_gaze(HeadPose(math.radians(12), 0.0, 0.0, 0.5), 15.0)
    # eyes turned away while the head faces the camera: iris mode says no, pose-only says yes
    sideways = HeadPose(0.0, 0.0, 0.0, iris=0.75)
    assert not mutual_gaze(sideways, 10.0, "pose_and_iris", 0.1)
    assert mutual_gaze(sideways, 10.0, "pose", 0.1)
    # no iris landmarks (SixDRepNet): the pose decides
    assert mutual_gaze(HeadPose(0.0, 0.0, 0.0), 10.0, "pose_and_iris")
    with pytest.raises(ValueError, match="gaze_mode"):
        mutual_gaze(look, 10.0, "eyes")


def test_sixdrep_rotation_round_trip():
    for angles in [(0.1, -0.4, 0.2), (-0.3, 0.9, -0.1), (0.0, 0.0, 0.0)]:
        r = rotation_from_euler(*angles)
        assert np.allclose(rotation_from_6d(rotation_to_6d(r)), r, atol=1e-9)
        assert np.allclose(euler_from_rotation(r), angles, atol=1e-9)
    pose = head_pose_from_6d(rotation_to_6d(rotation_from_euler(0.2, -0.5, 0.1)))
    assert (pose.pitch, pose.yaw, pose.roll) == pytest.approx((0.2, -0.5, 0.1), abs=1e-9)
    assert math.isnan(pose.iris)


# ---------------------------------------------------------------------- real photos through mediapipe
def photos():
    import matplotlib
    from skimage import data
    hopper = cv2.imread(str(Path(matplotlib.get_data_path()) / "sample_data" / "grace_hopper.jpg"))
    return {"astronaut": data.astronaut(), "grace_hopper": np.ascontiguousarray(hopper[:, :, ::-1])}


@pytest.fixture(scope="module")
def faces():
    from face_detection.mediapipe_backend import MediaPipeFaces
    backend = MediaPipeFaces()
    yield backend
    backend.close()


def pose_of(backend, rgb):
    found = backend.detect(rgb)
    assert len(found) == 1, f"{len(found)} faces"
    points = backend.landmarks(rgb, found[0])
    assert points is not None and points.shape == (478, 3)
    return head_pose_from_landmarks(points)


@pytest.mark.parametrize("name", ["astronaut", "grace_hopper"])
def test_frontal_photo_faces_the_camera_and_mirror_is_symmetric(faces, name):
    rgb = photos()[name]
    pose = pose_of(faces, rgb)
    mirrored = pose_of(faces, np.ascontiguousarray(rgb[:, ::-1]))
    assert abs(math.degrees(pose.yaw)) < 5 and abs(math.degrees(pose.pitch)) < 5
    assert 0.42 < pose.iris < 0.58
    assert mutual_gaze(pose, 10.0)
    # mirroring flips the yaw's sign: the two readings are symmetric about 0
    assert abs(math.degrees(pose.yaw + mirrored.yaw)) < 2.0
    assert abs(math.degrees(pose.pitch - mirrored.pitch)) < 4.0


def test_rotated_photo_gives_its_roll(faces):
    rgb = photos()["astronaut"]
    h, w = rgb.shape[:2]
    upright = pose_of(faces, rgb)
    m = cv2.getRotationMatrix2D((w / 2, h / 2), 20.0, 1.0)   # counter-clockwise on screen
    rotated = pose_of(faces, cv2.warpAffine(rgb, m, (w, h), borderMode=cv2.BORDER_REPLICATE))
    assert math.degrees(rotated.roll - upright.roll) == pytest.approx(-20.0, abs=4.0)


@pytest.mark.parametrize("name", ["astronaut", "grace_hopper"])
def test_turned_photo_reads_its_turn_and_mirror_is_symmetric(faces, name):
    """The simulator's turned visitor (pepper_sim: the photo textured onto an ellipsoid turned by 45 degrees
    towards the image's left): a clear positive yaw, no mutual gaze; the mirror image reads the same yaw
    with the opposite sign, and a smaller turn a smaller yaw."""
    from pepper_sim.scene import HAIR, HEADS, SIDE_HEAD_YAW_DEG, turned_head
    rgb = photos()[name]
    turned = turned_head(rgb, *HEADS[name], SIDE_HEAD_YAW_DEG, 0.0, HAIR[name])
    pose = pose_of(faces, turned)
    mirrored = pose_of(faces, np.ascontiguousarray(turned[:, ::-1]))
    slight = pose_of(faces, turned_head(rgb, *HEADS[name], 15.0, 0.0, HAIR[name]))
    assert math.degrees(pose.yaw) > 18.0
    assert not mutual_gaze(pose, 10.0)
    assert abs(math.degrees(pose.yaw + mirrored.yaw)) < 6.0
    assert 0.0 < slight.yaw < pose.yaw
