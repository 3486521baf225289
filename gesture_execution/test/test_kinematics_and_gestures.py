"""Kinematics, pointing IK, trajectories and gesture files without ROS."""
import math
from pathlib import Path

import numpy as np
import pytest

from dec_common.curves import KeyframeCurve
from dec_common.pepper import JOINTS, REST_POSE
from gesture_execution.gestures import load_gestures
from gesture_execution.kinematics import ELBOW_OFFSET, SHOULDER, arms, head_angles, pepper_arms_urdf, world_to_torso
from gesture_execution.trajectory import TrajectoryError, plan, sample, validate

DATA = Path(__file__).resolve().parents[1] / "data" / "gesture.yaml"
ZERO_R = {f"R{j}": 0.0 for j in ("ShoulderPitch", "ShoulderRoll", "ElbowYaw", "ElbowRoll", "WristYaw")}


@pytest.fixture(scope="module")
def model():
    return arms()


def test_forward_kinematics_at_the_zero_pose(model):
    elbow = model.position("RElbow", ZERO_R)
    expected = np.array([SHOULDER[0] + ELBOW_OFFSET[0], -SHOULDER[1] - ELBOW_OFFSET[1], SHOULDER[2] + ELBOW_OFFSET[2]])
    assert np.allclose(elbow, expected, atol=1e-9)            # (0.1242, -0.16474, 0.08695)
    wrist = model.position("RWrist", ZERO_R)
    # the forearm leaves the elbow tilted up by 0.157 rad (9 degrees) and is 0.15 m long
    assert np.allclose(wrist - elbow, [0.15 * math.cos(0.157079), 0.0, 0.15 * math.sin(0.157079)], atol=1e-6)
    assert "RShoulderPitch" in pepper_arms_urdf()


def test_pitch_down_and_roll_out_move_the_arm_as_naoqi_defines_them(model):
    down = model.position("RHand", {**ZERO_R, "RShoulderPitch": 1.5})
    assert down[2] < model.shoulder("R")[2] - 0.25
    out = model.position("RHand", {**ZERO_R, "RShoulderRoll": -1.2})
    assert out[1] < model.shoulder("R")[1] - 0.25


def test_mirror_symmetry(model):
    angles_r = {"RShoulderPitch": 0.4, "RShoulderRoll": -0.5, "RElbowYaw": 1.0, "RElbowRoll": 0.6, "RWristYaw": 0.3}
    angles_l = {"LShoulderPitch": 0.4, "LShoulderRoll": 0.5, "LElbowYaw": -1.0, "LElbowRoll": -0.6, "LWristYaw": -0.3}
    right, left = model.position("RPointer", angles_r), model.position("LPointer", angles_l)
    assert np.allclose(right, left * [1, -1, 1], atol=1e-9)


def test_fk_ik_round_trip(model):
    rng = np.random.default_rng(2)
    for _ in range(20):
        pitch, roll = rng.uniform(-1.2, 1.2), rng.uniform(-1.4, -0.05)
        angles = {**model.pointing_pose("R"), "RShoulderPitch": pitch, "RShoulderRoll": roll}
        target = model.shoulder("R") + 2.0 * model.ray("R", angles)
        solution = model.solve_pointing(target, side="R")
        assert solution.error_deg < 0.01
        assert solution.joints["RShoulderPitch"] == pytest.approx(pitch, abs=1e-3)
        assert solution.joints["RShoulderRoll"] == pytest.approx(roll, abs=1e-3)


def test_pointing_error_on_a_grid_of_reachable_targets(model):
    """A straight arm reaches every direction from 10 to 75 degrees to either side, low to high; dead ahead
    it cannot bend inward (ShoulderRoll stops at 0.5 degrees), so the node turns the base there first."""
    worst = 0.0
    ahead = model.solve_pointing(world_to_torso((1.0, 0.0, 0.5), 0, 0, 0))
    assert not ahead.reachable and ahead.error_deg > 2.0
    for azimuth in np.radians([-75, -60, -45, -30, -20, -10, 10, 20, 30, 45, 60, 75]):
        for height in (0.0, 0.5, 1.0, 1.5, 2.2):
            for distance in (1.0, 2.0, 3.5):
                target = world_to_torso((distance * math.cos(azimuth), distance * math.sin(azimuth), height), 0, 0, 0)
                solution = model.solve_pointing(target)
                assert solution.reachable, (math.degrees(azimuth), height, distance, solution.error_deg)
                for name, value in solution.joints.items():
                    assert JOINTS[name].within(value)
                worst = max(worst, solution.error_deg)
    assert worst < 2.0


