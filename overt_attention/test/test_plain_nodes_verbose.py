"""saliency_node and attention_visualization (plain nodes) in and out of verbose mode: their debug images
(the annotated saliency map, the overlay) are drawn only for a subscriber or in verbose mode, and verbose
mode logs what each node receives and publishes."""
import time

import cv2
import numpy as np
import pytest
from rclpy.parameter import Parameter
from sensor_msgs.msg import CompressedImage, Image

from dec_common.qos import SENSOR_QOS
from dec_common.testing import RosHarness, wait_for
from dec_interfaces.msg import SaliencyPeaks
from overt_attention import attention_visualization
from overt_attention.attention_visualization import AttentionVisualization
from overt_attention.saliency_node import SaliencyNode

COLOR = "/naoqi_driver/camera/front/image_raw"
PEAKS = "/overt_attention/saliency_peak"
MAP = "/overt_attention/saliency_map/compressed"
OVERLAY = "/overt_attention/visualization"


@pytest.fixture
def drawn(monkeypatch):
    """How often each debug image was drawn."""
    counts = {"map": 0, "overlay": 0}
    overlay, draw = SaliencyNode._overlay, attention_visualization.draw_overlay

    def counted_map(*args):
        counts["map"] += 1
        return overlay(*args)

    def counted_overlay(*args, **kwargs):
        counts["overlay"] += 1
        return draw(*args, **kwargs)

    monkeypatch.setattr(SaliencyNode, "_overlay", staticmethod(counted_map))
    monkeypatch.setattr(attention_visualization, "draw_overlay", counted_overlay)
    return counts


def camera_image() -> Image:
    img = np.full((480, 640, 3), 120, np.uint8)
    cv2.rectangle(img, (420, 100), (500, 180), (230, 40, 40), -1)
    return Image(height=480, width=640, encoding="rgb8", step=1920, data=img.tobytes())


def saliency(harness, verbose: bool) -> SaliencyNode:
    return harness.add_node(SaliencyNode(context=harness.context, parameter_overrides=[
        Parameter("process_hz", value=5.0), Parameter("use_depth_weighting", value=False),
        Parameter("verbose_mode", value=verbose)]))


def visualization(harness, verbose: bool) -> AttentionVisualization:
    return harness.add_node(AttentionVisualization(context=harness.context, parameter_overrides=[
        Parameter("verbose_mode", value=verbose)]))


def logged(node) -> list:
    lines = []
    node.get_logger().info = lambda text, **kw: lines.append(text)
    return lines


def camera(probe):
    """publish() of a camera frame, once the node under test subscribes."""
    pub = probe.create_publisher(Image, COLOR, SENSOR_QOS)
    assert wait_for(lambda: pub.get_subscription_count() > 0, 10.0)
    msg = camera_image()
    return lambda: pub.publish(msg)


def test_saliency_map_is_drawn_only_once_someone_subscribes(drawn):
    with RosHarness() as harness:
        node = saliency(harness, verbose=False)
        lines = logged(node)
        probe = harness.make_node("quiet_probe")
        peaks, maps = [], []
        probe.create_subscription(SaliencyPeaks, PEAKS, peaks.append, 10)
        publish = camera(probe)
        assert wait_for(lambda: (publish(), len(peaks) >= 3)[1], 20.0, period=0.2)
        assert drawn["map"] == 0                     # peaks computed, the map never drawn
        probe.create_subscription(CompressedImage, MAP, maps.append, 10)
        assert wait_for(lambda: (publish(), bool(maps))[1], 20.0, period=0.2)
        assert drawn["map"] >= 1 and maps[-1].format == "jpeg"
        assert not [line for line in lines if line.startswith(("received", "published"))]


def test_overlay_is_drawn_only_once_someone_subscribes(drawn, monkeypatch):
    received = []
    handle = AttentionVisualization._on_image
    monkeypatch.setattr(AttentionVisualization, "_on_image",
                        lambda self, msg: (received.append(msg), handle(self, msg)))
    with RosHarness() as harness:
        visualization(harness, verbose=False)
        probe = harness.make_node("quiet_probe")
        publish = camera(probe)
        assert wait_for(lambda: (publish(), len(received) >= 5)[1], 20.0, period=0.2)
        assert drawn["overlay"] == 0                 # frames arrive, the overlay is never drawn
        overlays = []
        probe.create_subscription(Image, OVERLAY, overlays.append, SENSOR_QOS)
        assert wait_for(lambda: (publish(), bool(overlays))[1], 20.0, period=0.2)
        assert drawn["overlay"] >= 1 and overlays[-1].encoding == "bgr8"


def test_verbose_nodes_draw_their_debug_images_and_log_their_traffic(drawn):
    start = time.monotonic()
    with RosHarness() as harness:
        sal, viz = saliency(harness, verbose=True), visualization(harness, verbose=True)
        sal_lines, viz_lines = logged(sal), logged(viz)
        probe = harness.make_node("verbose_probe")
        publish = camera(probe)
        # nobody outside subscribes to the overlay: verbose mode draws it anyway
        assert wait_for(lambda: (publish(), drawn["overlay"] >= 1 and drawn["map"] >= 1)[1], 30.0, period=0.2)
        assert wait_for(lambda: (publish(), any(line.startswith(f"published {OVERLAY}") for line in viz_lines))[1],
                        20.0, period=0.2), viz_lines
        assert f"received {COLOR}: 640x480 rgb8" in sal_lines, sal_lines
        assert any(line.startswith(f"published {PEAKS}: ") for line in sal_lines), sal_lines
        assert any(line.startswith(f"published {MAP}: jpeg, ") for line in sal_lines), sal_lines
        assert f"received {COLOR}: 640x480 rgb8" in viz_lines, viz_lines
        assert f"published {OVERLAY}: 640x480 bgr8" in viz_lines, viz_lines
        assert wait_for(lambda: any(line.startswith(f"received {PEAKS}: ") for line in viz_lines), 10.0), viz_lines
        # throttled: one line per topic and direction every 2 s, not one per frame
        elapsed = time.monotonic() - start
        assert sum(line.startswith(f"received {COLOR}") for line in viz_lines) <= 1 + elapsed / 2.0
