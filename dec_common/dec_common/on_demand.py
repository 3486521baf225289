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

A node that reads a high-rate input only from its own loop (a controller's tick) can take it polled
(``polled=True``): the executor never waits on the subscription (its callback group never lets it run), so
a message wakes no Python thread; the DDS keeps up to ``depth`` of them and :meth:`poll`, called by the
loop, hands every one that came since to the callback, in order. The rclpy wake-up per message is what the
50 Hz joint states cost; polled, they cost the DDS's own delivery.
"""
from __future__ import annotations

import contextlib
import threading
from typing import Any, Callable, Iterator, Optional

from rclpy.callback_groups import CallbackGroup
from rclpy.exceptions import InvalidHandle


class NeverReadyGroup(CallbackGroup):
    """A callback group whose entities the executor never waits on or runs (polled subscriptions)."""

    def can_execute(self, entity: Any) -> bool:
        return False

    def beginning_execution(self, entity: Any) -> bool:
        return False

    def ending_execution(self, entity: Any) -> None:
        pass


class OnDemandSubscription:
    """Subscribe on the first hold, unsubscribe on the last release."""

    def __init__(self, node: Any, msg_type: Any, topic: str, callback: Callable[[Any], None], qos: Any,
                 polled: bool = False, depth: Optional[int] = None):
        """Arguments in the order of ``node.create_subscription``; ``polled``: the messages wait in the DDS
        (``depth`` of them, the QoS's when None) until :meth:`poll` takes them."""
        self.node, self.msg_type, self.topic, self.qos, self.callback = node, msg_type, topic, qos, callback
        self.polled = polled
        if polled and depth is not None and getattr(qos, "depth", depth) < depth:
            import copy
            self.qos = copy.copy(qos)
            self.qos.depth = depth
        self._group = NeverReadyGroup() if polled else None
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
                self._sub = self.node.create_subscription(self.msg_type, self.topic, self._on_msg, self.qos,
                                                          callback_group=self._group)

    def release(self) -> None:
        """One hold less; unsubscribes after the last."""
        with self._lock:
            self._holds = max(0, self._holds - 1)
            if self._holds == 0 and self._sub is not None:
                self.node.destroy_subscription(self._sub)
                self._sub = None

    def poll(self) -> int:
        """A polled subscription: hand every message waiting in the DDS to the callback (oldest first);
        how many there were (0 when not subscribed)."""
        count = 0
        with self._lock:
            sub = self._sub
            while sub is not None:
                try:
                    with sub.handle:
                        taken = sub.handle.take_message(sub.msg_type, sub.raw)
                except InvalidHandle:      # the node is being destroyed (shutdown): nothing more comes
                    break
                if taken is None:
                    break
                self._on_msg(taken[0])
                count += 1
        return count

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
