"""CPU of a few nodes of a launch profile, run on their own: the profile cut down to the nodes named, launched,
and each node's user + system time read from /proc over a window after a settle time.

    ./dec python tools/node_cpu.py --profile tour_sim --keep naoqi_bridge,animate_behavior \
        --measure animate_behavior --window 30 [--set animate_behavior.led_enabled=false] [--rounds 2]

Run it in a network namespace of its own (``unshare -n``) so no other system's nodes are seen. Each round is
a fresh launch; the cores of every round are printed, then their mean.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Optional

import yaml

from dec_common.process_stats import node_pids

CLOCK_TICKS = os.sysconf("SC_CLK_TCK")
KEYS = ("name", "package", "executable", "namespace", "params_files", "parameters", "remappings", "env",
        "arguments", "managed", "respawn", "max_respawns", "respawn_delay", "order", "exit_ok", "startup_timeout")


def cpu_seconds(pid: int) -> Optional[float]:
    """utime + stime of a process (s), None when it is gone."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return (int(fields[11]) + int(fields[12])) / CLOCK_TICKS



def cut_profile(profile: str, keep: list[str], folder: Path) -> Path:
    """The profile with only the nodes named (includes resolved), written as a profile file."""
    from dec_launch.profile import load_profile

    specs = [s for s in load_profile(profile).nodes if s.name in keep]
    missing = set(keep) - {s.name for s in specs}
    if missing:
        raise SystemExit(f"{profile} has no node(s) {', '.join(sorted(missing))}")
    path = folder / f"{profile}_cut.yaml"
    path.write_text(yaml.safe_dump({"description": f"{profile}: {', '.join(keep)}",
                                    "nodes": [{k: getattr(s, k) for k in KEYS} for s in specs]}))
    return path


def one_round(profile: Path, measure: list[str], window: float, settle: float, sets: list[str]) -> dict[str, float]:
    """Launch, wait for 'nodes up' and ``settle`` s, then the cores of each measured node over ``window``."""
    with tempfile.TemporaryDirectory() as tmp:
        args = [sys.executable, "-m", "dec_launch.cli", "launch", str(profile), "--quiet", "--no-report",
                "--run-dir", str(Path(tmp) / "run"), "--duration", str(settle + window + 60.0),
                "--transition-timeout", "60"]
        for s in sets:
            args += ["--set", s]
        launcher = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        up = threading.Event()
        lines: list[str] = []

        def read() -> None:
            for line in launcher.stdout:
                lines.append(line)
                if "nodes up" in line:
                    up.set()

        threading.Thread(target=read, daemon=True).start()
        try:
            deadline = time.monotonic() + 180.0
            while not up.wait(1.0):
                if launcher.poll() is not None or time.monotonic() > deadline:
                    raise SystemExit("the profile did not come up:\n" + "".join(lines[-30:]))
            time.sleep(settle)
            pids = node_pids(launcher.pid)
            start = {n: cpu_seconds(pids[n]) for n in measure}
            t0 = time.monotonic()
            time.sleep(window)
            elapsed = time.monotonic() - t0
            return {n: (cpu_seconds(pids[n]) - start[n]) / elapsed for n in measure}
        finally:
            launcher.terminate()
            try:
                launcher.wait(60)
            except subprocess.TimeoutExpired:
                launcher.kill()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--profile", default="tour_sim")
    ap.add_argument("--keep", required=True, help="comma-separated node names to launch")
    ap.add_argument("--measure", required=True, help="comma-separated node names to measure")
    ap.add_argument("--window", type=float, default=30.0)
    ap.add_argument("--settle", type=float, default=8.0)
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--set", action="append", default=[], metavar="NODE.PARAM=VALUE")
    a = ap.parse_args()
    measure = a.measure.split(",")
    with tempfile.TemporaryDirectory() as tmp:
        profile = cut_profile(a.profile, a.keep.split(","), Path(tmp))
        rounds = []
        for i in range(a.rounds):
            cores = one_round(profile, measure, a.window, a.settle, a.set)
            rounds.append(cores)
            print(f"round {i + 1}: " + ", ".join(f"{n} {c:.3f} cores" for n, c in cores.items()), flush=True)
    for n in measure:
        print(f"mean {n}: {sum(r[n] for r in rounds) / len(rounds):.3f} cores over {len(rounds)} x {a.window:.0f} s")


if __name__ == "__main__":
    main()
