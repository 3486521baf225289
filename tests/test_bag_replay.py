"""Rosbag replay: the committed robot-like simulator bag (tools/record_robot_bag.py: JPEG colour,
compressedDepth, 48 kHz x 4 microphones, joint states, odometry with drift, laser, tf and the latched
tf_static, and the simulator's ground truth) played by ``dec bag play`` into person_detection,
face_detection, speech_event and localization (with map_server); their outputs against the ground truth.
The robot's pose is read as a tf consumer reads it: localization's map -> odom chained with the bag's
odom -> base_footprint; tf_static reaches localization and a listener that subscribes in the middle of the
play (latched). And a bag in DEC's format (sqlite3, CompressedImage on /camera/color/image_raw/compressed)
played into person_detection with its topics remapped at play time.

Gaze: the front-facing visitor (amina) looks at the robot and must be seen in mutual gaze; the simulator
draws the turned face (grace, view "side") as the frontal photo squeezed sideways, which a head-pose model
reads as frontal, so her gaze is printed and not held to the ground truth (her face's detection and id are).
"""
import math
import subprocess
import sys
import threading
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
from dec_common.qos import LATCHED_QOS
from dec_common.speech_recognition import words
from dec_common.testing import NodeProcess, RosHarness, bring_up, wait_for
from dec_common.transforms import TransformBuffer, TransformError, add_tf_message, stamp_seconds
from dec_interfaces.msg import FaceDetection, PersonDetection
from dec_launch.bag import read_info
from face_detection.face_detection_node import FaceDetectionNode
from pepper_navmap.evaluation import PoseTrack, pose_error
from pepper_navmap.localization_node import LocalizationNode
from pepper_navmap.map_server_node import MapServerNode
from pepper_sim.projection import visitors_in_view
from person_detection.person_detection_node import PersonDetectionNode
from tf2_msgs.msg import TFMessage

pytestmark = pytest.mark.process

DATA = Path(__file__).parent / "data"
BAG = DATA / "robot_sim_bag"
TRUTH = DATA / "robot_sim_bag_truth.yaml"
DEC_BAG = DATA / "dec_format_bag"
COLOR = "/naoqi_driver/camera/front/image_raw/compressed"
INFO = "/naoqi_driver/camera/front/camera_info"
RATE = 0.5                 # half speed: the four modules share a loaded two-core machine
#: the image modules work on the newest frame and skip the ones that came while they were busy: on a
#: loaded machine few frames may get an answer (how many is their throughput: the benchmarks'); each answer
#: is checked, and there must be enough of them while the robot stands and while it drives
MIN_ANSWERS_STANDING = 4
MIN_ANSWERS_DRIVING = 2
U_TOLERANCE_PX = 60.0
#: the visitors' words a transcript must contain: whisper tiny.en on espeak's voices spells the rest its own
#: way ("Hello robot, where is the mobile money exhibit?" came out as "But where is the mobile money and
#: save it?", "This museum is wonderful" as "This new year is wonderful")
KEY_WORDS = {"amina": {"money"}, "grace": {"wonderful"}}
COLLECT = {"/person_detection/data": PersonDetection, "/face_detection/data": FaceDetection,
           "/speech_event/text": String, "/localization": Odometry, "/sim/visitors": PersonDetection,
           "/sim/robot_pose": Odometry, "/sim/face_detection/data": FaceDetection, "/joint_states": JointState,
           INFO: CameraInfo, COLOR: CompressedImage, "/tf": TFMessage, "/tf_static": TFMessage}
