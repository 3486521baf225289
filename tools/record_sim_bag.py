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
import sys
import time
from pathlib import Path

from sim_recording import COLOR, COLOR_INFO, DEPTH, RecordingError, SimRecording, bag_size_mb

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_OUT = ROOT / "person_detection" / "test" / "data" / "sim_visitors_bag"
TOPICS = [COLOR + "/compressed", DEPTH + "/compressedDepth", COLOR_INFO, "/sim/visitors", "/sim/robot_pose",
          "/joint_states"]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(DEFAULT_OUT), help="bag folder (replaced)")
    parser.add_argument("--seconds", type=float, default=4.0, help="recording length after the first frame")
    parser.add_argument("--fps", type=float, default=10.0, help="camera frame rate")
    parser.add_argument("--scenario", default="person_detection_bag")
    args = parser.parse_args()

    import cv2  # noqa: F401  (fail early without OpenCV)

    out = Path(args.out)
    try:
        with SimRecording(out, TOPICS, args.scenario, args.fps, jpeg_quality=80,
                          bridge_params=["laser_rate:=0.0"]) as recording:
            time.sleep(args.seconds)
            counts = recording.stop()
    except RecordingError as exc:
        print(exc, file=sys.stderr)
        return 1
    print(f"wrote {out} ({bag_size_mb(out):.2f} MB): " + ", ".join(f"{t} {n}" for t, n in sorted(counts.items())))
    return 0


if __name__ == "__main__":
    sys.exit(main())
