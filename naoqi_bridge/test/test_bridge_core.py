"""The bridge's core without rclpy: message conversions, checked commands, audio files and the sensor
streams, over the simulated Pepper and over a backend that only has what the interface requires."""
import math
import time

import numpy as np
import pytest

from dec_common.audio import wav_bytes
from dec_common.paths import config_dir
from dec_common.pepper import PEPPER_FRONT_FOV, PEPPER_LASER, CameraModel
from dec_common.robot_backend import (
    BackendError,
    CameraFrame,
    Contact,
    GroundTruth,
    ImageFace,
    ImuReading,
    VisitorTruth,
)
from naoqi_bridge import conversions as convert
from naoqi_bridge.audio_files import AudioFiles, stream_frames
from naoqi_bridge.commands import BaseWatchdog, CommandError, SpeechQueue, backend_call, joint_angles
from naoqi_bridge.guarded import GuardedCalls
from naoqi_bridge.naoqi_backend import DEPTH_FOV, DEPTH_OPTICAL_FRAME, NAOQI_LASER, NaoqiBackend
from naoqi_bridge.parameters import PARAMETERS
from naoqi_bridge.streams import SensorStreams
from pepper_sim.backend import ROBOT_AUDIO_WAIT, SimBackend

DEFAULTS = {spec.name: spec.default for spec in PARAMETERS}


def test_camera_info_and_laser_scan_follow_the_models():
    model = CameraModel(640, 480, *PEPPER_FRONT_FOV)
    info = convert.camera_info(convert.header("CameraTop_optical_frame", 12.5), model)
    assert (info.width, info.height) == (640, 480) and info.header.stamp.sec == 12
    assert info.k[0] == pytest.approx(320 / math.tan(math.radians(55.2) / 2)) and info.k[2] == pytest.approx(319.5)
    assert list(info.p) == [info.k[0], 0.0, info.k[2], 0.0, 0.0, info.k[4], info.k[5], 0.0, 0.0, 0.0, 1.0, 0.0]
    scan = convert.laser_scan(np.full(121, 2.0), PEPPER_LASER, 10.0)
    assert scan.angle_min == pytest.approx(-2.0944) and scan.angle_increment == pytest.approx(4.1888 / 120)
    assert (scan.range_min, scan.range_max, scan.scan_time) == (pytest.approx(0.1), 5.0, pytest.approx(0.1))


def test_camera_messages_and_ground_truth():
    rgb = np.zeros((48, 64, 3), np.uint8)
    depth = np.full((48, 64), 1.5, np.float32)
    face = ImageFace("v1", 30.0, 20.0, 8.0, 10.0, 1.5, True, 0.0)
    frame = CameraFrame(rgb, depth, 100.0, faces=[face])

    def model(which, w, h):
        return CameraModel(w, h, *PEPPER_FRONT_FOV)

    msgs = convert.camera_messages(frame, "CameraTop_optical_frame", model, jpeg_quality=80)
    assert set(msgs) == {"color", "color_info", "compressed", "depth", "depth_info", "sim_faces"}
    assert msgs["depth"].encoding == "16UC1" and np.frombuffer(bytes(msgs["depth"].data), np.uint16)[0] == 1500
    assert msgs["sim_faces"].faces[0].label_id == "v1" and msgs["sim_faces"].faces[0].centroid.z == 1.5
    robot_frame = CameraFrame(rgb, None, 100.0)                    # a real robot: no depth here, no truth
    assert set(convert.camera_messages(robot_frame, "f", model, depth=True)) == {"color", "color_info"}
    truth = convert.ground_truth(GroundTruth((1.0, 2.0, 0.5), [VisitorTruth("v1", 3.0, 4.0, 1.7, "side", False)],
                                             {"FaceLedRight1": (1.0, 0.0, 0.0), "ChestLedRed": (0.0, 0.0, 0.0)}))
    assert truth["sim_pose"].header.frame_id == "map" and truth["sim_pose"].pose.pose.position.y == 2.0
    person = truth["sim_visitors"].persons[0]
    assert (person.label_id, person.class_name, person.confidence, person.position.z) == ("v1", "side", 0.5, 1.7)
    assert truth["sim_leds"].message == "1 of 2 lit"


