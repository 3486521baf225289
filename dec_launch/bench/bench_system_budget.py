"""Benchmark: the system budget. Runs the simulated tour (tour_sim: two exhibits, walked to and back to the
start) and reports, per node and in total, CPU (user + system, children included, as cores averaged over
the tour) and peak resident memory. Every node the profile starts appears, so modules added later join the
table by themselves.

Beside each node runs its floor: an empty rclpy lifecycle node with the same subscriptions (topics, types
and QoS read from the live graph) and callbacks that do nothing, spun the same way (dec_common's
DecExecutor). Its CPU is what the middleware alone costs for that node's inputs on this machine, its RSS what
an rclpy process costs before any module code. The subscriptions are read from the graph once, when the
window opens: a node that subscribes only during goals (OnDemandSubscription) gets a floor with them if a
goal runs at that moment, so its floor can exceed its own average (each floor's topics are in the JSON).
The table puts each node's floor beside its target; a node over its target but near its floor is bound by
the middleware, not by its own work.

Peak RSS summed over the nodes counts the shared libraries (Python, rclpy, the DDS) once per process; the
proportional set size (PSS, shared pages split between their users) is reported beside it as the memory the
system really holds.

Run alone: ``./dec python dec_launch/bench/bench_system_budget.py [--profile tour_sim] [--json-out F]``.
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
from typing import Optional

import yaml

from dec_common.paths import config_dir

CLOCK_TICKS = os.sysconf("SC_CLK_TCK")
PAGE = os.sysconf("SC_PAGE_SIZE")
TARGETS_CORES = {"gesture_execution": 0.03, "text_to_speech": 0.03, "animate_behavior": 0.03,
                 "overt_attention": 0.08, "naoqi_bridge": 0.30,
                 # navigation: under 15 % of a core each while driving, so less over a tour that also stands
                 "localization": 0.15, "navigator": 0.15, "map_server": 0.02}
#: the actuator system (the modules of tour_sim before perception, speech and conversation joined it)
ACTUATOR_NODES = ("naoqi_bridge", "animate_behavior", "gesture_execution", "saliency_node", "overt_attention",
                  "text_to_speech", "behavior_controller")
TOTAL_CORES_TARGET = 0.7          # the actuator system
TOTAL_RSS_TARGET_MB = 900.0       # the actuator system
WHOLE_CORES_TARGET = 1.5          # every module of the tour
WHOLE_RSS_TARGET_MB = 3000.0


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


def children_by_node(parent: int) -> dict[str, int]:
    """Node name (from ``__node:=``) -> pid, for the launcher's child processes."""
    out = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
            ppid = int(stat.rsplit(")", 1)[1].split()[1])
            if ppid != parent:
                continue
            args = (entry / "cmdline").read_bytes().split(b"\0")
        except (OSError, ValueError):
            continue
        for arg in args:
            if arg.startswith(b"__node:="):
                out[arg.decode()[len("__node:="):]] = int(entry.name)
    return out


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


# ---------------------------------------------------------------------- the floor node
def floor_node(name: str, subscriptions_json: str) -> None:
    """An empty lifecycle node with the given subscriptions, spun as every pepper-tour node is."""
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    from dec_common.executor import DecExecutor
    from dec_common.messages import get_interface

    subscriptions = json.loads(subscriptions_json)

    class FloorNode(LifecycleNode):
        def on_activate(self, state):
            self.subs = []
            for topic, type_name, reliable, transient, depth in subscriptions:
                qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=max(1, depth),
                                 reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
                                 durability=(DurabilityPolicy.TRANSIENT_LOCAL if transient
                                             else DurabilityPolicy.VOLATILE))
                self.subs.append(self.create_subscription(get_interface(type_name), topic, lambda m: None, qos))
            return TransitionCallbackReturn.SUCCESS

    rclpy.init()
    node = FloorNode(name)
    node.trigger_configure()
    node.trigger_activate()
    executor = DecExecutor()
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def graph_subscriptions(node_names: list[str], settle: float = 6.0) -> dict[str, list]:
    """Each node's subscriptions from the live graph: [topic, type, reliable, transient_local, depth]."""
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy

    from dec_launch.graph import CliNode

    out: dict[str, list] = {}
    with CliNode("budget_probe") as cli:
        cli.settle(settle)
        for name in node_names:
            subs = []
            try:
                topics = cli.node.get_subscriber_names_and_types_by_node(name, "/")
            except Exception:
                topics = []
            for topic, types in topics:
                if "/_action/" in topic or topic.endswith(("/transition_event", "/parameter_events")) or \
                        topic == "/parameter_events":
                    continue
                infos = [i for i in cli.node.get_subscriptions_info_by_topic(topic) if i.node_name == name]
                qos = infos[0].qos_profile if infos else None
                subs.append([topic, types[0],
                             qos is None or qos.reliability == ReliabilityPolicy.RELIABLE,
                             qos is not None and qos.durability == DurabilityPolicy.TRANSIENT_LOCAL,
                             int(qos.depth) if qos is not None and qos.depth else 10])
            out[name] = subs
    return out


