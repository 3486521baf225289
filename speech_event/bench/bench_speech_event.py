"""speech_event benchmark: word error on the project's own synthetic recordings (espeak-ng voices x noise
levels, heard through Pepper's four head microphones), time from the end of an utterance to its
transcript, CPU while listening to room noise and while transcribing, and the sound direction error.

Everything runs the real pipeline in-process (SpeechListener: channel selection, resampling, RMS gate,
silero VAD, the state machine, faster-whisper tiny.en int8 on 2 threads, SRP-PHAT) on 48 kHz 4-channel
buffers rendered with dec_common.mic_array, fed as the bridge delivers them (4096 frames per buffer).
Prints one JSON list of results on its last line (tools/bench.py)."""
from __future__ import annotations

import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
for sub in ("dec_common", "speech_event"):
    if str(ROOT / sub) not in sys.path:
        sys.path.insert(0, str(ROOT / sub))

from dec_common.audio import espeak, resample  # noqa: E402
from dec_common.mic_array import PEPPER_CHANNEL_MAP, render_source  # noqa: E402
from dec_common.speech_recognition import word_error_rate  # noqa: E402
from speech_event.direction import angle_error_deg  # noqa: E402
from speech_event.listener import Callbacks, SpeechListener  # noqa: E402
from speech_event.recognizer import Recognizer  # noqa: E402
from speech_event.vad import SileroVad, VadConfig  # noqa: E402

RATE = 48000
CHUNK = 4096
SENTENCES = [
    "How does mobile money work?",
    "Where is the exhibition about mobile money?",
    "Yes please, show me the next painting.",
    "What time does the museum close today?",
    "Please tell me more about this painting.",
]
VOICES = ["en-us", "en-gb+f2", "en-us+m3", "en"]
# room noise as RMS (full scale 1), independent per microphone; the SNR at the front pair is reported
NOISE = {"quiet room": 0.003, "busy gallery": 0.01, "crowd": 0.03}


def visitor(samples16k_or_native, rate, azimuth_deg=0.0, distance=1.3, gain=0.6):
    speech = resample(samples16k_or_native, rate, RATE)
    a = math.radians(azimuth_deg)
    return render_source(speech, RATE, (distance * math.cos(a), distance * math.sin(a), 0.45),
                         PEPPER_CHANNEL_MAP, gain=gain)


def room(seconds, rms, rng):
    """Pink-ish room noise, independent per microphone."""
    n = int(RATE * seconds)
    white = rng.normal(0, 1, (n, 4))
    spectrum = np.fft.rfft(white, axis=0)
    spectrum /= np.sqrt(np.maximum(np.fft.rfftfreq(n, 1 / RATE), 50.0))[:, None]
    noise = np.fft.irfft(spectrum, n, axis=0)
    return (noise / noise.std() * rms).astype(np.float32)


def pcm_buffers(block):
    pcm = (np.clip(block, -1, 1) * 32767).astype(np.int16)
    for at in range(0, len(pcm), CHUNK):
        yield pcm[at:at + CHUNK].reshape(-1)


class Probe:
    def __init__(self):
        self.texts, self.directions, self.ends = [], [], []

    def callbacks(self, clock):
        return Callbacks(transcript=lambda i, t, c: self.texts.append((i, t, clock())),
                         direction=self.directions.append,
                         voice_activity=lambda on: None if on else self.ends.append(clock()))


