"""The NAOqi backend against pepper_sim's faithful fake NAOqi (its own process, the real qi protocol): each test
checks one way the real API differs from what a lenient fake would accept, and fails without the fix."""
import math
import signal
import socket
import threading
import time

import numpy as np
import pytest

from dec_common.robot_backend import BackendError
from dec_common.testing import wait_for
from naoqi_bridge.naoqi_backend import (
    DEPTH_OPTICAL_FRAME,
    NAOQI_LASER,
    NaoqiBackend,
    VelocityEstimate,
    bezier_keys,
    laser_ranges,
    naoqi_url,
)
from pepper_sim.fake_naoqi import LASER_KEY, LASER_MOUNTS, FakeClient, laser_points, spawn

pytestmark = pytest.mark.process


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Mics:
    """Collects microphone blocks."""

    def __init__(self):
        self.blocks, self.maps, self.lock = [], [], threading.Lock()

    def __call__(self, samples, rate, channel_map):
        with self.lock:
            self.blocks.append(samples.copy())
            self.maps.append(list(channel_map))

    def take(self) -> np.ndarray:
        with self.lock:
            blocks, self.blocks = self.blocks, []
        return np.concatenate(blocks) if blocks else np.zeros(0, np.int16)


@pytest.fixture(scope="module")
def fake_port():
    port = free_port()
    fake = spawn(port)
    yield port
    fake.stop()
    fake.cleanup_log()


def port_of(backend: NaoqiBackend) -> int:
    return int(backend.url.rsplit(":", 1)[1])


def connect(port: int, logs=None, active: bool = True, url: str = "", **kwargs) -> NaoqiBackend:
    log = (lambda level, text: logs.append((level, text))) if logs is not None else None
    backend = NaoqiBackend(url or f"tcp://127.0.0.1:{port}", log=log, reconnect_max_delay=1.0, camera_size=(320, 240),
                           camera_fps=5, basic_awareness="off", **kwargs)
    backend.start()
    assert backend.wait_connected(20.0), logs
    if active:
        backend.activate(True)   # the bridge's activation wakes the robot up
    return backend


@pytest.fixture()
def robot(fake_port):
    logs, mics = [], Mics()
    backend = connect(fake_port, logs)
    backend.set_microphone_callback(mics)
    client = FakeClient(fake_port)
    yield backend, client, logs, mics
    backend.stop()
    client.close()


def test_microphones_reach_a_listening_client_with_the_heads_channel_map(robot):
    backend, client, logs, mics = robot
    assert wait_for(lambda: len(mics.blocks) >= 2, 10.0), (client.state(), logs)
    assert client.state()["unreachable_clients"] == []
    assert mics.maps[-1] == [3, 5, 0, 2]


def test_body_names_include_the_wheels(robot):
    names, positions, velocities = robot[0].joint_states()
    assert len(names) == len(positions) == 20 and names[-3:] == ["WheelFL", "WheelFR", "WheelB"]


def test_robot_is_woken_up_on_activation_and_rests_on_cleanup(fake_port):
    client = FakeClient(fake_port)
    backend = connect(fake_port, active=False)
    try:
        assert not client.state()["awake"] and not client.state()["awareness"]
        with pytest.raises(BackendError, match="resting"):
            backend.set_angles(["HeadYaw"], [0.3], 0.2, False)
        backend.activate(True)
        assert client.state()["awake"]
        backend.set_angles(["HeadYaw"], [0.3], 0.2, False)   # awake: accepted
    finally:
        backend.stop()
    assert not client.state()["awake"]
    backend = connect(fake_port, autonomous_life="disabled")
    try:   # disabling autonomous life rests the robot: it is woken up after
        assert client.state()["life"] == "disabled" and client.state()["awake"]
    finally:
        backend.stop()
        client.close()


