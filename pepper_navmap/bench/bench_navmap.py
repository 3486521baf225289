"""Benchmark: planning time (230 x 170 and 1000 x 1000 cells), path length against the shortest 8-connected
grid path at the same clearance, and random goals in the simulator (bridge with odometry drift, map
server, localization, navigator; the simulator runs in real time): goals reached, collisions (the
simulator's contact reports), localization error against the true pose, CPU of the localization and
navigator processes while driving. The figures are printed and written to the run folder
(navmap_bench.json, with the simulator's contacts.tsv when there were contacts).

    ./dec python pepper_navmap/bench/bench_navmap.py [--goals 50] [--no-sim]
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from dec_common.occupancy_map import OCCUPIED, OccupancyMap, load_map
from dec_common.paths import config_dir
from pepper_navmap.costmap import global_costmap
from pepper_navmap.evaluation import free_points, random_goals
from pepper_navmap.planner import GlobalPlanner, PlanningError, grid_shortest_length, warm_up

MAP = config_dir() / "maps" / "dec_exhibition.yaml"
BENCH_TIMEOUT_S = 2400   # tools/bench.py: 50 goals of about 25 s each


def result(name, value, unit, target, ok):
    return {"name": name, "value": round(float(value), 3), "unit": unit, "target": target, "ok": bool(ok)}


def random_obstacles(rows: int, cols: int, seed: int, count: int) -> OccupancyMap:
    rng = np.random.default_rng(seed)
    grid = np.zeros((rows, cols), dtype=np.int16)
    grid[0, :] = grid[-1, :] = grid[:, 0] = grid[:, -1] = OCCUPIED
    for _ in range(count):
        r, c = rng.integers(0, rows), rng.integers(0, cols)
        grid[r:r + rng.integers(3, max(4, rows // 12)), c:c + rng.integers(3, max(4, cols // 12))] = OCCUPIED
    return OccupancyMap(grid, 0.05, (0.0, 0.0, 0.0))


def planning_benchmarks() -> list[dict]:
    out = []
    rng = np.random.default_rng(7)
    room = load_map(MAP)
    small = OccupancyMap(room.grid[5:175, 5:235].copy(), room.resolution, (0.25, 0.25, 0.0))   # 230 x 170
    for label, occupancy, target in (("230x170", small, 50.0), ("1000x1000", random_obstacles(1000, 1000, 3, 400),
                                                                 500.0)):
        planner = GlobalPlanner(global_costmap(occupancy))
        times, ratios = [], []
        points = free_points(planner, rng, 80)
        warm_up()
        # the farthest pair among the random points first: the worst case
        pts = np.array(points)
        d = np.hypot(*(pts[:, None, :] - pts[None, :, :]).transpose(2, 0, 1))
        i, j = np.unravel_index(np.argmax(d), d.shape)
        points = [points[i], points[j]] + points
        for s, g in zip(points[0::2], points[1::2]):
            try:
                plan = planner.plan(s, g)
            except PlanningError:
                continue
            times.append(plan.planning_time * 1000)
            if label == "230x170":
                sc = tuple(int(v) for v in planner.costmap.world_to_cell(*s))
                gc = tuple(int(v) for v in planner.costmap.world_to_cell(*g))
                same = planner.blocked | (planner.distance < plan.min_clearance - planner.costmap.resolution)
                best = grid_shortest_length(same, sc, gc) * planner.costmap.resolution
                if best > 0.5:
                    ratios.append(plan.length / best)
        out.append(result(f"plan {label} median", np.median(times), "ms", f"< {target:.0f}",
                          np.median(times) < target))
        p95 = np.percentile(times, 95)
        out.append(result(f"plan {label} p95", p95, "ms", f"< {target:.0f}", p95 < target))
        # the single slowest plan says more about the shared machine's scheduling than about the planner
        out.append(result(f"plan {label} max", np.max(times), "ms", "-", True))
        if ratios:
            out.append(result("path length / shortest grid path (worst)", max(ratios), "ratio", "<= 1.05",
                              max(ratios) <= 1.05))
    return out


def cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def sim_benchmark(n_goals: int, seed: int = 11) -> list[dict]:
    import rclpy  # noqa: F401
    from diagnostic_msgs.msg import DiagnosticStatus
    from nav_msgs.msg import Odometry

    from dec_common.calls import ActionCall, CallState, DecActionClient
    from dec_common.geometry import yaw_of, yaw_quaternion
    from dec_common.qos import RELIABLE_SENSOR_QOS
    from dec_common.testing import NodeProcess, RosHarness, bring_up, wait_for
    from dec_common.transforms import stamp_seconds
    from dec_interfaces.action import NavigateToPose
    from pepper_navmap.evaluation import PoseTrack, pose_error

    room = load_map(MAP)
    planner = GlobalPlanner(global_costmap(room))
    run_dir = Path(tempfile.mkdtemp(prefix="bench-navmap-"))
    bridge_args = ["-p", "camera_fps:=0.0", "-p", "scenario:=empty_room", "-p", f"output_dir:={run_dir}",
                   "-p", "odom_scale_error:=0.02", "-p", "odom_yaw_drift:=0.01", "-p", "odom_noise:=0.01"]
    procs = {
        "bridge": NodeProcess.module("naoqi_bridge.naoqi_bridge_node", ros_args=bridge_args),
        "map_server": NodeProcess.module("pepper_navmap.map_server_node"),
        "localization": NodeProcess.module("pepper_navmap.localization_node"),
        "navigator": NodeProcess.module("pepper_navmap.navigator_node"),
    }
    out = []
    try:
        with RosHarness() as harness:
            node = harness.make_node("bench_navmap")
            state = {"truth": None, "loc": None}
            track, estimates, contacts = PoseTrack(keep=1_000_000), [], []

            def on_truth(msg):
                state["truth"] = msg
                p = msg.pose.pose.position
                track.add(stamp_seconds(msg.header.stamp), p.x, p.y, yaw_of(msg.pose.pose.orientation))

            def on_loc(msg):
                state["loc"] = msg
                p = msg.pose.pose
                estimates.append((stamp_seconds(msg.header.stamp),
                                  (p.position.x, p.position.y, yaw_of(p.orientation))))
            node.create_subscription(Odometry, "/sim/robot_pose", on_truth, RELIABLE_SENSOR_QOS)
            node.create_subscription(Odometry, "/localization", on_loc, RELIABLE_SENSOR_QOS)
            node.create_subscription(DiagnosticStatus, "/sim/contacts", lambda m: contacts.append(m.message),
                                     RELIABLE_SENSOR_QOS)
            for name in ("/naoqi_bridge", "/map_server", "/localization", "/navigator"):
                bring_up(node, name)
            assert wait_for(lambda: state["loc"] is not None, 20.0), "no localization"
            client = DecActionClient(node, NavigateToPose, "/navigate_to_pose")
            reached, times, goals = 0, [], []
            cpu0 = {k: cpu_seconds(p.pid) for k, p in procs.items()}
            t_start = time.monotonic()
            for i, (x, y, theta) in enumerate(random_goals(planner, n_goals, seed)):
                goal = NavigateToPose.Goal()
                goal.pose.header.frame_id = "map"
                goal.pose.pose.position.x, goal.pose.pose.position.y = x, y
                q = yaw_quaternion(theta)
                goal.pose.pose.orientation.z, goal.pose.pose.orientation.w = q[2], q[3]
                t0 = time.monotonic()
                call = ActionCall(client, goal, server_timeout=10.0)
                done = call.state if wait_for(lambda c=call: c.poll().done, 180.0) else CallState.TIMEOUT
                # the true pose of the moment the goal ended (the newest message may be older on a loaded machine)
                done_at = time.time()
                wait_for(lambda: stamp_seconds(state["truth"].header.stamp) >= done_at, 10.0)
                truth = state["truth"].pose.pose
                d = math.hypot(truth.position.x - x, truth.position.y - y)
                dth = abs(math.remainder(yaw_of(truth.orientation) - theta, 2 * math.pi))
                ok = done is CallState.SUCCEEDED and d <= 0.15 + 0.05 and dth <= 0.15 + 0.05
                reached += ok
                times.append(time.monotonic() - t0)
                goals.append({"goal": [round(x, 3), round(y, 3), round(theta, 3)], "state": done.name, "ok": bool(ok),
                              "off_m": round(d, 3), "off_deg": round(math.degrees(dth), 2),
                              "seconds": round(times[-1], 1),
                              "message": call.error or getattr(call.result, "error_msg", "")})
                print(f"goal {i + 1}/{n_goals} ({x:.2f}, {y:.2f}, {theta:.2f}): {done.name}, off {d:.3f} m "
                      f"{math.degrees(dth):.1f} deg, {times[-1]:.1f} s", file=sys.stderr)
            driving = time.monotonic() - t_start
            cpu = {k: (cpu_seconds(p.pid) - cpu0[k]) / driving * 100 for k, p in procs.items()}
            stamps = [t for t, _ in estimates if track.at(t) is not None]
            err = np.array([pose_error(pose, track.at(t)) for t, pose in estimates if track.at(t) is not None])
            wait_for(lambda: False, 0.5)   # the last contact reports arrive
            for text in contacts:
                print(f"contact: {text}", file=sys.stderr)
            heading = np.degrees(err[:, 1])
            out += [result(f"sim goals reached ({n_goals})", 100.0 * reached / n_goals, "%", ">= 95",
                        reached >= 0.95 * n_goals),
                    result("sim contacts (walls and visitors)", len(contacts), "contacts", "0", not contacts),
                    result("localization error p99", np.percentile(err[:, 0], 99), "m", "< 0.10",
                           np.percentile(err[:, 0], 99) < 0.10),
                    result("localization error max", err[:, 0].max(), "m", "< 0.10", err[:, 0].max() < 0.10),
                    result("localization heading error p99", np.percentile(heading, 99), "deg", "< 3",
                           np.percentile(heading, 99) < 3.0),
                    result("localization heading error max", heading.max(), "deg", "< 3", heading.max() < 3.0),
                    result("localization estimates within 0.10 m and 3 deg",
                           100.0 * np.mean((err[:, 0] < 0.10) & (heading < 3.0)), "%", "-", True),
                    result("navigator CPU while driving", cpu["navigator"], "% core", "< 15", cpu["navigator"] < 15),
                    result("localization CPU while driving", cpu["localization"], "% core", "< 15",
                           cpu["localization"] < 15),
                    result("time per goal median", np.median(times), "s", "-", True)]
            worst = np.argsort(-(err[:, 0] / 0.10 + heading / 3.0))[:10]
            details = {"results": out, "goals": goals, "estimates": len(err),
                       "worst_estimates": [{"t": round(stamps[i] - stamps[0], 2), "error_m": round(err[i, 0], 3),
                                            "error_deg": round(heading[i], 2)} for i in worst],
                       "contacts": contacts}
            (run_dir / "navmap_bench.json").write_text(json.dumps(details, indent=1))
            print(f"figures written to {run_dir / 'navmap_bench.json'}", file=sys.stderr)
    finally:
        for p in procs.values():
            p.stop()
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--goals", type=int, default=int(os.environ.get("NAVMAP_BENCH_GOALS", "50")))
    parser.add_argument("--no-sim", action="store_true", help="planning figures only")
    args = parser.parse_args()
    results = planning_benchmarks()
    if not args.no_sim:
        results += sim_benchmark(args.goals)
    print(json.dumps(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
