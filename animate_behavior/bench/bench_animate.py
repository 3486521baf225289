"""Benchmark: the animation loop's period jitter at 30 Hz (the loop thread, with a publishing callback)."""
import json
import time
from pathlib import Path

import numpy as np
import rclpy

from animate_behavior.animator import Animator, AnimatorSettings
from animate_behavior.limbs import load_limbs
from dec_common.periodic import PeriodicThread
from naoqi_bridge_msgs.msg import JointAnglesWithSpeed


def main():
    data = load_limbs(Path(__file__).resolve().parents[1] / "data" / "limbs.yaml")
    animator = Animator(data, "all", 0.5, AnimatorSettings(), time.monotonic(), seed=1)
    rclpy.init()
    node = rclpy.create_node("bench_animate")
    pub = node.create_publisher(JointAnglesWithSpeed, "/joint_angles", 10)
    stamps = []

    def tick():
        stamps.append(time.monotonic())
        names, angles, _ = animator.tick(stamps[-1])
        pub.publish(JointAnglesWithSpeed(joint_names=names, joint_angles=angles, speed=0.08))

    loop = PeriodicThread(30.0, tick).start()
    time.sleep(10.0)
    loop.stop()
    node.destroy_node()
    rclpy.shutdown()
    periods = np.diff(stamps) * 1000.0
    error = np.abs(periods - 1000.0 / 30.0)
    jitter = float(np.std(periods))
    # the machine's own floor: how long a plain time.sleep(1/30) overshoots on this host
    sleeps = []
    for _ in range(150):
        t0 = time.monotonic()
        time.sleep(1.0 / 30.0)
        sleeps.append((time.monotonic() - t0 - 1.0 / 30.0) * 1000.0)
    print(json.dumps([
        {"name": "animation loop period jitter at 30 Hz (std)", "value": jitter, "unit": "ms", "target": "< 5",
         "ok": bool(jitter < 5)},
        {"name": "animation loop period error p50", "value": float(np.percentile(error, 50)), "unit": "ms",
         "target": "-", "ok": True},
        {"name": "animation loop period error p95", "value": float(np.percentile(error, 95)), "unit": "ms",
         "target": "-", "ok": True},
        {"name": "host floor: time.sleep(1/30) overshoot p95 (no load)", "value": float(np.percentile(sleeps, 95)),
         "unit": "ms", "target": "-", "ok": True},
    ]))


if __name__ == "__main__":
    main()
