"""navigator: the ``navigate_to_pose`` action (Nav2's NavigateToPose fields) over the navigation core.

A goal runs in its own thread at ``control_rate``: the robot's pose from ``localization``, obstacles from
the laser, people from ``persons`` (in the map frame, or any frame the tf buffer can transform), the
command on ``cmd_vel``, every new path on ``plan``, feedback (current pose, distance remaining, navigation
time, estimated time remaining, recoveries). Pose, laser and tf are polled by the goal's loop, not
delivered by the executor. A newer goal pre-empts the running one; cancel stops the
robot. Nothing runs between goals.
"""
from __future__ import annotations

import math
import threading
import time
from typing import Any, Optional

import numpy as np
from builtin_interfaces.msg import Duration
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from sensor_msgs.msg import LaserScan

from dec_common.action_server import DecActionServer, GoalContext
from dec_common.lifecycle_node import DecLifecycleNode, spin_node
from dec_common.on_demand import OnDemandSubscription
from dec_common.parameters import ParamSpec
from dec_common.transforms import Transform, TransformBuffer, TransformError, add_tf_message
from dec_interfaces.action import NavigateToPose
from dec_interfaces.msg import PersonDetection

from .controller import ControllerParams
from .navigation import FAILED_STATUS, SUCCEEDED_STATUS, Navigation, NavigatorParams, Person, scan_points
from .planner import PlannerParams, PlanningError, warm_up
from .ros_convert import fill_pose, grid_or_none, path_to_msg, pose_xy_yaw, quaternion_problem

try:
    from tf2_msgs.msg import TFMessage
except ImportError:
    TFMessage = None

Result = NavigateToPose.Result
#: /tf messages kept between two polls (odometry, joint frames and localization: about 3 at 20 Hz polls)
TF_POLL_DEPTH = 50


def _duration(seconds: float) -> Duration:
    seconds = max(0.0, float(seconds))
    return Duration(sec=int(seconds), nanosec=int((seconds - int(seconds)) * 1e9))


def navigation_params(p: dict[str, Any]) -> tuple[NavigatorParams, ControllerParams, PlannerParams]:
    """The navigation core's parameters from the node's."""
    nav = NavigatorParams(
        robot_radius=p["robot_radius"], global_inflation_radius=p["global_inflation_radius"],
        local_inflation_radius=p["local_inflation_radius"], cost_scaling_factor=p["cost_scaling_factor"],
        local_size=p["local_costmap_size"], replan_period=p["replan_period"],
        social_distance=p["social_distance"], person_slow_distance=p["person_slow_distance"],
        blocked_replan_after=p["blocked_replan_after"], blocked_timeout=p["blocked_timeout"],
        max_recoveries=p["max_recoveries"], progress_radius=p["progress_radius"],
        progress_time=p["progress_time"], wait_duration=p["wait_duration"], spin_angle=p["spin_angle"],
        backup_distance=p["backup_distance"], backup_speed=p["backup_speed"], allow_unknown=p["allow_unknown"])
    controller = ControllerParams(
        desired_linear_vel=p["max_vel_x"], max_vel_theta=p["max_vel_theta"],
        max_linear_accel=p["max_linear_accel"], max_linear_decel=p["max_linear_decel"],
        max_angular_accel=p["max_angular_accel"], lookahead_dist=p["lookahead_dist"],
        min_lookahead_dist=p["min_lookahead_dist"], max_lookahead_dist=p["max_lookahead_dist"],
        lookahead_time=p["lookahead_time"], regulated_min_radius=p["regulated_min_radius"],
        regulated_min_speed=min(p["regulated_min_speed"], p["max_vel_x"]), approach_dist=p["approach_dist"],
        min_approach_vel=p["min_approach_vel"], rotate_to_heading_min_angle=p["rotate_to_heading_min_angle"],
        collision_time=p["collision_time"], xy_goal_tolerance=p["xy_goal_tolerance"],
        yaw_goal_tolerance=p["yaw_goal_tolerance"])
    planner = PlannerParams(cost_weight=p["planner_cost_weight"], clearance_radius=p["planner_clearance"],
                            goal_tolerance=p["planner_tolerance"], allow_unknown=p["allow_unknown"],
                            min_clearance=p["planner_min_clearance"])
    return nav, controller, planner


