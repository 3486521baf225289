"""The middleware floor's empty twin: a node's subscriptions read from the graph (topics, types, QoS) come
back the same from its twin process, which receives the messages and ends cleanly on Ctrl-C; a published
topic's rate and sample are read live and the twin publishes the sample on the mirror topic."""
import contextlib
import time

from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Image
from std_msgs.msg import String

from dec_common.floor_node import floor_command, node_subscriptions
from dec_common.testing import NodeProcess, RosHarness, wait_for


@contextlib.contextmanager
def running_twin(command):
    """A floor twin process for the block: alive at its end, then stopped with exit code 0, log removed."""
    twin = NodeProcess(command)
    try:
        yield twin
        assert twin.alive(), twin.output()
    finally:
        code = twin.stop()
        output = twin.output()
        twin.cleanup_log()
    assert code == 0, output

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
        with running_twin(floor_command("floor_twin", expected)) as twin:
            assert wait_for(lambda: read("floor_twin"), 60.0), (node_subscriptions(probe, "floor_twin", depths=depths),
                                                                 twin.output())
            pub = probe.create_publisher(Image, "/floor_test/image", 5)
            assert wait_for(lambda: pub.get_subscription_count() == 2, 10.0)
            pub.publish(Image(height=1, width=1, encoding="mono8", step=1, data=b"\0"))


def test_the_twin_publishes_a_sample_of_each_topic_on_its_mirror_at_the_rate(tmp_path):
    from rclpy.serialization import deserialize_message

    from dec_common.floor_node import TopicSampler, mirrored, node_publications

    with RosHarness() as harness:
        original = harness.make_node("floor_publisher")
        image = Image(height=48, width=64, encoding="rgb8", step=192, data=bytes(64 * 48 * 3))
        pub = original.create_publisher(Image, "/floor_test/camera", QoSProfile(
            depth=2, reliability=ReliabilityPolicy.BEST_EFFORT))
        probe = harness.make_node("floor_probe")
        expected = [["/floor_test/camera", "sensor_msgs/msg/Image", False, False, 2]]
        assert wait_for(lambda: node_publications(probe, "floor_publisher",
                                                  depths={"/floor_test/camera": 2}) == expected, 15.0)
        sampler = TopicSampler(probe, expected)
        assert wait_for(lambda: pub.get_subscription_count() == 1, 10.0)
        sampler.restart()
        for _ in range(10):
            pub.publish(image)
            time.sleep(0.1)
        assert 2.0 < sampler.rates()["/floor_test/camera"] < 15.0, sampler.rates()
        sample = sampler.samples["/floor_test/camera"]
        assert deserialize_message(sample, Image) == image
        sampler.close()

        sample_file = tmp_path / "camera.bin"
        sample_file.write_bytes(sample)
        received = []
        mirror = mirrored("/floor_test/camera")
        probe.create_subscription(Image, mirror, received.append, 10)
        with running_twin(floor_command("floor_publisher_twin", [], [[mirror, "sensor_msgs/msg/Image", True, False,
                                                                     2, 20.0, str(sample_file)]])) as twin:
            assert wait_for(lambda: len(received) >= 5, 60.0), twin.output()
            assert (received[-1].width, received[-1].height, len(received[-1].data)) == (64, 48, 64 * 48 * 3)


def test_the_sampler_counts_a_message_that_arrives_while_it_subscribes():
    """A busy topic can deliver before the sampler has made its other subscriptions (an executor already
    spins the node): the callback must find the sampler ready (it once raised and stopped that executor)."""
    from dec_common.floor_node import TopicSampler

    class DeliveringNode:          # delivers one message from inside create_subscription
        def create_subscription(self, msg_type, topic, callback, qos, raw=False):
            callback(b"\x00\x01", {"publication_sequence_number": 7})
            return topic

        def destroy_subscription(self, sub):
            pass

    sampler = TopicSampler(DeliveringNode(), [["/a", "std_msgs/msg/String", True, False],
                                              ["/b", "std_msgs/msg/String", True, False]])
    assert sampler.samples == {"/a": b"\x00\x01", "/b": b"\x00\x01"}
    assert all(rate > 0 for rate in sampler.rates().values())
    sampler.close()
