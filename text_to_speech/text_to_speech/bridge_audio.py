"""The bridge calls that carry Pepper's audio (the ROS side of pepper_sinks.py): send_audio_buffer for
streaming, load_audio_file / play_audio / unload_audio_file for files. Each call has a bounded wait and
fails with a SinkError naming the server; the node creates the clients and hands them in."""
from __future__ import annotations

import array
import time
from typing import Any

import numpy as np

from dec_common.calls import ActionCall, CallState, ServiceCall
from naoqi_bridge_msgs.action import PlayAudio
from naoqi_bridge_msgs.srv import LoadAudioFile, SendAudioBuffer, UnloadAudioFile

from .pepper_sinks import PepperFileSink, PepperStreamSink
from .sinks import SinkError, StopFlag

SLOW_ANSWER = 1.0     # s: a send_audio_buffer answer this late means the robot's speakers ran dry


class BridgeStream:
    """PepperStreamSink's ``send``: one send_audio_buffer call per chunk, waited for (that is the pacing's
    back-pressure); a late answer is warned about (throttled), a failed one raises SinkError."""

    def __init__(self, client: Any, timeout: float, logger: Any):
        self.client, self.timeout, self.logger = client, timeout, logger

    def __call__(self, pcm: np.ndarray) -> None:
        sent = time.monotonic()
        call = ServiceCall(self.client, SendAudioBuffer.Request(audio_data=array.array("h", pcm.tobytes())),
                           server_timeout=self.timeout, response_timeout=self.timeout)
        state = call.wait()
        took = time.monotonic() - sent
        if took > SLOW_ANSWER:
            self.logger.warning(f"send_audio_buffer answered after {took:.1f} s", throttle_duration_sec=10.0)
        if state is not CallState.SUCCEEDED or not call.response.success:
            raise SinkError(f"send_audio_buffer: {call.error or call.response.message}")

    def sink(self, volume: float, chunk_frames: int) -> PepperStreamSink:
        return PepperStreamSink(self, volume, chunk_frames)


class BridgeFiles:
    """PepperFileSink's ``load``, ``play`` and ``unload`` on the bridge's file services and action."""

    def __init__(self, load_client: Any, play_client: Any, unload_client: Any, timeout: float, volume: float):
        self.load_client, self.play_client, self.unload_client = load_client, play_client, unload_client
        self.timeout, self.volume = timeout, volume

    def load(self, data: bytes) -> str:
        call = ServiceCall(self.load_client, LoadAudioFile.Request(audio_data=array.array("B", data)),
                           server_timeout=self.timeout, response_timeout=self.timeout)
        if call.wait() is not CallState.SUCCEEDED or not call.response.success:
            raise SinkError(f"load_audio_file: {call.error or call.response.message}")
        return call.response.file_id

    def play(self, file_id: str, should_stop: StopFlag) -> float:
        """Play a loaded file to its end (cancelled when should_stop turns true); the seconds played."""
        call = ActionCall(self.play_client, PlayAudio.Goal(file_id=file_id, volume=float(self.volume), pan=0.0),
                          server_timeout=self.timeout)
        while not call.poll().done:
            if should_stop():
                call.cancel()
                call.wait()
                break
            time.sleep(0.005)
        if call.state is CallState.FAILED:
            raise SinkError(f"play_audio: {call.error}")
        return float(call.result.played_secs) if call.result is not None else 0.0

    def unload(self, file_id: str) -> None:
        ServiceCall(self.unload_client, UnloadAudioFile.Request(file_id=file_id), server_timeout=self.timeout).wait()

    def sink(self) -> PepperFileSink:
        return PepperFileSink(self.load, self.play, self.unload, self.volume)