def test_joint_angles_refusals_keep_the_clamped_notes():
    cmd = joint_angles(["HeadPitch"], [5.0], 2.0, False, None)
    assert cmd.speed == 1.0 and "HeadPitch 5.0000 -> 0.6370" in cmd.clamped[0]
    with pytest.raises(CommandError, match="speed nan must be in") as refused:
        joint_angles(["HeadPitch"], [5.0], math.nan, False, None)
    assert refused.value.clamped == cmd.clamped
    with pytest.raises(CommandError, match="unknown joint name 'Tail'"):
        joint_angles(["HeadYaw", "Tail"], [0.1, 0.2], 0.5, False, None)
    relative = joint_angles(["HeadYaw"], [0.1], 0.5, True, {"HeadYaw": 0.3})
    assert relative.angles == [pytest.approx(0.1)] and relative.relative


def test_base_watchdog_and_speech_queue():
    base = BaseWatchdog()
    with pytest.raises(CommandError, match="not a number"):
        base.command((math.nan, 0.0, 0.0))
    base.command((0.2, 0.0, 0.0))
    assert not base.expired(0.05)
    time.sleep(0.08)
    assert base.expired(0.05) and not base.expired(0.05)      # once, then the base counts as stopped
    base.command((0.2, 0.0, 0.0))
    assert not base.expired(0.0)                                # 0: never
    said = []
    speech = SpeechQueue(said.append)
    speech.start()
    for text in ("  Hello ", "", "again"):
        speech.put(text)
    speech.stop(timeout=5.0)
    assert said == ["Hello", "again"]


class Speakers:
    """Stands in for a backend's speakers: plays instantly, keeps what it was given."""

    def __init__(self):
        self.played = []

    def play(self, samples, rate, label, should_stop, on_progress=None):
        self.played.append((samples, rate, label))
        on_progress(len(samples) / rate)
        return "completed", len(samples) / rate


def test_audio_files_load_play_and_refuse():
    files = AudioFiles(max_bytes=100_000)
    tone = (np.sin(np.arange(8000) * 0.1) * 0.5).astype(np.float32)
    ok, file_id, message = files.load(wav_bytes(tone, 16000))
    assert ok and file_id == "audio_1" and message == "0.50 s at 16000 Hz, 1 channel(s)"
    assert files.load(b"x" * 200_000)[2] == "audio_data is 200000 bytes; the limit is 100000"
    assert not files.load(b"not a wav")[0]
    speakers, positions = Speakers(), []
    ok, status, result = files.play(speakers, file_id, 0.5, -1.0, False, lambda: False, positions.append)
    assert ok and result == {"status": "completed", "played_secs": pytest.approx(0.5)} and positions == [0.5]
    stereo = speakers.played[0][0]
    assert np.abs(stereo[:, 1]).max() < 1e-6 and np.abs(stereo[:, 0]).max() == pytest.approx(0.25, 0.01)
    assert files.unload(file_id) == (True, "unloaded audio_1") and file_id not in files
    assert stream_frames([1, 2, 3])[0] is None and "stereo interleaved" in stream_frames([1, 2, 3])[1]
    frames, message = stream_frames(list(range(8)))
    assert frames.shape == (4, 2) and message == "4 frames queued"
    assert stream_frames([0] * (2 * 16385))[1] == "16385 frames; at most 16384 per call"

    def fails():
        raise BackendError("not connected to NAOqi at tcp://x:9559")
    assert backend_call(fails, "done") == (False, "not connected to NAOqi at tcp://x:9559")


def test_sensor_streams_over_the_simulator(tmp_path):
    params = dict(DEFAULTS, scenario=str(config_dir() / "sim" / "tour_default.yaml"), output_dir=str(tmp_path),
                  camera_width=160, camera_height=120, publish_compressed=False)
    logged = []
    backend = SimBackend.from_params(params, lambda level, text: logged.append((level, text)))
    assert logged[0][0] == "info" and "sim backend: scenario" in logged[0][1]
    assert backend.has_ground_truth and backend.laser_geometry() == PEPPER_LASER
    for v in backend.scenario.visitors:
        v.present = True
    published = {}
    streams = SensorStreams(backend, lambda call, what: call(), published.update, params)
    for stream in (streams.joint_states, streams.odometry, streams.laser, streams.camera, streams.ground_truth):
        stream()
    assert {"joint_states", "odom", "laser", "color", "color_info", "depth", "depth_info", "sim_faces", "sim_pose",
            "sim_visitors", "sim_leds"} <= set(published) and "compressed" not in published
    assert published["color"].width == 160 and published["color_info"].k[2] == pytest.approx(79.5)
    assert len(published["laser"].ranges) == 121 and len(published["sim_visitors"].persons) >= 1
    assert published["odom"].header.frame_id == "odom" and "HeadYaw" in published["joint_states"].name
    # the simulator's readings carry the time of the physics state they describe (one stamp here: no step ran)
    stamps = {key: published[key].header.stamp for key in ("odom", "laser", "sim_pose")}
    assert len({(s.sec, s.nanosec) for s in stamps.values()}) == 1
    assert stamps["odom"].sec + stamps["odom"].nanosec * 1e-9 == pytest.approx(backend.state_stamp, abs=1e-6)
    assert "sim_contacts" not in published                 # no contact yet
    backend.base.contacts.append(Contact(1.5, "visitor v1", 2.0, 3.0, 0.3))
    streams.ground_truth()
    contact = published.pop("sim_contacts")
    assert contact.hardware_id == "visitor v1" and contact.level == contact.WARN
    assert {kv.key: float(kv.value) for kv in contact.values} == {"x": 2.0, "y": 3.0, "speed": 0.3, "sim_time": 1.5}
    streams.ground_truth()
    assert "sim_contacts" not in published                 # each contact once
    backend.robot_said("Would you like a tour?")        # the hook reaches the scripted visitors ...
    backend._hear_robot(time.monotonic() + ROBOT_AUDIO_WAIT + 0.5)   # ... once the robot is done (no audio here)
    assert [text for _, _, text in backend.runner._pending] == ["Yes please, I would love a tour"]
    backend.stop()