def wait(pred, timeout=60.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end and not pred():
        time.sleep(0.005)


def process_cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def node_cpu_listening(seconds: float = 20.0, node_args: tuple = ()) -> tuple[float, float]:
    """CPU (fractions of a core) of the speech_event process listening to the simulated bridge's empty,
    quietly noisy room (message delivery, VAD, the per-frame publications), and of its floor beside it: an
    empty lifecycle node with the same subscriptions (dec_common.floor_node)."""

    from dec_common.floor_node import floor_command
    from dec_common.testing import NodeProcess, RosHarness, bring_up
    bridge_args = ["-p", "camera_fps:=0.0", "-p", "laser_rate:=0.0", "-p", "scenario:=empty_room"]
    subs = [["/naoqi_driver/audio", "naoqi_bridge_msgs/msg/AudioBuffer", True, False, 10],
            ["/text_to_speech/speaking", "std_msgs/msg/Bool", True, True, 1]]
    with NodeProcess.module("naoqi_bridge.naoqi_bridge_node", ros_args=bridge_args), \
            NodeProcess.module("speech_event.speech_event_node", ros_args=list(node_args)) as node_proc, \
            NodeProcess(floor_command("floor_speech_event", subs)) as floor, RosHarness() as harness:
        probe = harness.make_node("speech_event_bench")
        bring_up(probe, "/naoqi_bridge")
        bring_up(probe, "/speech_event", timeout=90.0)
        time.sleep(3.0)
        n0, f0, t0 = process_cpu_seconds(node_proc.pid), process_cpu_seconds(floor.pid), time.monotonic()
        time.sleep(seconds)
        wall = time.monotonic() - t0
        return ((process_cpu_seconds(node_proc.pid) - n0) / wall, (process_cpu_seconds(floor.pid) - f0) / wall)


def main() -> None:
    rng = np.random.default_rng(11)
    vad, recognizer = SileroVad(), Recognizer(threads=2)
    results = []

    def listener(probe, noise_reduction="spectral_subtraction"):
        vad.reset()
        return SpeechListener(vad, recognizer, VadConfig(), probe.callbacks(time.monotonic),
                              noise_reduction=noise_reduction)

    # ------------------------------------------------------------ word error per condition
    synth = {(s, v): espeak(s, voice=v) for s in SENTENCES for v in VOICES}
    for mode in ("off", "spectral_subtraction"):
        per_voice, total_err, total_words = {v: [0.0, 0] for v in VOICES}, 0.0, 0
        for cond, rms in NOISE.items():
            err = words = 0
            snr = []
            for (sentence, voice), (samples, rate) in synth.items():
                probe = Probe()
                lis = listener(probe, mode)
                speech = visitor(samples, rate)
                block = room(len(speech) / RATE + 2.0, rms, np.random.default_rng(len(sentence) + len(voice)))
                snr.append(20 * math.log10(float(np.sqrt(np.mean(speech[:, 2:].mean(axis=1) ** 2)))
                                           / float(np.sqrt(np.mean(block[:, 2:].mean(axis=1) ** 2)))))
                block[int(0.5 * RATE):int(0.5 * RATE) + len(speech)] += speech
                for data in pcm_buffers(block):
                    lis.feed(data, RATE, PEPPER_CHANNEL_MAP)
                wait(lambda: not lis.transcribing)
                lis.close()
                heard = " ".join(t for _, t, _ in probe.texts)
                n = len(sentence.split())
                e = word_error_rate(sentence, heard) * n
                err, words = err + e, words + n
                per_voice[voice][0] += e
                per_voice[voice][1] += n
            total_err, total_words = total_err + err, total_words + words
            quiet = rms == min(NOISE.values())
            results.append({"name": f"word error, noise reduction {mode}, {cond} (noise {rms} RMS, SNR "
                                    f"{np.mean(snr):.0f} dB), {len(synth)} utterances", "value": 100 * err / words,
                            "unit": "%", "target": "< 10" if quiet else "-", "ok": err / words < 0.10 or not quiet})
        results.append({"name": f"word error, noise reduction {mode}, all conditions",
                        "value": 100 * total_err / total_words, "unit": "%", "target": "-", "ok": True})
    for voice, (e, n) in per_voice.items():
        results.append({"name": f"word error, voice {voice} (all noise levels, noise reduction on)",
                        "value": 100 * e / n, "unit": "%", "target": "-", "ok": True})

    # ------------------------------------------------------------ end of utterance -> transcript, CPU
    samples, rate = espeak("Where can I find the exhibition about mobile money?", voice="en-gb+f2",
                           words_per_minute=165)          # a 3 s utterance
    speech = visitor(samples, rate)
    latencies, cpu_transcribing, cpu_seconds = [], [], []
    for _run in range(5):
        probe = Probe()
        lis = listener(probe)
        block = room(len(speech) / RATE + 1.6, 0.003, rng)
        block[int(0.3 * RATE):int(0.3 * RATE) + len(speech)] += speech
        for data in pcm_buffers(block):
            lis.feed(data, RATE, PEPPER_CHANNEL_MAP)
        cpu0 = time.process_time()
        t0 = time.monotonic()
        wait(lambda: probe.texts)
        if probe.texts and probe.ends:
            latencies.append(probe.texts[0][2] - probe.ends[0])
            cpu_transcribing.append((time.process_time() - cpu0) / max(1e-6, time.monotonic() - t0))
            cpu_seconds.append(time.process_time() - cpu0)
        lis.close()
    results.append({"name": f"end of a {len(samples) / rate:.1f} s utterance -> transcript (median of 5)",
                    "value": 1000 * float(np.median(latencies)), "unit": "ms", "target": "< 500",
                    "ok": float(np.median(latencies)) < 0.5})
    results.append({"name": "end of utterance -> transcript, worst of 5", "value": 1000 * max(latencies),
                    "unit": "ms", "target": "-", "ok": True})
    results.append({"name": "CPU time of one transcription after the end (load-independent)",
                    "value": 1000 * float(np.median(cpu_seconds)), "unit": "core-ms", "target": "-", "ok": True})
    results.append({"name": "CPU while transcribing", "value": 100 * float(np.median(cpu_transcribing)),
                    "unit": "% of a core", "target": "-", "ok": True})

    # listening to a quiet room: the whole pipeline per second of audio (CPU seconds / audio seconds)
    probe = Probe()
    lis = listener(probe)
    seconds = 30.0
    noise = room(seconds, 0.003, rng)
    buffers = list(pcm_buffers(noise))
    cpu0 = time.process_time()
    for data in buffers:
        lis.feed(data, RATE, PEPPER_CHANNEL_MAP)
    cpu = time.process_time() - cpu0
    lis.close()
    results.append({"name": "CPU while listening to room noise (pipeline, 48 kHz x 4)", "value": 100 * cpu / seconds,
                    "unit": "% of a core", "target": "< 5", "ok": cpu / seconds < 0.05})
    try:
        node_cpu, floor_cpu = node_cpu_listening()
        results.append({"name": "CPU of the speech_event node listening to the simulated room (process)",
                        "value": 100 * node_cpu, "unit": "% of a core", "target": "-", "ok": True})
        results.append({"name": "  its middleware floor (empty node, same subscriptions)", "value": 100 * floor_cpu,
                        "unit": "% of a core", "target": "-", "ok": True})
        own = node_cpu - floor_cpu
        results.append({"name": "  speech_event's own work over the floor", "value": 100 * own,
                        "unit": "% of a core", "target": "< 5", "ok": own < 0.05})
    except Exception as exc:          # reported, not hidden: the figure is missing
        print(f"node CPU not measured: {exc}", file=sys.stderr)
        results.append({"name": "CPU of the speech_event node listening (process): not measured",
                        "value": float("nan"), "unit": "% of a core", "target": "< 5", "ok": False})
    results.append({"name": "false utterances in 30 s of room noise", "value": float(len(probe.ends)),
                    "unit": "count", "target": "0", "ok": not probe.ends})

    # ------------------------------------------------------------ sound direction (rendered 4 channels)
    errors = []
    short, srate = espeak("Excuse me, where is the exit?", voice="en-us")
    for azimuth in range(-165, 180, 30):
        for distance in (1.0, 2.0):
            probe = Probe()
            lis = listener(probe)
            lis.set_enabled(False)          # direction only: nothing to transcribe
            spoken = visitor(short, srate, azimuth, distance)
            block = room(len(spoken) / RATE + 1.5, 0.003, rng)
            block[int(0.4 * RATE):int(0.4 * RATE) + len(spoken)] += spoken
            for data in pcm_buffers(block):
                lis.feed(data, RATE, PEPPER_CHANNEL_MAP)
            lis.close()
            if probe.directions:
                errors.append(angle_error_deg(probe.directions[-1].azimuth_deg, azimuth))
            else:
                errors.append(180.0)
    results.append({"name": f"sound direction error, mean of {len(errors)} (12 azimuths x 1 and 2 m)",
                    "value": float(np.mean(errors)), "unit": "deg", "target": "< 10",
                    "ok": float(np.mean(errors)) < 10})
    results.append({"name": "sound direction error, worst", "value": float(np.max(errors)), "unit": "deg",
                    "target": "-", "ok": True})
    results.append({"name": "load average (1 min) during the benchmark", "value": os.getloadavg()[0],
                    "unit": "", "target": "-", "ok": True})
    for r in results:
        print(f"{r['name']}: {r['value']:.2f} {r['unit']} (target {r['target']})", file=sys.stderr)
    print(json.dumps(results))


if __name__ == "__main__":
    main()