def test_bezier_trajectories_send_bezier_keys_and_report_refusals(robot):
    backend, client, logs, _ = robot
    duration = backend.trajectory(["HeadYaw"], [[0.3, 0.1]], [[0.5, 1.0]], bezier=True)
    assert duration == pytest.approx(1.0)
    names, times, keys = client.calls("angleInterpolationBezier")[-1][3]
    assert names == ["HeadYaw"] and times == [[0.5, 1.0]]
    assert [k[0] for k in keys[0]] == pytest.approx([0.3, 0.1]) and all(len(k) == 3 for k in keys[0])
    assert wait_for(lambda: "refused" not in [c[2] for c in client.calls()[-1:]], 1.0)
    assert backend.joint_states()[1][backend.joint_states()[0].index("HeadYaw")] == pytest.approx(0.1)
    with pytest.raises(BackendError, match="refused"):
        backend.trajectory(["HeadYaw"], [[0.3, 0.1]], [[1.0, 0.5]], bezier=False)   # times must increase


def test_bezier_keys_are_naoqi_keys():
    keys = bezier_keys([0.3, 0.1], [0.6, 1.5])
    assert keys[0] == [0.3, [3, pytest.approx(-0.2), 0.0], [3, pytest.approx(0.3), 0.0]]
    assert keys[1][1] == [3, pytest.approx(-0.3), 0.0]


def test_led_fades_wait_for_their_duration_and_names_are_checked(fake_port):
    from naoqi_bridge_msgs.action import RunLed
    backend = connect(fake_port, call_timeout=0.5)
    try:
        t0 = time.monotonic()
        backend.led("FaceLeds", RunLed.Goal.MODE_RGB_FADE, (0.0, 0.0, 1.0), 1.0, 1.2)
        assert time.monotonic() - t0 >= 1.1
        backend.led("FaceLedsRight", RunLed.Goal.MODE_ON, (0.0, 0.0, 0.0), 1.0, 0.0)   # an old name, translated
        client = FakeClient(fake_port)
        assert client.calls("on")[-1][3] == ["RightFaceLeds"]
        client.close()
        with pytest.raises(BackendError, match="not an LED or LED group"):
            backend.led("ChestLedBlink", RunLed.Goal.MODE_ON, (0.0, 0.0, 0.0), 1.0, 0.0)
    finally:
        backend.stop()


def test_a_list_of_leds_is_one_call_per_name(fake_port):
    from naoqi_bridge_msgs.action import RunLed
    backend = connect(fake_port, call_timeout=0.5)
    client = FakeClient(fake_port)
    try:
        before = len(client.calls("fadeRGB"))
        t0 = time.monotonic()
        backend.led("FaceLedRight1,FaceLedLeft1,FaceLedsRight", RunLed.Goal.MODE_RGB_FADE, (1.0, 1.0, 1.0), 1.0, 0.6)
        elapsed = time.monotonic() - t0
        names = [call[3][0] for call in client.calls("fadeRGB")[before:]]
        assert sorted(names) == ["FaceLedLeft1", "FaceLedRight1", "RightFaceLeds"]   # old names translated
        assert 0.5 <= elapsed < 3 * (0.6 + 0.5), elapsed    # the fades ran, each within its own wait
        with pytest.raises(BackendError, match="not an LED or LED group"):
            backend.led("FaceLedRight1,Nose", RunLed.Goal.MODE_ON, (0.0, 0.0, 0.0), 1.0, 0.0)
    finally:
        client.close()
        backend.stop()


def test_depth_is_its_own_camera_and_frames_carry_host_time(robot):
    backend = robot[0]
    frame = backend.camera("front")
    assert frame is not None and frame.rgb.shape == (240, 320, 3)
    assert abs(frame.stamp - time.time()) < 5.0          # the fake robot's clock is 1000 s ahead
    assert frame.depth_frame == DEPTH_OPTICAL_FRAME and frame.depth_m.shape == (240, 320)
    assert np.allclose(frame.depth_m, 1.5)
    front, depth = backend.camera_model("front", 320, 240), backend.camera_model("depth", 320, 240)
    assert depth.hfov_deg != front.hfov_deg
    assert backend.head == "xtion"


def test_a_stereo_head_disables_depth_only_and_old_heads_map_channels(tmp_path):
    port = free_port()
    fake = spawn(port, "--head", "stereo", "--mic-config", "0")
    mics = Mics()
    try:
        backend = connect(port)
        backend.set_microphone_callback(mics)
        try:
            assert backend.head == "stereo" and "depth" in backend.disabled_streams
            frame = backend.camera("front")
            assert frame is not None and frame.depth_m is None
            assert wait_for(lambda: mics.maps, 10.0) and mics.maps[-1] == [5, 3, 0, 2]
        finally:
            backend.stop()
    finally:
        fake.stop()
        fake.cleanup_log()


