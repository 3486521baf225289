"""Rosbag replay: the committed robot-like simulator bag (tools/record_robot_bag.py: JPEG colour,
compressedDepth, 48 kHz x 4 microphones, joint states, odometry with drift, laser, and the simulator's
ground truth) played by ``dec bag play`` into person_detection, face_detection, speech_event and
localization (with map_server); their outputs against the ground truth. And a bag in DEC's format (sqlite3,
CompressedImage on /camera/color/image_raw/compressed) played into person_detection with its topics
remapped at play time.

Gaze: the front-facing visitor (amina) looks at the robot and must be seen in mutual gaze; the simulator
draws the turned face (grace, view "side") as the frontal photo squeezed sideways, which a head-pose model
reads as frontal, so her gaze is printed and not held to the ground truth (her face's detection and id are).
"""
import math
import subprocess
import sys
import time
from collections import defaultdict
from pathlib import Path

import pytest
import yaml
from nav_msgs.msg import Odometry
from rclpy.lifecycle import TransitionCallbackReturn
from rclpy.parameter import Parameter
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import CameraInfo, CompressedImage, JointState
from std_msgs.msg import String

from dec_common.geometry import yaw_of
from dec_common.speech_recognition import words
from dec_common.testing import NodeProcess, RosHarness, bring_up, wait_for
from dec_interfaces.msg import FaceDetection, PersonDetection
from dec_launch.bag import read_info
from face_detection.face_detection_node import FaceDetectionNode
from pepper_navmap.evaluation import PoseTrack, pose_error
from pepper_navmap.localization_node import LocalizationNode
from pepper_navmap.map_server_node import MapServerNode
from pepper_sim.projection import visitors_in_view
from person_detection.person_detection_node import PersonDetectionNode

pytestmark = pytest.mark.process

DATA = Path(__file__).parent / "data"
BAG = DATA / "robot_sim_bag"
TRUTH = DATA / "robot_sim_bag_truth.yaml"
DEC_BAG = DATA / "dec_format_bag"
COLOR = "/naoqi_driver/camera/front/image_raw/compressed"
INFO = "/naoqi_driver/camera/front/camera_info"
RATE = 0.5                 # half speed: the four modules share a loaded two-core machine
#: the image modules work on the newest frame and skip the ones that came while they were busy: on a
#: loaded machine fewer frames get an answer (their throughput is the benchmarks'), each answer is checked
MIN_ANSWERED = 0.25
U_TOLERANCE_PX = 60.0
#: the visitors' words a transcript must contain: whisper tiny.en on espeak's voices spells the rest its own
#: way ("Hello robot, where is the mobile money exhibit?" came out as "But where is the mobile money and
#: save it?", "This museum is wonderful" as "This new year is wonderful")
KEY_WORDS = {"amina": {"money"}, "grace": {"wonderful"}}
COLLECT = {"/person_detection/data": PersonDetection, "/face_detection/data": FaceDetection,
           "/speech_event/text": String, "/localization": Odometry, "/sim/visitors": PersonDetection,
           "/sim/robot_pose": Odometry, "/sim/face_detection/data": FaceDetection, "/joint_states": JointState,
           INFO: CameraInfo, COLOR: CompressedImage}


def _t(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def _latest(items, t):
    before = [m for m in items if _t(m.header.stamp) <= t]
    return max(before, key=lambda m: _t(m.header.stamp)) if before else None


def play(bag: Path, *extra: str, rate: float = RATE, timeout: float = 120.0) -> subprocess.CompletedProcess:
    """``dec bag play`` as a process (what `./dec bag play` runs)."""
    return subprocess.run([sys.executable, "-m", "dec_launch.cli", "bag", "play", str(bag), "--rate", str(rate),
                           "--wait-for-subscribers", "10", *extra], capture_output=True, text=True, timeout=timeout)


def lifecycle_up(harness: RosHarness, node):
    harness.add_node(node)
    assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS, node.get_name()
    assert node.trigger_activate() == TransitionCallbackReturn.SUCCESS, node.get_name()
    return node


def collector(harness: RosHarness, topics: dict) -> dict[str, list]:
    """{topic: [messages]} as they arrive (best effort matches every publisher; nothing is dropped on
    localhost at these rates with a deep queue)."""
    node = harness.make_node("bag_replay_probe")
    qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT)
    got: dict[str, list] = {t: [] for t in topics}
    for topic, cls in topics.items():
        node.create_subscription(cls, topic, lambda m, t=topic: got[t].append(m), qos)
    return got


