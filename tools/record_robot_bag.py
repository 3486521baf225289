"""Record the robot-like replay bag from the simulator, with its ground truth beside it.

The NAOqi bridge (sim backend) plays the scenario config/sim/robot_bag.yaml with odometry drift on; this
script drives the base (still while the visitors speak, then forward and a small turn there and back),
republishes the raw depth at half resolution (320 x 240, Pepper's depth camera) as image_transport
compressedDepth, and records what a robot's bag holds: JPEG colour, compressedDepth, colour camera_info,
the microphones (48 kHz x 4), joint states, odometry, the laser, /tf (odom -> base_footprint, base_link,
Head) and the latched /tf_static (the camera mounts; recorded with its transient-local QoS, so
``dec bag play`` plays it latched), plus the simulator's ground truth (/sim/visitors, /sim/robot_pose,
/sim/face_detection/data).
Written to tests/data/robot_sim_bag (mcap) and tests/data/robot_sim_bag_truth.yaml (what each visitor said
and when, their gaze, the robot's true path). It also writes tests/data/dec_format_bag: a few seconds of the
colour stream in DEC's format (sqlite3 storage, sensor_msgs/CompressedImage on
/camera/color/image_raw/compressed, camera_info on /camera/color/camera_info), to be replayed with its
topics remapped.

    unshare -n bash -c 'ip link set lo up && ./dec python tools/record_robot_bag.py'

(in its own network namespace so no other ROS system is recorded).
"""
from __future__ import annotations

import argparse
import math
import shutil
import sys
import threading
import time
from pathlib import Path

import yaml
from sim_recording import COLOR, COLOR_INFO, DEPTH, RecordingError, SimRecording, bag_size_mb

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data"
SCENARIO = "robot_bag"
INFO = COLOR_INFO
SENSORS = [COLOR + "/compressed", DEPTH + "/compressedDepth", INFO, "/naoqi_driver/audio", "/joint_states",
           "/naoqi_driver/odom", "/naoqi_driver/laser", "/tf", "/tf_static"]
TRUTH = ["/sim/visitors", "/sim/robot_pose", "/sim/face_detection/data"]
DEC_COLOR = "/camera/color/image_raw/compressed"
DEC_INFO = "/camera/color/camera_info"
#: (start s, end s, forward m/s, turn rad/s) after the first frame: still while the visitors speak
DRIVE = [(10.0, 13.0, 0.2, 0.0), (13.0, 14.5, 0.0, 0.1), (14.5, 16.0, 0.0, -0.1)]


def write_dec_bag(src: Path, out: Path, seconds: float) -> dict[str, int]:
    """The first ``seconds`` of src's colour stream and camera_info, as DEC's robot recorded them: sqlite3
    storage, DEC's RealSense topic names; the recorded CDR bytes and stamps are copied unchanged."""
    from rosbags.rosbag2 import Reader, StoragePlugin, Writer

    from dec_launch.bag import make_typestore
    names = {COLOR + "/compressed": DEC_COLOR, INFO: DEC_INFO}
    if out.exists():
        shutil.rmtree(out)
    store = make_typestore()
    counts = {t: 0 for t in names.values()}
    with Reader(src) as reader:
        conns = [c for c in reader.connections if c.topic in names]
        end = reader.start_time + int(seconds * 1e9)
        writer = Writer(out, version=Writer.VERSION_LATEST, storage_plugin=StoragePlugin.SQLITE3)
        writer.open()
        try:
            out_conns = {c.topic: writer.add_connection(names[c.topic], c.msgtype, typestore=store) for c in conns}
            for conn, stamp, data in reader.messages(conns, stop=end):
                writer.write(out_conns[conn.topic], stamp, data)
                counts[names[conn.topic]] += 1
        finally:
            writer.close()
    return counts


