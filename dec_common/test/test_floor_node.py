"""The middleware floor's empty twin: a node's subscriptions read from the graph (topics, types, QoS) come
back the same from its twin process, which receives the messages and ends cleanly on Ctrl-C."""
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Image
from std_msgs.msg import String

from dec_common.floor_node import floor_command, node_subscriptions
from dec_common.testing import NodeProcess, RosHarness, wait_for


def test_the_twin_has_the_nodes_subscriptions_and_ends_on_ctrl_c():
    with RosHarness() as harness:
        original = harness.make_node("floor_original")
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        original.create_subscription(String, "/floor_test/state", lambda m: None, latched)
        original.create_subscription(Image, "/floor_test/image", lambda m: None,
                                     QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT))
        probe = harness.make_node("floor_probe")
        expected = sorted([["/floor_test/image", "sensor_msgs/msg/Image", False, False, 5],
                           ["/floor_test/state", "std_msgs/msg/String", True, True, 1]])

        depths = {"/floor_test/image": 5, "/floor_test/state": 1}     # the graph does not carry them

        def read(name):
            subs = sorted(node_subscriptions(probe, name, depths=depths))
            return subs if subs == expected else None

        assert wait_for(lambda: read("floor_original"), 15.0), \
            node_subscriptions(probe, "floor_original", depths=depths)
        twin = NodeProcess(floor_command("floor_twin", expected))
        try:
            assert wait_for(lambda: read("floor_twin"), 60.0), (node_subscriptions(probe, "floor_twin", depths=depths),
                                                                 twin.output())
            pub = probe.create_publisher(Image, "/floor_test/image", 5)
            assert wait_for(lambda: pub.get_subscription_count() == 2, 10.0)
            pub.publish(Image(height=1, width=1, encoding="mono8", step=1, data=b"\0"))
            assert twin.alive(), twin.output()
        finally:
            code = twin.stop()
            output = twin.output()
            twin.cleanup_log()
        assert code == 0, output