@pytest.fixture(scope="module")
def replay():
    """The robot bag played once into the four modules; what they published and the ground truth."""
    assert (BAG / "metadata.yaml").is_file() and TRUTH.is_file(), "record it with tools/record_robot_bag.py"
    truth = yaml.safe_load(TRUTH.read_text())
    x, y, theta = truth["robot_start"]
    # verbose: its log (printed when a transcript is wrong) shows the utterances it cut
    with NodeProcess.module("speech_event.speech_event_node", ros_args=["-p", "verbose_mode:=true"]) as speech, \
            RosHarness() as harness:
        got = collector(harness, COLLECT)
        lifecycle_up(harness, MapServerNode(context=harness.context))
        lifecycle_up(harness, LocalizationNode(context=harness.context, parameter_overrides=[
            Parameter("seed", value=5), Parameter("initial_pose_x", value=float(x)),
            Parameter("initial_pose_y", value=float(y)), Parameter("initial_pose_theta", value=float(theta))]))
        lifecycle_up(harness, PersonDetectionNode(context=harness.context, parameter_overrides=[
            Parameter("use_compressed", value=True)]))
        # faces in the whole image: a frame the loaded person detector skipped must not hide its faces
        lifecycle_up(harness, FaceDetectionNode(context=harness.context, parameter_overrides=[
            Parameter("use_compressed", value=True), Parameter("require_person_detection", value=False)]))
        bring_up(harness.make_node("bag_replay_lifecycle"), "/speech_event", timeout=120.0)
        t0 = time.monotonic()
        result = play(BAG)
        played = time.monotonic() - t0
        assert result.returncode == 0, result.stdout + result.stderr
        # the last utterance is transcribed after its trailing silence
        wait_for(lambda: len(got["/speech_event/text"]) >= len(truth["visitors"]), 30.0)
        time.sleep(1.0)
        log = speech.output()
    print(f"played in {played:.1f} s: " + ", ".join(f"{t} {len(m)}" for t, m in got.items()))
    return {"got": got, "truth": truth, "speech_log": log, "player": result.stdout}


def test_person_detection_tracks_each_visitor_with_one_id_and_true_depth(replay):
    got = replay["got"]
    frames, data = got[COLOR], got["/person_detection/data"]
    truth = {k: got[k] for k in ("/sim/visitors", "/sim/robot_pose", "/joint_states", INFO)}
    assert len(frames) >= 60 and all(truth.values()), {k: len(v) for k, v in got.items()}
    assert len(data) >= MIN_ANSWERED * len(frames), f"{len(data)} messages for {len(frames)} frames"
    ids: dict[str, set] = defaultdict(set)
    seen: dict[str, int] = defaultdict(int)
    missed, depth_errors = [], []
    with_depth = matched = 0
    for msg in sorted(data, key=lambda m: _t(m.header.stamp)):
        t = _t(msg.header.stamp)
        visitors, pose, joints, info = (_latest(truth[k], t) for k in truth)
        if None in (visitors, pose, joints, info):
            continue
        p = pose.pose.pose
        head = dict(zip(joints.name, joints.position))
        expected = visitors_in_view((p.position.x, p.position.y, yaw_of(p.orientation)), head.get("HeadYaw", 0.0),
                                    head.get("HeadPitch", 0.0),
                                    [(v.label_id, v.position.x, v.position.y) for v in visitors.persons],
                                    info.k[0], info.k[2], info.width)
        for vid, (u, depth) in expected.items():
            seen[vid] += 1
            match = [q for q in msg.persons if abs(q.centroid.x - u) < U_TOLERANCE_PX]
            if not match:
                if seen[vid] > 1:          # a track is confirmed on its second frame
                    missed.append((round(t, 2), vid, round(u)))
                continue
            assert len(match) == 1, f"{vid}: {len(match)} persons at u={u:.0f}"
            ids[vid].add(match[0].label_id)
            matched += 1
            if match[0].centroid.z > 0:       # 0: the frame went on without its depth partner
                with_depth += 1
                if abs(match[0].centroid.z - depth) > 0.10 * depth:
                    depth_errors.append((round(t, 2), vid, round(match[0].centroid.z, 2), round(depth, 2)))
        assert len(msg.persons) <= len(expected), f"a person where no visitor is: {msg.persons}"
    assert set(seen) == {v["id"] for v in replay["truth"]["visitors"]}, dict(seen)
    assert not missed, f"visitors in view but not detected: {missed}"
    assert not depth_errors, f"depth off by more than 10 %: {depth_errors}"
    # a colour frame waits 0.25 s (wall time) for its depth: on a loaded machine (the replay, three nodes
    # and the decoders on two cores) half of them or more can go on without; the depth found is checked above
    assert with_depth >= 0.3 * matched, f"depth for {with_depth} of {matched} detections"
    assert all(len(v) == 1 for v in ids.values()), f"ids changed: {dict(ids)}"
    assert len(set().union(*ids.values())) == len(ids), f"two visitors share an id: {dict(ids)}"