def test_a_refused_stream_subscription_disables_that_stream_only(fake_port):
    import qi
    other = qi.Session()   # another program holds 7 of the robot's 8 video subscribers
    other.connect(f"tcp://127.0.0.1:{fake_port}")
    video = other.service("ALVideoDevice")
    handles = [video.subscribeCamera(f"other_{i}", 0, 0, 11, 5) for i in range(7)]
    logs = []
    backend = connect(fake_port, logs)
    try:
        assert backend.camera("front") is not None
        assert "too many subscribers" in backend.disabled_streams["depth"]
        assert any("depth camera stream off" in text for _, text in logs)
    finally:
        backend.stop()
        for handle in handles:
            video.unsubscribe(handle)
        other.close()


def test_a_1khz_tone_is_heard_at_1khz(robot):
    backend, client, logs, mics = robot
    assert client.state()["output_rate"] == 48000
    t = np.arange(int(0.6 * 48000)) / 48000.0
    tone = (np.sin(2 * np.pi * 1000.0 * t) * 12000).astype(np.int16)
    assert wait_for(lambda: mics.blocks, 10.0)
    mics.take()
    backend.stream(np.stack([tone, tone], axis=1))
    assert wait_for(lambda: sum(len(b) for b in mics.blocks) >= 4 * 48000, 10.0)
    heard = mics.take().reshape(-1, 4)[:, 1].astype(np.float64)
    spectrum = np.abs(np.fft.rfft(heard * np.hanning(len(heard))))
    peak = np.fft.rfftfreq(len(heard), 1 / 48000.0)[int(np.argmax(spectrum))]
    assert peak == pytest.approx(1000.0, abs=20.0)


def test_reconnection_unsubscribes_the_old_video_subscribers(robot):
    backend, client, logs, _ = robot
    assert sorted(client.state()["video_subscribers"]) == ["pepper_tour_depth", "pepper_tour_front"]
    for n in range(2, 6):   # the network drops and comes back (the robot keeps its subscribers)
        backend._on_disconnected("test: network drop", backend._session)
        assert wait_for(lambda: backend.connect_count >= n and backend.connected, 20.0), logs
    assert sorted(client.state()["video_subscribers"]) == ["pepper_tour_depth", "pepper_tour_front"]
    assert backend.camera("front") is not None
    backend._stop.set()   # the bridge crashes: its subscribers stay on the robot
    backend._connected.clear()
    backend._close_session()
    again = connect(port_of(backend))
    try:
        assert sorted(client.state()["video_subscribers"]) == ["pepper_tour_depth", "pepper_tour_front"]
        assert again.camera("front") is not None
    finally:
        again.stop()


def test_laser_imu_sonar_contacts_and_efforts_from_almemory(robot):
    backend = robot[0]
    ranges = backend.laser()
    geometry = backend.laser_geometry()
    assert len(ranges) == geometry.beams == 61
    assert ranges[30] == pytest.approx(2.5, abs=0.05)            # straight ahead: the front wall
    assert np.isnan(ranges[15:23]).all() and np.isnan(ranges[38:46]).all()   # blind sectors
    assert np.isfinite(ranges[:15]).sum() >= 12 and np.isfinite(ranges[46:]).sum() >= 12
    torso = backend.imu("torso")
    assert torso.linear_acceleration[2] == pytest.approx(-9.81) and torso.angular_velocity == (0.0, 0.0, 0.0)
    assert torso.orientation_rpy is not None
    base = backend.imu("base")
    assert base.linear_acceleration[2] == pytest.approx(-9.81) and base.orientation_rpy is None
    assert backend.sonars()["front"] == pytest.approx(2.43)
    assert set(backend.contacts().values()) == {False} and "bumper_back" in backend.contacts()
    assert backend.joint_efforts()["HeadYaw"] > 0.0              # stiff motors draw current