RELIABLE_TOPICS = {"/tf", "/tf_static"}
#: bag time (s, at the bag's pace) after which a listener subscribes to /tf_static, long after it was played
LATE_SUBSCRIBER_AT = 4.0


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
    localhost at these rates with a deep queue). tf, whose publishers are all reliable (the player as
    recorded, localization), is taken reliably: a lookup needs every edge."""
    node = harness.make_node("bag_replay_probe")
    qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT)
    reliable = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    got: dict[str, list] = {t: [] for t in topics}
    for topic, cls in topics.items():
        node.create_subscription(cls, topic, lambda m, t=topic: got[t].append(m),
                                 reliable if topic in RELIABLE_TOPICS else qos)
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
        localization = lifecycle_up(harness, LocalizationNode(context=harness.context, parameter_overrides=[
            Parameter("seed", value=5), Parameter("initial_pose_x", value=float(x)),
            Parameter("initial_pose_y", value=float(y)), Parameter("initial_pose_theta", value=float(theta))]))
        lifecycle_up(harness, PersonDetectionNode(context=harness.context, parameter_overrides=[
            Parameter("use_compressed", value=True)]))
        # faces in the whole image: a frame the loaded person detector skipped must not hide its faces
        lifecycle_up(harness, FaceDetectionNode(context=harness.context, parameter_overrides=[
            Parameter("use_compressed", value=True), Parameter("require_person_detection", value=False)]))
        bring_up(harness.make_node("bag_replay_lifecycle"), "/speech_event", timeout=120.0)
        late: list = []

        def subscribe_late() -> None:
            harness.make_node("late_tf_static_listener").create_subscription(TFMessage, "/tf_static", late.append,
                                                                             LATCHED_QOS)
        # the player waits for the subscribers (up to 10 s) before it plays: the listener comes within the play
        late_timer = threading.Timer(LATE_SUBSCRIBER_AT / RATE, subscribe_late)
        t0 = time.monotonic()
        late_timer.start()
        result = play(BAG)
        played = time.monotonic() - t0
        late_timer.cancel()
        assert result.returncode == 0, result.stdout + result.stderr
        # the last utterance is transcribed after its trailing silence
        wait_for(lambda: len(got["/speech_event/text"]) >= len(truth["visitors"]), 30.0)
        # tf (the bag's, the fastest stream, and localization's map -> odom) comes reliably: a loaded
        # machine may still be taking it from the queue
        wait_for(lambda: len(got["/tf"]) >= truth["topics"]["/tf"] + len(got["/localization"]), 30.0)
        time.sleep(1.0)
        log = speech.output()
    print(f"played in {played:.1f} s: " + ", ".join(f"{t} {len(m)}" for t, m in got.items()))
    return {"got": got, "truth": truth, "speech_log": log, "player": result.stdout, "late_tf_static": late,
            "localization_frames": localization.buffer}


def test_person_detection_tracks_each_visitor_with_one_id_and_true_depth(replay):
    got = replay["got"]
    frames, data = got[COLOR], got["/person_detection/data"]
    truth = {k: got[k] for k in ("/sim/visitors", "/sim/robot_pose", "/joint_states", INFO)}
    assert len(frames) >= 60 and all(truth.values()), {k: len(v) for k, v in got.items()}
    assert_answers_standing_and_driving(replay, [_t(m.header.stamp) for m in data], len(frames))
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


def assert_answers_standing_and_driving(replay, stamps: list[float], frames: int) -> None:
    """Enough answers of an image module to check them, before the robot drives and while it drives."""
    drive_from = read_info(BAG).start_ns / 1e9 + replay["truth"]["drive"][0]["from"]
    standing = sum(s < drive_from for s in stamps)
    driving = len(stamps) - standing
    assert standing >= MIN_ANSWERS_STANDING and driving >= MIN_ANSWERS_DRIVING, \
        f"{standing} answers while standing, {driving} while driving, for {frames} frames"


def _inside(face, truth) -> bool:
    return abs(face.centroid.x - truth.centroid.x) < truth.width * 0.75 and \
        abs(face.centroid.y - truth.centroid.y) < truth.height * 0.75


def test_face_detection_finds_the_faces_with_one_id_each_and_mutual_gaze(replay):
    got = replay["got"]
    truth = {round(_t(m.header.stamp), 4): m for m in got["/sim/face_detection/data"]}
    found = {round(_t(m.header.stamp), 4): m for m in got["/face_detection/data"]}
    answered = sorted(s for s in truth if s in found)
    assert_answers_standing_and_driving(replay, answered, len(truth))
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


def tf_tree(got) -> TransformBuffer:
    """Every transform played and published: the bag's tf (odom -> base_footprint, base_link, Head), its
    tf_static (the camera mounts) and localization's map -> odom."""
    tree = TransformBuffer(cache_time=1e6, tolerance=0.1)
    for msg in got["/tf_static"]:
        add_tf_message(tree, msg.transforms, static=True)
    for msg in sorted(got["/tf"], key=lambda m: min(stamp_seconds(t.header.stamp) for t in m.transforms)):
        add_tf_message(tree, msg.transforms)
    return tree


def bag_messages(topic: str, cls) -> list:
    """A topic's messages as the bag holds them (not replayed)."""
    from rclpy.serialization import deserialize_message
    from rosbags.rosbag2 import Reader
    with Reader(BAG) as reader:
        conns = [c for c in reader.connections if c.topic == topic]
        return [deserialize_message(bytes(data), cls) for _, _, data in reader.messages(conns)]


def test_the_bags_tf_is_the_odometry():
    """odom -> base_footprint on the bag's /tf is its odometry, stamp for stamp (as the bridge publishes it)."""
    messages = bag_messages("/naoqi_driver/odom", Odometry)
    odometry = {_t(m.header.stamp): m.pose.pose for m in messages}   # a stalled physics step repeats a stamp
    odom_tf = [t for m in bag_messages("/tf", TFMessage) for t in m.transforms if t.header.frame_id == "odom"]
    assert {t.child_frame_id for t in odom_tf} == {"base_footprint"} and len(odom_tf) == len(messages) > 200
    for t in odom_tf:
        pose = odometry[_t(t.header.stamp)]
        assert (t.transform.translation.x, t.transform.translation.y, yaw_of(t.transform.rotation)) == \
            pytest.approx((pose.position.x, pose.position.y, yaw_of(pose.orientation)), abs=1e-9)


