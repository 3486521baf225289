"""Benchmark: text_to_speech's resident memory over many utterances (espeak-ng streamed to the simulated
Pepper, the tour's configuration), the node and the bridge as processes. The growth after a warm-up, per 100
utterances, and the node's threads: a synthesis thread per utterance fragmented glibc's malloc arenas (about
9 MB per 100 utterances, for good). The node runs without dec launch's MALLOC_ARENA_MAX=2, so the figure is
the code's own."""
import json
import os
import statistics
import sys
import tempfile

from dec_common.calls import ActionCall, CallState, DecActionClient
from dec_common.testing import NodeProcess, RosHarness, bring_up
from dec_interfaces.action import TTS

BENCH_TIMEOUT_S = 900
UTTERANCES = 84
WARM_UP = 10           # the executor's threads and DDS buffers settle in the first utterances
EVERY = 6              # a multiple of len(TEXTS): every sample is taken after the same text
TEXTS = ("Welcome to the Digital Experience Center. This is the mobile money exhibit.", "Shall we go on?",
         "Please follow me.")


def status(pid: int) -> tuple[float, int]:
    fields = dict(line.split(":", 1) for line in open(f"/proc/{pid}/status") if ":" in line)
    return int(fields["VmRSS"].split()[0]) / 1024.0, int(fields["Threads"])


def main() -> None:
    env = {k: v for k, v in os.environ.items() if not k.startswith("MALLOC_")}
    with tempfile.TemporaryDirectory() as out:
        bridge_args = ["-p", "camera_fps:=0.0", "-p", "laser_rate:=0.0", "-p", f"output_dir:={out}"]
        with NodeProcess.module("naoqi_bridge.naoqi_bridge_node", ros_args=bridge_args) as _bridge, \
                RosHarness() as harness:
            probe = harness.make_node("tts_memory_bench")
            bring_up(probe, "/naoqi_bridge")
            with NodeProcess.module("text_to_speech.text_to_speech_node", env=env,
                                    ros_args=["-p", "engine:=espeak_pepper", "-p", "playback_method:=stream"]) as tts:
                bring_up(probe, "/text_to_speech")
                client = DecActionClient(probe, TTS, "/text_to_speech")
                samples, failures = [], 0
                for i in range(UTTERANCES + 1):
                    if i >= WARM_UP and i % EVERY == 0:
                        samples.append((i,) + status(tts.pid))
                    if i == UTTERANCES:
                        break
                    call = ActionCall(client, TTS.Goal(text=TEXTS[i % len(TEXTS)]), server_timeout=10.0)
                    if call.wait() is not CallState.SUCCEEDED or not call.result.success:
                        failures += 1
    # medians of the first and last four samples (RSS steps by about 1 MB with the text just spoken)
    first, last = samples[:4], samples[-4:]
    growth = statistics.median(s[1] for s in last) - statistics.median(s[1] for s in first)
    span = statistics.median(s[0] for s in last) - statistics.median(s[0] for s in first)
    per_100 = growth / span * 100.0
    print(f"RSS {[round(s[1], 1) for s in samples]} MB, threads {[s[2] for s in samples]}, "
          f"{failures} failed utterance(s)", file=sys.stderr)
    rows = [{"name": "text_to_speech: RSS growth per 100 utterances after warm-up", "value": per_100, "unit": "MB",
             "target": "< 2", "ok": per_100 < 2.0},
            {"name": "text_to_speech: threads after the run (executor pool included)",
             "value": float(samples[-1][2]), "unit": "threads", "target": "-", "ok": True},
            {"name": "text_to_speech: failed utterances (memory run)", "value": float(failures), "unit": "count",
             "target": "0", "ok": failures == 0}]
    print(json.dumps(rows))


if __name__ == "__main__":
    main()
