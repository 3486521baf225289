"""Drive another node's lifecycle through its standard services (for launchers, tools and tests)."""
from __future__ import annotations

import time
from typing import Callable

from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState, GetAvailableTransitions, GetState
from rclpy.node import Node

from .calls import MATCH_SETTLE

#: transition labels accepted by change_state, as ros2 lifecycle set names them
TRANSITIONS = {
    "configure": Transition.TRANSITION_CONFIGURE,
    "cleanup": Transition.TRANSITION_CLEANUP,
    "activate": Transition.TRANSITION_ACTIVATE,
    "deactivate": Transition.TRANSITION_DEACTIVATE,
    "shutdown": Transition.TRANSITION_UNCONFIGURED_SHUTDOWN,
}


def wait_for(predicate: Callable[[], bool], timeout: float, period: float = 0.02) -> bool:
    """Poll ``predicate`` until true or ``timeout`` seconds pass; returns its last value."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(period)
    return bool(predicate())


class LifecycleClient:
    """Drive a lifecycle node through its standard services from a test node."""

    def __init__(self, node: Node, target: str):
        self.node = node
        self.target = target.rstrip("/")
        if not self.target.startswith("/"):
            self.target = "/" + self.target
        self._change = node.create_client(ChangeState, f"{self.target}/change_state")
        self._get = node.create_client(GetState, f"{self.target}/get_state")
        self._transitions = node.create_client(GetAvailableTransitions,
                                               f"{self.target}/get_available_transitions")

    def wait_for_services(self, timeout: float = 10.0) -> bool:
        """True once the node's lifecycle services are up and get_state has answered: a node that was
        just discovered may not have matched this client's reply reader yet, and a first request sent
        then goes unanswered (get_state is re-sent; change_state is not)."""
        end = time.monotonic() + timeout
        if not (self._change.wait_for_service(timeout_sec=timeout) and
                self._get.wait_for_service(timeout_sec=max(0.0, end - time.monotonic()))):
            return False
        time.sleep(MATCH_SETTLE)    # the node's side of the match: a reply to a reader it does not know is lost
        try:
            self.get_state(timeout=max(0.1, end - time.monotonic()))
        except TimeoutError:
            return False
        return True

    def _call(self, client, request, timeout: float, resend_every: float = 0.0):
        """Call and wait. ``resend_every`` > 0 re-sends an idempotent request: right after a node
        restarts, the graph can still show its dead predecessor and a request can be lost."""
        end = time.monotonic() + timeout
        while True:
            future = client.call_async(request)
            step_end = min(end, time.monotonic() + resend_every) if resend_every > 0 else end
            while not future.done() and time.monotonic() < step_end:
                time.sleep(0.01)
            if future.done():
                return future.result()
            client.remove_pending_request(future)
            if time.monotonic() >= end:
                raise TimeoutError(f"{client.srv_name} did not answer within {timeout} s")

    def change_state(self, transition: str | int, timeout: float = 10.0) -> bool:
        """Request a transition by label ('configure', ...) or by raw id; returns success."""
        request = ChangeState.Request()
        if isinstance(transition, str):
            request.transition.id = TRANSITIONS.get(transition, 0)
            request.transition.label = transition
        else:
            request.transition.id = transition
        return bool(self._call(self._change, request, timeout).success)

    def get_state(self, timeout: float = 10.0) -> str:
        """Label of the node's current state."""
        return self._call(self._get, GetState.Request(), timeout, resend_every=1.0).current_state.label

    def available_transitions(self, timeout: float = 10.0) -> list[tuple[str, int, str]]:
        """(label, id, goal state label) of each transition possible from the current state."""
        response = self._call(self._transitions, GetAvailableTransitions.Request(), timeout, resend_every=1.0)
        return [(t.transition.label, t.transition.id, t.goal_state.label)
                for t in response.available_transitions]

    def destroy(self) -> None:
        """Destroy the service clients."""
        for client in (self._change, self._get, self._transitions):
            self.node.destroy_client(client)


