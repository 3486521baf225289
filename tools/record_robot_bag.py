"""Record the robot-like replay bag from the simulator, with its ground truth beside it.

The NAOqi bridge (sim backend) plays the scenario config/sim/robot_bag.yaml with odometry drift on; this
script drives the base (still while the visitors speak, then forward and a small turn there and back),
republishes the raw depth at half resolution (320 x 240, Pepper's depth camera) as image_transport
compressedDepth, and records what a robot's bag holds: JPEG colour, compressedDepth, colour camera_info,
the microphones (48 kHz x 4), joint states, odometry, the laser and /tf, /tf_static when the bridge
publishes them, plus the simulator's ground truth (/sim/visitors, /sim/robot_pose, /sim/face_detection/data).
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

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data"
SCENARIO = "robot_bag"
COLOR = "/naoqi_driver/camera/front/image_raw"
DEPTH = "/naoqi_driver/camera/depth/image_raw"
INFO = "/naoqi_driver/camera/front/camera_info"
SENSORS = [COLOR + "/compressed", DEPTH + "/compressedDepth", INFO, "/naoqi_driver/audio", "/joint_states",
           "/naoqi_driver/odom", "/naoqi_driver/laser"]
OPTIONAL = ["/tf", "/tf_static"]          # recorded when the bridge publishes them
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


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(DATA / "robot_sim_bag"), help="bag folder (replaced)")
    parser.add_argument("--truth", default=str(DATA / "robot_sim_bag_truth.yaml"))
    parser.add_argument("--dec-out", default=str(DATA / "dec_format_bag"), help="DEC-format bag (replaced)")
    parser.add_argument("--dec-seconds", type=float, default=3.0)
    parser.add_argument("--seconds", type=float, default=17.0, help="recording length after the first frame")
    parser.add_argument("--fps", type=float, default=5.0, help="camera frame rate")
    parser.add_argument("-v", "--log", action="store_true", help="print the end of the bridge's log")
    args = parser.parse_args()

    import numpy as np
    from geometry_msgs.msg import Twist
    from sensor_msgs.msg import CompressedImage, Image

    from dec_common.images import encode_compressed_depth
    from dec_common.lifecycle_client import LifecycleClient
    from dec_common.qos import SENSOR_QOS
    from dec_common.testing import NodeProcess, RosHarness, wait_for
    from dec_launch.bag import BagRecorder
    from pepper_sim.scenario import load_scenario

    scenario_file = ROOT / "config" / "sim" / f"{SCENARIO}.yaml"
    scenario = load_scenario(scenario_file)
    out = Path(args.out)
    if out.exists():
        shutil.rmtree(out)
    bridge = NodeProcess.module("naoqi_bridge.naoqi_bridge_node", ros_args=[
        "-p", "backend:=sim", "-p", f"scenario:={SCENARIO}", "-p", f"camera_fps:={args.fps}",
        "-p", "publish_compressed:=true", "-p", "jpeg_quality:=75", "-p", "laser_rate:=10.0",
        "-p", "joint_states_rate:=10.0", "-p", "odom_rate:=15.0", "-p", "imu_rate:=0.0",
        "-p", "odom_scale_error:=0.03", "-p", "odom_yaw_drift:=0.03", "-p", "odom_noise:=0.01"])
    with bridge, RosHarness() as harness:
        node = harness.make_node("robot_bag_recorder")
        depth_pub = node.create_publisher(CompressedImage, DEPTH + "/compressedDepth", SENSOR_QOS)
        cmd = node.create_publisher(Twist, "/cmd_vel", 10)
        frames = []

        def republish(msg: Image) -> None:
            mm = np.frombuffer(bytes(msg.data), "<u2").reshape(msg.height, msg.width)[::2, ::2]
            depth_pub.publish(CompressedImage(header=msg.header, format="16UC1; compressedDepth png",
                                              data=encode_compressed_depth(mm, level=9)))

        node.create_subscription(Image, DEPTH, republish, SENSOR_QOS)
        node.create_subscription(CompressedImage, COLOR + "/compressed", frames.append, SENSOR_QOS)
        client = LifecycleClient(node, "/naoqi_bridge")
        if not client.wait_for_services(30.0) or not client.change_state("configure", timeout=30.0):
            print(f"the bridge did not configure:\n{bridge.output()[-2000:]}", file=sys.stderr)
            return 1
        recorder = BagRecorder(node, out, SENSORS + OPTIONAL + TRUTH)
        if not client.change_state("activate", timeout=30.0):
            recorder.close()
            print(f"the bridge did not activate:\n{bridge.output()[-2000:]}", file=sys.stderr)
            return 1
        activated = time.time()           # the simulator's scenario clock starts here (within ~0.1 s)
        needed = set(SENSORS + TRUTH)
        if not wait_for(lambda: bool(frames) and not needed & set(recorder.missing()), 30.0):
            recorder.close()
            print(f"topics missing: {sorted(needed & set(recorder.missing()))}", file=sys.stderr)
            return 1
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
        counts = recorder.close()
        client.change_state("deactivate", timeout=10.0)
        log = bridge.output()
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
        size = sum(f.stat().st_size for f in folder.rglob("*") if f.is_file())
        print(f"wrote {folder} ({size / 1e6:.2f} MB)")
    print(", ".join(f"{t} {n}" for t, n in sorted(counts.items())) + f"; DEC format: {dec_counts}")
    if "--log" in sys.argv[1:] or "-v" in sys.argv[1:]:
        print(log[-3000:])
    missing_tf = [t for t in OPTIONAL if not counts.get(t)]
    if missing_tf:
        print(f"not published by the bridge, so not recorded: {', '.join(missing_tf)}")
    if any(math.isnan(x) for p in truth["robot_path"] for x in p):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