# ---------------------------------------------------------------------- the tour
def run_tour(profile: str, duration: float, sample_period: float = 0.5) -> dict:
    """Launch the profile, measure from 'all nodes up' to its end; the floors run beside it."""
    with tempfile.TemporaryDirectory() as tmp:
        env_kb = yaml.safe_load((config_dir() / "tour" / "dec_environment.yaml").read_text())
        env_kb["tour_specification"] = [1, 2, 4]
        kb = Path(tmp) / "env.yaml"
        kb.write_text(yaml.safe_dump(env_kb))
        launcher = subprocess.Popen(
            [sys.executable, "-m", "dec_launch.cli", "launch", profile, "--quiet", "--run-dir",
             str(Path(tmp) / "run"), "--set", f"behavior_controller.environment_knowledge_base={kb}",
             "--duration", str(duration)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        up = threading.Event()
        output: list[str] = []

        def read() -> None:
            for line in launcher.stdout:
                output.append(line)
                if "nodes up" in line:
                    up.set()

        threading.Thread(target=read, daemon=True).start()
        nodes: dict[str, Tracked] = {}
        floors: dict[str, Tracked] = {}
        floor_procs: dict[str, subprocess.Popen] = {}
        floor_subs: dict[str, list] = {}
        try:
            if not up.wait(120):
                raise RuntimeError("the profile did not come up: " + "".join(output)[-2000:])
            t_open = time.monotonic()
            for name, pid in children_by_node(launcher.pid).items():
                nodes.setdefault(name, Tracked()).sample(pid, window_open=True)
            floor_subs = graph_subscriptions(sorted(nodes))
            for name, subs in floor_subs.items():
                floor_procs[name] = subprocess.Popen([sys.executable, __file__, "--floor-node", f"floor_{name}",
                                                      json.dumps(subs)])
            time.sleep(2.0)   # floors import and subscribe before their window opens
            for name, proc in floor_procs.items():
                floors.setdefault(name, Tracked()).sample(proc.pid, window_open=True)
            t_floor = time.monotonic()
            while launcher.poll() is None:
                for name, pid in children_by_node(launcher.pid).items():
                    nodes.setdefault(name, Tracked()).sample(pid, window_open=True)
                for name, proc in floor_procs.items():
                    floors[name].sample(proc.pid, window_open=True)
                time.sleep(sample_period)
            t_close = time.monotonic()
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
            raise RuntimeError(f"the tour ended with exit {launcher.returncode}: " + "".join(output)[-2000:])
        window, floor_window = t_close - t_open, t_close - t_floor
        return {
            "window_s": window,
            "nodes": {n: {"cores": t.cpu() / window, "cpu_s": t.cpu(), "peak_rss_mb": t.peak_mb,
                          "peak_pss_mb": t.peak_pss_mb} for n, t in sorted(nodes.items())},
            "floors": {n: {"cores": t.cpu() / floor_window, "peak_rss_mb": t.peak_mb, "peak_pss_mb": t.peak_pss_mb,
                           "subscriptions": [sub[0] for sub in floor_subs.get(n, [])]}
                       for n, t in sorted(floors.items())},
        }


def results(budget: dict) -> list[dict]:
    rows = []
    total_cores = sum(n["cores"] for n in budget["nodes"].values())
    total_rss = sum(n["peak_rss_mb"] for n in budget["nodes"].values())
    floor_cores = sum(f["cores"] for f in budget["floors"].values())
    actuators = [n for name, n in budget["nodes"].items() if name in ACTUATOR_NODES]
    act_cores, act_rss = sum(n["cores"] for n in actuators), sum(n["peak_rss_mb"] for n in actuators)
    rows.append({"name": "system budget: the actuator system's CPU (bridge, animation, gestures, attention, "
                 "speech synthesis, mission)", "value": act_cores, "unit": "cores",
                 "target": f"< {TOTAL_CORES_TARGET}", "ok": bool(act_cores < TOTAL_CORES_TARGET)})
    rows.append({"name": "system budget: the actuator system's peak RSS (sum of its nodes)", "value": act_rss,
                 "unit": "MB", "target": f"< {TOTAL_RSS_TARGET_MB:.0f}", "ok": bool(act_rss < TOTAL_RSS_TARGET_MB)})
    rows.append({"name": "system budget: whole tour_sim CPU", "value": total_cores, "unit": "cores",
                 "target": f"< {WHOLE_CORES_TARGET}", "ok": bool(total_cores < WHOLE_CORES_TARGET)})
    rows.append({"name": "system budget: whole tour_sim peak RSS (sum of nodes)", "value": total_rss, "unit": "MB",
                 "target": f"< {WHOLE_RSS_TARGET_MB:.0f}", "ok": bool(total_rss < WHOLE_RSS_TARGET_MB)})
    rows.append({"name": "system budget: whole tour_sim PSS (shared pages split)",
                 "value": sum(n.get("peak_pss_mb", 0.0) for n in budget["nodes"].values()), "unit": "MB",
                 "target": "-", "ok": True})
    rows.append({"name": "system budget: middleware floor, all nodes' empty twins", "value": floor_cores,
                 "unit": "cores", "target": "-", "ok": True})
    rows.append({"name": "system budget: middleware floor, all nodes' empty twins peak RSS",
                 "value": sum(f["peak_rss_mb"] for f in budget["floors"].values()), "unit": "MB",
                 "target": "-", "ok": True})
    for name, node in budget["nodes"].items():
        target = TARGETS_CORES.get(name)
        rows.append({"name": f"system budget: {name} CPU", "value": node["cores"], "unit": "cores",
                     "target": f"< {target}" if target else "-", "ok": bool(target is None or node["cores"] < target)})
        rows.append({"name": f"system budget: {name} peak RSS", "value": node["peak_rss_mb"], "unit": "MB",
                     "target": "-", "ok": True})
        floor = budget["floors"].get(name)
        if floor:
            rows.append({"name": f"system budget: {name} floor (empty node, same subscriptions) CPU",
                         "value": floor["cores"], "unit": "cores", "target": "-", "ok": True})
    return rows


def table(budget: dict) -> str:
    """Per node: cores, its floor (empty twin) and target side by side, peak RSS (floor RSS) and PSS."""
    nan = float("nan")
    lines = [f"tour window {budget['window_s']:.0f} s",
             f"{'node':<26} {'cores':>7} {'floor':>7} {'target':>7} {'peak MB':>8} {'floor MB':>8} {'PSS MB':>7}"]
    for name, node in budget["nodes"].items():
        floor = budget["floors"].get(name, {})
        target = TARGETS_CORES.get(name)
        lines.append(f"{name:<26} {node['cores']:7.3f} {floor.get('cores', nan):7.3f} "
                     f"{(f'< {target:.2f}' if target else '-'):>7} {node['peak_rss_mb']:8.0f} "
                     f"{floor.get('peak_rss_mb', nan):8.0f} {node.get('peak_pss_mb', nan):7.0f}")
    nodes, floors = budget["nodes"].values(), budget["floors"].values()
    lines.append(f"{'total':<26} {sum(n['cores'] for n in nodes):7.3f} {sum(f['cores'] for f in floors):7.3f} "
                 f"{f'< {WHOLE_CORES_TARGET}':>7} {sum(n['peak_rss_mb'] for n in nodes):8.0f} "
                 f"{sum(f['peak_rss_mb'] for f in floors):8.0f} {sum(n.get('peak_pss_mb', 0.0) for n in nodes):7.0f}")
    lines.append(f"(whole tour: < {WHOLE_CORES_TARGET} cores, < {WHOLE_RSS_TARGET_MB:.0f} MB summed; the actuator "
                 f"system: < {TOTAL_CORES_TARGET} cores, < {TOTAL_RSS_TARGET_MB:.0f} MB; 'floor' = an empty "
                 "lifecycle node with the same subscriptions: the middleware's share of each figure)")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", default="tour_sim")
    parser.add_argument("--duration", type=float, default=420.0, help="longest tour (s)")
    parser.add_argument("--json-out", default="", help="also write the per-node figures here")
    args = parser.parse_args()
    budget = run_tour(args.profile, args.duration)
    print(table(budget), file=sys.stderr)
    if args.json_out:
        Path(args.json_out).write_text(json.dumps(budget, indent=2))
    print(json.dumps(results(budget)))


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--floor-node":
        floor_node(sys.argv[2], sys.argv[3])
    else:
        main()
