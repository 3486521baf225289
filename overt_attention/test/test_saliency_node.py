"""saliency_node through ROS: a salient square in a published image comes back as the top peak."""
import cv2
import numpy as np
from rclpy.parameter import Parameter
from sensor_msgs.msg import CompressedImage, Image

from dec_common.qos import SENSOR_QOS
from dec_common.testing import RosHarness, wait_for
from dec_interfaces.msg import SaliencyPeaks
from overt_attention.saliency_node import SaliencyNode


def test_saliency_node_publishes_peaks_and_map():
    with RosHarness() as harness:
        harness.add_node(SaliencyNode(context=harness.context, parameter_overrides=[
            Parameter("process_hz", value=5.0), Parameter("use_depth_weighting", value=False)]))
        probe = harness.make_node("saliency_probe")
        got, maps = [], []
        probe.create_subscription(SaliencyPeaks, "/overt_attention/saliency_peak", got.append, 10)
        probe.create_subscription(CompressedImage, "/overt_attention/saliency_map/compressed", maps.append, 10)
        pub = probe.create_publisher(Image, "/naoqi_driver/camera/front/image_raw", SENSOR_QOS)
        img = np.full((480, 640, 3), 120, np.uint8)
        cv2.rectangle(img, (420, 100), (500, 180), (230, 40, 40), -1)
        msg = Image(height=480, width=640, encoding="rgb8", step=1920, data=img.tobytes())
        msg.header.frame_id = "CameraTop_optical_frame"
        assert wait_for(lambda: pub.get_subscription_count() > 0, 10.0)
        assert wait_for(lambda: (pub.publish(msg), bool(got))[1], 10.0, period=0.2)
        top = got[-1].peaks[0]
        assert 400 <= top.x <= 520 and 80 <= top.y <= 200 and top.score > 0.9
        assert got[-1].header.frame_id == "CameraTop_optical_frame"
        assert wait_for(lambda: bool(maps), 5.0) and maps[-1].format == "jpeg"