def add_frames(src: Path, out: Path) -> dict[str, int]:
    """Copy the bag ``src`` to ``out`` (zstd-compressed mcap) with the frames the bridge publishes added from
    its own odometry and joint states (naoqi_bridge.frames): odom -> base_footprint on /tf with each
    odometry message (same stamp), base_link and Head on /tf with each joint state, and the camera mounts
    once on /tf_static (latched QoS) at the bag's start. For a recording made before the bridge had tf;
    messages per added topic."""
    from nav_msgs.msg import Odometry
    from rclpy.serialization import deserialize_message, serialize_message
    from rosbags.rosbag2 import Reader, StoragePlugin, Writer
    from rosbags.rosbag2.enums import CompressionFormat, CompressionMode
    from sensor_msgs.msg import JointState

    from dec_common.geometry import yaw_of
    from dec_common.qos import COMMAND_QOS, LATCHED_QOS
    from dec_common.time_stamps import stamp_from_ns
    from dec_launch.bag import ensure_type, make_typestore, offered_qos
    from naoqi_bridge import frames

    def qos(profile):
        return offered_qos([type("Endpoint", (), {"qos_profile": profile})()])

    if out.exists():
        shutil.rmtree(out)
    store = make_typestore()
    with Reader(src) as reader:
        items = [(stamp, conn.topic, conn.msgtype, bytes(data)) for conn, stamp, data in reader.messages()]
        start = reader.start_time
    added = []
    for stamp, topic, _, data in items:
        if topic == "/naoqi_driver/odom":
            odom = deserialize_message(data, Odometry)
            p = odom.pose.pose
            tf = frames.tf_message([frames.odom_frame(p.position.x, p.position.y, yaw_of(p.orientation))], 0.0)
            tf.transforms[0].header.stamp = odom.header.stamp
            added.append((stamp, "/tf", serialize_message(tf)))
        elif topic == "/joint_states":
            joints = deserialize_message(data, JointState)
            tf = frames.tf_message(frames.joint_frames(dict(zip(joints.name, joints.position))), 0.0)
            for t in tf.transforms:
                t.header.stamp = joints.header.stamp
            added.append((stamp, "/tf", serialize_message(tf)))
    static = frames.tf_message(frames.mount_frames(), 0.0)
    for t in static.transforms:
        t.header.stamp = stamp_from_ns(start)
    added.append((start, "/tf_static", serialize_message(static)))
    writer = Writer(out, version=Writer.VERSION_LATEST, storage_plugin=StoragePlugin.MCAP)
    writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
    writer.open()
    try:
        conns = {}
        for topic, msgtype, profile in sorted({(t, m, None) for _, t, m, _ in items}) + [
                ("/tf", "tf2_msgs/msg/TFMessage", COMMAND_QOS), ("/tf_static", "tf2_msgs/msg/TFMessage", LATCHED_QOS)]:
            ensure_type(store, msgtype)
            conns[topic] = writer.add_connection(topic, msgtype, typestore=store,
                                                 offered_qos_profiles=qos(profile) if profile else ())
        merged = sorted([(stamp, topic, data) for stamp, topic, _, data in items] + added, key=lambda m: m[0])
        for stamp, topic, data in merged:
            writer.write(conns[topic], stamp, data)
    finally:
        writer.close()
    return {"/tf": sum(1 for a in added if a[1] == "/tf"), "/tf_static": 1}


def robot_path(bag: Path, period: float = 0.5) -> list[list[float]]:
    """[t (s from the bag's start), x, y, theta] of the true robot pose, every ``period`` s."""
    from rosbags.rosbag2 import Reader

    from dec_common.geometry import yaw_of
    from dec_launch.bag import make_typestore
    store = make_typestore()
    path: list[list[float]] = []
    with Reader(bag) as reader:
        conns = [c for c in reader.connections if c.topic == "/sim/robot_pose"]
        for conn, stamp, data in reader.messages(conns):
            t = (stamp - reader.start_time) / 1e9
            if path and t - path[-1][0] < period:
                continue
            p = store.deserialize_cdr(data, conn.msgtype).pose.pose
            path.append([round(t, 3), round(p.position.x, 4), round(p.position.y, 4),
                         round(yaw_of(p.orientation), 4)])
    return path


