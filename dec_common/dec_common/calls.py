"""Non-blocking service and action calls with timeouts, for timers and behaviour-tree leaves.

Each call object is started once and then polled; ``poll()`` never blocks. ``wait()`` blocks the calling
thread (for tools and tests running outside the executor's callbacks).
"""
from __future__ import annotations

import enum
import threading
import time
from typing import Any, Optional

from action_msgs.msg import GoalStatus
from rclpy.action import ActionClient
from rclpy.client import Client


class CallState(enum.Enum):
    """Where a call stands."""
    WAITING_FOR_SERVER = "waiting_for_server"
    PENDING = "pending"          # request sent / goal running
    SUCCEEDED = "succeeded"
    FAILED = "failed"            # the server answered failure (aborted goal, rejected goal, exception)
    TIMEOUT = "timeout"
    UNAVAILABLE = "unavailable"  # no server within the server timeout
    CANCELED = "canceled"

    @property
    def done(self) -> bool:
        return self not in (CallState.WAITING_FOR_SERVER, CallState.PENDING)


#: seconds a just-discovered server gets to match a client's reply reader: a request sent before the
#: server knows the reader is answered into the void (Fast DDS: "client will not receive response")
MATCH_SETTLE = 0.3


def settled(client: Any) -> bool:
    """Whether a service client's server has been ready for MATCH_SETTLE seconds (first sight is noted
    on the client; readiness lost starts the wait again)."""
    now = time.monotonic()
    if not client.service_is_ready():
        client._dec_ready_since = None
        return False
    since = getattr(client, "_dec_ready_since", None)
    if since is None:
        client._dec_ready_since = since = now
    return now - since >= MATCH_SETTLE


class _Call:
    """A call that is driven by ``poll()`` (from a timer or a loop) and ends in a ``CallState``."""
    state: CallState

    def poll(self) -> CallState:
        raise NotImplementedError

    def wait(self, period: float = 0.01) -> CallState:
        """Block (outside executor callbacks) until the call is done."""
        while not self.poll().done:
            time.sleep(period)
        return self.state


class ServiceCall(_Call):
    """One request to a service: waits for the server up to ``server_timeout``, then for the answer."""

    def __init__(self, client: Client, request: Any, server_timeout: float = 2.0,
                 response_timeout: float = 10.0, resend_after: Optional[float] = None):
        """``resend_after``: for an idempotent request only, send it again when no answer came within that
        many seconds (a reply lost because the server had not yet matched this client's reply reader, as
        Fast DDS does under load: "client will not receive response"); the first answer to any copy counts."""
        self.client = client
        self.request = request
        self.server_timeout = server_timeout
        self.response_timeout = response_timeout
        self.resend_after = resend_after
        self.state = CallState.WAITING_FOR_SERVER
        self.response: Any = None
        self.error = ""
        self.sent = 0
        self._t0 = time.monotonic()
        self._last_sent = self._t0
        self._futures: list = []

    def poll(self) -> CallState:
        """Advance the call; returns its state."""
        now = time.monotonic()
        if self.state is CallState.WAITING_FOR_SERVER:
            if settled(self.client):
                self._send(now)
                self.state, self._t0 = CallState.PENDING, now
            elif not self.client.service_is_ready() and now - self._t0 > self.server_timeout:
                self.state = CallState.UNAVAILABLE
                self.error = f"service {self.client.srv_name} not available within {self.server_timeout:.1f} s"
        if self.state is CallState.PENDING:
            done = next((f for f in self._futures if f.done()), None)
            if done is not None:
                exc = done.exception()
                if exc is not None:
                    self.state, self.error = CallState.FAILED, f"service call raised: {exc}"
                else:
                    self.response = done.result()
                    self.state = CallState.SUCCEEDED
                self._forget_others(done)
            elif now - self._t0 > self.response_timeout:
                self._forget_others(None)
                self.state = CallState.TIMEOUT
                copies = f" ({self.sent} sends)" if self.sent > 1 else ""
                self.error = (f"service {self.client.srv_name} did not answer within "
                              f"{self.response_timeout:.1f} s{copies}")
            elif self.resend_after is not None and now - self._last_sent >= self.resend_after:
                self._send(now)
        return self.state

    def _send(self, now: float) -> None:
        self._futures.append(self.client.call_async(self.request))
        self.sent += 1
        self._last_sent = now

    def _forget_others(self, keep: Any) -> None:
        for future in self._futures:
            if future is not keep:
                self.client.remove_pending_request(future)
                future.cancel()
        self._futures = [keep] if keep is not None else []


