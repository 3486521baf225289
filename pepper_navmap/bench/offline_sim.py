"""The navigation stack against the simulator's base and laser in simulated time (no ROS, no waiting).

The simulator's base (pepper_sim.base.BaseSim: walls stop it, odometry drifts) and laser
(pepper_sim.camera.laser_scan) are stepped at the physics rate; odometry comes at ``odom_rate``, scans at
``laser_rate`` and the navigator ticks at ``control_rate``, as over ROS. The localization follows the
node's logic (pepper_navmap.localization_node): every scan is matched at the odometry of its instant, the
published pose is map -> odom (from the last filter update) times the newest odometry. ``scan_delay``
stamps a scan later than the instant it was taken (a loaded bridge), ``odom_delay`` delivers odometry
late. Every published estimate is logged against the true pose of the same instant.

    ./dec python pepper_navmap/bench/offline_sim.py [--goals 50] [--seed 11] [--log run.tsv]
"""
from __future__ import annotations

import argparse
import heapq
import json
import math
import sys
import time
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from dec_common.geometry import wrap_angle
from dec_common.occupancy_map import load_map
from dec_common.paths import config_dir
from dec_common.pepper import PEPPER_LASER
from dec_common.transforms import Transform
from pepper_navmap.evaluation import random_goals
from pepper_navmap.navigation import FAILED_STATUS, SUCCEEDED_STATUS, Navigation, scan_points
from pepper_navmap.particle_filter import ParticleFilter
from pepper_sim.base import BaseSim
from pepper_sim.camera import laser_scan

MAP = config_dir() / "maps" / "dec_exhibition.yaml"


@dataclass
class Options:
    goals: int = 50
    first_goal: int = 1          # run goals first_goal.. of the sequence, starting at the one before's pose
    seed: int = 11
    filter_seed: int = 5
    physics_rate: float = 100.0
    odom_rate: float = 15.0
    laser_rate: float = 10.0
    control_rate: float = 20.0
    odom_scale_error: float = 0.02
    odom_yaw_drift: float = 0.01
    odom_noise: float = 0.01
    scan_delay: float = 0.0
    stamp_jitter: tuple = (0.0, 0.0)    # (probability, largest delay s) of a late stamp
    goal_timeout: float = 180.0
    start: tuple = (1.5, 4.5, 0.0)
    localization: dict = field(default_factory=dict)   # localization parameter overrides
    navigator: dict = field(default_factory=dict)      # navigator parameter overrides


def node_defaults(node_class) -> dict:
    return {spec.name: spec.default for spec in node_class.PARAMETERS}


class OfflineLocalization:
    """The localization node's logic on plain values (pepper_navmap.localization_node): odometry goes into a
    transform buffer by its stamp, each scan is matched at the odometry interpolated at its stamp (a scan
    newer than the newest odometry waits for the next), the pose is map -> odom times the odometry."""

    def __init__(self, occupancy, params: dict, start: tuple, odom: tuple, stamp: float):
        from dec_common.transforms import TransformBuffer
        from pepper_navmap.localization_node import filter_params
        self.pf = ParticleFilter(occupancy, filter_params(params))
        self.pf.initialise(*start, params["initial_sd_xy"], params["initial_sd_theta"], odom=odom)
        self.map_T_odom = Transform.planar(*start) * Transform.planar(*odom).inverse()
        self.buffer = TransformBuffer(cache_time=10.0, tolerance=params["transform_tolerance"])
        self.buffer.set_transform("odom", "base_footprint", Transform.planar(*odom), stamp)
        self.waiting: Optional[tuple] = None
        self.updates = 0
        self.skipped = 0

    def on_odom(self, stamp: float, odom: tuple) -> tuple:
        """An odometry message: the published pose."""
        self.buffer.set_transform("odom", "base_footprint", Transform.planar(*odom), stamp)
        if self.waiting is not None and self.waiting[0] <= stamp:
            waiting, self.waiting = self.waiting, None
            self._update(*waiting)
        return (self.map_T_odom * Transform.planar(*odom)).xy_yaw

    def on_scan(self, stamp: float, ranges: np.ndarray, angles: np.ndarray) -> None:
        newest = self.buffer.latest_time("base_footprint")
        if newest is not None and stamp > newest:
            self.waiting = (stamp, ranges, angles)
            return
        self._update(stamp, ranges, angles)

    def _update(self, stamp: float, ranges: np.ndarray, angles: np.ndarray) -> None:
        from dec_common.transforms import TransformError
        try:
            odom = self.buffer.lookup("odom", "base_footprint", stamp).xy_yaw
        except TransformError:
            self.skipped += 1
            return
        self.pf.odometry(odom)
        if self.pf.scan(ranges, angles, PEPPER_LASER.range_min, PEPPER_LASER.range_max):
            est = self.pf.estimate
            self.map_T_odom = Transform.planar(est.x, est.y, est.theta) * Transform.planar(*odom).inverse()
            self.updates += 1


