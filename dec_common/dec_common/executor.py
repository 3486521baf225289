"""The executor every pepper-tour node spins on: a thread pool for work that may block, with cheap
subscription callbacks run in the spinning thread itself.

rclpy's MultiThreadedExecutor hands every ready entity to a pool thread. For a subscription that costs a
thread hand-off and two extra wake-ups of the spinning thread (one when the message is taken, one when the
callback ends), each rebuilding the wait set in Python: at 50 Hz joint states that alone was 10-16 % of a
core on the 2-core machine, four times a single-threaded executor's cost. Here a subscription in a mutually
exclusive callback group (the node's default group included) runs inline, as the single-threaded executor
would run it; such callbacks already exclude each other within their group, and by the house rules they
only store or queue. Everything else (timers, services, action goals and their execute callbacks, and any
subscription in a reentrant group) still goes to the pool, so blocking work keeps its own threads.

An entity destroyed by another thread while the wait set is being built (an on-demand subscription released
by a goal's thread) makes rclpy raise InvalidHandle out of spin, which ended the node; here that wait is
simply built again without it.

The pool's threads all start with the executor. A ThreadPoolExecutor starts them one at a time, the first
time that many callbacks overlap, so a node's thread count grew with use (overt_attention: one more thread
the first time two service calls overlapped), which a soak, checking that no node's threads grow from tour
to tour, reports as growth.
"""
from __future__ import annotations

import threading
from typing import Any, Callable, Optional

from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.exceptions import InvalidHandle
from rclpy.executors import (
    ConditionReachedException,
    ExternalShutdownException,
    MultiThreadedExecutor,
    ShutdownException,
    TimeoutException,
)
from rclpy.subscription import Subscription


def runs_inline(entity: Any) -> bool:
    """Whether the executor runs this entity's callback in the spinning thread."""
    return isinstance(entity, Subscription) and isinstance(entity.callback_group, MutuallyExclusiveCallbackGroup)


class DecExecutor(MultiThreadedExecutor):
    """A MultiThreadedExecutor that runs subscriptions of mutually exclusive groups inline."""

    def __init__(self, num_threads: Optional[int] = None, **kwargs: Any):
        super().__init__(num_threads=num_threads, **kwargs)
        self.inline_calls = 0
        self.pool_calls = 0
        self.rebuilt_waits = 0     # waits built again because an entity was destroyed meanwhile
        self._start_pool_threads()

    def _start_pool_threads(self, timeout: float = 30.0) -> None:
        """Start every pool thread now: as many tasks as threads, each held until all have begun (the pool
        starts a thread for a task when none is idle)."""
        count = self._executor._max_workers
        all_started = threading.Barrier(count + 1, timeout=timeout)

        def wait_for_the_others() -> None:
            try:
                all_started.wait()
            except threading.BrokenBarrierError:   # a stalled machine: the rest start when first needed
                pass
        for _ in range(count):
            self._executor.submit(wait_for_the_others)
        wait_for_the_others()

    def _spin_once_impl(self, timeout_sec: Any = None,
                        wait_condition: Callable[[], bool] = lambda: False) -> None:
        try:
            handler, entity, _node = self.wait_for_ready_callbacks(timeout_sec, None, wait_condition)
        except (ExternalShutdownException, ShutdownException, TimeoutException, ConditionReachedException):
            return
        except InvalidHandle:      # destroyed while the wait set was built: the next wait no longer has it
            self.rebuilt_waits += 1
            self._cb_iter = None
            return
        if runs_inline(entity):
            self.inline_calls += 1
            handler()
            if handler.exception() is not None:
                raise handler.exception()
        else:
            self.pool_calls += 1
            self._executor.submit(handler)
            self._futures.append(handler)
        for future in self._futures[:]:
            if future.done():
                self._futures.remove(future)
                future.result()  # raise any exceptions
