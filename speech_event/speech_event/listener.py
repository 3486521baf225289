"""The listening pipeline without ROS: microphone buffers in; voice activity, VAD probabilities, sound
direction and transcripts out through callbacks; goals wait on it for an utterance.

Audio flows on the caller's thread (the microphone callback): channel selection, streaming resampling to
16 kHz, the RMS gate, silero VAD and the utterance state machine take well under a millisecond per 32 ms
frame. Finished utterances go to a transcription thread through an unbounded queue, so the audio thread
never waits for the recogniser and no audio is dropped while it works.
"""
from __future__ import annotations

import queue
import threading
import time
from collections import OrderedDict, deque
from dataclasses import dataclass
from typing import Callable, Optional, Sequence

import numpy as np

from .channels import StreamResampler, deinterleave, select_channel
from .direction import Direction, DirectionEstimator
from .noise import NOISE_REDUCTION, spectral_subtraction
from .vad import FRAME, VAD_RATE, End, Onset, Segmenter, VadConfig

STATUS_WAITING, STATUS_SPEECH, STATUS_TRANSCRIBING = "waiting", "speech", "transcribing"


@dataclass
class Callbacks:
    """Where the listener's outputs go (each may be None)."""
    voice_activity: Optional[Callable[[bool], None]] = None
    vad_prob: Optional[Callable[[float], None]] = None
    direction: Optional[Callable[[Direction], None]] = None
    transcript: Optional[Callable[[int, str, float], None]] = None
    log: Optional[Callable[[str], None]] = None


@dataclass
class UtteranceRecord:
    id: int
    started: float
    status: str = STATUS_SPEECH          # speech | transcribing | done | dropped
    reason: str = ""
    text: str = ""
    confidence: float = 0.0
    ended: float = 0.0
    transcribed: float = 0.0
    duration_s: float = 0.0
    barge_in: bool = False               # begun while the robot spoke (see Segmenter)
    claimed: bool = False                # the answer of a recognition goal


@dataclass
class Outcome:
    """What a recognition goal ends with: status ok | timeout | stopped | error."""
    status: str
    text: str = ""
    confidence: float = 0.0
    message: str = ""
    utterance: int = 0


