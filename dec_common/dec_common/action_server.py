"""Action server helper: validate goals with a message, pre-empt, cancel, periodic feedback."""
from __future__ import annotations

import math
import threading
import time
from typing import Any, Callable, Optional

from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.action.server import ServerGoalHandle
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.node import Node

#: validate(goal) returns None when the goal is acceptable, else the reason it is not
Validator = Callable[[Any], Optional[str]]


class GoalContext:
    """What an execute function gets: the goal, a stop flag and throttled feedback."""

    def __init__(self, handle: ServerGoalHandle, action_type: Any, feedback_period: float):
        self.handle = handle
        self.goal = handle.request
        self.action_type = action_type
        self.feedback_period = feedback_period
        self.started = time.monotonic()
        self.preempted = threading.Event()
        self._last_feedback = 0.0

    @property
    def elapsed(self) -> float:
        """Seconds since execution began."""
        return time.monotonic() - self.started

    @property
    def stop_requested(self) -> bool:
        """True once the goal was cancelled, pre-empted by a newer goal, or the server is going away."""
        return self.handle.is_cancel_requested or self.preempted.is_set() or not self.handle.is_active

    def feedback(self, force: bool = False, **fields: Any) -> None:
        """Publish feedback with these fields, at most once per feedback_period unless forced."""
        now = time.monotonic()
        if not force and now - self._last_feedback < self.feedback_period:
            return
        self._last_feedback = now
        msg = self.action_type.Feedback()
        for key, value in fields.items():
            setattr(msg, key, value)
        self.handle.publish_feedback(msg)

    def wait(self, seconds: float, step: float = 0.02) -> bool:
        """Sleep up to ``seconds`` in small steps; False as soon as a stop is requested."""
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            if self.stop_requested:
                return False
            time.sleep(min(step, max(0.0, end - time.monotonic())))
        return not self.stop_requested


def fill_result(action_type: Any, success: bool, message: str, **fields: Any) -> Any:
    """A Result with success/message (or Nav2-style error_msg) set where the type has them."""
    result = action_type.Result()
    if hasattr(result, "success"):
        result.success = success
    for name in ("message", "error_msg"):
        if hasattr(result, name):
            setattr(result, name, message)
            break
    for key, value in fields.items():
        setattr(result, key, value)
    return result


#: seconds a finished goal's result is kept for its client (rclpy's default is 900 s: a server taking ten goals
#: a second, as the bridge's LEDs, held some 30 MB of finished goals); a client asks for the result when the
#: goal is accepted, so it has it long before
RESULT_KEEP_S = 60.0


class DecActionServer:
    """An action server whose execute function returns ``(success, message, extra_result_fields)``.

    * ``validate`` rejects bad goals with a reason. With ``invalid_goals="abort"`` (default) the goal is
      accepted and immediately aborted with the reason in the result, so callers see why; with
      ``"reject"`` it is rejected outright (the reason is logged).
    * ``preempt=True``: a new goal stops the running one (its result reports the pre-emption).
    * ``concurrent=True``: goals execute side by side (the execute function orders them itself, e.g. a
      speech queue); ``stop_active`` stops them all.
    * cancel is always accepted; execute sees it through ``ctx.stop_requested``.
    * ``failure_fields``: result fields set when a goal is refused (e.g. PlayAudio's status "failed"), for
      result types without a message field (the reason is logged either way).
    * ``result_timeout``: seconds a finished goal's result stays available (RESULT_KEEP_S).
    """

    def __init__(self, node: Node, action_type: Any, name: str,
                 execute: Callable[[GoalContext], tuple], validate: Optional[Validator] = None,
                 preempt: bool = True, invalid_goals: str = "abort", feedback_period: float = 0.1,
                 callback_group: Any = None, failure_fields: Optional[dict] = None, concurrent: bool = False,
                 result_timeout: float = RESULT_KEEP_S):
        if invalid_goals not in ("abort", "reject"):
            raise ValueError("invalid_goals must be 'abort' or 'reject'")
        self.node = node
        self.action_type = action_type
        self.name = name
        self._execute_fn = execute
        self._validate = validate
        self._preempt = preempt
        self._invalid_goals = invalid_goals
        self._feedback_period = feedback_period
        self._failure_fields = dict(failure_fields or {})
        self._lock = threading.Lock()
        self._active: Optional[GoalContext] = None
        self._concurrent = concurrent
        self._running: set[GoalContext] = set()
        self._invalid: dict[bytes, str] = {}
        self.server = ActionServer(
            node, action_type, name, execute_callback=self._execute,
            goal_callback=self._on_goal, cancel_callback=lambda _h: CancelResponse.ACCEPT,
            callback_group=callback_group or ReentrantCallbackGroup(), result_timeout=int(math.ceil(result_timeout)))

    def _on_goal(self, goal: Any) -> GoalResponse:
        reason = None
        if self._validate is not None:
            try:
                reason = self._validate(goal)
            except Exception as exc:  # a validator bug must not kill the server
                reason = f"goal could not be validated: {exc}"
        if reason is None:
            return GoalResponse.ACCEPT
        self.node.get_logger().warning(f"{self.name}: goal rejected: {reason}")
        if self._invalid_goals == "reject":
            return GoalResponse.REJECT
        # remembered by identity of the request object until execute picks it up
        self._invalid[id(goal)] = reason
        return GoalResponse.ACCEPT

    def _execute(self, handle: ServerGoalHandle) -> Any:
        reason = self._invalid.pop(id(handle.request), None)
        if reason is not None:
            handle.abort()
            return fill_result(self.action_type, False, reason, **self._failure_fields)
        ctx = GoalContext(handle, self.action_type, self._feedback_period)
        with self._lock:
            self._running.add(ctx)
            previous, self._active = (None if self._concurrent else self._active), ctx
        if previous is not None:
            if self._preempt:
                previous.preempted.set()
            else:
                handle.abort()
                with self._lock:
                    self._active = previous
                    self._running.discard(ctx)
                return fill_result(self.action_type, False, "another goal is running")
        try:
            outcome = self._execute_fn(ctx)
            success, message = outcome[0], outcome[1]
            extra = outcome[2] if len(outcome) > 2 else {}
        except Exception as exc:
            self.node.get_logger().error(f"{self.name}: execution failed: {type(exc).__name__}: {exc}")
            success, message, extra = False, f"execution failed: {exc}", {}
        finally:
            with self._lock:
                self._running.discard(ctx)
                if self._active is ctx:
                    self._active = next(iter(self._running), None) if self._concurrent else None
        result = fill_result(self.action_type, success, message, **extra)
        if not handle.is_active:
            return result
        if handle.is_cancel_requested:
            handle.canceled()
        elif success:
            handle.succeed()
        else:
            handle.abort()
        return result

    @property
    def active(self) -> Optional[GoalContext]:
        """The goal being executed, if any."""
        return self._active

    def stop_active(self) -> None:
        """Ask the running goal to stop (used by stop services and deactivate)."""
        with self._lock:
            running = list(self._running)
        for ctx in running:
            ctx.preempted.set()

    def destroy(self) -> None:
        """Stop the running goal and destroy the server."""
        self.stop_active()
        self.server.destroy()
