"""API keys stay secret: text_to_speech speaks through the (fake) ElevenLabs API with its key taken from
the environment, in verbose mode, while every topic is recorded; the key then appears in no log line, no
parameter (`dec param dump`), no file of the run folder and no byte of the recorded bag."""
import subprocess
import sys
import time
from pathlib import Path

import pytest

from dec_common.calls import ActionCall, CallState, DecActionClient
from dec_common.testing import NodeProcess, RosHarness, bring_up, ros_env
from dec_interfaces.action import TTS
from dec_launch.bag import BagRecorder
from text_to_speech.fake_elevenlabs import FakeElevenLabs

pytestmark = pytest.mark.process
KEY = "sk-test-9f8e7d6c5b4a3210-do-not-leak"


def files_containing(folder: Path, secret: bytes) -> list[str]:
    return [str(p) for p in folder.rglob("*") if p.is_file() and secret in p.read_bytes()]


def test_the_elevenlabs_key_leaks_nowhere(tmp_path):
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    with FakeElevenLabs(api_key=KEY, voices=("pepper-voice",)) as fake, RosHarness() as harness:
        node = NodeProcess.module("text_to_speech.text_to_speech_node", ros_args=[
            "-p", "engine:=elevenlabs_local", "-p", "elevenlabs_voice_id:=pepper-voice",
            "-p", f"elevenlabs_base_url:={fake.url}", "-p", "elevenlabs_api_key_env:=DEC_TEST_TTS_KEY",
            "-p", f"output_dir:={run_dir}", "-p", "verbose_mode:=true"],
            env={"DEC_TEST_TTS_KEY": KEY, "DEC_RUN_DIR": str(run_dir)})
        with node:
            probe = harness.make_node("secret_probe")
            bring_up(probe, "/text_to_speech", timeout=60.0)
            recorder = BagRecorder(probe, tmp_path / "bag")
            time.sleep(1.0)
            call = ActionCall(DecActionClient(probe, TTS, "/text_to_speech"),
                              TTS.Goal(text="Welcome. This sentence travels through the speech service."),
                              server_timeout=10.0)
            assert call.wait() is CallState.SUCCEEDED, call.error
            assert fake.requests, "the fake API was never called"
            dump = subprocess.run([sys.executable, "-m", "dec_launch.cli", "param", "dump", "/text_to_speech"],
                                  capture_output=True, text=True, timeout=60, env=ros_env())
            recorder.close()
        output = node.output()
    assert dump.returncode == 0 and "elevenlabs_api_key_env" in dump.stdout, dump.stdout + dump.stderr
    assert KEY not in dump.stdout
    assert "engine elevenlabs_local" in output and KEY not in output
    assert list(run_dir.glob("*.wav")) or list(run_dir.rglob("*.wav"))
    assert not files_containing(run_dir, KEY.encode())
    assert list((tmp_path / "bag").iterdir()) and not files_containing(tmp_path / "bag", KEY.encode())
