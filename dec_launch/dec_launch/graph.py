"""A short-lived CLI node spinning in the background, and ROS graph queries as ros2cli does them."""
from __future__ import annotations

import os
import sys
import threading
import time
from typing import Optional

import rclpy
from rclpy.context import Context
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

ACTION_MARK = "/_action/"


class CliNode:
    """rclpy context + node + executor thread; use as a context manager."""

    def __init__(self, name: str = "dec_cli", spin: bool = True):
        self.context = Context()
        # no rclpy signal handler: Ctrl-C must reach the verb (to cancel a goal) with the context alive
        rclpy.init(context=self.context, args=[], signal_handler_options=SignalHandlerOptions.NO)
        self.node = Node(f"{name}_{os.getpid()}", context=self.context, start_parameter_services=False)
        self.executor = MultiThreadedExecutor(num_threads=2, context=self.context)
        self.executor.add_node(self.node)
        # a node that only publishes needs no executor; an idle one in the same process still costs
        # latency (the bag player's timing)
        self._thread = threading.Thread(target=self._spin, daemon=True)
        if spin:
            self._thread.start()

    def _spin(self) -> None:
        try:
            self.executor.spin()
        except Exception as exc:   # a callback's error ends the spinning: say so (not after shutdown)
            if self.context.ok():
                print(f"[cli] {self.node.get_name()} stopped spinning: {type(exc).__name__}: {exc}",
                      file=sys.stderr)

    def close(self) -> None:
        # stop the spinning thread before destroying what it waits on
        rclpy.try_shutdown(context=self.context)
        self.executor.shutdown(timeout_sec=3.0)
        if self._thread.is_alive():
            self._thread.join(timeout=3.0)
        self.node.destroy_node()

    def __enter__(self) -> "CliNode":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # ---------------------------------------------------------------- discovery helpers
    def settle(self, seconds: float, until=None) -> None:
        """Give discovery time: wait until ``until()`` is true (when given) or the graph has other nodes
        and stopped changing, or ``seconds`` pass."""
        end = time.monotonic() + seconds
        if until is not None:
            while time.monotonic() < end and not until():
                time.sleep(0.05)
            return
        last, stable_since = None, time.monotonic()
        while time.monotonic() < end:
            topics = self.node.get_topic_names_and_types()
            # endpoints are announced after their participant: a graph is settled when their counts are
            now = (tuple(self.node.get_node_names_and_namespaces()), tuple(topics),
                   tuple(self.node.get_service_names_and_types()),
                   tuple((self.node.count_publishers(name), self.node.count_subscribers(name)) for name, _ in topics))
            if now != last:
                last, stable_since = now, time.monotonic()
            elif time.monotonic() - stable_since > 1.0 and len(now[0]) > 1:
                return
            time.sleep(0.05)

    def nodes(self) -> list[str]:
        out = []
        for name, ns in self.node.get_node_names_and_namespaces():
            if name == self.node.get_name():
                continue
            out.append((ns.rstrip("/") + "/" + name) if ns != "/" else "/" + name)
        return sorted(set(out))

    def topics(self, include_hidden: bool = False) -> dict[str, list[str]]:
        return {name: types for name, types in self.node.get_topic_names_and_types()
                if include_hidden or ACTION_MARK not in name}

    def services(self, include_hidden: bool = False) -> dict[str, list[str]]:
        return {name: types for name, types in self.node.get_service_names_and_types()
                if include_hidden or ACTION_MARK not in name}

    def actions(self) -> dict[str, list[str]]:
        """Action names -> types, from the hidden send_goal services."""
        out = {}
        for name, types in self.node.get_service_names_and_types():
            if name.endswith("/_action/send_goal"):
                action = name[: -len("/_action/send_goal")]
                out[action] = [t.replace("_SendGoal", "") for t in types]
        return out

    def wait_for_topic_type(self, topic: str, timeout: float) -> Optional[str]:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            types = dict(self.node.get_topic_names_and_types()).get(topic)
            if types:
                return types[0]
            time.sleep(0.05)
        return None


def split_node_name(fqn: str) -> tuple[str, str]:
    """'/ns/name' -> ('name', '/ns')."""
    fqn = fqn if fqn.startswith("/") else "/" + fqn
    ns, _, name = fqn.rpartition("/")
    return name, ns or "/"
