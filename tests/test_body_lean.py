"""The hip and knee lean, checked by forward kinematics written here from the URDF figures
(docs/pepper_robot.md), independent of the code under test: a bow moves the head towards the visitor, the
simulated camera leans with the legs and its image shifts, pointing stays accurate with the torso leaning."""
import math

import numpy as np
import pytest

from dec_common.paths import config_dir
from dec_common.pepper import JOINTS, REST_POSE
from gesture_execution.goals import bow_nod_plan
from gesture_execution.kinematics import arms, world_to_torso
from pepper_sim.backend import SimBackend
from pepper_sim.camera import camera_pose
from pepper_sim.scenario import load_scenario
from pepper_sim.scene import load_scene


# ---------------------------------------------------------------------- the test's own chain (4 x 4 matrices)
def trans(x, y, z):
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def rot(axis, a):
    c, s = math.cos(a), math.sin(a)
    m = np.eye(4)
    i, j = {"x": (1, 2), "y": (2, 0), "z": (0, 1)}[axis]
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


def torso_world(q, x=0.0, y=0.0, theta=0.0):
    """URDF rows: HipRoll torso->Hip (0, 0, -0.139) about x; HipPitch Hip->Pelvis (0, 0, -0.079) about y;
    KneePitch Pelvis->Tibia (0, 0, -0.268) about y; base_footprint 0.334 m below the Tibia."""
    base_in_torso = (trans(0.00002, 0, -0.139) @ rot("x", q["HipRoll"]) @ trans(0, 0, -0.079)
                     @ rot("y", q["HipPitch"]) @ trans(0, 0, -0.268) @ rot("y", q["KneePitch"]) @ trans(0, 0, -0.334))
    return trans(x, y, 0) @ rot("z", theta) @ np.linalg.inv(base_in_torso)


def head_world(q, **pose):
    return torso_world(q, **pose) @ trans(-0.038, 0, 0.1699) @ rot("z", q["HeadYaw"]) @ rot("y", q["HeadPitch"])


def camera_top_world(q, **pose):
    return head_world(q, **pose) @ trans(0.0868, 0, 0.1631)


def arm_tip_and_shoulder(q, side, **pose):
    s = 1.0 if side == "L" else -1.0
    torso = torso_world(q, **pose)
    shoulder = torso @ trans(-0.057, s * 0.14974, 0.08682)
    tip = (shoulder @ rot("y", q[f"{side}ShoulderPitch"]) @ rot("z", q[f"{side}ShoulderRoll"])
           @ trans(0.1812, s * 0.015, 0.00013) @ rot("y", -0.157079) @ rot("x", q[f"{side}ElbowYaw"])
           @ rot("z", q[f"{side}ElbowRoll"]) @ trans(0.15, 0, 0) @ rot("x", q[f"{side}WristYaw"]) @ trans(0.07, 0, 0))
    return tip[:3, 3], shoulder[:3, 3]


# ---------------------------------------------------------------------- the bow
def test_the_chain_here_puts_the_torso_at_its_published_height():
    upright = {j: 0.0 for j in ("HipRoll", "HipPitch", "KneePitch")}
    assert torso_world(upright)[2, 3] == pytest.approx(0.820, abs=1e-4)


def test_a_bow_moves_the_head_towards_the_visitor():
    visitor = np.array([1.0, 0.0, 1.6])             # in front of a robot at the origin facing +x
    trajectory = bow_nod_plan("bow", 20, REST_POSE, 2.0)
    assert trajectory.joints == ["HipPitch"]
    bowed = dict(REST_POSE, HipPitch=trajectory.keyframes[0][0])
    assert bowed["HipPitch"] == pytest.approx(REST_POSE["HipPitch"] - math.radians(20))
    before, after = head_world(REST_POSE)[:3, 3], head_world(bowed)[:3, 3]
    assert after[0] > before[0] + 0.1                                     # forward
    assert after[2] < before[2]                                           # and lower
    assert np.linalg.norm(visitor - after) < np.linalg.norm(visitor - before) - 0.05
    assert trajectory.keyframes[0][-1] == pytest.approx(REST_POSE["HipPitch"])   # and back up