def add_frames_to_recording(src: Path, out: Path, truth_file: Path) -> int:
    """``--add-frames``: the bag with tf (add_frames) and the truth's message counts for it."""
    from dec_launch.bag import read_info
    if src.resolve() == out.resolve():
        print("--add-frames needs another folder than --out (it is replaced)", file=sys.stderr)
        return 1
    counts = add_frames(src, out)
    truth = yaml.safe_load(truth_file.read_text())
    truth["topics"] = {t.name: t.count for t in read_info(out).topics}
    truth_file.write_text(yaml.safe_dump(truth, sort_keys=False, width=110))
    print(f"wrote {out} ({bag_size_mb(out):.2f} MB), added {counts}")
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(DATA / "robot_sim_bag"), help="bag folder (replaced)")
    parser.add_argument("--truth", default=str(DATA / "robot_sim_bag_truth.yaml"))
    parser.add_argument("--dec-out", default=str(DATA / "dec_format_bag"), help="DEC-format bag (replaced)")
    parser.add_argument("--dec-seconds", type=float, default=3.0)
    parser.add_argument("--seconds", type=float, default=17.0, help="recording length after the first frame")
    parser.add_argument("--fps", type=float, default=5.0, help="camera frame rate")
    parser.add_argument("-v", "--log", action="store_true", help="print the end of the bridge's log")
    parser.add_argument("--add-frames", metavar="BAG", default=None,
                        help="record nothing: write --out from BAG (a recording without tf) with the bridge's "
                             "frames added from its odometry and joint states, and update the truth's topics")
    args = parser.parse_args()
    if args.add_frames:
        return add_frames_to_recording(Path(args.add_frames), Path(args.out), Path(args.truth))

    from geometry_msgs.msg import Twist

    from pepper_sim.scenario import load_scenario

    scenario = load_scenario(ROOT / "config" / "sim" / f"{SCENARIO}.yaml")
    out = Path(args.out)
    bridge_params = ["laser_rate:=10.0", "joint_states_rate:=10.0", "odom_rate:=15.0", "imu_rate:=0.0",
                     "odom_scale_error:=0.03", "odom_yaw_drift:=0.03", "odom_noise:=0.01"]
    try:
        with SimRecording(out, SENSORS + TRUTH, SCENARIO, args.fps, jpeg_quality=75, bridge_params=bridge_params,
                          node_name="robot_bag_recorder", compress=True) as recording:
            cmd = recording.node.create_publisher(Twist, "/cmd_vel", 10)
            started = time.time()
            stop = threading.Event()

            def drive() -> None:
                while not stop.wait(0.1):
                    t = time.time() - started
                    vx, wz = next(((v, w) for a, b, v, w in DRIVE if a <= t < b), (0.0, 0.0))
                    msg = Twist()
                    msg.linear.x, msg.angular.z = vx, wz
                    cmd.publish(msg)

            driver = threading.Thread(target=drive, daemon=True)
            driver.start()
            time.sleep(args.seconds)
            stop.set()
            driver.join(1.0)
            counts = recording.stop()
            activated = recording.activated
            log = recording.bridge_log(3000)
    except RecordingError as exc:
        print(exc, file=sys.stderr)
        return 1
    from rosbags.rosbag2 import Reader
    with Reader(out) as reader:
        bag_start = reader.start_time / 1e9
    truth = {
        "description": "Ground truth of robot_sim_bag (tools/record_robot_bag.py, scenario config/sim/robot_bag.yaml); "
                       "times in seconds from the bag's start.",
        "scenario": SCENARIO,
        "duration": round(args.seconds, 1),
        "camera_fps": args.fps,
        "visitors": [{
            "id": v.id, "position": [v.x, v.y], "height": v.height, "view": v.view,
            "mutual_gaze": v.view == "front",
            "says": [{"t": round(activated + u.at - bag_start, 2), "text": u.text} for u in v.says]}
            for v in scenario.visitors],
        "robot_start": list(scenario.robot_start),
        "drive": [{"from": round(a + started - bag_start, 2), "to": round(b + started - bag_start, 2), "forward": v,
                   "turn": w} for a, b, v, w in DRIVE],
        "robot_path": robot_path(out),
        "topics": {t: n for t, n in sorted(counts.items())},
    }
    Path(args.truth).write_text(yaml.safe_dump(truth, sort_keys=False, width=110))
    dec_counts = write_dec_bag(out, Path(args.dec_out), args.dec_seconds)
    for folder in (out, Path(args.dec_out)):
        print(f"wrote {folder} ({bag_size_mb(folder):.2f} MB)")
    print(", ".join(f"{t} {n}" for t, n in sorted(counts.items())) + f"; DEC format: {dec_counts}")
    if args.log:
        print(log)
    if any(math.isnan(x) for p in truth["robot_path"] for x in p):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
