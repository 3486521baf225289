"""Record the face_detection test bag from the simulator (run: ./dec python tools/record_face_bag.py).

Starts the bridge (sim backend) on face_detection/test/data/face_bag_scenario.yaml in its own ROS domain
and records a few seconds of the JPEG colour stream, the depth stream (re-encoded here as image_transport
compressedDepth PNG at half resolution: the bridge publishes raw depth only), the colour camera_info and the
simulator's ground-truth faces into face_detection/test/data/sim_faces_bag (mcap). Run it in a network
namespace on a shared machine: unshare -n bash -c 'ip link set lo up && ./dec python tools/record_face_bag.py'.
"""
from __future__ import annotations

import argparse
import os
import shutil
import struct
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "face_detection" / "test" / "data"
COLOR = "/naoqi_driver/camera/front/image_raw"
DEPTH = "/naoqi_driver/camera/depth/image_raw"
TOPICS = [COLOR + "/compressed", "/naoqi_driver/camera/front/camera_info", DEPTH + "/compressedDepth",
          "/sim/face_detection/data"]


def compressed_depth(msg):
    """image_transport compressedDepth of a 16UC1 image at half resolution (Pepper's depth camera gives
    320x240; it keeps the bag small): a 12-byte header (format 0 = PNG, two unused quantisation floats)
    and the PNG."""
    import cv2
    import numpy as np
    from sensor_msgs.msg import CompressedImage
    mm = np.frombuffer(bytes(msg.data), "<u2").reshape(msg.height, msg.step // 2)[::2, :msg.width:2]
    ok, png = cv2.imencode(".png", np.ascontiguousarray(mm), [cv2.IMWRITE_PNG_COMPRESSION, 3])
    if not ok:
        raise RuntimeError("PNG encoding failed")
    return CompressedImage(header=msg.header, format="16UC1; compressedDepth png",
                           data=struct.pack("<iff", 0, 0.0, 0.0) + png.tobytes())


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=6.0, help="how long to record")
    parser.add_argument("--warmup", type=float, default=1.0, help="seconds after activation before recording")
    parser.add_argument("--output", default=str(DATA / "sim_faces_bag"))
    args = parser.parse_args()
    os.environ.setdefault("ROS_DOMAIN_ID", "77")
    from sensor_msgs.msg import CompressedImage, Image

    from dec_common.qos import SENSOR_QOS
    from dec_common.testing import LifecycleClient, NodeProcess, RosHarness
    from dec_launch.bag import BagRecorder

    out = Path(args.output)
    if out.exists():
        shutil.rmtree(out)
    bridge_args = ["-p", f"scenario:={DATA / 'face_bag_scenario.yaml'}", "-p", "publish_compressed:=true",
                   "-p", "publish_depth:=true", "-p", "camera_fps:=15.0", "-p", "jpeg_quality:=75",
                   "-p", "seed:=11"]
    with NodeProcess.module("naoqi_bridge.naoqi_bridge_node", ros_args=bridge_args) as proc, \
            RosHarness() as harness:
        node = harness.make_node("face_bag_recorder")
        relay = node.create_publisher(CompressedImage, DEPTH + "/compressedDepth", SENSOR_QOS)
        node.create_subscription(Image, DEPTH, lambda m: relay.publish(compressed_depth(m)), SENSOR_QOS)
        client = LifecycleClient(node, "/naoqi_bridge")
        if not (client.wait_for_services(30.0) and client.change_state("configure", timeout=60.0)):
            print(proc.output(), file=sys.stderr)
            return 1
        if not client.change_state("activate", timeout=30.0):
            print(proc.output(), file=sys.stderr)
            return 1
        time.sleep(args.warmup)       # the visitors are in place and every stream runs
        recorder = BagRecorder(node, out, TOPICS)
        time.sleep(args.seconds)
        counts = recorder.close()
        client.change_state("deactivate", timeout=10.0)
    size = sum(f.stat().st_size for f in out.rglob("*") if f.is_file())
    print(f"{out}: {size / 1e6:.1f} MB, {counts}")
    return 0 if all(counts.get(t, 0) > 0 for t in TOPICS) else 1


if __name__ == "__main__":
    sys.exit(main())
