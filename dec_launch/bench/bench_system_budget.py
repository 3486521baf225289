"""Benchmark: the system budget. Runs the simulated tour (tour_sim: two exhibits, walked to and back to the
start) and reports, per node and in total, CPU (user + system, children included, as cores averaged over
the tour) and peak resident memory. Every node the profile starts appears, so modules added later join the
table by themselves.

Before the tour an idle window measures the same nodes with nothing to do: the profile up without the nodes
that end its launch (the mission, which hands out every goal), from a few seconds after 'all nodes up'. The
targets for nodes with no active goal (gestures, speech synthesis, animation: under 3 % of a core) are read
there; the attention controller's and the simulator's hold in both windows.

Beside each node runs its floor: an empty rclpy lifecycle node with the same subscriptions (topics, types
and QoS read from the live graph) and callbacks that do nothing, and the same publications (each published
topic's type and QoS from the graph, one message of it sampled live and published, as a pre-built message,
at the topic's measured rate), spun the same way (dec_common.floor_node). The twins publish on mirror
topics (/floor_mirror/...), which the twins of the subscribing nodes read, so a publishing twin has the
readers its node has and the real nodes neither receive stale samples nor pay for delivering to twins.
Its CPU is what the middleware alone costs for that node's inputs and outputs on this machine (for the
simulator: publishing ~1.5 MB of colour, depth and camera info per frame at 15 fps, joint states at 50 Hz,
laser, odometry, tf and audio), its RSS what an rclpy process costs before any module code. The endpoints
are read from the graph once, when the window opens: a node that subscribes only during goals
(OnDemandSubscription) gets a floor with them if a goal runs at that moment, so its floor can exceed its
own average; a topic published only on events (nothing received in the few seconds sampled) has no twin
publisher (each floor's topics and publication rates are in the JSON). The table puts each node's floor
beside its target; a node over its target but near its floor is bound by the middleware, not by its own
work.

Peak RSS summed over the nodes counts the shared libraries (Python, rclpy, the DDS) once per process; the
proportional set size (PSS, shared pages split between their users) is reported beside it as the memory the
system really holds.

Run alone: ``./dec python dec_launch/bench/bench_system_budget.py [--profile tour_sim] [--idle 30]
[--json-out F]``.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Optional

import yaml

from dec_common.floor_node import MIRROR, floor_command, node_subscriptions
from dec_common.paths import config_dir
from dec_common.process_stats import node_pids

BENCH_TIMEOUT_S = 1200   # an idle window, then the tour, each with its start-up (and one retry)
CLOCK_TICKS = os.sysconf("SC_CLK_TCK")
PAGE = os.sysconf("SC_PAGE_SIZE")
#: in the tour: the attention controller and the simulator (camera 15 fps, depth on) busy or not; navigation
#: under 15 % of a core each while driving, so less over a tour that also stands
TARGETS_CORES = {"overt_attention": 0.08, "naoqi_bridge": 0.30,
                 "localization": 0.15, "navigator": 0.15, "map_server": 0.02}
#: with no active goal (the idle window): waiting nodes cost almost nothing
IDLE_TARGETS_CORES = {"gesture_execution": 0.03, "text_to_speech": 0.03, "animate_behavior": 0.03,
                      "overt_attention": 0.08, "naoqi_bridge": 0.30}
#: the actuator system (the modules of tour_sim before perception, speech and conversation joined it)
ACTUATOR_NODES = ("naoqi_bridge", "animate_behavior", "gesture_execution", "saliency_node", "overt_attention",
                  "text_to_speech", "behavior_controller")
TOTAL_CORES_TARGET = 0.7          # the actuator system
TOTAL_RSS_TARGET_MB = 900.0       # the actuator system
WHOLE_CORES_TARGET = 1.5          # every module of the tour
WHOLE_RSS_TARGET_MB = 3000.0
FLOOR = "floor (empty twin: same subscriptions and publications)"


# ---------------------------------------------------------------------- /proc sampling
def cpu_seconds(pid: int) -> Optional[float]:
    """utime + stime of a process and its waited-for children (s), None when it is gone."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return sum(int(fields[i]) for i in (11, 12, 13, 14)) / CLOCK_TICKS