def test_laser_ranges_place_each_laser_in_base_footprint():
    values = []
    for side in LASER_MOUNTS:
        for x, y in laser_points(side):
            values += [x, y]
    ranges = laser_ranges(values)
    angles = NAOQI_LASER.angle_min + np.arange(NAOQI_LASER.beams) * NAOQI_LASER.increment
    seen = np.isfinite(ranges)
    # every range is the distance to the square room's wall (half size 2.5 m) along its beam
    wall = 2.5 / np.maximum(np.abs(np.cos(angles)), np.abs(np.sin(angles)))
    assert np.allclose(ranges[seen], wall[seen], rtol=0.06)
    assert LASER_KEY.format(side="Front", seg=1, axis="X").endswith("Seg01/X/Sensor/Value")


def test_naoqi_29_uses_tls_on_9503():
    assert naoqi_url("tcps", "10.0.0.5", 9559) == "tcps://10.0.0.5:9503"
    assert naoqi_url("tcp", "10.0.0.5", 9559) == "tcp://10.0.0.5:9559"
    from naoqi_bridge.naoqi_backend import _AuthenticatorFactory
    auth = _AuthenticatorFactory("nao", "secret").newAuthenticator().initialAuthData()
    assert auth == {"user": "nao", "token": "secret"}
    assert math.isfinite(NAOQI_LASER.increment)


def test_naoqi_29_tcps_login_end_to_end():
    port = free_port()
    fake = spawn(port, "--tcps", "nao", "s3cret")
    try:
        logs, mics = [], Mics()
        backend = connect(port, logs, url=naoqi_url("tcps", "127.0.0.1", port), user="nao", password="s3cret")
        backend.set_microphone_callback(mics)
        client = FakeClient(port, login=("nao", "s3cret"))   # the test's own view goes through the login too
        try:
            assert backend.url.startswith("tcps://")
            assert len(backend.joint_states()[0]) == 20 and backend.camera("front") is not None
            backend.set_angles(["HeadYaw"], [0.2], 0.5, False)
            assert client.calls("setAngles")[-1][3][0] == ["HeadYaw"]
            assert wait_for(lambda: mics.blocks, 10.0)     # the robot still calls the listening client back
            assert len(client.calls("login")) >= 2 and not client.calls("refused")
        finally:
            backend.stop()
        for user, password in (("nao", "wrong"), ("", "")):
            logs = []
            backend = NaoqiBackend(naoqi_url("tcps", "127.0.0.1", port), user, password,
                                   log=lambda level, text: logs.append((level, text)), reconnect_max_delay=1.0)
            backend.start()
            try:
                assert not backend.wait_connected(4.0)
                assert any("refused the login of user" in text and "password" in text for _, text in logs), logs
            finally:
                backend.stop()
        reasons = [c[3][0] for c in client.calls("refused")]
        assert any("wrong user or password" in r for r in reasons) and any("no user and token" in r for r in reasons)
        client.close()
    finally:
        fake.stop()
        fake.cleanup_log()


def test_speaker_buffers_are_binary_as_the_robot_takes_them(robot):
    backend, client, logs, _ = robot
    method = next(m for m in client.session.service("ALAudioDevice").metaObject()["methods"].values()
                  if m["name"] == "sendRemoteBufferToOutput")
    assert method["parametersSignature"] == "(im)"     # the robot's: an ALValue holding a binary
    client.recorder.clearCalls()
    silence = np.zeros((100, 2), np.int16)
    utf8_like = np.frombuffer("\u00e9\u00e9".encode() * 100, dtype="<i2").reshape(-1, 2)   # valid UTF-8 bytes
    noise = np.random.default_rng(1).integers(-30000, 30000, (256, 2)).astype(np.int16)
    for pcm in (silence, utf8_like, noise):
        backend.stream(pcm)
    sent = [c[3] for c in client.calls("sendRemoteBufferToOutput")]
    assert sent == [[100, 400, "string"], [100, 400, "string"], [256, 1024, "string"]]