def _inside(face, truth) -> bool:
    return abs(face.centroid.x - truth.centroid.x) < truth.width * 0.75 and \
        abs(face.centroid.y - truth.centroid.y) < truth.height * 0.75


def test_face_detection_finds_the_faces_with_one_id_each_and_mutual_gaze(replay):
    got = replay["got"]
    truth = {round(_t(m.header.stamp), 4): m for m in got["/sim/face_detection/data"]}
    found = {round(_t(m.header.stamp), 4): m for m in got["/face_detection/data"]}
    answered = sorted(s for s in truth if s in found)
    assert len(answered) >= MIN_ANSWERED * len(truth), f"faces for {len(answered)} of {len(truth)} frames"
    gaze_of = {v["id"]: v["mutual_gaze"] for v in replay["truth"]["visitors"]}
    drive_from = read_info(BAG).start_ns / 1e9 + replay["truth"]["drive"][0]["from"]
    visible = hits = 0
    ids: dict[str, set] = defaultdict(set)
    still_ids: dict[str, set] = defaultdict(set)
    gaze: dict[str, list] = defaultdict(list)
    missed = []
    for s in answered[1:]:            # a face track is confirmed on its second frame
        for t in truth[s].faces:
            visible += 1
            match = [f for f in found[s].faces if _inside(f, t)]
            if match:
                hits += 1
                ids[t.label_id].add(match[0].label_id)
                if s < drive_from:
                    still_ids[t.label_id].add(match[0].label_id)
                gaze[t.label_id].append(match[0].mutual_gaze)
            else:
                missed.append((round(s - answered[0], 2), t.label_id, round(t.centroid.x), round(t.width),
                               [(round(f.centroid.x), round(f.width)) for f in found[s].faces]))
        for f in found[s].faces:
            assert any(_inside(f, t) for t in truth[s].faces), f"{s}: {f.label_id} at {f.centroid} is no visitor"
    print(f"faces: recall {hits}/{visible}; mutual gaze per visitor {({k: sum(v) / len(v) for k, v in gaze.items()})}")
    assert hits >= 0.9 * visible, missed
    assert set(ids) == set(still_ids) == set(gaze_of), dict(ids)
    # one id per visitor while the robot stands; while it turns, a loaded machine may skip frames far enough
    # apart that a small face box no longer overlaps its track (person boxes, larger, keep theirs): at most
    # one new id then, and never one shared by two visitors
    assert all(len(v) == 1 for v in still_ids.values()), dict(still_ids)
    assert all(len(v) <= 2 for v in ids.values()), dict(ids)
    assert sum(len(v) for v in ids.values()) == len(set().union(*ids.values())), dict(ids)
    looking = [vid for vid, g in gaze_of.items() if g]
    assert looking, "the bag's ground truth has nobody looking at the robot"
    for vid in looking:
        assert sum(gaze[vid]) >= 0.8 * len(gaze[vid]), f"{vid} looks at the robot: {gaze[vid]}"


