"""The bridge's tf frames: the chain from odom to each camera's optical frame agrees with the body model
(dec_common.pepper_body) for any joint angles, and the sensor streams publish odom -> base_footprint with
the odometry's stamp, the joint frames and the fixed mounts."""
import math

import numpy as np
import pytest

from dec_common import pepper_body
from dec_common.paths import config_dir
from dec_common.transforms import TransformBuffer, add_tf_message, stamp_seconds
from naoqi_bridge import frames
from naoqi_bridge.parameters import PARAMETERS
from naoqi_bridge.streams import SensorStreams
from pepper_sim.backend import SimBackend

DEFAULTS = {spec.name: spec.default for spec in PARAMETERS}


def _buffer(x, y, theta, angles) -> TransformBuffer:
    buffer = TransformBuffer()
    for parent, child, value in [frames.odom_frame(x, y, theta), *frames.joint_frames(angles)]:
        buffer.set_transform(parent, child, value, 10.0)
    for parent, child, value in frames.mount_frames():
        buffer.set_transform(parent, child, value, 0.0, static=True)
    return buffer


@pytest.mark.parametrize("angles", [{}, {"HeadYaw": 0.6, "HeadPitch": -0.3},
                                    {"HeadYaw": -0.4, "HeadPitch": 0.35, "HipPitch": -0.3, "HipRoll": 0.1,
                                     "KneePitch": 0.2}])
@pytest.mark.parametrize("camera,optical", [("top", "CameraTop_optical_frame"),
                                            ("bottom", "CameraBottom_optical_frame"),
                                            ("depth", "CameraDepth_optical_frame")])
def test_optical_frames_follow_the_body_model(angles, camera, optical):
    x, y, theta = 2.0, -1.0, 0.7
    buffer = _buffer(x, y, theta, angles)
    odom_T_cam = buffer.lookup("odom", optical)
    position, rotation = pepper_body.camera_in_world(x, y, theta, angles, camera)
    assert np.allclose(odom_T_cam.translation, position, atol=1e-9)
    # optical z along the body x axis (the optical axis), optical x to the right (-y), optical y down (-z)
    axes = odom_T_cam.apply(np.eye(3)) - np.asarray(odom_T_cam.translation)
    assert np.allclose(axes[2], rotation[:, 0], atol=1e-9)
    assert np.allclose(axes[0], -rotation[:, 1], atol=1e-9)
    assert np.allclose(axes[1], -rotation[:, 2], atol=1e-9)


def test_torso_and_head_frames():
    buffer = _buffer(0.0, 0.0, 0.0, {})
    base_T_torso = buffer.lookup("base_footprint", "base_link")
    assert base_T_torso.translation == pytest.approx((0.0, 0.0, pepper_body.TORSO_HEIGHT))
    assert base_T_torso.rotation == pytest.approx((0.0, 0.0, 0.0, 1.0))
    yawed = _buffer(0.0, 0.0, 0.0, {"HeadYaw": 0.5})
    assert yawed.lookup("base_footprint", "Head").yaw == pytest.approx(0.5)
    # a point 1 m ahead of the top camera is 1 m along the optical axis (z) of its optical frame
    ahead = buffer.lookup("CameraTop_optical_frame", "base_footprint").apply(
        [np.asarray(buffer.lookup("base_footprint", "CameraTop_frame").translation) + [1.0, 0.0, 0.0]])[0]
    assert ahead == pytest.approx([0.0, 0.0, 1.0], abs=1e-9)


def test_rotation_quaternion_round_trips():
    rng = np.random.default_rng(3)
    for _ in range(50):
        r = pepper_body.rot_z(rng.uniform(-3, 3)) @ pepper_body.rot_y(rng.uniform(-3, 3)) @ \
            pepper_body.rot_x(rng.uniform(-3, 3))
        q = frames.rotation_quaternion(r)
        t = frames.Transform((0.0, 0.0, 0.0), q)
        assert np.allclose(t.apply(np.eye(3)).T, r, atol=1e-9)


def test_streams_publish_the_frames(tmp_path):
    params = dict(DEFAULTS, scenario=str(config_dir() / "sim" / "empty_room.yaml"), output_dir=str(tmp_path),
                  camera_fps=0.0)
    backend = SimBackend.from_params(params, lambda level, text: None)
    published, subscribed = {}, {"tf"}
    streams = SensorStreams(backend, lambda call, what: call(), published.update, params,
                            wanted=lambda key: key in subscribed)
    streams.odometry()
    odom, tf = published["odom"], published["tf"]
    assert [(t.header.frame_id, t.child_frame_id) for t in tf.transforms] == [("odom", "base_footprint")]
    assert tf.transforms[0].header.stamp == odom.header.stamp
    assert tf.transforms[0].transform.translation.x == odom.pose.pose.position.x
    streams.joint_frames()
    assert [t.child_frame_id for t in published["tf"].transforms] == ["base_link", "Head"]
    streams.static_frames()
    buffer = TransformBuffer()
    add_tf_message(buffer, published["tf_static"].transforms, static=True)
    assert {"CameraTop_optical_frame", "CameraDepth_optical_frame", "camera_color_optical_frame"} <= \
        set(buffer.frames())
    assert stamp_seconds(published["tf_static"].transforms[0].header.stamp) > 0
    published.clear()
    subscribed.clear()                       # nobody listens: odometry only, no joint frames
    streams.odometry()
    streams.joint_frames()
    assert set(published) == {"odom"}
    backend.stop()
    assert math.isfinite(odom.pose.pose.position.x)
