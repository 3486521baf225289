"""localization: the robot's pose in the map from the laser (particle filter) or odometry alone.

Publishes ``localization`` (nav_msgs/Odometry, map -> base_footprint, with the filter's covariance) on
every odometry message, and ``map`` -> ``odom`` on ``tf``. The pose is set from ``initialpose``, the
``localization/set_pose`` service (theta in radians) or, at activation, the configured start pose (or the
start of an environment knowledge base: ``start_pose_knowledge_base``).
``use_laser: false`` is DEC's odometry anchor: map -> odom is fixed when the pose is set and the pose
follows the odometry.
"""
from __future__ import annotations

import math
import threading
from typing import Any, Optional

import numpy as np
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid, Odometry
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from sensor_msgs.msg import LaserScan

from dec_common.environment_kb import load_environment_kb
from dec_common.lifecycle_node import DecLifecycleNode, spin_node
from dec_common.parameters import ParamSpec
from dec_common.paths import resolve_config_path
from dec_common.transforms import Transform, TransformBuffer, TransformError, add_tf_message, stamp_seconds
from dec_interfaces.srv import SetPose

from .particle_filter import FilterParams, ParticleFilter
from .ros_convert import fill_pose, grid_or_none, pose_xy_yaw, transform_to_msg

try:
    from tf2_msgs.msg import TFMessage
except ImportError:   # the workspace's tf2_msgs package not built: no tf, the topics still work
    TFMessage = None


def filter_params(params: dict[str, Any]) -> FilterParams:
    """The particle filter's parameters from the node's."""
    return FilterParams(
        min_particles=params["min_particles"], max_particles=params["max_particles"],
        alpha1=params["alpha1"], alpha2=params["alpha2"], alpha3=params["alpha3"], alpha4=params["alpha4"],
        alpha5=params["alpha5"], max_beams=params["max_beams"], z_hit=params["z_hit"], z_rand=params["z_rand"],
        sigma_hit=params["sigma_hit"], likelihood_max_dist=params["laser_likelihood_max_dist"],
        update_min_d=params["update_min_d"], update_min_a=params["update_min_a"],
        resample_interval=params["resample_interval"], pf_err=params["pf_err"], pf_z=params["pf_z"],
        beam_model=params["beam_model"], beam_temperature=params["beam_temperature"],
        seed=None if params["seed"] < 0 else params["seed"])


