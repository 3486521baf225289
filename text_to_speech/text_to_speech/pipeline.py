"""The speech pipeline (ROS-free): utterances queue in order; each is split into sentences, and the
synthesis of sentence n+1 runs in a long-lived synthesis thread while sentence n plays, so long text starts
speaking at once. Stops (cancel, barge-in, shutdown) drop the remaining sentences and halt the sink."""
from __future__ import annotations

import queue
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from typing import Callable, Optional

from .engine import EngineError, SpeechEngine
from .sinks import AudioSink, SinkError
from .text import clean_text, split_sentences


class RobotSpeech:
    """An engine that speaks on the robot itself (naoqi_ros): ``say(text)`` hands the text over and the
    duration is estimated from chars_per_second plus speech_padding_s."""

    name = "naoqi_ros"

    def __init__(self, say: Callable[[str], None], chars_per_second: float = 12.0, padding: float = 0.5):
        self.say = say
        self.chars_per_second = chars_per_second
        self.padding = padding

    def duration(self, text: str) -> float:
        return len(text) / self.chars_per_second + self.padding


@dataclass
class Utterance:
    """One request to speak, from the topic or an action goal; the node waits on ``done``."""
    text: str
    language: str = ""
    source: str = "topic"                     # topic | action
    label: str = ""
    stop_event: threading.Event = field(default_factory=threading.Event)
    done: threading.Event = field(default_factory=threading.Event)
    status: str = "queuing"                   # queuing | speaking | done
    sentence_index: int = 0
    sentence_count: int = 0
    success: bool = False
    message: str = ""
    interrupted: bool = False
    stop_reason: str = ""
    playing: bool = False                     # true from the first sample until the last has played
    # timeline, monotonic seconds
    submitted: float = field(default_factory=time.monotonic)
    first_audio: Optional[float] = None
    audio_end: Optional[float] = None
    finished: Optional[float] = None
    spans: list = field(default_factory=list)

    def stop(self, reason: str) -> None:
        if not self.stop_event.is_set():
            self.stop_reason = reason
            self.stop_event.set()

    @property
    def stopped(self) -> bool:
        return self.stop_event.is_set()


@dataclass
class Hooks:
    """What the node does around playback: speaking flag, microphone mute, feedback."""
    playback_started: Callable[[Utterance], None] = lambda u: None
    playback_ended: Callable[[Utterance], None] = lambda u: None
    sentence_started: Callable[[Utterance], None] = lambda u: None


def speak(utt: Utterance, engine, sink: Optional[AudioSink], hooks: Hooks, lookahead: int = 2,
          worker: Optional["SynthesisWorker"] = None) -> None:
    """Speak ``utt`` to the end (or until stopped) and fill in its outcome. Never raises. PCM engines
    synthesise in ``worker`` (default: the process's shared one)."""
    sentences = split_sentences(clean_text(utt.text))
    utt.sentence_count = len(sentences)
    if not sentences:
        _finish(utt, True, "nothing to say")
        return
    utt.status = "speaking"
    try:
        if isinstance(engine, RobotSpeech):
            _speak_on_robot(utt, engine, sentences, hooks)
        else:
            _speak_pcm(utt, engine, sink, sentences, hooks, lookahead, worker)
    except Exception as exc:     # an engine or sink bug must fail the utterance, not the node
        _finish(utt, False, f"speech failed: {type(exc).__name__}: {exc}")


def _speak_on_robot(utt: Utterance, engine: RobotSpeech, sentences: list[str], hooks: Hooks) -> None:
    hooks.playback_started(utt)
    utt.playing = True
    try:
        for i, sentence in enumerate(sentences):
            if utt.stopped:
                break
            utt.sentence_index = i
            hooks.sentence_started(utt)
            engine.say(sentence)
            start = time.monotonic()
            utt.first_audio = utt.first_audio or start
            end = start + engine.duration(sentence)
            while time.monotonic() < end and not utt.stopped:
                time.sleep(0.01)
            utt.spans.append((start, min(end, time.monotonic())))
    finally:
        utt.playing = False
        utt.audio_end = time.monotonic()
        hooks.playback_ended(utt)
    _finish_stopped_or_done(utt)