def test_a_separate_depth_camera_is_published_in_its_own_frame_with_its_own_info():
    frame = CameraFrame(rgb=np.zeros((480, 640, 3), np.uint8), depth_m=np.ones((240, 320), np.float32),
                        stamp=time.time(), depth_frame=DEPTH_OPTICAL_FRAME)
    backend = NaoqiBackend("tcp://127.0.0.1:9559")
    out = convert.camera_messages(frame, "CameraTop_optical_frame", backend.camera_model)
    assert out["color"].header.frame_id == "CameraTop_optical_frame"
    assert out["depth"].header.frame_id == out["depth_info"].header.frame_id == DEPTH_OPTICAL_FRAME
    assert (out["depth_info"].width, out["depth_info"].height) == (320, 240)
    assert out["depth_info"].k[0] != pytest.approx(out["color_info"].k[0] / 2)   # not the top camera's, scaled


def test_the_simulated_base_imu_reads_turn_rate_heading_acceleration_and_gravity(tmp_path):
    params = dict(DEFAULTS, scenario=str(config_dir() / "sim" / "empty_room.yaml"), output_dir=str(tmp_path))
    backend = SimBackend.from_params(params, lambda level, text: None)
    still = backend.imu("base")
    assert still.angular_velocity == (0.0, 0.0, 0.0) and still.linear_acceleration[2] == pytest.approx(9.80665)
    assert backend.imu("torso") is None
    backend.start()
    try:
        backend.move(0.0, 0.0, 0.5)
        time.sleep(1.0)
        turning = backend.imu("base")
        assert turning.angular_velocity[2] == pytest.approx(0.5, abs=0.02)
        assert turning.orientation_rpy[2] == pytest.approx(backend.ground_truth().robot[2], abs=0.05)
        backend.move(0.3, 0.0, 0.0)
        time.sleep(0.2)                            # accelerating at 0.6 m/s^2
        assert backend.imu("base").linear_acceleration[0] == pytest.approx(0.6, abs=0.1)
    finally:
        backend.move(0.0, 0.0, 0.0)
        backend.stop()
    published = {}
    streams = SensorStreams(backend, lambda call, what: call(), published.update, params)
    streams.robot_sensors()
    msg = published["imu_base"]
    assert "imu_torso" not in published          # the simulated Pepper has the base unit only
    assert msg.header.frame_id == convert.IMU_FRAMES["base"] and msg.linear_acceleration.z == pytest.approx(9.80665)
    yaw = 2 * math.atan2(msg.orientation.z, msg.orientation.w)
    assert math.remainder(yaw - backend.imu("base").orientation_rpy[2], 2 * math.pi) == pytest.approx(0.0, abs=1e-6)


