"""A lifecycle test node with a topic, a service, an action and parameters, for the CLI tests.

Run as a script: python fixture_node.py --ros-args ...
"""
import sys

from std_msgs.msg import String
from std_srvs.srv import SetBool

from dec_common.action_server import DecActionServer
from dec_common.lifecycle_node import DecLifecycleNode, spin_node
from dec_common.parameters import ParamSpec
from dec_interfaces.action import AnimateBehavior


class FixtureNode(DecLifecycleNode):
    PARAMETERS = (
        ParamSpec("greeting", "hello", "Text published on ~/chatter."),
        ParamSpec("rate_hz", 10.0, "Publish rate in Hz.", minimum=0.5, maximum=50.0),
        ParamSpec("limits", [0.1, 0.2], "A list parameter.", list_of=float),
    )

    def __init__(self):
        super().__init__("fixture")
        self.pub = self.chatter_timer = self.service = self.server = None
        self.enabled = False

    def acquire(self, params):
        self.pub = self.create_lifecycle_publisher(String, "~/chatter", 10)
        self.service = self.create_service(SetBool, "~/set_enabled", self._set_enabled)
        self.server = DecActionServer(self, AnimateBehavior, "~/animate", self._animate,
                                      validate=self._validate, feedback_period=0.05)

    def start(self):
        self.chatter_timer = self.create_timer(1.0 / self.params["rate_hz"], self._chat)

    def stop(self):
        self.destroy_timer(self.chatter_timer)

    def release(self):
        self.server.destroy()
        self.destroy_service(self.service)
        self.destroy_lifecycle_publisher(self.pub)

    def _chat(self):
        self.pub.publish(String(data=self.get_parameter("greeting").value))

    def _set_enabled(self, request, response):
        self.enabled = request.data
        response.success, response.message = True, f"enabled={self.enabled}"
        return response

    @staticmethod
    def _validate(goal):
        if goal.behavior_type.lower() not in ("all", "body", "hands", "arms", "rotation", "home"):
            return f"unknown behavior_type '{goal.behavior_type}'"
        return None

    def _animate(self, ctx):
        seconds = ctx.goal.duration_seconds or 3600
        while ctx.elapsed < seconds:
            ctx.feedback(current_limb="arms", elapsed_time=ctx.elapsed, is_running=True)
            if not ctx.wait(0.02):
                return False, "cancelled", {"total_duration": ctx.elapsed}
        return True, "finished", {"total_duration": ctx.elapsed}


if __name__ == "__main__":
    spin_node(FixtureNode, sys.argv)
