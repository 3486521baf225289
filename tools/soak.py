#!/usr/bin/env python3
"""Soak: simulated tours back to back in one launch (the mission restarts when it ends), and per node the
resident memory, open file descriptors and threads, plus Fast DDS shared-memory files, after the first
tour and after the last. Targets: RSS growth under 5 %, no growth in descriptors, threads or segments.

    make soak TOURS=20        # = ./dec python tools/soak.py --tours 20
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Iterable, Optional

sys.path.insert(0, str(Path(__file__).resolve().parent))
from chaos import read_events, short_environment  # noqa: E402  (tools/ is not a package)

RSS_GROWTH_LIMIT = 0.05


def sample(pid: int) -> Optional[dict]:
    try:
        status = Path(f"/proc/{pid}/status").read_text()
        fds = len(os.listdir(f"/proc/{pid}/fd"))
    except OSError:
        return None
    fields = dict(line.split(":", 1) for line in status.splitlines() if ":" in line)
    return {"rss_mb": int(fields["VmRSS"].split()[0]) / 1024.0, "fds": fds, "threads": int(fields["Threads"])}


def shm_segments(pids: Iterable[int]) -> int:
    """Fast DDS shared-memory segments mapped by these processes (the launched system's own: other systems
    on the machine, such as parallel test runs, have their own segments in the same /dev/shm)."""
    segments = set()
    for pid in pids:
        try:
            maps = Path(f"/proc/{pid}/maps").read_text()
        except OSError:
            continue
        for line in maps.splitlines():
            path = line.split()[-1] if line.count(" ") >= 5 else ""
            if path.startswith("/dev/shm/fastrtps_") and not path[len("/dev/shm/fastrtps_"):].startswith("port"):
                segments.add(path)
    return len(segments)


def soak(tours: int, timeout_per_tour: float = 240.0, progress: Optional[Path] = None,
         extra: tuple[str, ...] = ()) -> dict:
    """``progress``: a JSON file rewritten after each tour with the snapshots so far (a long soak that is
    stopped early still leaves its figures). ``extra``: more launch arguments (``--set`` ...)."""
    import subprocess

    from dec_common.process_stats import end_process, node_pids
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = Path(tmp) / "run"
        kb = short_environment(Path(tmp), exhibits=(1, 2))
        proc = subprocess.Popen(
            # a node of a busy machine may take long to configure (speech_event loads its model)
            [sys.executable, "-m", "dec_launch.cli", "launch", "tour_sim", "--quiet", "--run-dir", str(run_dir),
             "--transition-timeout", "90",
             "--set", f"behavior_controller.environment_knowledge_base={kb}",
             "--set", "behavior_controller.exit_when_done=false",
             "--set", "behavior_controller.restart_when_done=true", *extra],
            stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
        snapshots: list[dict] = []
        try:
            deadline = time.monotonic() + timeout_per_tour * (tours + 1)
            while len(snapshots) < tours and proc.poll() is None and time.monotonic() < deadline:
                done = sum(e["event"] == "mission_finished" for e in read_events(run_dir))
                if done > len(snapshots):
                    pids = node_pids(proc.pid)
                    snapshots.append({"tour": done, "shm_segments": shm_segments(pids.values()),
                                      "nodes": {n: sample(p) for n, p in pids.items()}, "pids": pids})
                    print(f"[soak] tour {done}: {sum(s['rss_mb'] for s in snapshots[-1]['nodes'].values() if s):.0f} "
                          f"MB in all nodes, {time.strftime('%H:%M:%S')}", flush=True)
                    if progress is not None:
                        progress.write_text(json.dumps({"snapshots": snapshots}, indent=2))
                time.sleep(1.0)
        finally:
            end_process(proc, grace=90.0)
        return {"snapshots": snapshots}


def report(result: dict) -> tuple[str, bool]:
    snaps = result["snapshots"]
    if len(snaps) < 2:
        return f"only {len(snaps)} tour(s) finished", False
    first, last = snaps[0], snaps[-1]
    ok = True
    lines = [f"tours {first['tour']} -> {last['tour']}",
             "| node | RSS first (MB) | RSS last (MB) | growth | fds | threads | restarted |",
             "|---|---|---|---|---|---|---|"]
    for node, a in sorted(first["nodes"].items()):
        b = last["nodes"].get(node)
        if not a or not b:
            lines.append(f"| {node} | - | - | - | - | - | gone |")
            ok = False
            continue
        growth = (b["rss_mb"] - a["rss_mb"]) / a["rss_mb"]
        restarted = first["pids"][node] != last["pids"][node]
        ok &= growth < RSS_GROWTH_LIMIT and b["fds"] <= a["fds"] and b["threads"] <= a["threads"] and not restarted
        lines.append(f"| {node} | {a['rss_mb']:.0f} | {b['rss_mb']:.0f} | {growth * 100:+.1f} % | {a['fds']} -> "
                     f"{b['fds']} | {a['threads']} -> {b['threads']} | {'yes' if restarted else 'no'} |")
    lines.append(f"shared-memory segments mapped by the nodes: {first['shm_segments']} -> {last['shm_segments']}")
    ok &= last["shm_segments"] <= first["shm_segments"]
    return "\n".join(lines), ok


def main(argv: Optional[list[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--tours", type=int, default=20)
    parser.add_argument("--json-out", default="", help="the snapshots as JSON (rewritten after each tour)")
    parser.add_argument("--scenario", default="", help="the simulated visitors (config/sim/<name>.yaml; "
                                                         "default: the profile's)")
    args = parser.parse_args(argv)
    extra = ("--set", f"naoqi_bridge.scenario={args.scenario}") if args.scenario else ()
    result = soak(args.tours, progress=Path(args.json_out) if args.json_out else None, extra=extra)
    text, ok = report(result)
    print(text)
    if args.json_out:
        Path(args.json_out).write_text(json.dumps(result, indent=2))
    print("soak: " + ("within the targets" if ok else "OUTSIDE the targets"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
