"""The node in-process, driven by images: a simulator frame with two visitors and a depth image with
known distances comes back as two tracked persons with stable ids, depths and 3D positions; compressed
input works the same; bad parameters fail configure with a message."""
import time
from pathlib import Path

import cv2
import numpy as np
import pytest
from rclpy.lifecycle import TransitionCallbackReturn
from rclpy.parameter import Parameter
from sensor_msgs.msg import CameraInfo, CompressedImage, Image

from dec_common.images import encode_compressed_depth
from dec_common.qos import SENSOR_QOS
from dec_common.testing import RosHarness, wait_for
from dec_interfaces.msg import PersonDetection
from person_detection.person_detection_node import PersonDetectionNode

FRAME = Path(__file__).parent / "data" / "sim_two_visitors.jpg"
COLOR = "/naoqi_driver/camera/front/image_raw"
DEPTH = "/naoqi_driver/camera/depth/image_raw"
INFO = "/naoqi_driver/camera/front/camera_info"
FX = 610.0


def scene():
    rgb = np.ascontiguousarray(cv2.imread(str(FRAME))[:, :, ::-1])
    mm = np.full((480, 640), 6000, np.uint16)          # the far wall
    mm[210:450, 80:250] = 1800                         # amina, left
    mm[275:478, 385:505] = 3000                        # grace, right
    return rgb, mm


def run_node(harness, overrides, publish, frames=6):
    node = harness.add_node(PersonDetectionNode(context=harness.context, parameter_overrides=overrides))
    probe = harness.make_node("person_probe")
    got, debug = [], []
    probe.create_subscription(PersonDetection, "/person_detection/data", got.append, 50)
    probe.create_subscription(Image, "/person_detection/debug", debug.append, SENSOR_QOS)
    pubs = publish(probe)
    assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS
    assert node.trigger_activate() == TransitionCallbackReturn.SUCCESS
    assert wait_for(lambda: all(p.get_subscription_count() > 0 for k, p in pubs.items() if k != "send"), 10.0)
    sent = []
    for i in range(frames):
        stamp = probe.get_clock().now().to_msg()
        pubs["send"](stamp)
        sent.append(stamp)
        assert wait_for(lambda: len(got) > i, 10.0, period=0.02), f"no message for frame {i}"
    return node, got, debug, sent


def check(got, sent, with_depth=True):
    assert [(m.header.stamp.sec, m.header.stamp.nanosec) for m in got] == \
        [(s.sec, s.nanosec) for s in sent]                          # one message per frame, the image's stamp
    assert got[0].header.frame_id == "CameraTop_optical_frame"
    steady = got[1:]                                                # the first frame may precede the depth
    for msg in steady:
        assert len(msg.persons) == 2
    people = sorted(steady[-1].persons, key=lambda p: p.centroid.x)
    ids = [p.label_id for p in people]
    assert len(set(ids)) == 2
    for msg in steady:                                              # stable ids frame after frame
        assert [p.label_id for p in sorted(msg.persons, key=lambda p: p.centroid.x)] == ids
    left, right = people
    assert left.class_name == "person" and left.confidence > 0.9 and left.width > 100 and left.height > 150
    if with_depth:
        assert left.centroid.z == pytest.approx(1.8, abs=0.01) and right.centroid.z == pytest.approx(3.0, abs=0.01)
        assert left.position.z == pytest.approx(1.8, abs=0.01)
        assert left.position.x == pytest.approx((left.centroid.x - 319.5) * 1.8 / FX, abs=1e-3)
        assert left.position.x < 0 < right.position.x
    else:
        assert left.centroid.z == 0.0 and np.isnan(left.position.z)


def camera_info(stamp):
    info = CameraInfo(width=640, height=480, k=[FX, 0.0, 319.5, 0.0, FX, 239.5, 0.0, 0.0, 1.0])
    info.header.stamp, info.header.frame_id = stamp, "CameraTop_optical_frame"
    return info


