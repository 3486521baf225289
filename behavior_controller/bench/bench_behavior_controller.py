"""Benchmark: mission load time (the DEC tour, with its include and TreeNodesModel), and the tree's tick
period p50 / p99 / jitter at 50 Hz while the first tour runs with the whole simulated system (tour_sim,
two exhibits) on this machine."""
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

from behavior_controller.bt_node import TreeContext
from behavior_controller.library import DEC_LIBRARY
from behavior_controller.mission_loader import MissionLoader, Registry
from dec_common.paths import config_dir


def load_times(n: int = 20) -> list[float]:
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        MissionLoader(Registry(DEC_LIBRARY), TreeContext()).load(config_dir() / "tour" / "dec_tour.xml")
        times.append((time.perf_counter() - t0) * 1000.0)
    return times


def bare_loop_p99(seconds: float = 20.0) -> float:
    """The floor this machine sets: p99 period of an empty 50 Hz loop on the same fixed-rate thread,
    with nothing else running."""
    import numpy as np
    from dec_common.periodic import PeriodicThread
    stamps: list[float] = []
    loop = PeriodicThread(50.0, lambda: stamps.append(time.monotonic()), "bare_loop").start()
    time.sleep(seconds)
    loop.stop()
    return float(np.percentile(np.diff(stamps) * 1000.0, 99))


def tour_ticks() -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        env = yaml.safe_load((config_dir() / "tour" / "dec_environment.yaml").read_text())
        env["tour_specification"] = [1, 2, 4]
        kb = Path(tmp) / "env.yaml"
        kb.write_text(yaml.safe_dump(env))
        run = Path(tmp) / "run"
        proc = subprocess.run([sys.executable, "-m", "dec_launch.cli", "launch", "tour_sim", "--quiet", "--run-dir",
                               str(run), "--set", f"behavior_controller.environment_knowledge_base={kb}",
                               "--duration", "240"], capture_output=True, text=True, timeout=300)
        stats_file = run / "tick_stats.json"
        if proc.returncode != 0 or not stats_file.is_file():
            raise RuntimeError(f"the tour did not finish: {(proc.stdout + proc.stderr)[-2000:]}")
        return json.loads(stats_file.read_text())


def main() -> None:
    loads = load_times()
    floor = bare_loop_p99()
    ticks = tour_ticks()
    print(f"mission load: median {statistics.median(loads):.1f} ms; ticks: {ticks}", file=sys.stderr)
    print(json.dumps([
        {"name": "load + validate dec_tour.xml (median of 20)", "value": statistics.median(loads), "unit": "ms",
         "target": "< 200", "ok": bool(statistics.median(loads) < 200)},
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
    ]))


if __name__ == "__main__":
    main()