@pytest.mark.parametrize("legs", [dict(HipRoll=0.0, HipPitch=0.0, KneePitch=0.0),
                                  dict(HipRoll=0.0, HipPitch=-0.35, KneePitch=0.0),
                                  dict(HipRoll=0.2, HipPitch=0.3, KneePitch=-0.25),
                                  dict(HipRoll=-0.4, HipPitch=-0.8, KneePitch=0.5)])
def test_the_simulated_camera_leans_with_hip_and_knee(legs):
    q = dict(REST_POSE, **legs, HeadYaw=0.4, HeadPitch=0.2)
    position, rotation = camera_pose(1.0, 2.0, 0.7, q["HeadYaw"], q["HeadPitch"], legs=legs)
    expected = camera_top_world(q, x=1.0, y=2.0, theta=0.7)
    assert np.allclose(position, expected[:3, 3], atol=1e-4)
    assert np.allclose(rotation, expected[:3, :3], atol=1e-6)


def test_the_camera_image_shifts_up_when_the_robot_bows():
    scenario = load_scenario(config_dir() / "sim" / "tour_default.yaml")
    backend = SimBackend(load_scene(config_dir() / "sim" / "dec_exhibition_scene.yaml"), scenario, None,
                         width=320, height=240)
    robot = scenario.robot_start
    visitor = scenario.visitors[0]
    for v in scenario.visitors:
        v.present = v is visitor
    visitor.x, visitor.y = robot[0] + 2.0 * math.cos(robot[2]), robot[1] + 2.0 * math.sin(robot[2])
    visitor.view = "front"
    backend.joints.angles.update(HeadYaw=0.0, HeadPitch=-0.2)
    upright = backend.camera("front").faces
    backend.joints.angles["HipPitch"] = REST_POSE["HipPitch"] - 0.3
    bowed = backend.camera("front").faces
    assert len(upright) == 1 and len(bowed) == 1
    # the camera pitches down by about 0.3 rad: what is ahead moves up the image by about fy * 0.3
    fy = backend.front_camera.fy
    shift = upright[0].v - bowed[0].v
    assert 0.2 * fy < shift < 0.5 * fy, (upright[0].v, bowed[0].v)
    assert bowed[0].u == pytest.approx(upright[0].u, abs=8)


# ---------------------------------------------------------------------- pointing with the torso leaning
@pytest.mark.parametrize("legs", [dict(REST_POSE), dict(HipRoll=0.0, HipPitch=-0.35, KneePitch=0.0),
                                  dict(HipRoll=0.15, HipPitch=0.2, KneePitch=-0.2)])
def test_pointing_accuracy_holds_with_the_hip_lean(legs):
    pose = dict(x=1.5, y=-0.5, theta=0.6)
    worst = 0.0
    model = arms()
    for azimuth in np.radians([-70, -45, -20, 20, 45, 70]):
        for height in (0.3, 1.0, 1.8):
            for distance in (1.5, 3.0):
                bearing = pose["theta"] + azimuth
                target = np.array([pose["x"] + distance * math.cos(bearing),
                                   pose["y"] + distance * math.sin(bearing), height])
                local = world_to_torso(target, pose["x"], pose["y"], pose["theta"], legs)
                solution = model.solve_pointing(local)
                assert solution.reachable
                q = {**REST_POSE, **legs, **solution.joints}
                for name, value in solution.joints.items():
                    assert JOINTS[name].within(value)
                tip, shoulder = arm_tip_and_shoulder(q, solution.side, **pose)
                ray, wanted = tip - shoulder, target - shoulder
                cos = ray @ wanted / np.linalg.norm(ray) / np.linalg.norm(wanted)
                worst = max(worst, math.degrees(math.acos(min(1.0, cos))))
    assert worst < 2.0