def test_frames_and_head(model):
    local = world_to_torso((3.0, 2.0, 0.82), 1.0, 2.0, math.pi / 2)   # 2 m to the robot's right
    assert np.allclose(local, [0.0, -2.0, 0.0], atol=1e-9)
    yaw, pitch = head_angles(world_to_torso((2.0, 0.0, 0.0), 0, 0, 0))
    assert yaw == pytest.approx(0.0, abs=1e-6) and pitch > 0.3        # looks down at the floor in front


def test_curves_are_continuous_and_bounded():
    curve = KeyframeCurve([0, 1, 2, 3], [0.0, 1.0, 0.2, 0.8])
    t = np.linspace(0, 3, 3001)
    v = curve(t)
    assert v.min() >= -1e-12 and v.max() <= 1.0 + 1e-12               # no overshoot of the keyframes
    dv = np.diff(v) / np.diff(t)
    assert np.max(np.abs(np.diff(dv))) < 0.02                          # velocity has no jump
    assert curve(1.0) == pytest.approx(1.0) and curve(2.0) == pytest.approx(0.2)
    with pytest.raises(ValueError, match="strictly increasing"):
        KeyframeCurve([0, 1, 1], [0, 1, 2])


def test_shipped_gestures_are_valid_and_plan_safely():
    gestures, problems = load_gestures(DATA)
    assert problems == []
    assert {"welcome", "wave", "shake", "goodbye", "follow_me"} <= set(gestures)
    for g in gestures.values():
        trajectory = plan(g.joints, g.keyframes, g.times, REST_POSE)
        validate(sample(trajectory, REST_POSE))
        assert trajectory.keyframes[0][-1] == REST_POSE[trajectory.joints[0]]   # ends at rest
    wave = plan(gestures["wave"].joints, gestures["wave"].keyframes, gestures["wave"].times, REST_POSE, 4.0, 1.0)
    assert wave.duration == pytest.approx(5.0)                                 # scaled to 4 s plus rest


def test_bad_gestures_are_named_and_skipped(tmp_path):
    bad = tmp_path / "g.yaml"
    bad.write_text("""
gestures:
  dec_shake:
    joints: [RArm]
    joint_angles: {RArm: [[0.183, 0.1, -0.082, 0.5, 1.634]]}
    times: {RArm: [1.0]}
  short:
    joints: [RArm]
    joint_angles: {RArm: [[0.1, -0.1, 0.0, 0.5, 0.0], [0.2, -0.1, 0.0, 0.5, 0.0]]}
    times: {RArm: [1.0]}
  backwards:
    joints: [LArm]
    joint_angles: {LArm: [[0.1, 0.1, 0.0, -0.5, 0.0], [0.2, 0.1, 0.0, -0.5, 0.0]]}
    times: {LArm: [2.0, 1.0]}
  ok:
    joints: [Leg]
    joint_angles: {Leg: [[-0.1, 0.0, 0.0]]}
    times: {Leg: [1.0]}
""")
    gestures, problems = load_gestures(bad)
    assert list(gestures) == ["ok"]
    text = "\n".join(problems)
    assert "gesture 'dec_shake' skipped: limb RArm keyframe 0: RShoulderRoll = 0.1 is outside its limits" in text
    assert "gesture 'short' skipped: limb RArm: 2 keyframes but 1 times" in text
    assert "gesture 'backwards' skipped: limb LArm: times must be positive and strictly increasing" in text


def test_sampling_catches_a_curve_that_leaves_the_limits():
    with pytest.raises(TrajectoryError, match="HipPitch would reach"):
        validate({"__time__": np.array([0.0, 1.0]), "HipPitch": np.array([0.0, 1.2])})


def test_the_numpy_chain_matches_a_rigid_body_library_on_the_urdf(model):
    """The arm chain composed in numpy against pinocchio's model of the same URDF, at random poses."""
    pin = pytest.importorskip("pinocchio")
    reference = pin.buildModelFromXML(pepper_arms_urdf())
    data = reference.createData()
    rng = np.random.default_rng(3)
    frames = [f"{side}{link}" for side in "LR" for link in ("Shoulder", "Elbow", "Wrist", "Hand", "Pointer")]
    for _ in range(50):
        angles = {reference.names[i]: float(rng.uniform(JOINTS[reference.names[i]].lower,
                                                         JOINTS[reference.names[i]].upper))
                  for i in range(1, reference.njoints)}
        q = pin.neutral(reference)
        for i in range(1, reference.njoints):
            q[reference.joints[i].idx_q] = angles[reference.names[i]]
        pin.framesForwardKinematics(reference, data, q)
        for frame in frames:
            expected = np.array(data.oMf[reference.getFrameId(frame)].translation)
            assert np.allclose(model.position(frame, angles), expected, atol=1e-9), frame
