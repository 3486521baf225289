"""A subscription that exists only while someone needs it (a goal running), for high-rate inputs.

An rclpy subscription to the 50 Hz joint states costs a few per cent of a core in every node even when its
callback does nothing, so a node that needs the joints only while it executes a goal holds them only then:

    self.joints = OnDemandSubscription(self, JointState, topic, self._on_joints, qos)
    ...
    def _execute(self, ctx):
        with self.joints.held(first_within=0.5):   # subscribed; the first message is in (or 0.5 s passed)
            ...

Holds are counted (overlapping goals share one subscription); the last release destroys it. ``held`` must
not run in the thread that would deliver the message (the executor's spinning thread): action execute
callbacks and worker threads are fine.
"""
from __future__ import annotations

import contextlib
import threading
from typing import Any, Callable, Iterator


class OnDemandSubscription:
    """Subscribe on the first hold, unsubscribe on the last release."""

    def __init__(self, node: Any, msg_type: Any, topic: str, callback: Callable[[Any], None], qos: Any):
        """Arguments in the order of ``node.create_subscription``."""
        self.node, self.msg_type, self.topic, self.qos, self.callback = node, msg_type, topic, qos, callback
        self._lock = threading.Lock()
        self._holds = 0
        self._sub = None
        self._received = threading.Event()

    def _on_msg(self, msg: Any) -> None:
        self.callback(msg)
        self._received.set()

    @property
    def subscribed(self) -> bool:
        return self._sub is not None

    @property
    def received(self) -> bool:
        """Whether a message has arrived since the subscription was made."""
        return self._sub is not None and self._received.is_set()

    def acquire(self) -> None:
        """One more hold; subscribes when it is the first."""
        with self._lock:
            self._holds += 1
            if self._sub is None:
                self._received.clear()
                self._sub = self.node.create_subscription(self.msg_type, self.topic, self._on_msg, self.qos)

    def release(self) -> None:
        """One hold less; unsubscribes after the last."""
        with self._lock:
            self._holds = max(0, self._holds - 1)
            if self._holds == 0 and self._sub is not None:
                self.node.destroy_subscription(self._sub)
                self._sub = None

    def wait_first(self, timeout: float) -> bool:
        """Wait (bounded) until a message has arrived since subscribing; False when none came in time, at
        once when the topic has no publisher (nothing would come)."""
        if self._received.is_set():
            return True
        if self.node.count_publishers(self.topic) == 0:
            return False
        return self._received.wait(timeout)

    @contextlib.contextmanager
    def held(self, first_within: float = 0.0) -> Iterator["OnDemandSubscription"]:
        """Hold the subscription for a block; optionally wait up to ``first_within`` s for a first message."""
        self.acquire()
        try:
            if first_within > 0:
                self.wait_first(first_within)
            yield self
        finally:
            self.release()

    def close(self) -> None:
        """Drop every hold and the subscription (for stop/deactivate)."""
        with self._lock:
            self._holds = 0
            if self._sub is not None:
                self.node.destroy_subscription(self._sub)
                self._sub = None
