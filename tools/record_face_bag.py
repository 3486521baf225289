"""Record the face_detection test bag from the simulator (run: ./dec python tools/record_face_bag.py).

Steps pepper_sim's SimBackend on face_detection/test/data/face_bag_scenario.yaml on a simulated clock (the
scenario at 100 Hz, the camera at 15 fps, whatever the machine's load) and writes what the bridge
publishes for each frame: the JPEG colour stream, the depth stream (as image_transport compressedDepth PNG
at half resolution: the bridge publishes raw depth only), the colour camera_info and the simulator's
ground-truth faces, with the bridge's own conversions, into face_detection/test/data/sim_faces_bag (mcap).
No ROS process runs.
"""
from __future__ import annotations

import argparse
import shutil
import sys
import time
from pathlib import Path

from sim_recording import COLOR, COLOR_INFO, DEPTH, bag_size_mb, compressed_depth

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "face_detection" / "test" / "data"
TOPICS = {"compressed": (COLOR + "/compressed", "sensor_msgs/msg/CompressedImage"),
          "color_info": (COLOR_INFO, "sensor_msgs/msg/CameraInfo"),
          "depth": (DEPTH + "/compressedDepth", "sensor_msgs/msg/CompressedImage"),
          "sim_faces": ("/sim/face_detection/data", "dec_interfaces/msg/FaceDetection")}
OPTICAL_FRAME = "CameraTop_optical_frame"
PHYSICS_DT = 0.01


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--start", type=float, default=2.0, help="scenario time of the first frame (s)")
    parser.add_argument("--seconds", type=float, default=6.0, help="how long to record (scenario time, s)")
    parser.add_argument("--fps", type=float, default=15.0, help="camera frames per second")
    parser.add_argument("--jpeg-quality", type=int, default=75)
    parser.add_argument("--output", default=str(DATA / "sim_faces_bag"))
    args = parser.parse_args()
    from rclpy.serialization import serialize_message
    from rosbags.rosbag2 import StoragePlugin, Writer

    from dec_common.paths import resolve_config_path
    from dec_launch.bag import ensure_type, make_typestore
    from naoqi_bridge import conversions as convert
    from pepper_sim.backend import SimBackend
    from pepper_sim.scenario import load_scenario
    from pepper_sim.scene import load_scene

    scenario = load_scenario(DATA / "face_bag_scenario.yaml")
    scene = load_scene(resolve_config_path(scenario.scene, "sim", (".yaml",)))
    sim = SimBackend(scene, scenario, None)
    out = Path(args.output)
    if out.exists():
        shutil.rmtree(out)
    store = make_typestore()
    writer = Writer(out, version=Writer.VERSION_LATEST, storage_plugin=StoragePlugin.MCAP)
    writer.open()
    connections = {}
    for key, (topic, msgtype) in TOPICS.items():
        ensure_type(store, msgtype)
        connections[key] = writer.add_connection(topic, msgtype, typestore=store)
    counts = dict.fromkeys(TOPICS, 0)
    epoch = float(int(time.time()))       # the stamps: now, plus the scenario time
    t, frame_t, end = 0.0, args.start, args.start + args.seconds
    try:
        while frame_t < end - 1e-9:
            while t < frame_t - 1e-9:          # the visitors walk, turn and leave on the scenario clock
                t = round(t + PHYSICS_DT, 6)
                b = sim.base.true
                sim.runner.step(t, (b.x, b.y), PHYSICS_DT)
            frame = sim.camera("front")
            frame.stamp = epoch + frame_t
            msgs = convert.camera_messages(frame, OPTICAL_FRAME, sim.camera_model, args.jpeg_quality, True)
            msgs["depth"] = compressed_depth(msgs["depth"], level=3)
            stamp_ns = int(round(frame.stamp * 1e9))
            for key in TOPICS:
                writer.write(connections[key], stamp_ns, serialize_message(msgs[key]))
                counts[key] += 1
            frame_t = round(frame_t + 1.0 / args.fps, 6)
    finally:
        writer.close()
    print(f"{out}: {bag_size_mb(out):.1f} MB, {counts}")
    return 0 if all(counts.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