class LocalizationNode(DecLifecycleNode):
    PARAMETERS = [
        ParamSpec("use_laser", True, "Particle filter on the laser; false: odometry anchor (no laser)."),
        ParamSpec("set_initial_pose", True, "Start from initial_pose_x/y/theta (or the knowledge base's start) at "
                  "activation."),
        ParamSpec("start_pose_knowledge_base", "", "A DEC environment knowledge base (a path, or a name under "
                  "config/tour/) whose start pose (its first tour location) replaces initial_pose_x/y/theta "
                  "(empty: those)."),
        ParamSpec("initial_pose_x", 1.5, "Start pose x in the map (m).", minimum=-1e4, maximum=1e4),
        ParamSpec("initial_pose_y", 4.5, "Start pose y in the map (m).", minimum=-1e4, maximum=1e4),
        ParamSpec("initial_pose_theta", 0.0, "Start heading in the map (rad).", minimum=-7.0, maximum=7.0),
        ParamSpec("initial_sd_xy", 0.1, "Spread of the particles around a set pose (m).", minimum=0.0, maximum=5.0),
        ParamSpec("initial_sd_theta", 0.05, "Spread of the particles' heading around a set pose (rad).",
                  minimum=0.0, maximum=3.2),
        ParamSpec("min_particles", 500, "Fewest particles (AMCL min_particles).", minimum=10, maximum=100000),
        ParamSpec("max_particles", 2000, "Most particles (AMCL max_particles).", minimum=10, maximum=100000),
        ParamSpec("alpha1", 0.05, "Rotation noise from rotation.", minimum=0.0, maximum=5.0),
        ParamSpec("alpha2", 0.05, "Rotation noise from translation.", minimum=0.0, maximum=5.0),
        ParamSpec("alpha3", 0.05, "Translation noise from translation.", minimum=0.0, maximum=5.0),
        ParamSpec("alpha4", 0.05, "Translation noise from rotation.", minimum=0.0, maximum=5.0),
        ParamSpec("alpha5", 0.05, "Strafe noise from translation (omni model).", minimum=0.0, maximum=5.0),
        ParamSpec("max_beams", 60, "Laser beams used per update.", minimum=2, maximum=2000),
        ParamSpec("z_hit", 0.5, "Weight of the hit model.", minimum=0.0, maximum=1.0),
        ParamSpec("z_rand", 0.5, "Weight of the random-measurement model.", minimum=0.0, maximum=1.0),
        ParamSpec("sigma_hit", 0.2, "Standard deviation of a hit (m).", minimum=0.01, maximum=2.0),
        ParamSpec("laser_likelihood_max_dist", 2.0, "Distance field cap (m).", minimum=0.1, maximum=20.0),
        ParamSpec("beam_model", "product", "How beams combine: product (tempered) or amcl (1 + sum pz^3).",
                  choices=["product", "amcl"]),
        ParamSpec("beam_temperature", 1.0, "Tempering of the product beam model (1: plain product).", minimum=0.5,
                  maximum=100.0),
        ParamSpec("update_min_d", 0.15, "Translation before a filter update (m).", minimum=0.0, maximum=5.0),
        ParamSpec("update_min_a", 0.15, "Rotation before a filter update (rad).", minimum=0.0, maximum=6.3),
        ParamSpec("resample_interval", 1, "Filter updates per resampling.", minimum=1, maximum=100),
        ParamSpec("pf_err", 0.05, "KLD sampling error bound.", minimum=0.001, maximum=1.0),
        ParamSpec("pf_z", 0.99, "KLD sampling quantile.", minimum=0.5, maximum=0.9999),
        ParamSpec("transform_tolerance", 0.3, "How far a scan's stamp may lie outside the odometry (s).",
                  minimum=0.0, maximum=5.0),
        ParamSpec("global_frame", "map", "Map frame."),
        ParamSpec("odom_frame", "odom", "Odometry frame."),
        ParamSpec("base_frame", "base_footprint", "Robot base frame."),
        ParamSpec("publish_tf", True, "Publish map -> odom on tf."),
        ParamSpec("seed", -1, "Random seed of the filter (-1: random).", minimum=-1, maximum=2 ** 31 - 1),
    ]

    def __init__(self, **kwargs: Any):
        super().__init__("localization", **kwargs)
        self.pose_pub = self.tf_pub = self.set_pose_srv = None
        self.subs_ = []
        self.filter: Optional[ParticleFilter] = None
        self.map_T_odom: Optional[Transform] = None
        self.covariance = np.diag([0.01, 0.01, 0.0025])
        self.buffer = TransformBuffer(cache_time=10.0)
        self._lock = threading.Lock()
        self._pending_pose: Optional[tuple[float, float, float]] = None
        self._last_odom: Optional[Odometry] = None
        self._waiting_scan: Optional[LaserScan] = None
        self._occupancy = None
        self.scan_updates = 0

    # ------------------------------------------------------------------ lifecycle
    def acquire(self, params: dict[str, Any]) -> None:
        if params["min_particles"] > params["max_particles"]:
            raise ValueError("min_particles must not exceed max_particles")
        self.start_pose = (params["initial_pose_x"], params["initial_pose_y"], params["initial_pose_theta"])
        self.start_source = "the configured start pose"
        if params["start_pose_knowledge_base"]:
            path = resolve_config_path(params["start_pose_knowledge_base"], "tour", (".yaml",))
            start = load_environment_kb(path).start()
            self.start_pose = (start.x, start.y, start.theta)
            self.start_source = f"the start of {path} ({start.description})"
        self.filter_params = filter_params(params)
        self.buffer = TransformBuffer(cache_time=10.0, tolerance=params["transform_tolerance"])
        self.pose_pub = self.create_lifecycle_publisher(Odometry, self.interface("localization"),
                                                        self.interface_qos("localization"))
        if TFMessage is not None and params["publish_tf"]:
            self.tf_pub = self.create_lifecycle_publisher(TFMessage, self.interface("tf"), self.interface_qos("tf"))
        self.set_pose_srv = self.create_service(SetPose, self.interface("localization_set_pose"), self._on_set_pose,
                                                callback_group=MutuallyExclusiveCallbackGroup())

    def start(self) -> None:
        group = MutuallyExclusiveCallbackGroup()
        sub = self.create_subscription
        self.subs_ = [
            sub(Odometry, self.interface("odom"), self._on_odom, self.interface_qos("odom"), callback_group=group),
            sub(PoseWithCovarianceStamped, self.interface("initial_pose"), self._on_initial_pose,
                self.interface_qos("initial_pose"), callback_group=group),
        ]
        if self.params["use_laser"]:
            self.subs_ += [
                sub(OccupancyGrid, self.interface("map"), self._on_map, self.interface_qos("map"),
                    callback_group=group),
                sub(LaserScan, self.interface("laser"), self._on_scan, self.interface_qos("laser"),
                    callback_group=group)]
            if TFMessage is not None:
                self.subs_.append(sub(TFMessage, self.interface("tf_static"), self._on_tf_static,
                                      self.interface_qos("tf_static"), callback_group=group))
        if self.params["set_initial_pose"]:
            self._set_pose(*self.start_pose, self.start_source)

    def stop(self) -> None:
        for s in self.subs_:
            self.destroy_subscription(s)
        self.subs_ = []

    def release(self) -> None:
        if self.set_pose_srv is not None:
            self.destroy_service(self.set_pose_srv)
        for pub in (self.pose_pub, self.tf_pub):
            if pub is not None:
                self.destroy_lifecycle_publisher(pub)
        self.pose_pub = self.tf_pub = self.set_pose_srv = None
        self.filter = None
        self.map_T_odom = None

    # ------------------------------------------------------------------ setting the pose
    def _set_pose(self, x: float, y: float, theta: float, source: str) -> Optional[str]:
        """Set the pose now (odometry known) or as soon as the first odometry arrives."""
        if not all(math.isfinite(v) for v in (x, y, theta)):
            return "x, y and theta must be finite numbers"
        with self._lock:
            self._pending_pose = (float(x), float(y), float(theta))
            if self._last_odom is not None:
                self._apply_pending(self._last_odom)
        self.get_logger().info(f"pose set to ({x:.2f}, {y:.2f}, {theta:.3f} rad) from {source}")
        return None

    def _apply_pending(self, odom: Odometry) -> None:
        x, y, theta = self._pending_pose
        self._pending_pose = None
        ox, oy, oth = pose_xy_yaw(odom.pose.pose)
        odom_T_base = Transform.planar(ox, oy, oth)
        self.map_T_odom = Transform.planar(x, y, theta) * odom_T_base.inverse()
        sd_xy, sd_th = self.params["initial_sd_xy"], self.params["initial_sd_theta"]
        self.covariance = np.diag([sd_xy ** 2, sd_xy ** 2, sd_th ** 2])
        if self.params["use_laser"] and self._occupancy is not None:
            self.filter = ParticleFilter(self._occupancy, self.filter_params)
            self.filter.initialise(x, y, theta, sd_xy, sd_th, odom=(ox, oy, oth))

    def _on_set_pose(self, request: SetPose.Request, response: SetPose.Response) -> SetPose.Response:
        frame = request.frame_id.strip().lstrip("/")
        if frame not in ("", self.params["global_frame"]):
            response.success, response.message = False, (f"frame_id '{request.frame_id}' is not the map frame "
                                                         f"'{self.params['global_frame']}'")
            return response
        problem = self._set_pose(request.x, request.y, request.theta, "localization/set_pose")
        response.success = problem is None
        response.message = problem or f"pose set to ({request.x:.2f}, {request.y:.2f}, {request.theta:.3f} rad)"
        return response

    def _on_initial_pose(self, msg: PoseWithCovarianceStamped) -> None:
        frame = msg.header.frame_id.strip().lstrip("/")
        if frame not in ("", self.params["global_frame"]):
            self.get_logger().warning(f"initialpose in frame '{msg.header.frame_id}' ignored: not "
                                      f"'{self.params['global_frame']}'")
            return
        x, y, theta = pose_xy_yaw(msg.pose.pose)
        self._set_pose(x, y, theta, "initialpose")

    # ------------------------------------------------------------------ inputs
    def _on_map(self, msg: OccupancyGrid) -> None:
        occupancy = grid_or_none(msg, self.get_logger())
        if occupancy is None:
            return
        with self._lock:
            self._occupancy = occupancy
            # (re)start the filter at the current estimate; a pose still waiting for odometry starts it later
            current = self._current_pose()
            if self._pending_pose is None and current is not None:
                self._pending_pose = current
                self._apply_pending(self._last_odom)

    def _on_tf_static(self, msg) -> None:
        add_tf_message(self.buffer, msg.transforms, static=True)

    def _current_pose(self) -> Optional[tuple[float, float, float]]:
        if self.map_T_odom is None or self._last_odom is None:
            return None
        ox, oy, oth = pose_xy_yaw(self._last_odom.pose.pose)
        return (self.map_T_odom * Transform.planar(ox, oy, oth)).xy_yaw

    def _on_odom(self, msg: Odometry) -> None:
        ox, oy, oth = pose_xy_yaw(msg.pose.pose)
        stamp = stamp_seconds(msg.header.stamp)
        self.buffer.set_transform(self.params["odom_frame"], self.params["base_frame"],
                                  Transform.planar(ox, oy, oth), stamp)
        waiting = self._waiting_scan
        if waiting is not None and stamp_seconds(waiting.header.stamp) <= stamp:
            self._waiting_scan = None
            self._update_with(waiting)
        with self._lock:
            self._last_odom = msg
            if self._pending_pose is not None:
                self._apply_pending(msg)
            if self.map_T_odom is None:
                return
            map_T_odom = self.map_T_odom
            cov = self.covariance.copy()
        self._publish(msg, map_T_odom, cov)

    def _on_scan(self, msg: LaserScan) -> None:
        """A scan newer than the newest odometry waits for the next odometry message: matched with the
        odometry of an older instant it would turn the estimate by the robot's motion in between."""
        newest = self.buffer.latest_time(self.params["base_frame"])
        if newest is not None and stamp_seconds(msg.header.stamp) > newest:
            self._waiting_scan = msg
            return
        self._update_with(msg)

    def _update_with(self, msg: LaserScan) -> None:
        with self._lock:
            pf = self.filter
            if pf is None:
                return
        stamp = stamp_seconds(msg.header.stamp)
        p = self.params
        try:
            odom_T_base = self.buffer.lookup(p["odom_frame"], p["base_frame"], stamp)
        except TransformError as exc:
            self.get_logger().warning(f"scan skipped: no odometry at its time ({exc})",
                                      throttle_duration_sec=5.0)
            return
        offset = (0.0, 0.0, 0.0)
        frame = msg.header.frame_id.lstrip("/")
        if frame and frame != p["base_frame"]:
            try:
                offset = self.buffer.lookup(p["base_frame"], frame).xy_yaw
            except TransformError:
                self.get_logger().warning(f"laser frame '{frame}' unknown: taken as {p['base_frame']}",
                                          throttle_duration_sec=30.0)
        odom = odom_T_base.xy_yaw
        with self._lock:
            if self.filter is not pf:
                return
            pf.odometry(odom)
            n = len(msg.ranges)
            angles = msg.angle_min + msg.angle_increment * np.arange(n)
            if pf.scan(np.asarray(msg.ranges, dtype=float), angles, msg.range_min, msg.range_max, offset):
                est = pf.estimate
                self.map_T_odom = Transform.planar(est.x, est.y, est.theta) * Transform.planar(*odom).inverse()
                self.covariance = est.covariance
                self.scan_updates += 1
                self.debug(f"filter update {self.scan_updates}: ({est.x:.3f}, {est.y:.3f}, {est.theta:.3f}), "
                           f"{pf.particle_count} particles")

    # ------------------------------------------------------------------ output
    def _publish(self, odom: Odometry, map_T_odom: Transform, cov: np.ndarray) -> None:
        p = self.params
        ox, oy, oth = pose_xy_yaw(odom.pose.pose)
        x, y, theta = (map_T_odom * Transform.planar(ox, oy, oth)).xy_yaw
        msg = Odometry()
        msg.header.stamp = odom.header.stamp
        msg.header.frame_id = p["global_frame"]
        msg.child_frame_id = p["base_frame"]
        fill_pose(msg.pose.pose, x, y, theta)
        c = np.zeros((6, 6))
        idx = [0, 1, 5]
        for i in range(3):
            for j in range(3):
                c[idx[i], idx[j]] = cov[i, j]
        msg.pose.covariance = c.ravel().tolist()
        msg.twist = odom.twist
        self.pose_pub.publish(msg)
        if self.tf_pub is not None:
            self.tf_pub.publish(TFMessage(transforms=[transform_to_msg(map_T_odom, p["global_frame"],
                                                                       p["odom_frame"], odom.header.stamp)]))


def main(args: Optional[list[str]] = None) -> None:
    spin_node(LocalizationNode, args, threads=2)


if __name__ == "__main__":
    main()
