"""Benchmarks of the NAOqi bridge: joint_states rate and jitter, ROS -> NAOqi latency."""
import json
import socket
import sys
import time

import numpy as np

from dec_common.testing import LifecycleClient, NodeProcess, RosHarness, wait_for
from dec_common.time_stamps import stamp_seconds


def joint_states_rate() -> list:
    from sensor_msgs.msg import JointState
    with NodeProcess.module("naoqi_bridge.naoqi_bridge_node", ros_args=["-p", "camera_fps:=15.0"]), \
            RosHarness() as harness:
        node = harness.make_node("bench_probe")
        stamps = []
        node.create_subscription(JointState, "/joint_states", lambda m: stamps.append(
            stamp_seconds(m.header.stamp)), 100)
        client = LifecycleClient(node, "/naoqi_bridge")
        client.wait_for_services(30.0)
        client.change_state("configure", timeout=30.0)
        client.change_state("activate")
        wait_for(lambda: len(stamps) > 10, 20.0)
        time.sleep(1.0)
        start = len(stamps)
        time.sleep(10.0)
        window = np.array(stamps[start:])
    periods = np.diff(window)
    rate = (len(window) - 1) / (window[-1] - window[0])
    jitter = float(np.std(periods) * 1000.0)
    return [
        {"name": "joint_states rate (sim, camera at 15 fps)", "value": float(rate), "unit": "Hz",
         "target": "50 +- 5 %", "ok": bool(abs(rate - 50.0) <= 2.5)},
        {"name": "joint_states period jitter (std)", "value": jitter, "unit": "ms", "target": "-", "ok": True},
        {"name": "joint_states period p99", "value": float(np.percentile(periods, 99) * 1000), "unit": "ms",
         "target": "-", "ok": True},
    ]


def qi_round_trip() -> list:
    import qi

    from naoqi_bridge_msgs.msg import JointAnglesWithSpeed
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    fake = NodeProcess([sys.executable, "-m", "pepper_sim.fake_naoqi", "--port", str(port)])
    try:
        wait_for(lambda: "listening" in fake.output(), 20.0)
        args = ["-p", "backend:=naoqi", "-p", f"port:={port}", "-p", "camera_fps:=0.0"]
        with NodeProcess.module("naoqi_bridge.naoqi_bridge_node", ros_args=args) as bridge, \
                RosHarness() as harness:
            node = harness.make_node("bench_qi")
            pub = node.create_publisher(JointAnglesWithSpeed, "/joint_angles", 10)
            client = LifecycleClient(node, "/naoqi_bridge")
            client.wait_for_services(30.0)
            client.change_state("configure", timeout=30.0)
            client.change_state("activate")
            wait_for(lambda: "connected to NAOqi" in bridge.output(), 20.0)
            wait_for(lambda: pub.get_subscription_count() > 0, 10.0)
            time.sleep(1.0)
            session = qi.Session()
            session.connect(f"tcp://127.0.0.1:{port}")
            recorder = session.service("FakeRecorder")
            recorder.clearCalls()
            sent = []
            for i in range(60):
                angle = 0.001 * (i + 1)
                sent.append((time.time(), angle))
                pub.publish(JointAnglesWithSpeed(joint_names=["HeadYaw"], joint_angles=[angle], speed=0.5))
                time.sleep(0.05)
            time.sleep(1.0)
            calls = [c for c in json.loads(recorder.getCalls()) if c[2] == "setAngles"]
            session.close()
    finally:
        fake.stop()
        fake.cleanup_log()
    arrived = {round(c[3][1][0], 4): c[0] for c in calls}
    latency = [(arrived[round(a, 4)] - t) * 1000.0 for t, a in sent if round(a, 4) in arrived]
    p50, p95 = float(np.median(latency)), float(np.percentile(latency, 95))
    return [
        {"name": "ROS joint_angles -> fake NAOqi setAngles p50", "value": p50, "unit": "ms", "target": "-",
         "ok": True},
        {"name": "ROS joint_angles -> fake NAOqi setAngles p95", "value": p95, "unit": "ms", "target": "< 20",
         "ok": bool(p95 < 20 and len(latency) == len(sent))},
    ]


def main():
    results = joint_states_rate() + qi_round_trip()
    print(json.dumps(results))


if __name__ == "__main__":
    main()