def test_joint_velocities_come_from_the_robots_velocity_keys(robot):
    backend, client, _, _ = robot
    head = backend.joint_states()[0].index("HeadYaw")
    backend.set_angles(["HeadYaw"], [-1.0], 0.1, False)    # 10 % of 7.34 rad/s
    backend.set_angles(["HeadYaw"], [1.0], 0.1, False)
    moving = []
    deadline = time.monotonic() + 2.0
    while time.monotonic() < deadline:
        moving.append(backend.joint_states()[2][head])
        time.sleep(0.05)
    assert max(moving) == pytest.approx(0.734, rel=0.01)    # the robot's own figure, not a difference
    assert backend.effort_source == "torque" and backend.joint_efforts()["HeadYaw"] > 0.0


def test_without_velocity_keys_velocities_are_filtered_differences():
    port = free_port()
    fake = spawn(port, "--no-motion-keys")
    try:
        backend = connect(port)
        try:
            head = backend.joint_states()[0].index("HeadYaw")
            backend.set_angles(["HeadYaw"], [-1.5], 0.1, False)
            estimates = []
            deadline = time.monotonic() + 2.5
            while time.monotonic() < deadline:
                estimates.append(backend.joint_states()[2][head])
                time.sleep(0.02)
            assert np.median(estimates[len(estimates) // 3:]) == pytest.approx(-0.734, rel=0.25)
            assert backend.effort_source == "current" and backend.joint_efforts()["HeadYaw"] > 0.0
        finally:
            backend.stop()
    finally:
        fake.stop()
        fake.cleanup_log()


def test_velocity_estimate_follows_the_slope_and_restarts_after_a_gap():
    estimate = VelocityEstimate(tau=0.05, max_gap=0.5)
    rng = np.random.default_rng(3)
    stamp, out = 0.0, []
    for _ in range(100):   # 0.5 rad/s, readings 20 ms apart with jitter
        stamp += 0.02 + rng.uniform(-0.006, 0.006)
        out = estimate.update(["HeadYaw"], [0.5 * stamp], stamp)
    assert out[0] == pytest.approx(0.5, rel=0.02)
    assert estimate.update(["HeadYaw"], [10.0], stamp + 2.0) == [0.0]   # after a lost link: no jump
    assert estimate.update(["HeadYaw"], [10.0 + 0.5 * 0.02], stamp + 2.02)[0] == pytest.approx(0.5 * 0.33, rel=0.1)


def test_a_silent_link_is_lost_commands_fail_fast_and_nothing_stale_runs_later():
    port = free_port()
    fake = spawn(port)
    try:
        logs = []
        backend = connect(port, logs, call_timeout=1.0, link_timeout=1.5)
        client = FakeClient(port)
        try:
            fake.signal(signal.SIGSTOP)    # the network is cut: the socket stays open, nothing answers
            assert wait_for(lambda: not backend.connected, 10.0), logs
            assert any("link is silent" in text for _, text in logs)
            from naoqi_bridge_msgs.action import RunLed
            t0 = time.monotonic()
            for command in (lambda: backend.set_angles(["HeadYaw"], [0.66], 0.5, False),
                            lambda: backend.led("FaceLeds", RunLed.Goal.MODE_ON, (0.0, 0.0, 0.0), 1.0, 0.0),
                            lambda: backend.say("while the link is cut"),
                            lambda: backend.move(0.1, 0.0, 0.0)):
                with pytest.raises(BackendError, match="nothing is queued"):
                    command()
            assert time.monotonic() - t0 < 1.0    # refused at once, not after a call timeout each
            fake.signal(signal.SIGCONT)            # the link is back
            assert wait_for(lambda: backend.connected and backend.connect_count >= 2, 20.0), logs
            backend.set_angles(["HeadYaw"], [-0.4], 0.5, False)
            assert wait_for(lambda: client.calls("setAngles"), 5.0)
            assert [c[3][1] for c in client.calls("setAngles")] == [[-0.4]]   # only the command sent after
            assert not client.calls("say") and not client.calls("on") and not client.calls("move")
            assert backend.camera("front") is not None and len(backend.joint_states()[0]) == 20
        finally:
            backend.stop()
            client.close()
    finally:
        if fake.alive():
            fake.signal(signal.SIGCONT)
        fake.stop()
        fake.cleanup_log()