def rss_mb(pid: int) -> tuple[Optional[float], Optional[float]]:
    """(current, peak) resident memory (MB)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return None, None
    values = {}
    for line in status.splitlines():
        key, _, rest = line.partition(":")
        if key in ("VmRSS", "VmHWM"):
            values[key] = int(rest.split()[0]) / 1024.0
    return values.get("VmRSS"), values.get("VmHWM")


def pss_mb(pid: int) -> Optional[float]:
    """Proportional set size (MB): private pages plus this process's share of shared ones."""
    try:
        for line in Path(f"/proc/{pid}/smaps_rollup").read_text().splitlines():
            if line.startswith("Pss:"):
                return int(line.split()[1]) / 1024.0
    except (OSError, ValueError, IndexError):
        pass
    return None



@dataclass
class Tracked:
    """CPU and memory of one name over a window, across restarts (each pid counted once)."""

    pids: dict[int, tuple[float, float]] = field(default_factory=dict)   # pid -> (cpu at start, last cpu)
    peak_mb: float = 0.0
    peak_pss_mb: float = 0.0

    def sample(self, pid: int, window_open: bool) -> None:
        cpu = cpu_seconds(pid)
        if cpu is None:
            return
        start, _ = self.pids.get(pid, (cpu if window_open else 0.0, cpu))
        self.pids[pid] = (start, cpu)
        _, peak = rss_mb(pid)
        if peak:
            self.peak_mb = max(self.peak_mb, peak)
        pss = pss_mb(pid)
        if pss:
            self.peak_pss_mb = max(self.peak_pss_mb, pss)

    def cpu(self) -> float:
        return sum(last - start for start, last in self.pids.values())


# ---------------------------------------------------------------------- the floors
def twin_publications(pubs: dict[str, list], rates: dict[str, float], publishers: dict[str, int],
                      samples: dict[str, bytes], folder: Path) -> dict[str, list]:
    """Each node's publications for its twin, on the mirror topics: [topic, type, reliable, transient_local,
    depth, rate_hz, sample_file]. A topic's measured rate is split evenly between its publishers (one
    node each, but /tf); a topic nothing was received on (an event that did not happen while sampling) is
    left out, and so is a volatile one without a rate."""
    from dec_common.floor_node import mirrored

    files: dict[str, Path] = {}
    out: dict[str, list] = {}
    for name, endpoints in pubs.items():
        out[name] = []
        for topic, type_name, reliable, transient, depth in endpoints:
            rate = rates.get(topic, 0.0) / max(1, publishers.get(topic, 1))
            if topic not in samples or not (rate > 0 or transient):
                continue
            if topic not in files:
                files[topic] = folder / f"sample_{len(files)}.bin"
                files[topic].write_bytes(samples[topic])
            out[name].append([mirrored(topic), type_name, reliable, transient, depth, round(rate, 2),
                              str(files[topic])])
    return out


def twin_subscriptions(subs: dict[str, list], mirrored_topics: set[str]) -> dict[str, list]:
    """Each node's subscriptions for its twin: a topic that a twin publishes is read from its mirror."""
    from dec_common.floor_node import mirrored

    return {name: [[mirrored(s[0]) if s[0] in mirrored_topics else s[0], *s[1:]] for s in endpoints]
            for name, endpoints in subs.items()}


def _announced(node, name: str) -> bool:
    """Whether the graph shows the node's endpoints (every node publishes at least /rosout)."""
    try:
        return bool(node.get_publisher_names_and_types_by_node(name, "/"))
    except Exception:     # not discovered yet
        return False


