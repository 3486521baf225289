"""Benchmarks of conversation_manager: retrieval time (ChromaDB), extractive answer time, intent accuracy on
the labelled phrase set, and - with the node in its own process and a fake LLM streaming 20 tokens/s - the
time from sending a goal to the first sentence on /text_to_speech/input, plus the node's configure time,
time until its index is ready, and memory."""
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

from conversation_manager.core import ConversationCore, Settings
from conversation_manager.fake_llm import Behaviour, FakeLLMServer, json_reply, tokens_of

PKG = Path(__file__).resolve().parents[1]
ROOT = PKG.parent
KNOWLEDGE = [ROOT / "config" / "knowledge" / "dec_exhibition.json", ROOT / "config" / "tour" / "dec_environment.yaml"]
QUESTIONS = ["How far can the drone fly?", "What do the soil sensors measure?", "When did mobile money start?",
             "How thick are the printed layers?", "How long is the tour?", "Is the tour free?",
             "Where are the toilets?", "Where can I get a coffee?", "Can I visit the lab?",
             "What does the delivery drone carry?"]
FIRST = "The drone can fly more than one hundred kilometres."
REPLY = json_reply(FIRST + " It carries about two kilograms of medicine to a clinic.", "ASK_EXHIBIT_QUESTION", 0.9)


def core_figures(tmp: Path) -> list:
    core = ConversationCore(Settings(knowledge_files=KNOWLEDGE, index_dir=tmp / "core", store="chroma",
                                     embedding_cache="none"))
    t0 = time.perf_counter()
    core.load()
    cold = time.perf_counter() - t0
    for q in QUESTIONS:        # warm-up
        core.answer(q)
    retrieval, answer = [], []
    for _ in range(5):
        for q in QUESTIONS:
            t0 = time.perf_counter()
            core.retrieve(q)
            retrieval.append((time.perf_counter() - t0) * 1000.0)
            t0 = time.perf_counter()
            core.answer(q)
            answer.append((time.perf_counter() - t0) * 1000.0)
    labelled = yaml.safe_load((PKG / "test" / "data" / "intent_phrases.yaml").read_text())
    pairs = [(p, label) for label, phrases in labelled.items() for p in phrases]
    correct = sum(core.answer(p).intent == label for p, label in pairs)
    accuracy = 100.0 * correct / len(pairs)
    r, a = float(np.median(retrieval)), float(np.median(answer))
    return [
        {"name": "index build from scratch (embedder, intents, chroma, 18 passages + 52 sentences)",
         "value": cold, "unit": "s", "target": "-", "ok": True},
        {"name": "retrieval: question embedding + ChromaDB top-5 (median)", "value": r, "unit": "ms",
         "target": "< 30", "ok": r < 30},
        {"name": "retrieval p90", "value": float(np.percentile(retrieval, 90)), "unit": "ms", "target": "-",
         "ok": True},
        {"name": "extractive answer incl. retrieval and intent (median)", "value": a, "unit": "ms",
         "target": "< 300", "ok": a < 300},
        {"name": "extractive answer p90", "value": float(np.percentile(answer, 90)), "unit": "ms", "target": "-",
         "ok": True},
        {"name": f"intent accuracy on {len(pairs)} labelled phrases", "value": accuracy, "unit": "%",
         "target": ">= 90", "ok": accuracy >= 90.0},
    ]


def log(msg: str) -> None:
    print(f"[bench_conversation] {msg}", file=sys.stderr, flush=True)


def node_figures(tmp: Path) -> list:
    from std_msgs.msg import String

    from dec_common.calls import ActionCall, CallState, DecActionClient
    from dec_common.lifecycle_client import LifecycleClient
    from dec_common.testing import NodeProcess, RosHarness
    from dec_interfaces.action import ConversationManager

    with FakeLLMServer(Behaviour(reply=REPLY, tokens_per_s=20.0)) as llm, RosHarness() as harness:
        args = ["-p", f"index_dir:={tmp / 'node'}", "-p", "llm.backend:=openai", "-p", f"llm.base_url:={llm.base_url}",
                "-p", "stream_to_tts:=true"]
        proc = NodeProcess.module("conversation_manager.conversation_manager_node", ros_args=args)
        try:
            probe = harness.make_node("bench_probe")
            heard = []

            def on_text(msg):
                heard.append((time.monotonic(), msg.data))

            probe.create_subscription(String, "/text_to_speech/input", on_text, 10)
            log("node started; waiting for its lifecycle services")
            lc = LifecycleClient(probe, "/conversation_manager")
            if not lc.wait_for_services(60.0):
                raise RuntimeError("no lifecycle services: " + proc.output()[-2000:])
            t0 = time.monotonic()
            if not lc.change_state("configure", timeout=60.0):
                raise RuntimeError("configure failed: " + proc.output()[-2000:])
            configure = time.monotonic() - t0
            log(f"configured in {configure:.2f} s")
            lc.change_state("activate", timeout=30.0)
            client = DecActionClient(probe, ConversationManager, "/conversation_manager")
            firsts = []
            ready = None
            for n in range(6):
                heard.clear()
                sent = time.monotonic()
                call = ActionCall(client, ConversationManager.Goal(prompt=QUESTIONS[0], stream=1), server_timeout=30.0,
                                  result_timeout=120.0)
                state = call.wait(period=0.002)      # ActionCall sends the goal on its first poll
                if state is not CallState.SUCCEEDED or not call.result.success:
                    raise RuntimeError(f"goal failed: {call.error or call.result.message}")
                if n == 0:
                    ready = time.monotonic() - t0      # the first goal waited for the background index
                    continue
                if heard and heard[0][1] == FIRST:
                    firsts.append(heard[0][0] - sent)
            rss = 0.0
            for line in Path(f"/proc/{proc.pid}/status").read_text().splitlines():
                if line.startswith("VmRSS:"):
                    rss = float(line.split()[1]) / 1024.0
            lc.change_state("deactivate", timeout=10.0)
            lc.change_state("cleanup", timeout=30.0)
        finally:
            proc.stop()
    first = float(np.median(firsts)) if firsts else float("inf")
    tokens = len(tokens_of(REPLY[:REPLY.index(FIRST) + len(FIRST) + 3]))
    return [
        {"name": "node configure (the index then loads in the background)", "value": configure, "unit": "s",
         "target": "-", "ok": True},
        {"name": "node ready for the first answer, from configure", "value": ready, "unit": "s", "target": "-",
         "ok": True},
        {"name": "node resident memory after answering", "value": rss, "unit": "MiB", "target": "-", "ok": True},
        {"name": f"first sentence on /text_to_speech/input after the goal (fake LLM 20 tokens/s, sentence "
                 f"ends at token {tokens})", "value": first * 1000.0, "unit": "ms", "target": "< 1000",
         "ok": first < 1.0},
    ]


def main() -> None:
    with tempfile.TemporaryDirectory(prefix="bench_conversation_") as tmp:
        node = node_figures(Path(tmp))
        results = core_figures(Path(tmp)) + node
    for r in results:
        print(f"{r['name']}: {r['value']:.3f} {r['unit']}", file=sys.stderr)
    print(json.dumps(results))


if __name__ == "__main__":
    main()
