"""Benchmarks of dec_launch: 10-node start-up, restart after a crash, bag play timing, recording drops."""
import json
import os
import re
import signal
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from sensor_msgs.msg import Image

from dec_common.testing import NodeProcess, RosHarness, wait_for
from dec_launch.bag import BagPlayer, BagRecorder
from dec_launch.graph import CliNode


def ten_node_profile(folder: Path) -> Path:
    nodes = "\n".join(f"  - {{name: node_{i}, package: dec_common, executable: heartbeat, respawn: true, "
                      f"respawn_delay: 0.0, max_respawns: 5}}" for i in range(10))
    path = folder / "ten.yaml"
    path.write_text(f"nodes:\n{nodes}\n")
    return path


def launch_benchmarks(folder: Path) -> list:
    run_dir = folder / "run"
    t0 = time.monotonic()
    proc = NodeProcess([sys.executable, "-m", "dec_launch.cli", "launch", str(ten_node_profile(folder)),
                        "--run-dir", str(run_dir), "--quiet"])
    try:
        ok = wait_for(lambda: "all 10 nodes up" in (run_dir / "launch.log").read_text()
                      if (run_dir / "launch.log").exists() else False, 60.0)
        startup = time.monotonic() - t0 if ok else float("nan")
        log = (run_dir / "launch.log").read_text()
        pid = int(re.search(r"started node_3 \(pid (\d+)\)", log).group(1))
        restarts = []
        for attempt in range(3):
            t1 = time.monotonic()
            os.kill(pid, signal.SIGKILL)
            f"restart {attempt + 1} of 5"
            done = wait_for(lambda: (run_dir / "launch.log").read_text().count("node_3 restarted and active")
                            > attempt, 30.0)
            restarts.append(time.monotonic() - t1 if done else float("nan"))
            log = (run_dir / "launch.log").read_text()
            pid = int(re.findall(r"started node_3 \(pid (\d+)\)", log)[-1])
    finally:
        proc.stop(timeout=30.0)
        proc.cleanup_log()
    restart = float(np.median(restarts))
    return [
        {"name": "dec launch: 10 nodes to active", "value": startup, "unit": "s", "target": "< 10",
         "ok": startup < 10},
        {"name": "restart to active after a crash (median of 3)", "value": restart, "unit": "s", "target": "< 5",
         "ok": restart < 5},
    ]


def image(i: int) -> Image:
    msg = Image(height=480, width=640, encoding="rgb8", step=640 * 3)
    msg.data = bytes([i % 256]) * (640 * 480 * 3)
    msg.header.frame_id = "camera"
    return msg


def bag_benchmarks(folder: Path) -> list:
    path = folder / "images"
    n = 150  # 5 s at 30 Hz
    frames = [image(i) for i in range(n)]
    with RosHarness() as harness:
        pub = harness.make_node("camera").create_publisher(Image, "/bench/image", 10)
        recorder = BagRecorder(harness.make_node("recorder"), path, ["/bench/image"], discovery_period=0.05)
        wait_for(lambda: not recorder.missing() and pub.get_subscription_count() > 0, 10.0)
        time.sleep(0.5)
        t0 = time.perf_counter()
        for i, frame in enumerate(frames):
            while time.perf_counter() < t0 + i / 30.0:
                time.sleep(0.001)
            pub.publish(frame)
        time.sleep(1.0)
        counts = recorder.close()
    dropped = n - counts.get("/bench/image", 0)
    # as dec bag play runs: the player alone in its process, the subscriber in another
    sink = NodeProcess([sys.executable, "-m", "dec_launch.cli", "topic", "hz", "/bench/image",
                        "sensor_msgs/msg/Image", "--duration", "30"])
    try:
        with CliNode("bench_player", spin=False) as cli:
            player = BagPlayer(cli.node, path)
            player.wait_for_subscribers(10.0)
            time.sleep(0.3)
            stats = player.play()
            player.close()
    finally:
        sink.stop()
        sink.cleanup_log()
    errors = np.abs(np.array(stats.timing_errors)) * 1000.0
    p50, p95 = float(np.percentile(errors, 50)), float(np.percentile(errors, 95))
    publish_p95 = float(np.percentile(np.array(stats.publish_durations) * 1000.0, 95))
    return [
        {"name": "bag play publish call duration p95 (921 kB image)", "value": publish_p95, "unit": "ms",
         "target": "-", "ok": True},
        {"name": "bag play timing error p50 (640x480 rgb8 at 30 Hz)", "value": p50, "unit": "ms", "target": "-",
         "ok": True},
        {"name": "bag play timing error p95 (640x480 rgb8 at 30 Hz)", "value": p95, "unit": "ms", "target": "< 5",
         "ok": p95 < 5},
        {"name": "messages dropped recording 640x480 rgb8 at 30 Hz (of 150)", "value": float(dropped),
         "unit": "msgs", "target": "0", "ok": dropped == 0},
    ]


def main():
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        results = launch_benchmarks(folder) + bag_benchmarks(folder)
    print(json.dumps(results))


if __name__ == "__main__":
    main()
