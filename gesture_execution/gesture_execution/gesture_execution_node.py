"""gesture_execution: named gestures from data/gesture.yaml, deictic pointing with inverse kinematics
(turning the base when the target is behind or out of reach), bows and nods."""
from __future__ import annotations

import math
import time
from typing import Any, Optional

from geometry_msgs.msg import Point, Twist
from nav_msgs.msg import Odometry
from rclpy.callback_groups import ReentrantCallbackGroup
from sensor_msgs.msg import JointState
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker

from dec_common.action_server import DecActionServer
from dec_common.calls import CallState, ServiceCall
from dec_common.geometry import wrap_angle, yaw_of
from dec_common.lifecycle_node import DecLifecycleNode, spin_node
from dec_common.on_demand import OnDemandSubscription
from dec_common.parameters import ParamSpec
from dec_common.paths import package_data_file
from dec_common.pepper import REST_POSE
from dec_interfaces.action import Gesture
from dec_interfaces.msg import AttentionState
from dec_interfaces.srv import SetAttentionMode
from naoqi_bridge_msgs.msg import JointAnglesTrajectory, JointAnglesWithSpeed

from .gestures import load_gestures
from .goals import bow_nod_plan, goal_error, goal_kind
from .kinematics import arms, head_angles, world_to_torso
from .pointing import BaseTurns, arm_name, azimuth_of, hold_keyframes, torso_to_world
from .trajectory import INTERPOLATIONS, TrajectoryError, plan, sample, shaped, validate

DEFAULT_HEAD = {"HeadYaw": 0.0, "HeadPitch": -0.2}


def _package_file(name: str) -> str:
    return str(package_data_file("gesture_execution", f"data/{name}", __file__))


def _yaw(msg: Odometry) -> float:
    return yaw_of(msg.pose.pose.orientation)