class SpeechListener:
    """Voice activity, recognition and direction over a stream of interleaved int16 buffers."""

    def __init__(self, vad, recognizer, config: Optional[VadConfig] = None, callbacks: Optional[Callbacks] = None,
                 channel_mode: str = "front_pair", language: str = "en", direction_enabled: bool = True,
                 direction_period_s: float = 0.25, noise_reduction: str = "off",
                 clock: Callable[[], float] = time.monotonic):
        self.vad = vad
        self.recognizer = recognizer
        self.config = config or VadConfig()
        self.cb = callbacks or Callbacks()
        self.channel_mode = channel_mode
        self.language = language
        self.direction_enabled = direction_enabled
        self.direction_period_s = direction_period_s
        self.clock = clock
        if noise_reduction not in NOISE_REDUCTION:
            raise ValueError(f"noise_reduction {noise_reduction!r} is not one of {', '.join(NOISE_REDUCTION)}")
        self.noise_reduction = noise_reduction
        self._noise: "deque[np.ndarray]" = deque(maxlen=32)     # about 1 s of the latest non-speech frames
        self.segmenter = Segmenter(config)
        self._format: Optional[tuple] = None
        self._resampler: Optional[StreamResampler] = None
        self._direction: Optional[DirectionEstimator] = None
        self._direction_warned = False
        self._last_direction = 0.0
        self._pending = np.zeros(0, dtype=np.float32)
        self._enabled = True
        self._robot_speaking = False
        self._robot_began = float("-inf")   # when the robot last began to speak
        self.mute_while_speaking = True
        self.barge_in_window = 5.0          # s: a barge-in that ended this recently answers the next goal
        self._lock = threading.Condition()
        self._records: "OrderedDict[int, UtteranceRecord]" = OrderedDict()
        self._queue: "queue.Queue[Optional[tuple]]" = queue.Queue()
        self._worker = threading.Thread(target=self._transcribe_loop, name="speech_event-transcribe", daemon=True)
        self._worker.start()
        self.frames_seen = 0
        self.model_frames = 0

    # ------------------------------------------------------------------ switches
    @property
    def enabled(self) -> bool:
        """Recognition on: switched on by set_enabled and, with mute_while_speaking, the robot is quiet."""
        return self._enabled and not (self.mute_while_speaking and self._robot_speaking)

    def set_enabled(self, on: bool) -> None:
        self._enabled = bool(on)

    def set_robot_speaking(self, speaking: bool) -> None:
        if speaking and not self._robot_speaking:
            self._robot_began = self.clock()
        self._robot_speaking = bool(speaking)

    @property
    def robot_speaking(self) -> bool:
        """The robot is speaking (tts_speaking): speech that begins now may be a barge-in. text_to_speech
        also switches recognition off for its playback (set_enabled), so this is read on its own."""
        return self._robot_speaking

    @property
    def voice_active(self) -> bool:
        return self.segmenter.in_speech

    # ------------------------------------------------------------------ audio in (the microphone thread)
    def feed(self, data, rate: int, channel_map: Sequence[int]) -> None:
        """One microphone buffer (interleaved int16, any rate and channel map)."""
        fmt = (int(rate), tuple(channel_map))
        if fmt != self._format:
            self._reformat(fmt)
        block = deinterleave(data, channel_map)
        mono = select_channel(block, channel_map, self.channel_mode)
        self._pending = np.concatenate([self._pending, self._resampler.process(mono)])
        was_active = self.segmenter.in_speech
        if self._direction is not None and was_active:
            self._direction.add(block)
        count = len(self._pending) // FRAME
        for k in range(count):
            self._frame(self._pending[k * FRAME:(k + 1) * FRAME])
        self._pending = self._pending[count * FRAME:]
        if self._direction is not None and self.segmenter.in_speech:
            if not was_active:
                self._direction.add(block)      # the buffer where speech began
            now = self.clock()
            if now - self._last_direction >= self.direction_period_s:
                self._last_direction = now
                estimate = self._direction.estimate()
                if estimate is not None and self.cb.direction:
                    self.cb.direction(estimate)

    def _reformat(self, fmt: tuple) -> None:
        rate, cmap = fmt
        if self._format is not None:
            self._log(f"microphone format changed to {rate} Hz, channel map {list(cmap)}")
            self._handle(self.segmenter.flush("reset"))
        self._format = fmt
        self._resampler = StreamResampler(rate, VAD_RATE)
        self._pending = np.zeros(0, dtype=np.float32)
        self.vad.reset()
        self._direction = None
        if self.direction_enabled:
            try:
                self._direction = DirectionEstimator(rate, cmap)
            except KeyError as exc:
                if not self._direction_warned:
                    self._log(f"no sound direction: {exc.args[0]}")
                    self._direction_warned = True

    def _frame(self, frame: np.ndarray) -> None:
        self.frames_seen += 1
        if self.segmenter.gated(frame):
            prob = 0.0
        else:
            prob = self.vad(frame)
            self.model_frames += 1
        if self.cb.vad_prob:
            self.cb.vad_prob(prob)
        with self._lock:    # goals read the segmenter's current utterance under the same lock
            events = self.segmenter.push(frame, prob, self.enabled, self._robot_speaking)
        if not self.segmenter.in_speech and prob < self.config.neg_threshold and not events:
            self._noise.append(frame)
        self._handle(events)

    def _handle(self, events: list) -> None:
        for event in events:
            now = self.clock()
            if isinstance(event, Onset):
                with self._lock:
                    self._records[event.utterance] = UtteranceRecord(event.utterance, now)
                    while len(self._records) > 32:
                        self._records.popitem(last=False)
                    self._lock.notify_all()
                if self._direction is not None:
                    self._direction.reset()
                    self._last_direction = 0.0
                if self.cb.voice_activity:
                    self.cb.voice_activity(True)
            elif isinstance(event, End):
                with self._lock:
                    rec = self._records.get(event.utterance)
                    if rec is not None:
                        rec.ended, rec.duration_s = now, event.duration_s
                        rec.status = STATUS_TRANSCRIBING if event.transcribe else "dropped"
                        rec.reason = event.reason
                        rec.barge_in = event.barge_in
                    self._lock.notify_all()
                if event.transcribe:
                    noise = np.concatenate(self._noise) if self._noise else np.zeros(0, np.float32)
                    self._queue.put((event, noise))
                else:
                    self._log(f"utterance {event.utterance} ({event.duration_s:.2f} s) not transcribed: "
                              f"{event.reason}")
                if self.cb.voice_activity:
                    self.cb.voice_activity(False)

    # ------------------------------------------------------------------ transcription (its own thread)
    def _transcribe_loop(self) -> None:
        while True:
            item = self._queue.get()
            if item is None:
                return
            end, noise = item
            try:
                audio = end.audio
                if self.noise_reduction == "spectral_subtraction":
                    audio = spectral_subtraction(audio, noise)
                text, confidence = self.recognizer.transcribe(audio, self.language)
                status, reason = "done", ""
            except Exception as exc:
                text, confidence, status, reason = "", 0.0, "error", str(exc)
                self._log(f"utterance {end.utterance}: {exc}")
            with self._lock:
                rec = self._records.get(end.utterance)
                if rec is not None:
                    rec.status, rec.reason, rec.text, rec.confidence = status, reason, text, confidence
                    rec.transcribed = self.clock()
                self._lock.notify_all()
            if status == "done" and text and self.cb.transcript:
                self.cb.transcript(end.utterance, text, confidence)

    @property
    def transcribing(self) -> int:
        """Utterances waiting for or in transcription."""
        with self._lock:
            return sum(1 for r in self._records.values() if r.status == STATUS_TRANSCRIBING)

    def record(self, utterance: int) -> Optional[UtteranceRecord]:
        with self._lock:
            return self._records.get(utterance)

    # ------------------------------------------------------------------ goals
    def recognize(self, wait: float, should_stop: Callable[[], bool] = lambda: False,
                  feedback: Callable[[str], None] = lambda status: None, poll: float = 0.05) -> Outcome:
        """Wait up to ``wait`` s for speech to start (an utterance already under way counts, from its
        start; so does a barge-in that ended within ``barge_in_window`` s and answered no goal yet), then
        until it ends and is transcribed. An utterance that is dropped (too short, heard while recognition
        was off) does not end the goal: it goes on waiting for the rest of ``wait``."""
        deadline = self.clock() + wait
        with self._lock:
            target = self.segmenter.current_id
            if target is None:
                target = self._recent_barge_in()
            first = target if target is not None else self.segmenter.next_id
        status = None
        while True:
            if should_stop():
                return Outcome("stopped", message="stopped before a transcript")
            with self._lock:
                if target is None:
                    ids = [i for i, r in self._records.items() if i >= first and r.status != "dropped"]
                    target = min(ids) if ids else None
                rec = self._records.get(target) if target is not None else None
                if rec is not None and rec.status == "dropped":
                    first, target, rec = target + 1, None, None
                if rec is None and self.clock() >= deadline:
                    return Outcome("timeout", message=f"nobody spoke within {wait:.1f} s")
                outcome = None
                if rec is not None and rec.status == "error":
                    outcome = Outcome("error", message=rec.reason, utterance=rec.id)
                elif rec is not None and rec.status == "done":
                    outcome = Outcome("ok", rec.text, rec.confidence, utterance=rec.id)
                    rec.claimed = True
                if outcome is None:
                    now_status = STATUS_WAITING if rec is None else rec.status
                elif status != STATUS_TRANSCRIBING:   # a quick transcription still reports its stage
                    now_status = STATUS_TRANSCRIBING
                else:
                    return outcome
                if now_status == status:
                    self._lock.wait(poll)
                    continue
            status = now_status
            feedback(status)

    def _recent_barge_in(self) -> Optional[int]:
        """The newest unclaimed barge-in that ended within the window, the robot silent since (it has not
        asked anything newer that this could not be the answer to). Call with the lock held."""
        now = self.clock()
        for rec in reversed(self._records.values()):
            if rec.barge_in and not rec.claimed and rec.status in (STATUS_TRANSCRIBING, "done") and \
                    now - rec.ended <= self.barge_in_window and rec.ended > self._robot_began:
                return rec.id
        return None

    def close(self) -> None:
        """Stop the transcription thread (after what is queued)."""
        self._queue.put(None)
        self._worker.join(timeout=10.0)

    def _log(self, message: str) -> None:
        if self.cb.log:
            self.cb.log(message)
