"""The bridge calls behind Pepper's sinks, against fake clients (no ROS graph, no spinning): requests in
the bridge's format, answers and failures turned into SinkErrors naming the server, cancel on stop."""
import array
from concurrent.futures import Future
from types import SimpleNamespace

import numpy as np
import pytest
from action_msgs.msg import GoalStatus

from naoqi_bridge_msgs.action import PlayAudio
from naoqi_bridge_msgs.srv import LoadAudioFile, SendAudioBuffer, UnloadAudioFile
from text_to_speech import bridge_audio
from text_to_speech.bridge_audio import BridgeFiles, BridgeStream
from text_to_speech.pepper_sinks import PEPPER_RATE, PepperFileSink, PepperStreamSink
from text_to_speech.sinks import SinkError


def done(value) -> Future:
    f = Future()
    f.set_result(value)
    return f


class FakeService:
    """A service client whose server answers at once with ``answer(request)``."""

    def __init__(self, name, answer, ready=True):
        self.srv_name, self.answer, self.ready = name, answer, ready
        self.requests = []

    def service_is_ready(self):
        return self.ready

    def call_async(self, request):
        self.requests.append(request)
        return done(self.answer(request))


class FakeLogger:
    def __init__(self):
        self.warnings = []

    def warning(self, message, **kwargs):
        self.warnings.append((message, kwargs))


def send_service(success=True, message="", ready=True):
    return FakeService("/naoqi_driver/send_audio_buffer",
                       lambda r: SendAudioBuffer.Response(success=success, message=message), ready)


def test_stream_sends_the_chunk_as_int16_audio_data():
    client, log = send_service(), FakeLogger()
    send = BridgeStream(client, 1.0, log)
    pcm = np.array([1, -1, 300, -300], np.int16)
    send(pcm)
    assert isinstance(client.requests[0], SendAudioBuffer.Request)
    assert list(client.requests[0].audio_data) == [1, -1, 300, -300]
    assert log.warnings == []


def test_stream_failure_and_absent_server_raise_sink_errors():
    with pytest.raises(SinkError, match="send_audio_buffer: buffer full"):
        BridgeStream(send_service(success=False, message="buffer full"), 1.0, FakeLogger())(np.zeros(4, np.int16))
    with pytest.raises(SinkError, match="send_audio_buffer: service /naoqi_driver/send_audio_buffer not available"):
        BridgeStream(send_service(ready=False), 0.05, FakeLogger())(np.zeros(4, np.int16))


def test_a_late_answer_is_warned_about_throttled(monkeypatch):
    monkeypatch.setattr(bridge_audio, "SLOW_ANSWER", -1.0)      # every answer counts as late
    log = FakeLogger()
    BridgeStream(send_service(), 1.0, log)(np.zeros(4, np.int16))
    (message, kwargs), = log.warnings
    assert message.startswith("send_audio_buffer answered after") and kwargs == {"throttle_duration_sec": 10.0}


def test_stream_sink_wires_volume_and_chunk_size():
    client = send_service()
    sink = BridgeStream(client, 1.0, FakeLogger()).sink(volume=1.5, chunk_frames=1200)
    assert isinstance(sink, PepperStreamSink) and (sink.volume, sink.chunk_frames) == (1.5, 1200)
    sink.lead = 10.0
    assert sink.play(np.full(PEPPER_RATE // 10, 0.1, np.float32), PEPPER_RATE, lambda: False)
    assert [len(r.audio_data) for r in client.requests] == [2400] * 4


class FakeGoalHandle:
    accepted = True

    def __init__(self, server):
        self.server = server
        self.result = Future()
        if server.outcome is not None:
            self.result.set_result(server.outcome)

    def get_result_async(self):
        return self.result

    def cancel_goal_async(self):
        self.server.cancelled = True
        if not self.result.done():
            self.result.set_result(SimpleNamespace(result=PlayAudio.Result(status="cancelled", played_secs=0.4),
                                                   status=GoalStatus.STATUS_CANCELED))
        return done(None)


class FakePlayAction:
    """An action client whose server ends each goal with ``outcome`` (None: runs until cancelled)."""

    _action_name = "/naoqi_driver/play_audio"

    def __init__(self, outcome=None):
        self.outcome, self.goals, self.cancelled = outcome, [], False

    def server_is_ready(self):
        return True

    def send_goal_async(self, goal, feedback_callback=None):
        self.goals.append(goal)
        return done(FakeGoalHandle(self))


def files(play=None, load_ok=True):
    load = FakeService("/naoqi_driver/load_audio_file",
                       lambda r: LoadAudioFile.Response(success=load_ok, file_id="f7" if load_ok else "",
                                                        message="" if load_ok else "disk full"))
    unload = FakeService("/naoqi_driver/unload_audio_file", lambda r: UnloadAudioFile.Response(success=True))
    return BridgeFiles(load, play or FakePlayAction(), unload, 1.0, 0.8), load, unload


def test_file_load_sends_the_bytes_and_returns_the_id():
    bridge, load, _ = files()
    assert bridge.load(b"RIFF1234") == "f7"
    assert load.requests[0].audio_data == array.array("B", b"RIFF1234")
    failing, _, _ = files(load_ok=False)
    with pytest.raises(SinkError, match="load_audio_file: disk full"):
        failing.load(b"RIFF")


def test_file_play_runs_to_the_end_with_the_volume():
    finished = SimpleNamespace(result=PlayAudio.Result(success=True, status="completed", played_secs=1.5),
                               status=GoalStatus.STATUS_SUCCEEDED)
    player = FakePlayAction(finished)
    bridge, _, _ = files(player)
    assert bridge.play("f7", lambda: False) == pytest.approx(1.5)
    goal = player.goals[0]
    assert (goal.file_id, goal.volume, goal.pan) == ("f7", pytest.approx(0.8), 0.0) and not player.cancelled


def test_file_play_is_cancelled_on_stop_and_failures_raise():
    player = FakePlayAction(None)
    bridge, _, _ = files(player)
    assert bridge.play("f7", lambda: True) == pytest.approx(0.4) and player.cancelled
    aborted = SimpleNamespace(result=PlayAudio.Result(success=False, status="failed"),
                              status=GoalStatus.STATUS_ABORTED)
    bridge, _, _ = files(FakePlayAction(aborted))
    with pytest.raises(SinkError, match="play_audio: goal ended with status"):
        bridge.play("f7", lambda: False)


def test_file_sink_unloads_what_it_loaded():
    finished = SimpleNamespace(result=PlayAudio.Result(success=True, played_secs=0.2),
                               status=GoalStatus.STATUS_SUCCEEDED)
    bridge, load, unload = files(FakePlayAction(finished))
    sink = bridge.sink()
    assert isinstance(sink, PepperFileSink) and sink.volume == 0.8
    assert sink.play(np.zeros(1600, np.float32), 16000, lambda: False)
    assert len(load.requests) == 1 and [r.file_id for r in unload.requests] == ["f7"]