class DecActionClient(ActionClient):
    """rclpy's ActionClient with its request/response race closed.

    rclpy (Jazzy) sends a goal, cancel or result request and only then records its sequence number; with
    a multi-threaded executor the response can be handled in between, is dropped as "unexpected", and the
    caller's future never completes (a goal that hangs forever). Here sending-and-recording and handling a
    response hold one lock, so a response always finds its request.

    rclpy also keeps a goal's feedback callback until its result has been received: a goal sent and never
    asked for its result again (an LED fade sent and forgotten) stayed in the client for good, with the call
    that sent it. Here the callback goes when the server reports the goal ended."""

    _ENDED = (GoalStatus.STATUS_SUCCEEDED, GoalStatus.STATUS_CANCELED, GoalStatus.STATUS_ABORTED)

    def __init__(self, node: Any, action_type: Any, action_name: str, **kwargs: Any):
        super().__init__(node, action_type, action_name, **kwargs)
        self._request_lock = threading.RLock()
        try:  # the fully qualified name (namespace and remapping applied), for messages naming the server
            self.full_name = node.resolve_topic_name(action_name)
        except Exception:
            self.full_name = action_name

    def send_goal_async(self, goal, feedback_callback=None, goal_uuid=None):
        with self._request_lock:
            return super().send_goal_async(goal, feedback_callback=feedback_callback, goal_uuid=goal_uuid)

    def _cancel_goal_async(self, goal_handle):
        with self._request_lock:
            return super()._cancel_goal_async(goal_handle)

    def _get_result_async(self, goal_handle):
        with self._request_lock:
            return super()._get_result_async(goal_handle)

    async def execute(self, taken_data):
        # rclpy's execute has no suspension point: it runs to completion inside the lock
        with self._request_lock:
            done = await super().execute(taken_data)
            if "status" in taken_data:
                for status in taken_data["status"].status_list:
                    if status.status in self._ENDED:
                        self._feedback_callbacks.pop(bytes(status.goal_info.goal_id.uuid), None)
            return done