def test_speech_event_transcribes_what_each_visitor_said(replay):
    texts = [m.data for m in replay["got"]["/speech_event/text"]]
    print(f"transcripts: {texts}")
    heard = [set(words(t)) for t in texts]
    for visitor in replay["truth"]["visitors"]:
        for said in visitor["says"]:
            assert KEY_WORDS[visitor["id"]] <= set(words(said["text"]))
            assert any(KEY_WORDS[visitor["id"]] <= h for h in heard), \
                f"{visitor['id']} said '{said['text']}'; transcripts {texts}\n{replay['speech_log'][-3000:]}"
    assert len(texts) == sum(len(v["says"]) for v in replay["truth"]["visitors"]), texts


def test_localization_follows_the_true_pose(replay):
    got = replay["got"]
    track = PoseTrack(keep=100000)
    for m in got["/sim/robot_pose"]:
        p = m.pose.pose
        track.add(_t(m.header.stamp), p.position.x, p.position.y, yaw_of(p.orientation))
    estimates = [(_t(m.header.stamp), (m.pose.pose.position.x, m.pose.pose.position.y,
                                       yaw_of(m.pose.pose.orientation))) for m in got["/localization"]]
    errors = [pose_error(pose, track.at(t)) for t, pose in estimates if track.at(t) is not None]
    assert len(errors) >= 50, f"{len(errors)} estimates with ground truth ({len(estimates)} in all)"
    xy = sorted(e[0] for e in errors)
    yaw = sorted(math.degrees(e[1]) for e in errors)
    p95 = int(0.95 * (len(errors) - 1))
    print(f"localization error p95 {xy[p95]:.3f} m {yaw[p95]:.2f} deg, max {xy[-1]:.3f} m {yaw[-1]:.2f} deg")
    # a short drive gives the filter few updates (update_min_d 0.25 m): its estimate stays within the
    # spread it started with; the accuracy over long drives is the navigation tests' and benchmark's
    assert xy[p95] < 0.20 and yaw[p95] < 3.0, (xy[p95], yaw[p95])
    assert xy[-1] < 0.30 and yaw[-1] < 10.0, (xy[-1], yaw[-1])
    # the robot drove: the estimate followed it (not a filter that stayed at the start pose)
    start, end = estimates[0][1], estimates[-1][1]
    moved = math.hypot(end[0] - start[0], end[1] - start[1])
    assert moved > 0.4, f"the estimate moved {moved:.2f} m"


def test_a_dec_format_bag_replays_into_person_detection_with_remapped_topics():
    """DEC's sqlite3 bag with the RealSense names; person_detection listens on Pepper's camera topics and
    has no depth stream (colour only: depth 0). Both visitors in view are tracked with one id each."""
    assert (DEC_BAG / "metadata.yaml").is_file(), "record it with tools/record_robot_bag.py"
    assert list(DEC_BAG.glob("*.db3")), "DEC's bags are sqlite3"
    with RosHarness() as harness:
        got = collector(harness, {"/person_detection/data": PersonDetection, COLOR: CompressedImage})
        lifecycle_up(harness, PersonDetectionNode(context=harness.context, parameter_overrides=[
            Parameter("use_compressed", value=True)]))
        result = play(DEC_BAG, "--remap", f"/camera/color/image_raw/compressed:={COLOR}",
                      f"/camera/color/camera_info:={INFO}", timeout=60.0)
        assert result.returncode == 0, result.stdout + result.stderr
        wait_for(lambda: len(got["/person_detection/data"]) >= len(got[COLOR]), 2.0)
    frames, data = got[COLOR], got["/person_detection/data"]
    assert len(frames) >= 8, f"{len(frames)} frames arrived on the remapped topic"
    assert len(data) >= 0.6 * len(frames), f"{len(data)} messages for {len(frames)} frames"
    data.sort(key=lambda m: _t(m.header.stamp))
    confirmed = [m for m in data if _t(m.header.stamp) > _t(frames[0].header.stamp)]
    assert confirmed and all(len(m.persons) == 2 for m in confirmed), [len(m.persons) for m in data]
    left_ids = {min(m.persons, key=lambda p: p.centroid.x).label_id for m in confirmed}
    right_ids = {max(m.persons, key=lambda p: p.centroid.x).label_id for m in confirmed}
    assert len(left_ids) == len(right_ids) == 1 and left_ids != right_ids, (left_ids, right_ids)
    assert all(p.centroid.z == 0.0 and math.isnan(p.position.z) for m in confirmed for p in m.persons)