def stamp_delay(rng, jitter: tuple[float, float]) -> float:
    """How long after its sampling a message is stamped: about a millisecond, and with probability
    ``jitter[0]`` up to ``jitter[1]`` s (the bridge's thread waiting for a core between reading and
    stamping)."""
    p, most = jitter
    if p > 0 and rng.random() < p:
        return float(rng.uniform(0.02, most))
    return float(rng.exponential(0.001))


def run(opts: Options, log_path: Optional[str] = None, verbose: bool = True) -> dict:
    from pepper_navmap.localization_node import LocalizationNode
    from pepper_navmap.navigator_node import NavigatorNode, navigation_params
    room = load_map(MAP)
    loc_params = {**node_defaults(LocalizationNode), "seed": opts.filter_seed, **opts.localization}
    nav_params = {**node_defaults(NavigatorNode), **opts.navigator}
    nav = Navigation(room, None, *navigation_params(nav_params))
    base = BaseSim(room=room, odom_scale_error=opts.odom_scale_error, odom_yaw_drift=opts.odom_yaw_drift,
                   odom_noise=opts.odom_noise, seed=4)
    sequence = random_goals(nav.planner, opts.first_goal - 1 + opts.goals, opts.seed)
    start = opts.start if opts.first_goal == 1 or opts.start != Options.start else sequence[opts.first_goal - 2]
    base.place(*start)
    angles = PEPPER_LASER.angles()
    dt = 1.0 / opts.physics_rate
    odom_every = max(1, round(opts.physics_rate / opts.odom_rate))
    laser_every = max(1, round(opts.physics_rate / opts.laser_rate))
    control_every = max(1, round(opts.physics_rate / opts.control_rate))

    def odom_now():
        return (base.odom.x, base.odom.y, base.odom.theta)

    def truth_now():
        return (base.true.x, base.true.y, base.true.theta)

    loc = OfflineLocalization(room, loc_params, start, odom_now(), 0.0)
    jitter_rng = np.random.default_rng(opts.seed + 1000)
    events: list = []          # (delivery time, order, kind, stamp, payload, truth at sampling)
    order = 0
    published = None
    last_scan = None
    log = open(log_path, "w") if log_path else None
    if log:
        log.write("t\tgoal\tphase\ttrue_x\ttrue_y\ttrue_th\test_x\test_y\test_th\terr_m\terr_deg\tparticles\t"
                  "vx\twz\n")
    errors, goals, contacts = [], [], []
    goal_worst = [0.0, 0.0]      # this goal's worst position (m) and heading (deg) error
    step_i = 0
    phase = ""
    cmd = (0.0, 0.0)
    t_wall = time.perf_counter()

    def physics_step():
        nonlocal step_i, order, published, last_scan
        now = step_i * dt
        for contact in base.step(dt, (), now):
            contacts.append({"goal": g + 1, "t": round(now, 2), "what": contact.what,
                             "true": [round(v, 3) for v in truth_now()],
                             "estimate": [round(v, 3) for v in published] if published else None,
                             "speed": round(contact.speed, 3), "cmd": [round(cmd[0], 3), round(cmd[1], 3)],
                             "phase": phase})
        step_i += 1
        now = step_i * dt
        if step_i % laser_every == 0:
            ranges = laser_scan(room, base.true.x, base.true.y, base.true.theta, angles, (),
                                PEPPER_LASER.range_max, PEPPER_LASER.range_min)
            stamp = now + opts.scan_delay + stamp_delay(jitter_rng, opts.stamp_jitter)
            heapq.heappush(events, (stamp, order, "scan", stamp, ranges.astype(float), None))
            order += 1
        if step_i % odom_every == 0:
            stamp = now + stamp_delay(jitter_rng, opts.stamp_jitter)
            heapq.heappush(events, (stamp, order, "odom", stamp, odom_now(), truth_now()))
            order += 1
        while events and events[0][0] <= now:
            _, _, kind, stamp, payload, truth = heapq.heappop(events)
            if kind == "scan":
                last_scan = payload
                loc.on_scan(stamp, payload, angles)
                continue
            published = loc.on_odom(stamp, payload)
            # the estimate against the true pose when the odometry was read
            e_m = math.hypot(published[0] - truth[0], published[1] - truth[1])
            e_deg = math.degrees(abs(wrap_angle(published[2] - truth[2])))
            errors.append((e_m, e_deg))
            goal_worst[0], goal_worst[1] = max(goal_worst[0], e_m), max(goal_worst[1], e_deg)
            if log:
                log.write(f"{now:.2f}\t{g}\t{phase}\t{truth[0]:.4f}\t{truth[1]:.4f}\t{truth[2]:.4f}\t"
                          f"{published[0]:.4f}\t{published[1]:.4f}\t{published[2]:.4f}\t{e_m:.4f}\t{e_deg:.3f}\t"
                          f"{loc.pf.particle_count}\t{cmd[0]:.3f}\t{cmd[1]:.3f}\n")

    g = 0
    for g in range(opts.first_goal - 1, len(sequence)):
        gx, gy, gth = sequence[g]
        t0 = step_i * dt
        goal_worst[:] = [0.0, 0.0]
        status, message, recoveries = None, "", 0
        started = False
        while status is None:
            physics_step()
            now = step_i * dt
            if step_i % control_every == 0 and published is not None:
                obstacles = None
                if last_scan is not None:
                    obstacles = scan_points(published, last_scan, angles, PEPPER_LASER.range_min,
                                            PEPPER_LASER.range_max)
                if not started:
                    try:
                        nav.start((gx, gy, gth), published, now, obstacles)
                    except Exception as exc:   # no path
                        status, message = FAILED_STATUS, str(exc)
                        break
                    started = True
                    continue
                stepped = nav.update(now, published, obstacles)
                phase = stepped.message[:24].replace(" ", "_")
                recoveries = stepped.recoveries
                cmd = (stepped.vx, stepped.wz)
                base.command(stepped.vx, 0.0, stepped.wz)
                if stepped.status in (SUCCEEDED_STATUS, FAILED_STATUS):
                    status, message = stepped.status, stepped.message
                    base.command(0.0, 0.0, 0.0)
                    cmd = (0.0, 0.0)
                elif now - t0 > opts.goal_timeout:
                    status, message = "timeout", "timeout"
                    base.command(0.0, 0.0, 0.0)
        # let the base stop before judging the goal
        for _ in range(int(0.5 * opts.physics_rate)):
            physics_step()
        t = base.true
        d = math.hypot(t.x - gx, t.y - gy)
        dth = abs(wrap_angle(t.theta - gth))
        ok = status == SUCCEEDED_STATUS and d <= 0.20 and dth <= 0.20
        goals.append({"goal": [round(gx, 2), round(gy, 2), round(gth, 2)], "status": status, "ok": ok,
                      "off_m": round(d, 3), "off_deg": round(math.degrees(dth), 1),
                      "seconds": round(step_i * dt - t0, 1), "recoveries": recoveries, "message": message,
                      "worst_err_m": round(goal_worst[0], 3), "worst_err_deg": round(goal_worst[1], 2)})
        if verbose:
            print(f"goal {g + 1}: {status} off {d:.3f} m {math.degrees(dth):.1f} deg {step_i * dt - t0:.1f} s "
                  f"recoveries {recoveries} localization worst {goal_worst[0]:.3f} m {goal_worst[1]:.2f} deg "
                  f"{message if not ok else ''}", file=sys.stderr)
            for contact in contacts:
                if contact["goal"] == g + 1:
                    print(f"  contact: {json.dumps(contact)}", file=sys.stderr)
    if log:
        log.close()
    err = np.array(errors)
    summary = {
        "reached_pct": 100.0 * sum(g["ok"] for g in goals) / len(goals),
        "err_max_m": float(err[:, 0].max()), "err_p99_m": float(np.percentile(err[:, 0], 99)),
        "err_max_deg": float(err[:, 1].max()), "err_p99_deg": float(np.percentile(err[:, 1], 99)),
        "within_pct": float(100.0 * np.mean((err[:, 0] < 0.10) & (err[:, 1] < 3.0))),
        "estimates": len(err), "sim_seconds": round(step_i * dt, 1),
        "wall_seconds": round(time.perf_counter() - t_wall, 1),
        "contacts": len(contacts),
        "median_goal_s": float(np.median([g["seconds"] for g in goals])),
        "slowest_goal_s": float(max(g["seconds"] for g in goals)),
        "recoveries": int(sum(g["recoveries"] for g in goals)),
    }
    return {"summary": summary, "goals": goals, "contacts": contacts}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--goals", type=int, default=50)
    parser.add_argument("--seed", type=int, default=11)
    parser.add_argument("--start", type=float, nargs=3, default=None, metavar=("X", "Y", "THETA"))
    parser.add_argument("--first-goal", type=int, default=1, help="start at the pose of the goal before it")
    parser.add_argument("--filter-seed", type=int, default=5)
    parser.add_argument("--scan-delay", type=float, default=0.0)
    parser.add_argument("--jitter", type=float, nargs=2, default=(0.0, 0.0), metavar=("P", "MAX_S"),
                        help="a message is stamped late by up to MAX_S with probability P")
    parser.add_argument("--log", default=None, help="per-estimate TSV")
    parser.add_argument("--set", action="append", default=[], help="localization parameter NAME=VALUE")
    parser.add_argument("--nav", action="append", default=[], help="navigator parameter NAME=VALUE")
    args = parser.parse_args()

    def parse(items):
        out = {}
        for item in items:
            k, v = item.split("=", 1)
            out[k] = json.loads(v) if v[:1] in "-0123456789tf[" else v
        return out
    opts = Options(goals=args.goals, first_goal=args.first_goal, seed=args.seed, filter_seed=args.filter_seed,
                   scan_delay=args.scan_delay, start=tuple(args.start) if args.start else Options.start,
                   stamp_jitter=tuple(args.jitter),
                   localization=parse(args.set), navigator=parse(args.nav))
    result = run(opts, args.log)
    print(json.dumps(result["summary"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