class GestureExecutionNode(DecLifecycleNode):
    """/gesture_execution action (dec_interfaces/Gesture)."""

    PARAMETERS = (
        ParamSpec("gestures_file", "", "Gesture definitions (empty: the package's data/gesture.yaml)."),
        ParamSpec("pose_timeout", 2.0, "Longest wait for a pose before a deictic goal fails (s).",
                  minimum=0.1, maximum=30.0),
        ParamSpec("return_to_rest_time", 1.0, "Time to bring the arms back to rest after a gesture (s).",
                  minimum=0.2, maximum=5.0),
        ParamSpec("default_deictic_duration_ms", 3000, "Duration of a pointing gesture when the goal gives 0.",
                  minimum=1000, maximum=10000),
        ParamSpec("default_bow_angle_deg", 20, "Bow depth when the goal gives 0 (deg).", minimum=5, maximum=45),
        ParamSpec("default_nod_angle_deg", 15, "Nod depth when the goal gives 0 (deg).", minimum=5, maximum=30),
        ParamSpec("max_arm_azimuth_deg", 75.0, "Targets further to the side or behind make the base turn (deg).",
                  minimum=10.0, maximum=89.0),
        ParamSpec("turn_to_azimuth_deg", 30.0, "Where the target ends up after a base turn (deg off the front).",
                  minimum=0.0, maximum=60.0),
        ParamSpec("base_turn_speed", 0.4, "Largest base turn speed (rad/s).", minimum=0.05, maximum=1.0),
        ParamSpec("base_turn_tolerance_deg", 2.0, "Heading error at which a base turn ends (deg).",
                  minimum=0.2, maximum=10.0),
        ParamSpec("base_turn_timeout", 15.0, "Longest base turn (s).", minimum=1.0, maximum=60.0),
        ParamSpec("head_speed", 0.2, "Speed of the head turning to the target (when overt_attention is not "
                  "running and this node moves the head itself).", minimum=0.01, maximum=1.0),
        ParamSpec("interpolation", "bezier", "How the robot moves between keyframes: bezier (NAOqi's Bezier "
                  "timing), linear, or minimum_jerk (CSSR4Africa's interpolation key); each is checked against "
                  "the joint limits before anything moves.", choices=INTERPOLATIONS),
        ParamSpec("marker_period", 0.5, "Republish period of a pointing target's RViz markers during the "
                  "gesture (s).", minimum=0.1, maximum=5.0),
        ParamSpec("attention_timeout", 1.0, "Longest wait for overt_attention's set_mode service before pointing "
                  "moves the head itself (s).", minimum=0.05, maximum=10.0),
    )

    def __init__(self, **kwargs: Any):
        super().__init__("gesture_execution", **kwargs)
        self.traj_pub = self.head_pub = self.cmd_pub = self.marker_pub = self.server = None
        self.subs: list = []
        self.current: dict[str, float] = dict(REST_POSE)
        self.pose: Optional[Odometry] = None
        self.gestures: dict = {}
        self.attention_client = None
        self.attention_mode: Optional[str] = None   # overt_attention's mode, from its latched state
        self._told_fallback = False

    # ------------------------------------------------------------------ lifecycle
    def acquire(self, params: dict[str, Any]) -> None:
        self.gestures, problems = load_gestures(params["gestures_file"] or _package_file("gesture.yaml"))
        for problem in problems:
            self.get_logger().error(problem)
        self.get_logger().info(f"{len(self.gestures)} gestures: {', '.join(sorted(self.gestures))}")
        self.arms = arms()
        self.turns = BaseTurns(math.radians(params["max_arm_azimuth_deg"]), math.radians(params["turn_to_azimuth_deg"]),
                               params["base_turn_speed"], math.radians(params["base_turn_tolerance_deg"]))
        publisher = self.create_lifecycle_publisher
        self.traj_pub = publisher(JointAnglesTrajectory, self.interface("joint_angles_trajectory"),
                                  self.interface_qos("joint_angles_trajectory"))
        self.head_pub = publisher(JointAnglesWithSpeed, self.interface("joint_angles"),
                                  self.interface_qos("joint_angles"))
        self.cmd_pub = publisher(Twist, self.interface("cmd_vel"), self.interface_qos("cmd_vel"))
        self.marker_pub = publisher(Marker, self.interface("gesture_marker"), self.interface_qos("gesture_marker"))
        group = ReentrantCallbackGroup()
        self.attention_client = self.create_client(SetAttentionMode, self.interface("attention_set_mode"),
                                                   callback_group=group)
        self.server = DecActionServer(self, Gesture, self.interface("gesture_action"), self._execute,
                                      validate=self._validate, preempt=True, feedback_period=0.1,
                                      callback_group=group)

    def start(self) -> None:
        # joints and pose only while a goal runs: an idle 50 Hz subscription costs more than the node
        self.subs = [
            OnDemandSubscription(self, JointState, self.interface("joint_states"),
                                 lambda m: self.current.update(zip(m.name, m.position)),
                                 self.interface_qos("joint_states")),
            OnDemandSubscription(self, Odometry, self.interface("localization"),
                                 lambda m: setattr(self, "pose", m), self.interface_qos("localization")),
            OnDemandSubscription(self, AttentionState, self.interface("attention_state"),
                                 lambda m: setattr(self, "attention_mode", m.mode),
                                 self.interface_qos("attention_state")),
        ]

    def stop(self) -> None:
        self.server.stop_active()
        for sub in self.subs:
            sub.close()
        self.subs = []

    def release(self) -> None:
        if self.server is not None:
            self.server.destroy()
        if self.attention_client is not None:
            self.destroy_client(self.attention_client)
            self.attention_client = None
        for pub in (self.traj_pub, self.head_pub, self.cmd_pub, self.marker_pub):
            if pub is not None:
                self.destroy_lifecycle_publisher(pub)
        self.traj_pub = self.head_pub = self.cmd_pub = self.marker_pub = self.server = None

    # ------------------------------------------------------------------ goals
    def _validate(self, goal) -> Optional[str]:
        return goal_error(goal, self.gestures)

    def _execute(self, ctx):
        subs = list(self.subs)
        for sub in subs:
            sub.acquire()
        try:
            for sub in subs:
                sub.wait_first(0.5)
            return self._execute_goal(ctx)
        finally:
            for sub in subs:
                sub.release()

    def _execute_goal(self, ctx):
        kind, name = goal_kind(ctx.goal, self.gestures)
        duration = ctx.goal.gesture_duration / 1000.0 if ctx.goal.gesture_duration else None
        try:
            if kind == "named":
                g = self.gestures[name]
                trajectory = plan(g.joints, g.keyframes, g.times, self.current, duration,
                                  self.params["return_to_rest_time"])
                return self._run(ctx, trajectory, f"{name} done")
            if kind in ("bow", "nod"):
                return self._run(ctx, self._bow_nod(kind, ctx.goal, duration or 3.0), f"{kind} done")
            return self._point(ctx, duration or self.params["default_deictic_duration_ms"] / 1000.0)
        except TrajectoryError as exc:
            return False, f"unsafe trajectory refused, nothing moved: {exc}", {}

    def _bow_nod(self, kind: str, goal, duration: float):
        angle = goal.bow_nod_angle or self.params["default_bow_angle_deg" if kind == "bow" else
                                                  "default_nod_angle_deg"]
        return bow_nod_plan(kind, angle, self.current, duration)

    def _run(self, ctx, trajectory, message: str, markers=None):
        """Validate the sampled curve, send it, report elapsed time; cancel returns to rest. ``markers``:
        called every marker_period while the gesture runs."""
        trajectory, bezier = shaped(trajectory, self.current, self.params["interpolation"])
        validate(sample(trajectory, self.current, bezier=bezier))
        angles, times = trajectory.flattened()
        self.traj_pub.publish(JointAnglesTrajectory(joint_names=trajectory.joints, joint_angles=angles,
                                                    times=times, use_bezier=bezier))
        self.debug(f"{message[:-5]}: {len(trajectory.joints)} joints, {trajectory.duration:.2f} s "
                   f"({self.params['interpolation']})")
        t0 = time.monotonic()
        next_marker = t0
        while time.monotonic() - t0 < trajectory.duration:
            if markers is not None and time.monotonic() >= next_marker:
                markers()
                next_marker += self.params["marker_period"]
            ctx.feedback(elapsed_seconds=time.monotonic() - t0)
            if not ctx.wait(0.02):
                self._to_rest(trajectory.joints)
                return False, "cancelled; returning to rest", {"actual_duration_seconds": time.monotonic() - t0}
        return True, message, {"actual_duration_seconds": time.monotonic() - t0}

    def _to_rest(self, joints) -> None:
        rest = self.params["return_to_rest_time"]
        joints = [j for j in joints]
        self.traj_pub.publish(JointAnglesTrajectory(joint_names=joints, joint_angles=[REST_POSE[j] for j in joints],
                                                    times=[rest] * len(joints), use_bezier=True))
        self.cmd_pub.publish(Twist())

    # ------------------------------------------------------------------ pointing
    def _wait_pose(self, ctx) -> Optional[Odometry]:
        end = time.monotonic() + self.params["pose_timeout"]
        while self.pose is None and time.monotonic() < end and not ctx.stop_requested:
            time.sleep(0.02)
        return self.pose

    def _turn_to(self, ctx, heading: float) -> bool:
        """Closed-loop base turn on the localization heading; False on timeout or cancel."""
        end = time.monotonic() + self.params["base_turn_timeout"]
        try:
            while time.monotonic() < end and not ctx.stop_requested:
                error = wrap_angle(heading - _yaw(self.pose))
                if self.turns.arrived(error):
                    return True
                twist = Twist()
                twist.angular.z = self.turns.speed(error)
                self.cmd_pub.publish(twist)
                time.sleep(0.05)
            return False
        finally:
            self.cmd_pub.publish(Twist())

    def _point(self, ctx, duration: float):
        goal = ctx.goal
        pose = self._wait_pose(ctx)
        if pose is None:
            return False, f"no robot pose on {self.interface('localization')} within " \
                          f"{self.params['pose_timeout']:.1f} s", {}
        target = (goal.location_x, goal.location_y, goal.location_z)
        t_start = time.monotonic()
        start_heading = _yaw(pose)
        local = world_to_torso(target, pose.pose.pose.position.x, pose.pose.pose.position.y, start_heading,
                               dict(self.current))
        azimuth = azimuth_of(local)
        solution = self.arms.solve_pointing(local)
        turned = False
        heading = self.turns.heading_for(start_heading, azimuth, solution.reachable)
        if heading is not None:
            self.get_logger().info(f"target at {math.degrees(azimuth):.0f} deg: turning the base first")
            if not self._turn_to(ctx, heading):
                self._turn_to(ctx, start_heading)
                return False, "base turn did not finish (timeout or cancel)", {}
            turned = True
            pose = self.pose
            local = world_to_torso(target, pose.pose.pose.position.x, pose.pose.pose.position.y, _yaw(pose),
                                   dict(self.current))
            solution = self.arms.solve_pointing(local)
        if not solution.reachable:
            if turned:
                self._turn_to(ctx, start_heading)
            return False, f"target out of reach (pointing error {solution.error_deg:.1f} deg)", {}
        previous = self.attention_mode
        attention = self._attention(SetAttentionMode.Request(mode="location", location_x=float(target[0]),
                                                             location_y=float(target[1]),
                                                             location_z=float(target[2])))
        if not attention:
            yaw, pitch = head_angles(local)
            self.head_pub.publish(JointAnglesWithSpeed(joint_names=["HeadYaw", "HeadPitch"], joint_angles=[yaw, pitch],
                                                       speed=float(self.params["head_speed"])))
        trajectory = plan(*hold_keyframes(solution.joints, duration), self.current, None,
                          self.params["return_to_rest_time"])
        legs = dict(self.current)
        try:
            ok, message, extra = self._run(ctx, trajectory, f"pointed with the {arm_name(solution.side)} arm "
                                                           f"({solution.error_deg:.2f} deg) done",
                                           markers=lambda: self._markers(target, solution, pose, legs))
        finally:
            self._clear_markers()
        if attention:
            self._restore_attention(previous)
        else:
            self.head_pub.publish(JointAnglesWithSpeed(joint_names=list(DEFAULT_HEAD),
                                                       joint_angles=list(DEFAULT_HEAD.values()),
                                                       speed=float(self.params["head_speed"])))
        if turned:
            self._turn_to(ctx, start_heading)
        extra["actual_duration_seconds"] = time.monotonic() - t_start
        return ok, message.replace(" done", ""), extra

    def _attention(self, request: SetAttentionMode.Request) -> bool:
        """Ask overt_attention for a mode; False (said once in the log) when it is not running or refuses,
        so the caller moves the head itself."""
        call = ServiceCall(self.attention_client, request, server_timeout=self.params["attention_timeout"],
                           response_timeout=self.params["attention_timeout"] + 2.0,
                           resend_after=1.0)       # setting a mode is idempotent: a lost reply is asked again
        state = call.wait()
        if state is CallState.SUCCEEDED and call.response.success:
            return True
        if not self._told_fallback:
            reason = call.error if state is not CallState.SUCCEEDED else call.response.message
            self.get_logger().warning(f"overt_attention did not take the pointing target ({reason}): "
                                      f"gesture_execution moves the head itself")
            self._told_fallback = True
        return False

    def _restore_attention(self, previous: Optional[str]) -> None:
        """Give overt_attention back the mode it had before the pointing (a previous location mode's point
        is not in its state, so that one stays on the pointing target)."""
        if previous is None or previous == "location":
            self.get_logger().info(f"attention mode before pointing: {previous or 'unknown'}; left in location mode")
            return
        if not self._attention(SetAttentionMode.Request(mode=previous)):
            self.get_logger().warning(f"could not restore attention mode '{previous}'")

    def _clear_markers(self) -> None:
        """Remove the pointing markers at the end of the gesture."""
        stamp = self.get_clock().now().to_msg()
        for mid in range(3):
            m = Marker(id=mid, ns="gesture_execution", action=Marker.DELETE)
            m.header.frame_id, m.header.stamp = "map", stamp
            self.marker_pub.publish(m)

    def _markers(self, target, solution, pose, legs) -> None:
        """RViz markers in the map frame: target, shoulder, pointing ray."""
        sx, sy, sz = torso_to_world(self.arms.shoulder(solution.side), pose.pose.pose.position.x,
                                    pose.pose.pose.position.y, _yaw(pose), legs)
        sw = Point(x=sx, y=sy, z=sz)
        tw = Point(x=float(target[0]), y=float(target[1]), z=float(target[2]))
        stamp = self.get_clock().now().to_msg()
        for mid, mtype, points, color, scale in (
                (0, Marker.SPHERE, [tw], ColorRGBA(r=1.0, a=1.0), 0.12),
                (1, Marker.SPHERE, [sw], ColorRGBA(b=1.0, a=1.0), 0.08),
                (2, Marker.ARROW, [sw, tw], ColorRGBA(g=1.0, a=1.0), 0.03)):
            m = Marker(type=mtype, id=mid, ns="gesture_execution", action=Marker.ADD, color=color)
            m.header.frame_id, m.header.stamp = "map", stamp
            if mtype == Marker.ARROW:
                m.points = points
                m.scale.x, m.scale.y, m.scale.z = scale, scale * 2, scale * 2
            else:
                m.pose.position = points[0]
                m.pose.orientation.w = 1.0
                m.scale.x = m.scale.y = m.scale.z = scale
            self.marker_pub.publish(m)


def main(args: Optional[list[str]] = None) -> None:
    spin_node(GestureExecutionNode, args, threads=4)


if __name__ == "__main__":
    main()