def test_imu_conversion_of_roll_pitch_yaw():
    msg = convert.imu(ImuReading((0.1, -0.2, 0.3), (0.01, 0.02, 0.03), (0.5, 0.0, 9.8)), "imu_frame")
    q = msg.orientation
    assert q.w ** 2 + q.x ** 2 + q.y ** 2 + q.z ** 2 == pytest.approx(1.0)
    roll = math.atan2(2 * (q.w * q.x + q.y * q.z), 1 - 2 * (q.x ** 2 + q.y ** 2))
    pitch = math.asin(2 * (q.w * q.y - q.z * q.x))
    yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y ** 2 + q.z ** 2))
    assert (roll, pitch, yaw) == pytest.approx((0.1, -0.2, 0.3))
    assert (msg.angular_velocity.z, msg.linear_acceleration.x) == pytest.approx((0.03, 0.5))
    unknown = convert.imu(ImuReading(None, (0.0, 0.0, 0.1), (0.0, 0.0, 9.8)), "imu_frame")
    assert unknown.orientation_covariance[0] == -1.0       # REP 145: no orientation estimate


def test_naoqi_backend_has_no_ground_truth_and_the_top_camera_model():
    backend = NaoqiBackend.from_params(dict(DEFAULTS, backend="naoqi"), lambda level, text: None)
    assert backend.url == "tcp://127.0.0.1:9559" and not backend.has_ground_truth
    assert backend.ground_truth() is None and backend.laser() is None
    assert backend.laser_geometry() == NAOQI_LASER and NAOQI_LASER.beams == 61   # three lasers, two blind gaps
    depth = backend.camera_model("depth", 320, 240)   # the depth camera is its own sensor
    assert (depth.width, depth.hfov_deg) == (320, DEPTH_FOV[0]) and DEPTH_FOV[0] != PEPPER_FRONT_FOV[0]
    assert backend.camera_model("front", 640, 480).hfov_deg == PEPPER_FRONT_FOV[0]
    backend.robot_said("nothing to do on a robot")


class Logger:
    def __init__(self):
        self.lines = []

    def info(self, text, **kwargs):
        self.lines.append(("info", text))

    def warning(self, text, **kwargs):
        self.lines.append(("warn", text))

    def error(self, text, **kwargs):
        self.lines.append(("error", text))


def test_guarded_calls_log_instead_of_raising():
    logger, backend = Logger(), None
    calls = GuardedCalls(logger, lambda: backend)
    assert calls.checked("joint_angles", lambda: joint_angles(["HeadPitch"], [5.0], 0.0, False, None)) is None
    assert [level for level, _ in logger.lines] == ["warn", "error"]
    assert logger.lines[1][1] == "joint_angles rejected: speed 0.0 must be in (0, 1]"

    def fails():
        raise BackendError("ALMotion.move failed: boom")
    assert calls.safe(fails, "cmd_vel") is None and logger.lines[-1] == ("warn", "cmd_vel: ALMotion.move failed: boom")
    assert calls.safe(lambda: 1 / 0, "odometry") is None and logger.lines[-1][1].startswith("odometry: ZeroDivision")
    assert calls.poll(lambda: 42, "laser") is None                # no backend: nothing read
    calls.log("warn", "lost the NAOqi connection")
    assert logger.lines[-1] == ("warn", "lost the NAOqi connection")


def test_camera_frames_nobody_takes_are_not_rendered_or_encoded(tmp_path):
    params = dict(DEFAULTS, scenario=str(config_dir() / "sim" / "tour_default.yaml"), output_dir=str(tmp_path),
                  camera_width=160, camera_height=120, publish_compressed=True)
    backend = SimBackend.from_params(params, lambda level, text: None)
    reads, published, subscribed = [], {}, set()

    def poll(call, what):
        reads.append(what)
        return call()

    streams = SensorStreams(backend, poll, published.update, params, wanted=lambda key: key in subscribed)
    streams.camera()
    assert reads == [] and published == {}          # no subscriber: no render
    subscribed.add("color")
    streams.camera()
    assert reads == ["camera"] and "color" in published
    assert "compressed" not in published and "depth" not in published   # nobody takes JPEG or depth
    subscribed.update({"compressed", "depth"})
    streams.camera()
    assert published["compressed"].format == "jpeg" and published["depth"].encoding == "16UC1"
    backend.stop()


def test_simulator_reuses_the_frame_while_nothing_moves(tmp_path):
    params = dict(DEFAULTS, scenario=str(config_dir() / "sim" / "tour_default.yaml"), output_dir=str(tmp_path),
                  camera_width=160, camera_height=120)
    backend = SimBackend.from_params(params, lambda level, text: None)
    first, again = backend.camera("front"), backend.camera("front")
    assert again.rgb is first.rgb and again.depth_m is first.depth_m and again.stamp >= first.stamp
    backend.joints.angles["HeadYaw"] += 0.2          # the head turned: a new picture
    turned = backend.camera("front")
    assert turned.rgb is not first.rgb and not np.array_equal(turned.rgb, first.rgb)
    backend.stop()