def graph_floors(node_names: list[str], folder: Path, settle: float = 6.0,
                 sample_s: float = 4.0) -> dict[str, tuple[list, list]]:
    """Each node's twin endpoints, (subscriptions, publications), from the live graph; the published
    topics' rates and one message of each are sampled for ``sample_s`` seconds."""
    from dec_common.floor_node import TopicSampler, node_publications
    from dec_launch.graph import CliNode

    with CliNode("budget_probe") as cli:
        # every node with its endpoints (a loaded machine announces them late), then a quiet graph
        cli.settle(60.0, until=lambda: all(_announced(cli.node, name) for name in node_names))
        cli.settle(settle)
        subs = {name: node_subscriptions(cli.node, name) for name in node_names}
        pubs = {name: node_publications(cli.node, name) for name in node_names}
        topics = {p[0]: p for endpoints in pubs.values() for p in endpoints}
        publishers = {topic: len(cli.node.get_publishers_info_by_topic(topic)) for topic in topics}
        sampler = TopicSampler(cli.node, list(topics.values()))
        time.sleep(1.5)        # discovery, and the latched samples
        sampler.restart()
        time.sleep(sample_s)
        rates, samples = sampler.rates(), dict(sampler.samples)
        sampler.close()
    twin_pubs = twin_publications(pubs, rates, publishers, samples, folder)
    mirrored_topics = {p[0][len(MIRROR):] for endpoints in twin_pubs.values() for p in endpoints}
    twin_subs = twin_subscriptions(subs, mirrored_topics)
    return {name: (twin_subs[name], twin_pubs[name]) for name in node_names}


# ---------------------------------------------------------------------- the phases
class NotUp(RuntimeError):
    """The profile's launch failed before all its nodes were up (on a loaded machine: a slow configure)."""


def retried(phase: Callable[[], dict]) -> dict:
    """Run a phase, once more if its launch did not come up (the figures are of one complete run)."""
    try:
        return phase()
    except NotUp as exc:
        print(f"retrying once: {str(exc)[:300]}", file=sys.stderr)
        return phase()


def idle_profile(profile: str, folder: Path) -> Path:
    """The profile without the nodes that end the launch (the mission, which hands out every goal): the
    system up with nothing asked of it. Written as a profile file of its own, includes resolved."""
    from dec_launch.profile import load_profile

    keys = ("name", "package", "executable", "namespace", "params_files", "parameters", "remappings", "env",
            "arguments", "managed", "respawn", "max_respawns", "respawn_delay", "order", "exit_ok",
            "startup_timeout")
    nodes = [{key: getattr(spec, key) for key in keys} for spec in load_profile(profile).nodes
             if not spec.ends_launch]
    path = folder / f"{profile}_idle.yaml"
    path.write_text(yaml.safe_dump({"description": f"{profile} without its mission (idle window)",
                                    "nodes": nodes}))
    return path


