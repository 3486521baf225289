"""A minimal node on the pepper-tour base: publishes a heartbeat while active.

It exists to test the base, the launcher and the CLI, and as the smallest example of a module.
"""
from __future__ import annotations

from typing import Any, Optional

from std_msgs.msg import String
from std_srvs.srv import Trigger

from .lifecycle_node import DecLifecycleNode, spin_node
from .parameters import ParamSpec
from .qos import COMMAND_QOS


class HeartbeatNode(DecLifecycleNode):
    """Publishes ``message`` with a counter on ``~/beat`` at ``rate_hz`` while active."""

    PARAMETERS = (
        ParamSpec("rate_hz", 2.0, "Heartbeat rate in Hz.", minimum=0.1, maximum=100.0),
        ParamSpec("message", "alive", "Text published with each beat."),
        ParamSpec("mode", "normal", "normal, or fail_configure to make configure fail (launcher tests).",
                  choices=("normal", "fail_configure")),
    )

    def __init__(self, node_name: str = "heartbeat", **kwargs: Any):
        super().__init__(node_name, **kwargs)
        self.publisher = None
        self.reset_service = None
        self.timer = None
        self.count = 0

    def acquire(self, params: dict[str, Any]) -> None:
        if params["mode"] == "fail_configure":
            raise RuntimeError("mode is fail_configure")
        self.publisher = self.create_lifecycle_publisher(String, "~/beat", COMMAND_QOS)
        self.reset_service = self.create_service(Trigger, "~/reset", self._reset)

    def start(self) -> None:
        self.timer = self.create_timer(1.0 / self.params["rate_hz"], self._beat)

    def stop(self) -> None:
        if self.timer is not None:
            self.destroy_timer(self.timer)
            self.timer = None

    def release(self) -> None:
        if self.publisher is not None:
            self.destroy_lifecycle_publisher(self.publisher)
            self.publisher = None
        if self.reset_service is not None:
            self.destroy_service(self.reset_service)
            self.reset_service = None

    def _beat(self) -> None:
        self.count += 1
        self.publisher.publish(String(data=f"{self.params['message']} {self.count}"))
        self.debug(f"beat {self.count}")

    def _reset(self, _request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        response.success, response.message = True, f"counter reset from {self.count}"
        self.count = 0
        return response


def main(args: Optional[list[str]] = None) -> None:
    spin_node(HeartbeatNode, args)


if __name__ == "__main__":
    main()
