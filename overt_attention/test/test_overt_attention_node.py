"""The attention controller node in-process: a face off-centre turns the head toward it, modes and
enable/disable behave, bad requests are refused."""
import math

from geometry_msgs.msg import Point
from rclpy.lifecycle import TransitionCallbackReturn
from rclpy.parameter import Parameter
from sensor_msgs.msg import CameraInfo, JointState
from std_srvs.srv import SetBool

from dec_common.calls import CallState, ServiceCall
from dec_common.qos import RELIABLE_SENSOR_QOS, SENSOR_QOS
from dec_common.testing import RosHarness, wait_for
from dec_interfaces.msg import AttentionState, Face, FaceDetection
from dec_interfaces.srv import SetAttentionMode
from naoqi_bridge_msgs.msg import JointAnglesWithSpeed
from overt_attention.overt_attention_node import OvertAttentionNode


def test_face_tracking_modes_and_services():
    with RosHarness() as harness:
        node = harness.add_node(OvertAttentionNode(context=harness.context,
                                                   parameter_overrides=[Parameter("start_mode", value="social")]))
        probe = harness.make_node("attention_probe")
        commands, states = [], []
        probe.create_subscription(JointAnglesWithSpeed, "/joint_angles", commands.append, 10)
        probe.create_subscription(AttentionState, "/overt_attention/state", states.append, 10)
        info_pub = probe.create_publisher(CameraInfo, "/naoqi_driver/camera/front/camera_info", SENSOR_QOS)
        joints_pub = probe.create_publisher(JointState, "/joint_states", RELIABLE_SENSOR_QOS)
        faces_pub = probe.create_publisher(FaceDetection, "/face_detection/data", RELIABLE_SENSOR_QOS)
        assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS
        assert node.trigger_activate() == TransitionCallbackReturn.SUCCESS
        fx = 320 / math.tan(math.radians(55.2) / 2)
        info = CameraInfo(width=640, height=480, k=[fx, 0.0, 319.5, 0.0, fx, 239.5, 0.0, 0.0, 1.0])
        joints = JointState(name=["HeadYaw", "HeadPitch"], position=[0.0, -0.2])
        face = FaceDetection(faces=[Face(label_id="7", centroid=Point(x=560.0, y=240.0, z=1.5), confidence=0.9,
                                         mutual_gaze=True)])

        def feed():
            info_pub.publish(info)
            joints_pub.publish(joints)
            faces_pub.publish(face)
            return bool(commands)

        assert wait_for(feed, 10.0, period=0.05)
        expected = -math.atan2(560 - 319.5, fx)                     # a face on the right: turn right
        head = [c for c in commands if c.joint_names == ["HeadYaw", "HeadPitch"]]
        assert head[0].joint_angles[0] < 0 and abs(head[0].joint_angles[0]) < abs(expected) + 1e-3
        assert wait_for(lambda: (feed(), states and states[-1].target_kind == "face")[1], 5.0)
        assert states[-1].target_id == "7" and states[-1].mode == "social"
        inputs = ("/joint_states", "/face_detection/data", "/speech_event/direction", "/overt_attention/saliency_peak")

        def subscribed() -> set:
            return {t for t in inputs if probe.count_subscribers(t) > 0}

        # social mode reads joints, faces and the voice direction, not the saliency peaks
        assert wait_for(lambda: subscribed() == set(inputs[:3]), 5.0), subscribed()

        mode = probe.create_client(SetAttentionMode, "/overt_attention/set_mode")
        bad = ServiceCall(mode, SetAttentionMode.Request(mode="dreaming"), server_timeout=5.0)
        assert bad.wait() is CallState.SUCCEEDED and not bad.response.success
        assert "unknown mode 'dreaming'" in bad.response.message
        nan = ServiceCall(mode, SetAttentionMode.Request(mode="location", location_x=math.nan), server_timeout=5.0)
        assert nan.wait() is CallState.SUCCEEDED and not nan.response.success

        enable = probe.create_client(SetBool, "/overt_attention/set_enabled")
        commands.clear()
        off = ServiceCall(enable, SetBool.Request(data=False), server_timeout=5.0)
        assert off.wait() is CallState.SUCCEEDED and off.response.success
        assert wait_for(lambda: any(abs(c.joint_angles[0]) < 1e-6 and abs(c.joint_angles[1] + 0.2) < 1e-6
                                for c in commands), 5.0)   # head home
        assert wait_for(lambda: states[-1].mode == "disabled", 5.0)
        assert wait_for(lambda: not subscribed(), 5.0), subscribed()    # disabled attention reads nothing
        node.trigger_deactivate()
        node.trigger_cleanup()
