#!/usr/bin/env python3
"""Chaos during the simulated tour: kill nodes with SIGKILL while the mission uses them and watch the tour
go on. `make chaos` kills each managed node of tour_sim in turn (one tour each) and prints a table: node,
restart time, tour outcome, time to outcome. tests/test_chaos.py uses ``run_tour`` for the CI case.

    ./dec python tools/chaos.py [--nodes gesture_execution,text_to_speech] [--timeout 720]
"""
from __future__ import annotations

import argparse
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

import yaml

ROOT = Path(__file__).resolve().parents[1]


@dataclass
class Kill:
    """Kill ``node`` ``delay`` s after the ``occurrence``-th TourEvent named ``event`` (whose message
    contains ``contains``)."""

    node: str
    event: str
    contains: str = ""
    occurrence: int = 1
    delay: float = 0.5
    killed_at: Optional[float] = None


@dataclass
class TourOutcome:
    exit_code: Optional[int]
    status: str                      # mission_finished's status, or "none"
    seconds: float                   # launch to the end of the launch
    seconds_after_kill: Optional[float]
    restarts: dict[str, float] = field(default_factory=dict)    # node -> restart-to-active (s)
    events: list[dict] = field(default_factory=list)
    output: str = ""


def short_environment(folder: Path, exhibits=(1, 2, 4)) -> Path:
    """The environment knowledge base with a short tour: the location ids given (the first is where the
    tour starts and ends, the others are presented)."""
    from dec_common.paths import config_dir
    env = yaml.safe_load((config_dir() / "tour" / "dec_environment.yaml").read_text())
    env["tour_specification"] = list(exhibits)
    path = folder / "short_environment.yaml"
    path.write_text(yaml.safe_dump(env))
    return path


def node_pid(run_dir: Path, node: str) -> Optional[int]:
    """The newest pid the launcher reported for a node."""
    pid = None
    log = run_dir / "launch.log"
    for line in (log.read_text().splitlines() if log.is_file() else []):
        m = re.match(rf"\[launch\] started {re.escape(node)} \(pid (\d+)\)", line)
        if m:
            pid = int(m.group(1))
    return pid


def read_events(run_dir: Path) -> list[dict]:
    path = run_dir / "tour_events.jsonl"
    if not path.is_file():
        return []
    events = []
    for line in path.read_text().splitlines():
        try:
            events.append(json.loads(line))
        except json.JSONDecodeError:      # the line being written
            break
    return events


def run_tour(kills: list[Kill], run_dir: Path, timeout: float = 720.0, exhibits=(1, 2, 4),
             extra: tuple[str, ...] = ()) -> TourOutcome:
    """One tour_sim run with the kills; returns how it ended (the launch ends with the mission)."""
    run_dir.mkdir(parents=True, exist_ok=True)
    kb = short_environment(run_dir.parent if run_dir.parent.exists() else run_dir, exhibits)
    command = [sys.executable, "-m", "dec_launch.cli", "launch", "tour_sim", "--quiet", "--run-dir", str(run_dir),
               "--set", f"behavior_controller.environment_knowledge_base={kb}", "--set", "naoqi_bridge.camera_fps=10.0",
               "--duration", str(timeout - 20),
               "--transition-timeout", "60",      # a loaded machine: a node may take long to configure
               *extra]
    t0 = time.monotonic()
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines: list[str] = []
    reader = threading.Thread(target=lambda: lines.extend(proc.stdout), daemon=True)
    reader.start()
    pending = list(kills)
    try:
        while proc.poll() is None and time.monotonic() - t0 < timeout:
            events = read_events(run_dir)
            for kill in list(pending):
                hits = [e for e in events if e["event"] == kill.event and kill.contains in e.get("message", "")]
                if len(hits) >= kill.occurrence:
                    time.sleep(kill.delay)
                    pid = node_pid(run_dir, kill.node)
                    if pid is not None:
                        os.kill(pid, signal.SIGKILL)
                        kill.killed_at = time.monotonic()
                    pending.remove(kill)
            time.sleep(0.1)
    finally:
        from dec_common.process_stats import end_process
        end_process(proc)
        reader.join(10)
    end = time.monotonic()
    output = "".join(lines)
    restarts = {m.group(1): float(m.group(2)) for m in re.finditer(r"\[launch\] (\S+) restarted and active in "
                                                                   r"([\d.]+) s", output)}
    events = read_events(run_dir)
    finished = [e for e in events if e["event"] == "mission_finished"]
    last_kill = max((k.killed_at for k in kills if k.killed_at), default=None)
    return TourOutcome(proc.returncode, finished[-1]["status"] if finished else "none", end - t0,
                       end - last_kill if last_kill else None, restarts, events, output)


def main(argv: Optional[list[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--nodes", default="", help="comma-separated nodes (default: every managed node)")
    parser.add_argument("--timeout", type=float, default=720.0, help="longest tour (s)")
    args = parser.parse_args(argv)
    from dec_launch.profile import load_profile
    nodes = [n.name for n in load_profile("tour_sim").nodes if n.name != "behavior_controller"]
    if args.nodes:
        nodes = [n for n in args.nodes.split(",") if n]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for i, node in enumerate(nodes):
            kill = Kill(node, "exhibit_selected", delay=1.0)     # while it describes the first exhibit
            outcome = run_tour([kill], Path(tmp) / f"run_{i}_{node}", args.timeout)
            rows.append((node, outcome.restarts.get(node), outcome.status, outcome.exit_code,
                         outcome.seconds_after_kill))
            print(f"[chaos] {node}: restart {outcome.restarts.get(node)} s, tour {outcome.status} "
                  f"(exit {outcome.exit_code}) {outcome.seconds_after_kill or float('nan'):.1f} s after the kill",
                  flush=True)
    print()
    print(f"| {'node':<22} | restart to active | tour outcome | exit | time to outcome after the kill |")
    print(f"|{'-' * 24}|-------------------|--------------|------|--------------------------------|")
    for node, restart, status, code, after in rows:
        print(f"| {node:<22} | {f'{restart:.1f} s' if restart is not None else 'no restart':>17} | {status:>12} | "
              f"{code!s:>4} | {f'{after:.1f} s' if after is not None else '-':>30} |")
    return 0 if all(code == 0 and status != "none" for _, _, status, code, _ in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
