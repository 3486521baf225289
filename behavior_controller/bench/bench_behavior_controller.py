"""Benchmark: mission load time (the DEC tour, with its include and TreeNodesModel), and the tree's tick
period p50 / p99 / jitter at 50 Hz while the tour runs with the whole simulated system (tour_sim,
three exhibits) on this machine.

The tick period's tail is mostly the machine's: a thread that sleeps until a deadline wakes late when the
host is slow to resume an idle vCPU. So the benchmark also runs, during the same tour, a reference process
with an empty loop on the same fixed-rate thread: its p99 is the floor the machine sets under that load,
and the controller's own cost is the difference."""
import json
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Callable

import yaml

from behavior_controller.behavior_controller_node import tick_statistics
from behavior_controller.bt_node import TreeContext
from behavior_controller.library import DEC_LIBRARY
from behavior_controller.mission_loader import MissionLoader, Registry
from dec_common.paths import config_dir
from dec_common.periodic import PeriodicThread


def load_times(n: int = 20) -> list[float]:
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        MissionLoader(Registry(DEC_LIBRARY), TreeContext()).load(config_dir() / "tour" / "dec_tour.xml")
        times.append((time.perf_counter() - t0) * 1000.0)
    return times


SCRIPTED_MISSION = """<root BTCPP_format="4"><BehaviorTree><ReactiveSequence>
  <ScriptCondition code="battery &gt; 20 &amp;&amp; mode != 'docked'"/>
  <Script code="ticks += 1" _skipIf="paused"/>
  <Parallel success_count="-1">
    <Sleep msec="100000" _while="ticks &lt; 1000000" _onHalted="halted := true"/>
    <Switch2 variable="{mode}" case_1="touring" case_2="idle">
      <Sleep msec="100000"/><AlwaysSuccess/><AlwaysFailure/>
    </Switch2>
  </Parallel>
</ReactiveSequence></BehaviorTree></root>"""


def scripted_tick_us(n: int = 20000) -> float:
    """Mean cost of one tick_once of a reactive tree with scripts, pre-conditions and a Switch (scripts are
    compiled at load, so a tick only evaluates them), microseconds."""
    from behavior_controller.bt_testing import load_text
    mission = load_text(SCRIPTED_MISSION)
    for key, value in (("battery", 80), ("mode", "touring"), ("ticks", 0), ("paused", False)):
        mission.blackboard.set(key, value)
    t0 = time.perf_counter()
    for _ in range(n):
        mission.tick_once()
    return (time.perf_counter() - t0) / n * 1e6


def empty_loop_ticks(wait: Callable[[], object]) -> list[float]:
    """Tick times (CLOCK_MONOTONIC, the same in every process) of an empty 50 Hz loop on the tree's
    fixed-rate thread, ticking while ``wait()`` blocks."""
    stamps: list[float] = []
    loop = PeriodicThread(50.0, lambda: stamps.append(time.monotonic()), "empty_loop").start()
    wait()
    loop.stop()
    return stamps


def bare_loop_p99(seconds: float = 20.0) -> float:
    """The floor this machine sets: p99 period of an empty 50 Hz loop with nothing else running."""
    return tick_statistics(empty_loop_ticks(lambda: time.sleep(seconds)), [])["p99_ms"]


def reference_loop(out_file: str) -> None:
    """Tick an empty 50 Hz loop until SIGTERM, then write its tick times to ``out_file``."""
    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    Path(out_file).write_text(json.dumps(empty_loop_ticks(stop.wait)))


def tour_ticks() -> tuple[dict, dict]:
    """The controller's tick statistics during a three-exhibit tour, and the reference loop's over the
    same time."""
    with tempfile.TemporaryDirectory() as tmp:
        env = yaml.safe_load((config_dir() / "tour" / "dec_environment.yaml").read_text())
        env["tour_specification"] = [1, 2, 4]
        kb = Path(tmp) / "env.yaml"
        kb.write_text(yaml.safe_dump(env))
        run = Path(tmp) / "run"
        reference_file = Path(tmp) / "reference.json"
        reference = subprocess.Popen([sys.executable, __file__, "--reference-loop", str(reference_file)])
        try:
            proc = subprocess.run([sys.executable, "-m", "dec_launch.cli", "launch", "tour_sim", "--quiet",
                                   "--run-dir", str(run), "--set",
                                   f"behavior_controller.environment_knowledge_base={kb}", "--duration", "420"],
                                  capture_output=True, text=True, timeout=480)
        finally:
            reference.terminate()
            reference.wait(10)
        stats_file = run / "tick_stats.json"
        if proc.returncode != 0 or not stats_file.is_file():
            raise RuntimeError(f"the tour did not finish: {(proc.stdout + proc.stderr)[-2000:]}")
        ticks = json.loads(stats_file.read_text())
        first, last = ticks["window_monotonic_s"]
        stamps = [t for t in json.loads(reference_file.read_text()) if first <= t <= last]
        return ticks, tick_statistics(stamps, [])


def main() -> None:
    loads = load_times()
    scripted = scripted_tick_us()
    floor = bare_loop_p99()
    ticks, reference = tour_ticks()
    print(f"mission load: median {statistics.median(loads):.1f} ms; ticks: {ticks}; empty loop during the "
          f"tour: {reference}", file=sys.stderr)
    print(json.dumps([
        {"name": "load + validate dec_tour.xml (median of 20)", "value": statistics.median(loads), "unit": "ms",
         "target": "< 200", "ok": bool(statistics.median(loads) < 200)},
        {"name": "tick of a reactive tree with scripts and pre-conditions (mean of 20000)", "value": scripted,
         "unit": "us", "target": "< 1000", "ok": bool(scripted < 1000)},
        {"name": "tree tick period p50 during the simulated tour", "value": ticks["p50_ms"], "unit": "ms",
         "target": "20", "ok": True},
        {"name": "tree tick period p99 during the simulated tour", "value": ticks["p99_ms"], "unit": "ms",
         "target": "< 25", "ok": bool(ticks["p99_ms"] < 25.0)},
        {"name": "tree tick jitter (std) during the simulated tour", "value": ticks["jitter_ms"], "unit": "ms",
         "target": "-", "ok": True},
        {"name": "tick duration p99 during the simulated tour", "value": ticks["duration_p99_ms"], "unit": "ms",
         "target": "-", "ok": True},
        {"name": "machine floor: p99 period of an empty 50 Hz loop, idle machine", "value": floor, "unit": "ms",
         "target": "-", "ok": True},
        {"name": "machine floor: p99 period of an empty 50 Hz loop in another process during the tour",
         "value": reference["p99_ms"], "unit": "ms", "target": "-", "ok": True},
    ]))


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--reference-loop":
        reference_loop(sys.argv[2])
    else:
        main()
