"""dec doctor end to end against pepper_sim's fake NAOqi (its own process): every check passes on a healthy
robot, a head without depth camera is a warning, and an unreachable robot fails with the fix to try."""
import socket

import pytest

from dec_launch import cli
from pepper_sim.fake_naoqi import FakeClient, spawn

pytestmark = pytest.mark.process


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_doctor_checks_a_healthy_robot_and_moves_its_head_only_with_move(capsys):
    port = free_port()
    fake = spawn(port)
    try:
        code = cli.main(["doctor", "--robot", "127.0.0.1", "--port", str(port), "--seconds", "1.0"])
        out = capsys.readouterr().out
        assert code == 0, out
        for line in ("[ ok ] connection", "[ ok ] NAOqi version: 2.9.5.172", "[ ok ] services: all 11",
                     "[ ok ] round trip", "[ ok ] LED groups", "[warn] autonomy: autonomous life solitary, "
                     "basic awareness on", "[ ok ] front camera: 320x240 rgb8",
                     "[ ok ] depth camera: 320x240 16UC1 mm in CameraDepth_optical_frame", "[ ok ] laser",
                     "[ ok ] microphones: 48000 Hz, 4 channels, map [3, 5, 0, 2]",
                     "[ ok ] speakers: a 1000 Hz tone played, heard at 1000 Hz"):
            assert line in out, out
        assert "head motion" not in out
        client = FakeClient(port)
        assert not client.calls("wakeUp") and not client.calls("setAngles")
        code = cli.main(["doctor", "--robot", "127.0.0.1", "--port", str(port), "--seconds", "0.5", "--move"])
        out = capsys.readouterr().out
        assert code == 0 and "[ ok ] head motion: HeadYaw" in out and "basic awareness off" in out, out
        assert client.calls("wakeUp") and len(client.calls("setAngles")) == 2
        client.close()
    finally:
        fake.stop()
        fake.cleanup_log()


def test_doctor_warns_about_a_stereo_head_and_fails_with_a_fix_when_unreachable(capsys):
    port = free_port()
    fake = spawn(port, "--head", "stereo")
    try:
        code = cli.main(["doctor", "--robot", "127.0.0.1", "--port", str(port), "--seconds", "0.5"])
        out = capsys.readouterr().out
        assert code == 0 and "[warn] depth camera: no depth camera on this stereo head" in out, out
    finally:
        fake.stop()
        fake.cleanup_log()
    code = cli.main(["doctor", "--robot", "127.0.0.1", "--port", str(free_port()), "--timeout", "3"])
    out = capsys.readouterr().out
    assert code == 1 and "[FAIL] connection" in out and "fix: check the robot's address" in out, out
