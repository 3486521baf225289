"""Record person_detection's test bag from the simulator (NAOqi bridge, sim backend).

The bridge renders the scenario config/sim/person_detection_bag.yaml; this script republishes its raw
depth at half resolution (320 x 240, as Pepper's depth camera gives it; the node scales boxes to it) as
compressedDepth (PNG with image_transport's 12-byte header, as a robot's image_transport would)
and records a few seconds of JPEG colour, compressedDepth, camera_info and the simulator's ground truth
(/sim/visitors, /sim/robot_pose, /joint_states) into an mcap bag:

    unshare -n bash -c 'ip link set lo up && ./dec python tools/record_sim_bag.py'

(in its own network namespace so no other ROS system is recorded).
"""
from __future__ import annotations

import argparse
import shutil
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_OUT = ROOT / "person_detection" / "test" / "data" / "sim_visitors_bag"
COLOR = "/naoqi_driver/camera/front/image_raw"
DEPTH = "/naoqi_driver/camera/depth/image_raw"
TOPICS = [COLOR + "/compressed", DEPTH + "/compressedDepth", "/naoqi_driver/camera/front/camera_info",
          "/sim/visitors", "/sim/robot_pose", "/joint_states"]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(DEFAULT_OUT), help="bag folder (replaced)")
    parser.add_argument("--seconds", type=float, default=4.0, help="recording length after the first frame")
    parser.add_argument("--fps", type=float, default=10.0, help="camera frame rate")
    parser.add_argument("--scenario", default="person_detection_bag")
    args = parser.parse_args()

    import cv2  # noqa: F401  (fail early without OpenCV)
    import numpy as np
    from sensor_msgs.msg import CompressedImage, Image

    from dec_common.images import encode_compressed_depth
    from dec_common.lifecycle_client import LifecycleClient
    from dec_common.qos import SENSOR_QOS
    from dec_common.testing import NodeProcess, RosHarness, wait_for
    from dec_launch.bag import BagRecorder

    out = Path(args.out)
    if out.exists():
        shutil.rmtree(out)
    bridge = NodeProcess.module("naoqi_bridge.naoqi_bridge_node", ros_args=[
        "-p", "backend:=sim", "-p", f"scenario:={args.scenario}", "-p", f"camera_fps:={args.fps}",
        "-p", "publish_compressed:=true", "-p", "jpeg_quality:=80", "-p", "laser_rate:=0.0"])
    with bridge, RosHarness() as harness:
        node = harness.make_node("sim_bag_recorder")
        depth_pub = node.create_publisher(CompressedImage, DEPTH + "/compressedDepth", SENSOR_QOS)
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
        recorder = BagRecorder(node, out, TOPICS)
        if not client.change_state("activate", timeout=30.0):
            recorder.close()
            print(f"the bridge did not activate:\n{bridge.output()[-2000:]}", file=sys.stderr)
            return 1
        if not wait_for(lambda: bool(frames) and not recorder.missing(), 30.0):
            recorder.close()
            print(f"topics missing: {recorder.missing()}", file=sys.stderr)
            return 1
        time.sleep(args.seconds)
        counts = recorder.close()
        client.change_state("deactivate", timeout=10.0)
    size = sum(f.stat().st_size for f in out.rglob("*") if f.is_file())
    print(f"wrote {out} ({size / 1e6:.2f} MB): " + ", ".join(f"{t} {n}" for t, n in sorted(counts.items())))
    return 0


if __name__ == "__main__":
    sys.exit(main())