class ActionCall(_Call):
    """One goal to an action server: send, poll feedback and result, cancel on demand.

    It never waits forever. A goal that gets no answer fails after ``accept_timeout``; while it runs, the
    call asks the server for the result again every ``liveness_period`` seconds: a restarted server answers
    that it does not know the goal (it was lost with the old process), and a server gone from the graph
    for ``lost_timeout`` seconds ends the call too, each with a reason naming the server.
    """

    def __init__(self, client: ActionClient, goal: Any, server_timeout: float = 2.0,
                 result_timeout: Optional[float] = None, on_feedback=None, accept_timeout: float = 10.0,
                 liveness_period: float = 2.0, lost_timeout: float = 5.0):
        self.client = client
        self.goal = goal
        self.server_timeout = server_timeout
        self.result_timeout = result_timeout
        self.accept_timeout = accept_timeout
        self.liveness_period = liveness_period
        self.lost_timeout = lost_timeout
        self.on_feedback = on_feedback
        self._probes: list = []
        self._last_probe = 0.0
        self._absent_since: Optional[float] = None
        self.state = CallState.WAITING_FOR_SERVER
        self.result: Any = None
        self.status: int = GoalStatus.STATUS_UNKNOWN
        self.feedback: Any = None
        self.error = ""
        self._t0 = time.monotonic()
        self._goal_future = None
        self._result_future = None
        self._goal_handle = None
        self._cancel_sent = False

    @property
    def server_name(self) -> str:
        return getattr(self.client, "full_name", None) or getattr(self.client, "_action_name", "?")

    def _feedback(self, msg: Any) -> None:
        self.feedback = msg.feedback
        if self.on_feedback is not None:
            self.on_feedback(msg.feedback)

    def poll(self) -> CallState:
        """Advance the goal; returns its state."""
        now = time.monotonic()
        if self.state is CallState.WAITING_FOR_SERVER:
            if self.client.server_is_ready():
                self._goal_future = self.client.send_goal_async(self.goal, feedback_callback=self._feedback)
                self.state, self._t0 = CallState.PENDING, now
            elif now - self._t0 > self.server_timeout:
                self.state = CallState.UNAVAILABLE
                self.error = f"action server {self.server_name} not available within {self.server_timeout:.1f} s"
                return self.state
        if self.state is CallState.PENDING:
            if self._goal_handle is None:
                if not self._goal_future.done():
                    if now - self._t0 > self.accept_timeout:
                        self.state = CallState.FAILED
                        self.error = f"{self.server_name} did not answer the goal within {self.accept_timeout:.1f} s"
                    return self.state
                handle = self._goal_future.result()
                if handle is None or not handle.accepted:
                    self.state, self.error = CallState.FAILED, f"goal rejected by {self.server_name}"
                    return self.state
                self._goal_handle = handle
                self._result_future = handle.get_result_async()
                self._last_probe = now
                if self._cancel_sent:
                    handle.cancel_goal_async()
            answered = next((f for f in [self._result_future, *self._probes] if f.done()), None)
            if answered is not None:
                self._finish(answered.result())
            elif self.result_timeout is not None and now - self._t0 > self.result_timeout:
                self.cancel()
                self.state = CallState.TIMEOUT
                self.error = f"{self.server_name} gave no result within {self.result_timeout:.1f} s"
            else:
                self._check_liveness(now)
        return self.state

    def _finish(self, wrapped: Any) -> None:
        self.result, self.status = wrapped.result, wrapped.status
        if self.status == GoalStatus.STATUS_SUCCEEDED:
            self.state = CallState.SUCCEEDED
        elif self.status == GoalStatus.STATUS_CANCELED:
            self.state = CallState.CANCELED
        elif self.status == GoalStatus.STATUS_UNKNOWN:   # the server has no such goal: there is no result
            self.state, self.result = CallState.FAILED, None
            self.error = f"{self.server_name} lost the goal (the server restarted while it ran)"
        else:
            self.state = CallState.FAILED
            self.error = getattr(self.result, "message", "") or getattr(self.result, "error_msg", "") \
                or f"goal ended with status {self.status}"

    def _check_liveness(self, now: float) -> None:
        """Ask for the result again now and then; notice a server that left the graph."""
        if self.client.server_is_ready():
            self._absent_since = None
        elif self._absent_since is None:
            self._absent_since = now
        elif now - self._absent_since > self.lost_timeout:
            self.state = CallState.FAILED
            self.error = f"action server {self.server_name} left the graph while the goal ran"
            return
        if self._absent_since is None and now - self._last_probe >= self.liveness_period:
            self._last_probe = now
            self._probes = [f for f in self._probes if not f.cancelled()][-3:]
            self._probes.append(self._goal_handle.get_result_async())

    def cancel(self) -> None:
        """Request cancellation: now, or as soon as the goal is accepted (even if nobody polls again, as
        after a behaviour-tree halt)."""
        self._cancel_sent = True
        if self.state.done:
            return
        if self._goal_handle is not None:
            self._goal_handle.cancel_goal_async()
        elif self._goal_future is not None:
            self._goal_future.add_done_callback(self._cancel_when_accepted)

    @staticmethod
    def _cancel_when_accepted(future) -> None:
        try:
            handle = future.result()
        except Exception:          # the goal request itself failed: nothing to cancel
            return
        if handle is not None and handle.accepted:
            handle.cancel_goal_async()
