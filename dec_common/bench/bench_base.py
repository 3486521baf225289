"""Benchmarks of the shared base: message round trip between two nodes, lifecycle node start-up."""
import json
import statistics
import sys
import time

import rclpy
from rclpy.executors import SingleThreadedExecutor
from std_msgs.msg import String

from dec_common.qos import COMMAND_QOS
from dec_common.testing import LifecycleClient, NodeProcess, RosHarness


def percentile(values, q):
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(round(q * (len(ordered) - 1))))]


def round_trip(count=300):
    """Ping -> pong -> ping over Fast DDS, both nodes on one single-threaded executor in this thread."""
    rclpy.init()
    ping, pong = rclpy.create_node("ping"), rclpy.create_node("pong")
    executor = SingleThreadedExecutor()
    executor.add_node(ping)
    executor.add_node(pong)
    echo = pong.create_publisher(String, "/bench/pong", COMMAND_QOS)
    pong.create_subscription(String, "/bench/ping", echo.publish, COMMAND_QOS)
    got = {}
    ping.create_subscription(String, "/bench/pong", lambda m: got.__setitem__(m.data, time.perf_counter()),
                             COMMAND_QOS)
    pub = ping.create_publisher(String, "/bench/ping", COMMAND_QOS)
    end = time.monotonic() + 10.0
    while not (pub.get_subscription_count() and echo.get_subscription_count()) and time.monotonic() < end:
        executor.spin_once(timeout_sec=0.05)
    samples = []
    for i in range(count):
        key = str(i)
        t0 = time.perf_counter()
        pub.publish(String(data=key))
        deadline = time.monotonic() + 1.0
        while key not in got and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.01)
        if key in got:
            samples.append((got[key] - t0) * 1000.0)
    executor.shutdown()
    ping.destroy_node()
    pong.destroy_node()
    rclpy.shutdown()
    return samples


def lifecycle_startup():
    t0 = time.perf_counter()
    with NodeProcess.module("dec_common.heartbeat_node"), RosHarness() as harness:
        client = LifecycleClient(harness.make_node("probe"), "heartbeat")
        client.wait_for_services(20.0)
        client.change_state("configure")
        client.change_state("activate")
        elapsed = time.perf_counter() - t0
    return elapsed


def main():
    samples = round_trip()
    p50, p95 = statistics.median(samples), percentile(samples, 0.95)
    startup = lifecycle_startup()
    results = [
        {"name": "reliable String round trip p50", "value": p50, "unit": "ms", "target": "< 5", "ok": p50 < 5},
        {"name": "reliable String round trip p95", "value": p95, "unit": "ms", "target": "< 10", "ok": p95 < 10},
        {"name": "lifecycle node process start to active", "value": startup, "unit": "s", "target": "< 5",
         "ok": startup < 5},
    ]
    print(json.dumps(results))


if __name__ == "__main__":
    sys.exit(main())