def run_phase(profile: str, duration: float, launch_args: list[str], settle: float = 0.0,
              sample_period: float = 0.5) -> dict:
    """Launch a profile and measure its nodes from 'all nodes up' (plus ``settle`` s) to its end (the
    duration reached or the node that ends the launch done: the shutdown after it is left out); the
    floors run beside them, their subscriptions read from the graph when the window opens."""
    with tempfile.TemporaryDirectory() as tmp:
        launcher = subprocess.Popen(
            [sys.executable, "-m", "dec_launch.cli", "launch", profile, "--quiet", "--run-dir",
             str(Path(tmp) / "run"), "--duration", str(duration), "--transition-timeout", "60", *launch_args],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        up, ending = threading.Event(), threading.Event()
        output: list[str] = []

        def read() -> None:
            for line in launcher.stdout:
                output.append(line)
                if "nodes up" in line:
                    up.set()
                if ("duration of" in line and "reached" in line) or "ends the launch" in line:
                    ending.set()   # the nodes' shutdown that follows is not part of the window

        threading.Thread(target=read, daemon=True).start()
        nodes: dict[str, Tracked] = {}
        floors: dict[str, Tracked] = {}
        floor_procs: dict[str, subprocess.Popen] = {}
        floor_endpoints: dict[str, tuple[list, list]] = {}
        try:
            deadline = time.monotonic() + 180.0
            while not up.wait(1.0):
                if launcher.poll() is not None or time.monotonic() > deadline:
                    failed = [line for line in output if "FAILED" in line or "died" in line]
                    raise NotUp(f"{profile} did not come up: " + "".join(failed or output[-20:])[-2000:])
            time.sleep(settle)     # start-up work (caches, compiled kernels, indexes) is not idle time
            t_open = time.monotonic()
            for name, pid in node_pids(launcher.pid).items():
                nodes.setdefault(name, Tracked()).sample(pid, window_open=True)
            floor_endpoints = graph_floors(sorted(nodes), Path(tmp))
            for name, (subs, pubs) in floor_endpoints.items():
                floor_procs[name] = subprocess.Popen(floor_command(f"floor_{name}", subs, pubs))
            time.sleep(3.0)   # floors import, subscribe and find their readers before their window opens
            for name, proc in floor_procs.items():
                floors.setdefault(name, Tracked()).sample(proc.pid, window_open=True)
            t_floor = time.monotonic()
            while True:
                closing = launcher.poll() is not None or ending.is_set()
                for name, pid in node_pids(launcher.pid).items():
                    nodes.setdefault(name, Tracked()).sample(pid, window_open=True)
                for name, proc in floor_procs.items():
                    floors[name].sample(proc.pid, window_open=True)
                if closing:
                    break
                time.sleep(sample_period)
            t_close = time.monotonic()
            launcher.wait(180)
        finally:
            for proc in floor_procs.values():
                proc.terminate()
            for proc in floor_procs.values():
                try:
                    proc.wait(10)
                except subprocess.TimeoutExpired:
                    proc.kill()
            if launcher.poll() is None:
                launcher.terminate()
                launcher.wait(60)
        if launcher.returncode != 0:
            raise RuntimeError(f"{profile} ended with exit {launcher.returncode}: " + "".join(output)[-2000:])
        window, floor_window = t_close - t_open, t_close - t_floor
        return {
            "window_s": window,
            "nodes": {n: {"cores": t.cpu() / window, "cpu_s": t.cpu(), "peak_rss_mb": t.peak_mb,
                          "peak_pss_mb": t.peak_pss_mb} for n, t in sorted(nodes.items())},
            "floors": {n: {"cores": t.cpu() / floor_window, "peak_rss_mb": t.peak_mb, "peak_pss_mb": t.peak_pss_mb,
                           "subscriptions": [sub[0] for sub in floor_endpoints.get(n, ([], []))[0]],
                           "publications": {pub[0][len(MIRROR):]: pub[5]
                                            for pub in floor_endpoints.get(n, ([], []))[1]}}
                       for n, t in sorted(floors.items())},
        }


def run_tour(profile: str, duration: float) -> dict:
    """The simulated tour (three exhibits) from 'all nodes up' to the mission's end."""
    with tempfile.TemporaryDirectory() as tmp:
        env_kb = yaml.safe_load((config_dir() / "tour" / "dec_environment.yaml").read_text())
        env_kb["tour_specification"] = [1, 2, 4]
        kb = Path(tmp) / "env.yaml"
        kb.write_text(yaml.safe_dump(env_kb))
        return run_phase(profile, duration, ["--set", f"behavior_controller.environment_knowledge_base={kb}"])


def run_idle(profile: str, duration: float, settle: float) -> dict:
    """The profile up without its mission: every node waits for a goal that never comes."""
    with tempfile.TemporaryDirectory() as tmp:
        return run_phase(str(idle_profile(profile, Path(tmp))), duration + settle + 10.0, [], settle=settle)


def mb(value: Optional[float]) -> float:
    return float("nan") if value is None else value


def results(budget: dict, idle: Optional[dict] = None) -> list[dict]:
    rows = []
    nodes, floors = budget["nodes"], budget["floors"]
    total_cores = sum(n["cores"] for n in nodes.values())
    total_rss = sum(n["peak_rss_mb"] for n in nodes.values())
    floor_cores = sum(f["cores"] for f in floors.values())
    actuators = [name for name in nodes if name in ACTUATOR_NODES]
    act_cores = sum(nodes[n]["cores"] for n in actuators)
    act_rss = sum(nodes[n]["peak_rss_mb"] for n in actuators)
    act_floor_rss = sum(floors[n]["peak_rss_mb"] for n in actuators if n in floors)
    rows.append({"name": "system budget: the actuator system's CPU (bridge, animation, gestures, attention, "
                 "speech synthesis, mission)", "value": act_cores, "unit": "cores",
                 "target": f"< {TOTAL_CORES_TARGET}", "ok": bool(act_cores < TOTAL_CORES_TARGET)})
    rows.append({"name": "system budget: the actuator system's peak RSS (sum of its nodes)", "value": act_rss,
                 "unit": "MB", "target": f"< {TOTAL_RSS_TARGET_MB:.0f}", "ok": bool(act_rss < TOTAL_RSS_TARGET_MB)})
    rows.append({"name": "system budget: the actuator system's floor RSS (its nodes' empty twins: rclpy and the "
                 "DDS per process)", "value": act_floor_rss, "unit": "MB", "target": "-", "ok": True})
    rows.append({"name": "system budget: the actuator system's RSS above its floor (sum of node minus twin)",
                 "value": act_rss - act_floor_rss, "unit": "MB", "target": "-", "ok": True})
    rows.append({"name": "system budget: the actuator system's PSS (shared pages split)",
                 "value": sum(nodes[n].get("peak_pss_mb", 0.0) for n in actuators), "unit": "MB",
                 "target": "-", "ok": True})
    rows.append({"name": "system budget: whole tour_sim CPU", "value": total_cores, "unit": "cores",
                 "target": f"< {WHOLE_CORES_TARGET}", "ok": bool(total_cores < WHOLE_CORES_TARGET)})
    rows.append({"name": "system budget: whole tour_sim peak RSS (sum of nodes)", "value": total_rss, "unit": "MB",
                 "target": f"< {WHOLE_RSS_TARGET_MB:.0f}", "ok": bool(total_rss < WHOLE_RSS_TARGET_MB)})
    rows.append({"name": "system budget: whole tour_sim PSS (shared pages split)",
                 "value": sum(n.get("peak_pss_mb", 0.0) for n in nodes.values()), "unit": "MB",
                 "target": "-", "ok": True})
    rows.append({"name": "system budget: middleware floor, all nodes' empty twins", "value": floor_cores,
                 "unit": "cores", "target": "-", "ok": True})
    rows.append({"name": "system budget: middleware floor, all nodes' empty twins peak RSS",
                 "value": sum(f["peak_rss_mb"] for f in floors.values()), "unit": "MB",
                 "target": "-", "ok": True})
    if idle:
        rows.append({"name": "system budget: idle (no mission) whole system CPU",
                     "value": sum(n["cores"] for n in idle["nodes"].values()), "unit": "cores", "target": "-",
                     "ok": True})
    for name, node in nodes.items():
        target = TARGETS_CORES.get(name)
        floor = floors.get(name)
        rows.append({"name": f"system budget: {name} CPU (tour)", "value": node["cores"], "unit": "cores",
                     "target": f"< {target}" if target else "-", "ok": bool(target is None or node["cores"] < target)})
        if floor:
            rows.append({"name": f"system budget: {name} {FLOOR} CPU (tour)",
                         "value": floor["cores"], "unit": "cores", "target": "-", "ok": True})
        idle_node = (idle or {}).get("nodes", {}).get(name)
        if idle_node:
            idle_target = IDLE_TARGETS_CORES.get(name)
            rows.append({"name": f"system budget: {name} CPU idle (up, no goal)", "value": idle_node["cores"],
                         "unit": "cores", "target": f"< {idle_target}" if idle_target else "-",
                         "ok": bool(idle_target is None or idle_node["cores"] < idle_target)})
            idle_floor = idle["floors"].get(name)
            if idle_floor:
                rows.append({"name": f"system budget: {name} {FLOOR} CPU idle",
                             "value": idle_floor["cores"], "unit": "cores", "target": "-", "ok": True})
        rows.append({"name": f"system budget: {name} peak RSS", "value": node["peak_rss_mb"], "unit": "MB",
                     "target": "-", "ok": True})
        if floor:
            rows.append({"name": f"system budget: {name} peak RSS above its empty twin ({floor['peak_rss_mb']:.0f} MB)",
                         "value": node["peak_rss_mb"] - floor["peak_rss_mb"], "unit": "MB", "target": "-",
                         "ok": True})
        rows.append({"name": f"system budget: {name} PSS", "value": node.get("peak_pss_mb", 0.0), "unit": "MB",
                     "target": "-", "ok": True})
    return rows


def table(budget: dict, idle: Optional[dict] = None) -> str:
    """Per node: cores in the tour and idle, each beside its floor (empty twin) and target; peak RSS beside
    the twin's and the difference; PSS beside the twin's."""
    nan = float("nan")
    idle_nodes, idle_floors = (idle or {}).get("nodes", {}), (idle or {}).get("floors", {})
    lines = [f"tour window {budget['window_s']:.0f} s" + (f", idle window {idle['window_s']:.0f} s" if idle else ""),
             f"{'node':<22} {'tour':>6} {'floor':>6} {'target':>7} {'idle':>6} {'floor':>6} {'target':>7} "
             f"{'RSS MB':>7} {'twin':>5} {'own':>5} {'PSS MB':>7} {'twin':>5}"]

    def cell(value: Optional[float], fmt: str, width: int) -> str:
        return f"{value:{width}{fmt}}" if value is not None else f"{'-':>{width}}"

    for name, node in budget["nodes"].items():
        floor = budget["floors"].get(name, {})
        target, idle_target = TARGETS_CORES.get(name), IDLE_TARGETS_CORES.get(name)
        twin_rss = floor.get("peak_rss_mb")
        lines.append(
            f"{name:<22} {node['cores']:6.3f} {cell(floor.get('cores'), '.3f', 6)} "
            f"{(f'< {target:.2f}' if target else '-'):>7} {cell(idle_nodes.get(name, {}).get('cores'), '.3f', 6)} "
            f"{cell(idle_floors.get(name, {}).get('cores'), '.3f', 6)} "
            f"{(f'< {idle_target:.2f}' if idle_target else '-'):>7} {node['peak_rss_mb']:7.0f} "
            f"{cell(twin_rss, '.0f', 5)} {cell(node['peak_rss_mb'] - twin_rss if twin_rss else None, '.0f', 5)} "
            f"{node.get('peak_pss_mb', nan):7.0f} {cell(floor.get('peak_pss_mb'), '.0f', 5)}")
    nodes, floors = budget["nodes"].values(), budget["floors"].values()
    total_rss, floor_rss = sum(n["peak_rss_mb"] for n in nodes), sum(f["peak_rss_mb"] for f in floors)
    lines.append(
        f"{'total':<22} {sum(n['cores'] for n in nodes):6.3f} {sum(f['cores'] for f in floors):6.3f} "
        f"{f'< {WHOLE_CORES_TARGET}':>7} {sum(n['cores'] for n in idle_nodes.values()):6.3f} "
        f"{sum(f['cores'] for f in idle_floors.values()):6.3f} {'-':>7} {total_rss:7.0f} {floor_rss:5.0f} "
        f"{total_rss - floor_rss:5.0f} {sum(n.get('peak_pss_mb', 0.0) for n in nodes):7.0f} "
        f"{sum(f.get('peak_pss_mb', 0.0) for f in floors):5.0f}")
    lines.append(f"(whole tour: < {WHOLE_CORES_TARGET} cores, < {WHOLE_RSS_TARGET_MB:.0f} MB summed; the actuator "
                 f"system: < {TOTAL_CORES_TARGET} cores, < {TOTAL_RSS_TARGET_MB:.0f} MB; 'floor'/'twin' = an empty "
                 "lifecycle node with the same subscriptions and publications: the middleware's share of each "
                 "figure; 'own' = RSS "
                 "minus the twin's; 'idle' = the profile up without its mission)")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", default="tour_sim")
    parser.add_argument("--duration", type=float, default=420.0, help="longest tour (s)")
    parser.add_argument("--idle", type=float, default=30.0, help="idle window (s; 0: no idle phase)")
    parser.add_argument("--idle-settle", type=float, default=10.0,
                        help="seconds after 'all nodes up' before the idle window opens")
    parser.add_argument("--json-out", default="", help="also write the per-node figures here")
    args = parser.parse_args()
    idle = retried(lambda: run_idle(args.profile, args.idle, args.idle_settle)) if args.idle > 0 else None
    budget = retried(lambda: run_tour(args.profile, args.duration))
    print(table(budget, idle), file=sys.stderr)
    if args.json_out:
        Path(args.json_out).write_text(json.dumps({"tour": budget, "idle": idle}, indent=2))
    print(json.dumps(results(budget, idle)))


if __name__ == "__main__":
    main()
