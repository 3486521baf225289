"""Verbose mode's traffic log: throttled per topic and direction, short summaries, and a DecLifecycleNode in
verbose mode logs what it receives and publishes."""
from rclpy.lifecycle import TransitionCallbackReturn
from rclpy.parameter import Parameter
from sensor_msgs.msg import Image
from std_msgs.msg import String

from dec_common.lifecycle_node import DecLifecycleNode
from dec_common.qos import COMMAND_QOS
from dec_common.testing import RosHarness, wait_for
from dec_common.verbose import TrafficLog, summary


def test_lines_are_throttled_per_topic_and_direction():
    lines, now = [], [0.0]
    log = TrafficLog(lines.append, period=2.0, clock=lambda: now[0])
    for t in (0.0, 0.5, 1.9, 2.1):
        now[0] = t
        log.note("received", "/a", String(data="x"))
        log.note("published", "/a", String(data="y"))
    log.note("received", "/b", String(data="z"))
    assert lines == ["received /a: {'data': 'x'}", "published /a: {'data': 'y'}", "received /a: {'data': 'x'}",
                     "published /a: {'data': 'y'}", "received /b: {'data': 'z'}"]


def test_summaries_stay_short():
    assert summary(Image(width=640, height=480, encoding="rgb8", data=bytes(10))) == "640x480 rgb8"
    assert len(summary(String(data="w" * 1000))) <= 160


class Echo(DecLifecycleNode):
    def __init__(self, **kwargs):
        super().__init__("echo", **kwargs)

    def acquire(self, params):
        self.pub = self.create_lifecycle_publisher(String, "echo_out", COMMAND_QOS)

    def start(self):
        self.sub = self.create_subscription(String, "echo_in", lambda m: self.pub.publish(m), COMMAND_QOS)


def test_a_verbose_node_logs_its_traffic():
    with RosHarness() as harness:
        node = harness.add_node(Echo(context=harness.context,
                                     parameter_overrides=[Parameter("verbose_mode", value=True)]))
        lines = []
        node.get_logger().info = lambda text, **kw: lines.append(text)
        assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS
        assert node.trigger_activate() == TransitionCallbackReturn.SUCCESS
        probe = harness.make_node("probe")
        pub = probe.create_publisher(String, "echo_in", COMMAND_QOS)
        assert wait_for(lambda: pub.get_subscription_count() > 0, 10.0)
        pub.publish(String(data="hello"))
        assert wait_for(lambda: any(line.startswith("published /echo_out") for line in lines), 10.0), lines
        assert any(line == "received /echo_in: {'data': 'hello'}" for line in lines), lines