class SynthesisWorker:
    """A long-lived thread that runs synthesis jobs one after another. One per node rather than a thread per
    utterance: with a new thread for every utterance glibc's malloc arenas fragmented and the node's resident
    memory grew by about 0.1 MB per utterance, for good. A job that has not ended when the next one comes (an
    engine stuck in a call) keeps its thread, which exits after it; the next job gets a new thread, so a
    stuck engine never delays the next utterance's synthesis."""

    def __init__(self, name: str = "tts_synthesis"):
        self.name = name
        self._lock = threading.Lock()
        self._jobs: Optional[queue.SimpleQueue] = None
        self._busy: Optional[threading.Event] = None     # set while the current thread runs a job
        self._thread: Optional[threading.Thread] = None
        self.threads_started = 0

    def submit(self, job: Callable[[], None]) -> threading.Event:
        """Run ``job`` in the worker thread; the event is set when it has returned."""
        done = threading.Event()
        with self._lock:
            if self._thread is None or not self._thread.is_alive() or self._busy.is_set():
                if self._jobs is not None:
                    self._jobs.put(None)               # the old thread exits after its job
                self._jobs, self._busy = queue.SimpleQueue(), threading.Event()
                self._thread = threading.Thread(target=self._work, args=(self._jobs, self._busy),
                                                name=self.name, daemon=True)
                self.threads_started += 1
                self._thread.start()
            self._busy.set()
            self._jobs.put((job, done))
        return done

    @staticmethod
    def _work(jobs: queue.SimpleQueue, busy: threading.Event) -> None:
        while True:
            item = jobs.get()
            if item is None:
                return
            job, done = item
            try:
                job()
            except Exception:        # a job reports its own errors; the worker must outlive a broken one
                pass
            finally:
                busy.clear()
                done.set()

    def close(self, timeout: float = 5.0) -> None:
        """End the thread (after its current job, waiting at most ``timeout``)."""
        with self._lock:
            thread, jobs = self._thread, self._jobs
            self._thread = self._jobs = self._busy = None
        if jobs is not None:
            jobs.put(None)
        if thread is not None and thread is not threading.current_thread():
            thread.join(timeout)


_shared_worker: Optional[SynthesisWorker] = None
_shared_lock = threading.Lock()


def shared_worker() -> SynthesisWorker:
    """The process's default synthesis worker (for callers of ``speak`` that do not bring their own)."""
    global _shared_worker
    with _shared_lock:
        if _shared_worker is None:
            _shared_worker = SynthesisWorker()
        return _shared_worker


def _speak_pcm(utt: Utterance, engine: SpeechEngine, sink: AudioSink, sentences: list[str], hooks: Hooks,
               lookahead: int, worker: Optional[SynthesisWorker]) -> None:
    ready: queue.Queue = queue.Queue(maxsize=lookahead)
    abandon = threading.Event()

    def hand_over(item) -> None:
        """Put for the player, giving up when the player has abandoned the utterance."""
        while not abandon.is_set():
            try:
                ready.put(item, timeout=0.05)
                return
            except queue.Full:
                continue

    def synthesise() -> None:
        for i, sentence in enumerate(sentences):
            if utt.stopped or abandon.is_set():
                break
            try:
                item = (i, engine.synthesize(sentence, utt.language), engine.sample_rate, None)
            except EngineError as exc:
                item = (i, None, 0, f"sentence {i + 1}: {exc}")
            except Exception as exc:      # a broken engine must not leave the player waiting
                item = (i, None, 0, f"sentence {i + 1}: {type(exc).__name__}: {exc}")
            hand_over(item)
            if item[3] is not None:
                return
        hand_over(None)

    synthesised = (worker or shared_worker()).submit(synthesise)
    sink.begin(utt.label or utt.text[:30])
    started = False
    error = None
    try:
        while True:
            item = None
            while item is None and not utt.stopped:
                try:
                    item = ready.get(timeout=0.02)
                    if item is None:
                        break
                except queue.Empty:
                    continue
            if item is None or utt.stopped:
                break
            i, samples, rate, error = item
            if error is not None:
                break
            if not started:
                started = True
                hooks.playback_started(utt)
                utt.playing = True
            utt.sentence_index = i
            hooks.sentence_started(utt)
            if not sink.play(samples, rate, lambda: utt.stopped):
                break
            utt.first_audio = utt.first_audio or (sink.spans[0][0] if sink.spans else time.monotonic())
        if started and not utt.stopped:
            sink.finish(lambda: utt.stopped)
        elif started:
            sink.halt()
        else:
            sink.end_utterance(stopped=utt.stopped)
    except SinkError as exc:
        error = str(exc)
        sink.halt()
    finally:
        abandon.set()
        synthesised.wait(timeout=5.0)
        utt.spans = list(sink.spans)
        utt.playing = False
        if started:
            utt.first_audio = utt.spans[0][0] if utt.spans else utt.first_audio
            utt.audio_end = time.monotonic() if utt.stopped else max((e for _, e in utt.spans), default=None)
            hooks.playback_ended(utt)
    if error is not None and not utt.stopped:
        _finish(utt, False, error)
    else:
        _finish_stopped_or_done(utt)


