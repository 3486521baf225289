"""The face_detection node as a process: images and person boxes published by the test (no person_detection
node), faces matched to persons, stamps, empty messages, stale persons, bad images, debug image on demand."""
import math
import time

import numpy as np
import pytest
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point
from sensor_msgs.msg import Image
from std_msgs.msg import Header

from dec_common.qos import RELIABLE_SENSOR_QOS, SENSOR_QOS
from dec_common.testing import NodeProcess, RosHarness, bring_up, wait_for
from dec_interfaces.msg import FaceDetection, Person, PersonDetection

pytestmark = pytest.mark.process

COLOR = "/naoqi_driver/camera/front/image_raw"


def frame() -> np.ndarray:
    """640x480 with the astronaut's face (scikit-image) at about (240, 150), 80 px wide."""
    import cv2
    from skimage import data
    canvas = np.full((480, 640, 3), 90, np.uint8)
    photo = cv2.resize(data.astronaut()[:300, 100:360], (208, 240))
    canvas[40:280, 130:338] = photo
    return canvas


def image_msg(rgb: np.ndarray, stamp: float, encoding: str = "rgb8") -> Image:
    h, w = rgb.shape[:2]
    return Image(header=Header(stamp=stamp_msg(stamp), frame_id="CameraTop_optical_frame"), height=h, width=w,
                 encoding=encoding, step=w * 3, data=rgb.tobytes())


def stamp_msg(t: float) -> Time:
    return Time(sec=int(t), nanosec=int(round((t - int(t)) * 1e9)))


def persons_msg(stamp: float, label: str = "3", box=(120, 30, 350, 470), depth: float = 2.2) -> PersonDetection:
    x1, y1, x2, y2 = box
    return PersonDetection(header=Header(stamp=stamp_msg(stamp)), persons=[Person(
        label_id=label, class_name="person", confidence=0.9,
        centroid=Point(x=(x1 + x2) / 2, y=(y1 + y2) / 2, z=depth), width=float(x2 - x1), height=float(y2 - y1),
        position=Point(x=math.nan, y=math.nan, z=math.nan))])


def test_faces_take_person_ids_and_every_frame_gets_a_message():
    args = ["-p", "use_depth:=false", "-p", "person_detection_timeout:=0.5"]
    with NodeProcess.module("face_detection.face_detection_node", ros_args=args) as proc, RosHarness() as harness:
        node = harness.make_node("face_probe")
        got, debug = {}, []
        def on_faces(msg):
            got[round(msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9, 3)] = msg

        node.create_subscription(FaceDetection, "/face_detection/data", on_faces, RELIABLE_SENSOR_QOS)
        images = node.create_publisher(Image, COLOR, SENSOR_QOS)
        persons = node.create_publisher(PersonDetection, "/person_detection/data", RELIABLE_SENSOR_QOS)
        bring_up(node, "/face_detection", timeout=60.0)
        assert wait_for(lambda: images.get_subscription_count() > 0 and persons.get_subscription_count() > 0,
                        20.0), proc.output()
        rgb = frame()

        def send(stamp, person_stamp=None, **kw):
            if person_stamp is not None:
                persons.publish(persons_msg(person_stamp, **kw))
                time.sleep(0.2)
            images.publish(image_msg(rgb, stamp))
            return wait_for(lambda: round(stamp, 3) in got, 15.0)

        # a fresh person box: the face takes its id, depth comes from the person (no depth stream)
        assert send(100.0, person_stamp=100.0), proc.output()
        msg = got[100.0]
        assert [f.label_id for f in msg.faces] == ["3"], proc.output()
        face = msg.faces[0]
        assert 200 < face.centroid.x < 280 and 100 < face.centroid.y < 200
        assert face.centroid.z == pytest.approx(2.2)
        assert face.mutual_gaze and abs(face.head_yaw) < math.radians(10)
        assert msg.header.frame_id == "CameraTop_optical_frame"
        # the person's box is older than person_detection_timeout: an empty message for this image
        assert send(101.0), proc.output()
        assert got[101.0].faces == []
        # a person box elsewhere: the face is on nobody, the message is empty
        assert send(102.0, person_stamp=102.0, box=(400, 30, 630, 470)), proc.output()
        assert got[102.0].faces == []
        # an image the node cannot read is refused; the node keeps going
        images.publish(Image(header=Header(stamp=stamp_msg(103.0)), height=2, width=2, encoding="yuv422",
                             step=4, data=bytes(8)))
        node.create_subscription(Image, "/face_detection/debug", debug.append, SENSOR_QOS)
        time.sleep(1.0)
        assert send(104.0, person_stamp=104.0, label="9"), proc.output()
        assert [f.label_id for f in got[104.0].faces] == ["9"]
        assert 103.0 not in got and proc.alive()
        # someone subscribes to the debug image: it is drawn
        assert wait_for(lambda: len(debug) > 0, 10.0), proc.output()
        assert debug[-1].encoding == "bgr8" and debug[-1].width == 640
        assert "unsupported image encoding 'yuv422'" in proc.output()