class NavigatorNode(DecLifecycleNode):
    PARAMETERS = [
        ParamSpec("control_rate", 20.0, "Controller rate (Hz).", minimum=1.0, maximum=100.0),
        ParamSpec("robot_radius", 0.25, "Robot radius (m).", minimum=0.05, maximum=2.0),
        ParamSpec("global_inflation_radius", 0.30, "Inflation of the global costmap (m).", minimum=0.0, maximum=5.0),
        ParamSpec("local_inflation_radius", 0.40, "Inflation of the local costmap (m).", minimum=0.0, maximum=5.0),
        ParamSpec("cost_scaling_factor", 4.0, "Exponential decay of the inflation cost (1/m).", minimum=0.01,
                  maximum=100.0),
        ParamSpec("use_keepout", True, "Apply the keep-out filter mask when one is published."),
        ParamSpec("local_costmap_size", 3.0, "Side of the rolling local costmap (m).", minimum=1.0, maximum=20.0),
        ParamSpec("planner_clearance", 0.55, "The planner keeps this far from obstacles where it can (m).",
                  minimum=0.0, maximum=5.0),
        ParamSpec("planner_min_clearance", 0.4, "Plans keep at least this far from obstacles (m, cell centres) "
                  "except near the start and the goal, unless no such path exists (0: off).", minimum=0.0,
                  maximum=5.0),
        ParamSpec("planner_cost_weight", 0.5, "How much obstacle cost lengthens a planned step.", minimum=0.0,
                  maximum=10.0),
        ParamSpec("planner_tolerance", 0.5, "A blocked goal may move this far to a free cell (m).", minimum=0.0,
                  maximum=5.0),
        ParamSpec("allow_unknown", False, "Plan through unknown cells."),
        ParamSpec("replan_period", 1.0, "Seconds between replans.", minimum=0.1, maximum=60.0),
        ParamSpec("max_vel_x", 0.5, "Largest forward speed (m/s).", minimum=0.05, maximum=2.0),
        ParamSpec("max_vel_theta", 0.5, "Largest turn rate (rad/s).", minimum=0.05, maximum=3.0),
        ParamSpec("max_linear_accel", 0.5, "Largest acceleration (m/s^2).", minimum=0.05, maximum=5.0),
        ParamSpec("max_linear_decel", 1.0, "Largest deceleration (m/s^2).", minimum=0.05, maximum=5.0),
        ParamSpec("max_angular_accel", 1.6, "Largest angular acceleration (rad/s^2).", minimum=0.05, maximum=10.0),
        ParamSpec("lookahead_dist", 0.6, "Look-ahead when not velocity scaled (m).", minimum=0.1, maximum=5.0),
        ParamSpec("min_lookahead_dist", 0.3, "Shortest look-ahead (m).", minimum=0.05, maximum=5.0),
        ParamSpec("max_lookahead_dist", 0.9, "Longest look-ahead (m).", minimum=0.1, maximum=10.0),
        ParamSpec("lookahead_time", 1.5, "Look-ahead = speed x this (s).", minimum=0.1, maximum=10.0),
        ParamSpec("regulated_min_radius", 0.9, "Slow down on curves tighter than this (m).", minimum=0.0, maximum=10.0),
        ParamSpec("regulated_min_speed", 0.25, "Regulation never goes below this (m/s).", minimum=0.0, maximum=2.0),
        ParamSpec("approach_dist", 0.6, "Slow down this close to the goal (m).", minimum=0.0, maximum=5.0),
        ParamSpec("min_approach_vel", 0.05, "Slowest approach speed (m/s).", minimum=0.0, maximum=1.0),
        ParamSpec("rotate_to_heading_min_angle", 0.785, "Turn in place above this path angle (rad).", minimum=0.0,
                  maximum=3.2),
        ParamSpec("collision_time", 1.0, "Collision look-ahead (s).", minimum=0.1, maximum=10.0),
        ParamSpec("xy_goal_tolerance", 0.15, "Goal position tolerance (m).", minimum=0.01, maximum=5.0),
        ParamSpec("yaw_goal_tolerance", 0.15, "Goal heading tolerance (rad).", minimum=0.01, maximum=3.2),
        ParamSpec("social_distance", 0.5, "People are kept out of a disc of this radius (m).", minimum=0.0,
                  maximum=5.0),
        ParamSpec("person_slow_distance", 1.5, "People closer than this ahead slow the robot (m).", minimum=0.0,
                  maximum=10.0),
        ParamSpec("person_timeout", 1.0, "People are forgotten this long after the last message (s).",
                  minimum=0.1, maximum=60.0),
        ParamSpec("blocked_replan_after", 2.0, "Replan after being stopped this long (s).", minimum=0.0,
                  maximum=60.0),
        ParamSpec("blocked_timeout", 8.0, "A recovery after being stopped this long (s).", minimum=0.5,
                  maximum=300.0),
        ParamSpec("max_recoveries", 6, "Recoveries per goal before it fails.", minimum=0, maximum=100),
        ParamSpec("progress_radius", 0.5, "Required movement for progress (m).", minimum=0.05, maximum=5.0),
        ParamSpec("progress_time", 10.0, "Time allowed for that movement (s).", minimum=1.0, maximum=300.0),
        ParamSpec("wait_duration", 5.0, "Wait recovery (s).", minimum=0.0, maximum=60.0),
        ParamSpec("spin_angle", 1.57, "Spin recovery (rad).", minimum=0.0, maximum=6.3),
        ParamSpec("backup_distance", 0.3, "Back-up recovery distance (m).", minimum=0.0, maximum=2.0),
        ParamSpec("backup_speed", 0.1, "Back-up recovery speed (m/s).", minimum=0.01, maximum=0.5),
        ParamSpec("goal_timeout", 0.0, "A goal fails with TIMEOUT after this long (s; 0 = never).", minimum=0.0,
                  maximum=3600.0),
        ParamSpec("pose_timeout", 1.0, "The robot stops when the pose is older than this (s).", minimum=0.1,
                  maximum=30.0),
        ParamSpec("startup_timeout", 5.0, "Longest wait for the map and a pose when a goal arrives (s).",
                  minimum=0.1, maximum=120.0),
        ParamSpec("feedback_rate", 5.0, "Feedback messages per second.", minimum=0.1, maximum=50.0),
        ParamSpec("global_frame", "map", "Map frame."),
        ParamSpec("base_frame", "base_footprint", "Robot base frame."),
    ]

    def __init__(self, **kwargs: Any):
        super().__init__("navigator", **kwargs)
        self.cmd_pub = self.plan_pub = self.server = None
        self.subs_ = []
        self.polled_: list[OnDemandSubscription] = []
        self.nav: Optional[Navigation] = None
        self.buffer = TransformBuffer(cache_time=10.0, tolerance=0.5)
        self._lock = threading.Lock()
        self._occupancy = None
        self._keepout = None
        self._map_dirty = False
        self._pose: Optional[tuple[float, float, float]] = None
        self._pose_time = 0.0
        self._scan: Optional[LaserScan] = None
        self._scan_time = 0.0
        self._people: list[Person] = []
        self._people_time = 0.0
        self.tick_seconds: list[float] = []
        self._warm: Optional[threading.Thread] = None

    # ------------------------------------------------------------------ lifecycle
    def acquire(self, params: dict[str, Any]) -> None:
        if params["min_lookahead_dist"] > params["max_lookahead_dist"]:
            raise ValueError("min_lookahead_dist must not exceed max_lookahead_dist")
        self.nav_params, self.controller_params, self.planner_params = navigation_params(params)
        self.cmd_pub = self.create_lifecycle_publisher(Twist, self.interface("cmd_vel"), self.interface_qos("cmd_vel"))
        self.plan_pub = self.create_lifecycle_publisher(Path, self.interface("plan"), self.interface_qos("plan"))
        # numba compiles the planning kernels on a fresh checkout (tens of seconds on a loaded machine):
        # in the background, so configure answers at once; the first goal waits for it
        self._warm = threading.Thread(target=warm_up, name="planner_warm_up", daemon=True)
        self._warm.start()
        self.server = DecActionServer(self, NavigateToPose, self.interface("navigate_action"), self._execute,
                                      validate=self._validate, preempt=True,
                                      feedback_period=1.0 / params["feedback_rate"],
                                      callback_group=ReentrantCallbackGroup(),
                                      failure_fields={"error_code": Result.GOAL_REJECTED})

    def start(self) -> None:
        group = MutuallyExclusiveCallbackGroup()
        sub = self.create_subscription
        self.subs_ = [
            sub(OccupancyGrid, self.interface("map"), self._on_map, self.interface_qos("map"), callback_group=group),
            sub(PersonDetection, self.interface("persons"), self._on_persons, self.interface_qos("persons"),
                callback_group=group)]
        if self.params["use_keepout"]:
            self.subs_.append(sub(OccupancyGrid, self.interface("keepout_mask"), self._on_keepout,
                                  self.interface_qos("keepout_mask"), callback_group=group))
        # pose, laser and tf come at 10-40 Hz and only a goal's loop reads them: polled by that loop, so a
        # message wakes no executor thread (the wake-ups were most of the navigator's CPU while driving)
        self.polled_ = [
            OnDemandSubscription(self, Odometry, self.interface("localization"), self._on_pose,
                                 self.interface_qos("localization"), polled=True),
            OnDemandSubscription(self, LaserScan, self.interface("laser"), self._on_scan,
                                 self.interface_qos("laser"), polled=True)]
        if TFMessage is not None:
            self.subs_.append(sub(TFMessage, self.interface("tf_static"),
                                  lambda m: add_tf_message(self.buffer, m.transforms, static=True),
                                  self.interface_qos("tf_static"), callback_group=group))
            self.polled_.append(OnDemandSubscription(
                self, TFMessage, self.interface("tf"), lambda m: add_tf_message(self.buffer, m.transforms),
                self.interface_qos("tf"), polled=True, depth=TF_POLL_DEPTH))
        for polled in self.polled_:
            polled.acquire()

    def _poll_inputs(self) -> None:
        """Take the pose, scans and transforms that came since the last poll (oldest first)."""
        for polled in self.polled_:
            polled.poll()

    def stop(self) -> None:
        if self.server is not None:
            self.server.stop_active()
        for s in self.subs_:
            self.destroy_subscription(s)
        for polled in self.polled_:
            polled.close()
        self.subs_, self.polled_ = [], []

    def release(self) -> None:
        if self.server is not None:
            self.server.destroy()
        for pub in (self.cmd_pub, self.plan_pub):
            if pub is not None:
                self.destroy_lifecycle_publisher(pub)
        self.cmd_pub = self.plan_pub = self.server = None
        self.nav = None

    # ------------------------------------------------------------------ inputs
    def _on_map(self, msg: OccupancyGrid) -> None:
        self._new_grid("_occupancy", grid_or_none(msg, self.get_logger()))

    def _on_keepout(self, msg: OccupancyGrid) -> None:
        self._new_grid("_keepout", grid_or_none(msg, self.get_logger(), "keep-out mask"))

    def _new_grid(self, attribute: str, grid) -> None:
        """A valid map or keep-out mask replaces the old one; the costmap is rebuilt on the next tick."""
        if grid is None:
            return
        with self._lock:
            setattr(self, attribute, grid)
            self._map_dirty = True

    def _on_pose(self, msg: Odometry) -> None:
        self._pose = pose_xy_yaw(msg.pose.pose)
        self._pose_time = time.monotonic()

    def _on_scan(self, msg: LaserScan) -> None:
        self._scan = msg
        self._scan_time = time.monotonic()

    def _on_persons(self, msg: PersonDetection) -> None:
        frame = msg.header.frame_id.lstrip("/")
        people = []
        gf = self.params["global_frame"]
        transform: Optional[Transform] = None
        if frame and frame != gf:
            self._poll_inputs()
            try:
                transform = self.buffer.lookup(gf, frame)
            except TransformError:
                if frame == self.params["base_frame"] and self._pose is not None:
                    transform = Transform.planar(*self._pose)
                else:
                    self.get_logger().warning(f"people in frame '{frame}' ignored: no transform to '{gf}'",
                                              throttle_duration_sec=30.0)
                    return
        for person in msg.persons:
            pos = person.position
            if not (math.isfinite(pos.x) and math.isfinite(pos.y)):
                continue
            if transform is not None:
                x, y = transform.apply([[pos.x, pos.y, pos.z if math.isfinite(pos.z) else 0.0]])[0][:2]
            else:
                x, y = pos.x, pos.y
            people.append(Person(float(x), float(y)))
        self._people = people
        self._people_time = time.monotonic()

    # ------------------------------------------------------------------ goals
    def _validate(self, goal) -> Optional[str]:
        pose = goal.pose
        frame = pose.header.frame_id.strip().lstrip("/")
        if frame not in ("", self.params["global_frame"], self.params["base_frame"]):
            return (f"frame_id '{pose.header.frame_id}' is neither '{self.params['global_frame']}' nor "
                    f"'{self.params['base_frame']}'")
        p = pose.pose.position
        if not all(math.isfinite(v) for v in (p.x, p.y, p.z)):
            return "goal position has a NaN or infinite coordinate"
        problem = quaternion_problem(pose.pose.orientation)
        if problem:
            return f"goal {problem}"
        return None

    def _wait_inputs(self, ctx: GoalContext) -> Optional[str]:
        deadline = time.monotonic() + self.params["startup_timeout"]
        while time.monotonic() < deadline:
            if ctx.stop_requested:
                return "stopped before it began"
            self._poll_inputs()
            if self._occupancy is not None and self._pose_fresh():
                return None
            time.sleep(0.05)
        if self._occupancy is None:
            return f"no map on {self.resolved_name('map')} within {self.params['startup_timeout']:.0f} s"
        return (f"no pose on {self.resolved_name('localization')} within "
                f"{self.params['startup_timeout']:.0f} s")

    def resolved_name(self, logical: str) -> str:
        name = self.interface(logical)
        ns = self.get_namespace().rstrip("/")
        return name if name.startswith("/") else f"{ns}/{name}"

    def _pose_fresh(self) -> bool:
        return self._pose is not None and time.monotonic() - self._pose_time <= self.params["pose_timeout"]

    def _navigation(self) -> Navigation:
        with self._lock:
            if self.nav is None:
                self.nav = Navigation(self._occupancy, self._keepout, self.nav_params, self.controller_params,
                                      self.planner_params)
            elif self._map_dirty:
                self.nav.set_map(self._occupancy, self._keepout)
            self._map_dirty = False
            return self.nav

    def _obstacles(self, pose) -> Optional[np.ndarray]:
        scan = self._scan
        if scan is None or time.monotonic() - self._scan_time > 0.5:
            return None
        n = len(scan.ranges)
        angles = scan.angle_min + scan.angle_increment * np.arange(n)
        offset = (0.0, 0.0, 0.0)
        frame = scan.header.frame_id.lstrip("/")
        if frame and frame != self.params["base_frame"]:
            try:
                offset = self.buffer.lookup(self.params["base_frame"], frame).xy_yaw
            except TransformError:
                pass
        return scan_points(pose, np.asarray(scan.ranges, dtype=float), angles, scan.range_min, scan.range_max,
                           offset)

    def _people_now(self) -> list[Person]:
        return self._people if time.monotonic() - self._people_time <= self.params["person_timeout"] else []

    def _halt(self) -> None:
        if self.cmd_pub is not None:
            self.cmd_pub.publish(Twist())

    def _goal_pose(self, goal) -> tuple[float, float, float]:
        x, y, yaw = pose_xy_yaw(goal.pose.pose)
        if goal.pose.header.frame_id.strip().lstrip("/") == self.params["base_frame"]:
            return (Transform.planar(*self._pose) * Transform.planar(x, y, yaw)).xy_yaw
        return x, y, yaw

    def _execute(self, ctx: GoalContext):
        failure = {"error_code": Result.UNKNOWN}
        if ctx.goal.behavior_tree:
            self.get_logger().warning(f"behavior_tree '{ctx.goal.behavior_tree}' ignored: one built-in behaviour")
        problem = self._wait_inputs(ctx)
        if problem:
            return False, problem, failure
        if self._warm is not None:
            self._warm.join()
        nav = self._navigation()
        goal = self._goal_pose(ctx.goal)
        started = time.monotonic()
        with self._lock:
            try:
                plan = nav.start(goal, self._pose, started, self._obstacles(self._pose), self._people_now())
            except PlanningError as exc:
                return False, f"no path to ({goal[0]:.2f}, {goal[1]:.2f}): {exc}", failure
        self.get_logger().info(f"goal ({goal[0]:.2f}, {goal[1]:.2f}, {goal[2]:.2f} rad): path {plan.length:.2f} m "
                               f"planned in {plan.planning_time * 1000:.1f} ms")
        self._publish_plan(plan.points, goal[2])
        period = 1.0 / self.params["control_rate"]
        next_tick = time.monotonic()
        stale_since: Optional[float] = None
        last_message = ""
        try:
            while True:
                if ctx.stop_requested:
                    self._halt()
                    reason = "canceled" if ctx.handle.is_cancel_requested else "pre-empted by a newer goal"
                    return False, reason, failure
                self._poll_inputs()
                now = time.monotonic()
                if self.params["goal_timeout"] > 0 and now - started > self.params["goal_timeout"]:
                    self._halt()
                    return False, f"not reached within {self.params['goal_timeout']:.0f} s", \
                        {"error_code": Result.TIMEOUT}
                if not self._pose_fresh():
                    self._halt()
                    stale_since = stale_since or now
                    if now - stale_since > self.params["startup_timeout"]:
                        return False, f"no pose on {self.resolved_name('localization')} for " \
                                      f"{now - stale_since:.1f} s", failure
                else:
                    stale_since = None
                    t0 = time.perf_counter()
                    if self._map_dirty:
                        self._navigation()
                    pose = self._pose
                    with self._lock:
                        if ctx.stop_requested:
                            continue
                        step = nav.update(now, pose, self._obstacles(pose), self._people_now())
                    if step.message != last_message:
                        self.get_logger().info(f"{step.message} at ({pose[0]:.2f}, {pose[1]:.2f}, {pose[2]:.2f})")
                        last_message = step.message
                    self.tick_seconds.append(time.perf_counter() - t0)
                    del self.tick_seconds[:-200]
                    twist = Twist()
                    twist.linear.x, twist.angular.z = float(step.vx), float(step.wz)
                    self.cmd_pub.publish(twist)
                    if step.new_plan is not None:
                        self._publish_plan(step.new_plan.points, goal[2])
                    feedback = self._feedback(pose, now - started, step)
                    if step.status == SUCCEEDED_STATUS:
                        self._halt()
                        ctx.feedback(force=True, **feedback)
                        return True, f"goal reached in {now - started:.1f} s", \
                            {"error_code": Result.NONE}
                    if step.status == FAILED_STATUS:
                        self._halt()
                        return False, step.message, failure
                    ctx.feedback(**feedback)
                next_tick += period
                delay = next_tick - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
                else:
                    next_tick = time.monotonic()
        finally:
            with self._lock:
                if self.server is not None and self.server.active is ctx or self.server is None:
                    nav.cancel()

    def _feedback(self, pose, elapsed: float, step) -> dict:
        current = PoseStamped()
        current.header.frame_id = self.params["global_frame"]
        current.header.stamp = self.get_clock().now().to_msg()
        fill_pose(current.pose, *pose)
        return {"current_pose": current, "navigation_time": _duration(elapsed),
                "estimated_time_remaining": _duration(step.eta), "number_of_recoveries": int(step.recoveries),
                "distance_remaining": float(step.distance_remaining)}

    def _publish_plan(self, points: np.ndarray, goal_yaw: float) -> None:
        self.plan_pub.publish(path_to_msg(points, goal_yaw, self.params["global_frame"],
                                          self.get_clock().now().to_msg()))


def main(args: Optional[list[str]] = None) -> None:
    spin_node(NavigatorNode, args, threads=6)


if __name__ == "__main__":
    main()