def test_raw_colour_and_depth_give_tracked_persons_with_depth():
    rgb, mm = scene()

    def publish(probe):
        color = probe.create_publisher(Image, COLOR, SENSOR_QOS)
        depth = probe.create_publisher(Image, DEPTH, SENSOR_QOS)
        info = probe.create_publisher(CameraInfo, INFO, SENSOR_QOS)

        def send(stamp):
            header = camera_info(stamp).header
            info.publish(camera_info(stamp))
            depth.publish(Image(header=header, height=480, width=640, encoding="16UC1", step=1280, data=mm.tobytes()))
            color.publish(Image(header=header, height=480, width=640, encoding="rgb8", step=1920, data=rgb.tobytes()))
        return {"color": color, "depth": depth, "send": send}

    with RosHarness() as harness:
        node, got, debug, sent = run_node(harness, [], publish)
        check(got, sent)
        assert wait_for(lambda: bool(debug), 5.0)                   # drawn because the probe subscribes
        assert (debug[-1].width, debug[-1].height, debug[-1].encoding) == (640, 480, "rgb8")
        assert node.trigger_deactivate() == TransitionCallbackReturn.SUCCESS
        assert node.trigger_cleanup() == TransitionCallbackReturn.SUCCESS


def test_compressed_colour_and_compressed_depth():
    rgb, mm = scene()
    ok, jpeg = cv2.imencode(".jpg", rgb[:, :, ::-1])
    depth_payload = encode_compressed_depth(mm)

    def publish(probe):
        color = probe.create_publisher(CompressedImage, COLOR + "/compressed", SENSOR_QOS)
        depth = probe.create_publisher(CompressedImage, DEPTH + "/compressedDepth", SENSOR_QOS)
        info = probe.create_publisher(CameraInfo, INFO, SENSOR_QOS)

        def send(stamp):
            header = camera_info(stamp).header
            info.publish(camera_info(stamp))
            depth.publish(CompressedImage(header=header, format="16UC1; compressedDepth png", data=depth_payload))
            color.publish(CompressedImage(header=header, format="jpeg", data=jpeg.tobytes()))
        return {"color": color, "depth": depth, "send": send}

    with RosHarness() as harness:
        _, got, _, sent = run_node(harness, [Parameter("use_compressed", value=True)], publish)
        check(got, sent)


def test_colour_only_without_depth():
    rgb, _ = scene()

    def publish(probe):
        color = probe.create_publisher(Image, COLOR, SENSOR_QOS)

        def send(stamp):
            header = camera_info(stamp).header
            color.publish(Image(header=header, height=480, width=640, encoding="rgb8", step=1920, data=rgb.tobytes()))
        return {"color": color, "send": send}

    with RosHarness() as harness:
        _, got, _, sent = run_node(harness, [Parameter("use_depth", value=False)], publish, frames=4)
        check(got, sent, with_depth=False)


def test_a_bad_image_is_skipped_and_the_node_goes_on():
    rgb, _ = scene()

    def publish(probe):
        color = probe.create_publisher(Image, COLOR, SENSOR_QOS)

        def send(stamp):
            header = camera_info(stamp).header
            color.publish(Image(header=header, height=480, width=640, encoding="yuv422", step=1280,
                                data=bytes(480 * 1280)))
            time.sleep(0.5)
            color.publish(Image(header=header, height=480, width=640, encoding="rgb8", step=1920, data=rgb.tobytes()))
        return {"color": color, "send": send}

    with RosHarness() as harness:
        node, got, _, sent = run_node(harness, [Parameter("use_depth", value=False)], publish, frames=2)
        assert len(got) == 2 and node.state_label == "active"
        # each bad frame was refused, or replaced by the good one before the worker got to it
        assert node.skipped + node.pairer.dropped == 2 and node.skipped >= 1


@pytest.mark.parametrize("override, expected", [
    (Parameter("target_classes", value=["car"]), "only 'person'"),
    (Parameter("model_path", value="/nonexistent/model.onnx"), "does not exist"),
    (Parameter("confidence_threshold", value=1.5), "confidence_threshold"),
    (Parameter("model_precision", value="int4"), "model_precision"),
])
def test_bad_parameters_fail_configure(override, expected):
    with RosHarness() as harness:
        node = harness.add_node(PersonDetectionNode(context=harness.context, parameter_overrides=[override]))
        messages = []
        original = node.get_logger().error
        node.get_logger().error = lambda m, **kw: (messages.append(m), original(m, **kw))
        assert node.trigger_configure() == TransitionCallbackReturn.FAILURE
        assert any(expected in m for m in messages), messages