def test_the_replayed_tf_connects_the_map_to_the_camera_and_tf_static_is_latched(replay):
    got = replay["got"]
    children = {t.child_frame_id for m in got["/tf"] for t in m.transforms}
    assert {"base_footprint", "base_link", "Head"} <= children, children
    # the mounts, once; a listener that subscribed long after they were played got them too (latched)
    mounts = {t.child_frame_id for m in got["/tf_static"] for t in m.transforms}
    assert {"CameraTop_frame", "CameraTop_optical_frame", "CameraDepth_optical_frame"} <= mounts, mounts
    assert len(got["/tf_static"]) == 1, len(got["/tf_static"])
    assert [{t.child_frame_id for t in m.transforms} for m in replay["late_tf_static"]] == [mounts]
    # localization, subscribed before the play, has them in its tree
    assert replay["localization_frames"].can_transform("Head", "CameraTop_optical_frame")
    # the whole tree: the map to the head camera, with localization's map -> odom
    tree, t = tf_tree(got), _t(got["/localization"][-1].header.stamp)
    camera = tree.lookup("map", "CameraTop_optical_frame", t)
    assert 0.9 < camera.translation[2] < 1.5, camera.translation      # Pepper's head camera, about 1.1 m up


def test_localization_follows_the_true_pose(replay):
    """The estimate as a tf consumer (the navigator) reads it: localization's map -> odom on tf, chained with
    the bag's odom -> base_footprint at each estimate's time."""
    got = replay["got"]
    track = PoseTrack(keep=100000)
    for m in got["/sim/robot_pose"]:
        p = m.pose.pose
        track.add(_t(m.header.stamp), p.position.x, p.position.y, yaw_of(p.orientation))
    tree = tf_tree(got)
    estimates, missing = [], []
    for m in got["/localization"]:
        t = _t(m.header.stamp)
        try:
            estimates.append((t, tree.lookup("map", "base_footprint", t).xy_yaw))
        except TransformError as exc:
            missing.append(str(exc))
    assert len(missing) <= 0.05 * len(got["/localization"]), missing[:5]
    # the chain and localization's own estimate agree
    own = {round(_t(m.header.stamp), 6): m.pose.pose for m in got["/localization"]}
    for t, (x, y, _) in estimates:
        p = own[round(t, 6)].position
        assert math.hypot(x - p.x, y - p.y) < 0.02, (t, (x, y), (p.x, p.y))
    errors = [pose_error(pose, track.at(t)) for t, pose in estimates if track.at(t) is not None]
    assert len(errors) >= 50, f"{len(errors)} estimates with ground truth ({len(estimates)} in all)"
    xy = sorted(e[0] for e in errors)
    yaw = sorted(math.degrees(e[1]) for e in errors)
    p95 = int(0.95 * (len(errors) - 1))
    print(f"localization error p95 {xy[p95]:.3f} m {yaw[p95]:.2f} deg, max {xy[-1]:.3f} m {yaw[-1]:.2f} deg")
    # a short drive gives the filter few updates (update_min_d 0.15 m): its estimate stays within the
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
        # the detector works on the newest frame: the last one played gets its answer, late on a loaded machine
        frames, data = got[COLOR], got["/person_detection/data"]
        wait_for(lambda: frames and data and max(_t(m.header.stamp) for m in data) >= _t(frames[-1].header.stamp),
                 30.0)
    assert len(frames) >= 8, f"{len(frames)} frames arrived on the remapped topic"
    data.sort(key=lambda m: _t(m.header.stamp))
    confirmed = [m for m in data if _t(m.header.stamp) > _t(frames[0].header.stamp)]
    # how many frames get an answer is the detector's throughput (the benchmark's): enough to check the ids
    assert len(confirmed) >= 3, f"{len(confirmed)} answers after the first of {len(frames)} frames"
    assert all(len(m.persons) == 2 for m in confirmed), [len(m.persons) for m in data]
    left_ids = {min(m.persons, key=lambda p: p.centroid.x).label_id for m in confirmed}
    right_ids = {max(m.persons, key=lambda p: p.centroid.x).label_id for m in confirmed}
    assert len(left_ids) == len(right_ids) == 1 and left_ids != right_ids, (left_ids, right_ids)
    assert all(p.centroid.z == 0.0 and math.isnan(p.position.z) for m in confirmed for p in m.persons)