def _finish_stopped_or_done(utt: Utterance) -> None:
    if utt.stopped:
        utt.interrupted = True
        _finish(utt, utt.stop_reason == "barge-in", f"interrupted ({utt.stop_reason}) after sentence "
                                                    f"{utt.sentence_index + 1} of {utt.sentence_count}")
    else:
        _finish(utt, True, f"spoke {utt.sentence_count} sentence(s)")


def _finish(utt: Utterance, success: bool, message: str) -> None:
    utt.success, utt.message = success, message
    utt.status = "done"
    utt.finished = time.monotonic()
    utt.done.set()


class SpeechQueue:
    """Utterances spoken one after another by a worker thread, in the order submitted."""

    def __init__(self, run: Callable[[Utterance], None]):
        self._run = run
        self._queue: deque[Utterance] = deque()
        self._cv = threading.Condition()
        self._closing = False
        self.current: Optional[Utterance] = None
        self._thread = threading.Thread(target=self._work, name="tts_queue", daemon=True)
        self._thread.start()

    def submit(self, utt: Utterance) -> None:
        with self._cv:
            if self._closing:
                utt.stop("shutting down")
                _finish(utt, False, "text_to_speech is shutting down")
                return
            self._queue.append(utt)
            self._cv.notify()

    def drop_queued(self, source: str, reason: str) -> int:
        """Remove the queued (not yet started) utterances from ``source``; they finish interrupted."""
        with self._cv:
            dropped = [u for u in self._queue if u.source == source]
            self._queue = deque(u for u in self._queue if u.source != source)
        for u in dropped:
            u.stop(reason)
            u.interrupted = True
            _finish(u, False, f"dropped before speaking: {reason}")
        return len(dropped)

    def remove(self, utt: Utterance) -> bool:
        """Take a queued utterance out (its goal was cancelled before it started)."""
        with self._cv:
            if utt in self._queue:
                self._queue.remove(utt)
                return True
        return False

    @property
    def pending(self) -> int:
        with self._cv:
            return len(self._queue)

    def _work(self) -> None:
        while True:
            with self._cv:
                while not self._queue and not self._closing:
                    self._cv.wait(0.2)
                if self._closing:
                    return
                utt = self._queue.popleft()
                self.current = utt
            try:
                if utt.stopped:
                    _finish_stopped_or_done(utt)
                else:
                    self._run(utt)
            finally:
                if not utt.done.is_set():
                    _finish(utt, False, "speech ended without an outcome")
                self.current = None

    def close(self, reason: str = "shutting down") -> None:
        """Stop the current utterance, fail the queued ones, end the worker."""
        with self._cv:
            self._closing = True
            queued = list(self._queue)
            self._queue.clear()
            current = self.current
            self._cv.notify_all()
        if current is not None:
            current.stop(reason)
        for u in queued:
            u.stop(reason)
            _finish(u, False, f"not spoken: {reason}")
        self._thread.join(timeout=10.0)
