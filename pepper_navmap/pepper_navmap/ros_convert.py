"""Conversions between the cores' numpy types and ROS messages (nav_msgs, geometry_msgs, tf2_msgs)."""
from __future__ import annotations

import math
from typing import Any, Optional

import numpy as np
from geometry_msgs.msg import Pose, PoseStamped, TransformStamped
from nav_msgs.msg import OccupancyGrid, Path

from dec_common.geometry import yaw_of, yaw_quaternion
from dec_common.occupancy_map import OccupancyMap
from dec_common.transforms import Transform


def grid_to_msg(occupancy: OccupancyMap, frame_id: str, stamp) -> OccupancyGrid:
    """nav_msgs/OccupancyGrid of a map (row-major from the lower-left cell, as map_server publishes)."""
    msg = OccupancyGrid()
    msg.header.frame_id = frame_id
    msg.header.stamp = stamp
    msg.info.map_load_time = stamp
    msg.info.resolution = float(occupancy.resolution)
    msg.info.height, msg.info.width = (int(v) for v in occupancy.grid.shape)
    ox, oy, oyaw = occupancy.origin
    msg.info.origin.position.x, msg.info.origin.position.y = float(ox), float(oy)
    q = yaw_quaternion(oyaw)
    o = msg.info.origin.orientation
    o.x, o.y, o.z, o.w = q
    msg.data = np.clip(occupancy.grid, -1, 100).astype(np.int8).ravel().tolist()
    return msg


def grid_from_msg(msg: OccupancyGrid) -> OccupancyMap:
    """An OccupancyMap of a nav_msgs/OccupancyGrid; ValueError when its size and data disagree."""
    h, w = int(msg.info.height), int(msg.info.width)
    data = np.asarray(msg.data, dtype=np.int16)
    if h * w == 0 or data.size != h * w or msg.info.resolution <= 0:
        raise ValueError(f"occupancy grid of {w}x{h} cells with {data.size} values at resolution "
                         f"{msg.info.resolution}")
    origin = msg.info.origin
    return OccupancyMap(grid=data.reshape(h, w), resolution=float(msg.info.resolution),
                        origin=(float(origin.position.x), float(origin.position.y), yaw_of(origin.orientation)),
                        source=msg.header.frame_id)


def grid_or_none(msg: OccupancyGrid, logger: Any, what: str = "map") -> Optional[OccupancyMap]:
    """grid_from_msg, or None after an error line naming what was ignored (a bad grid never stops a node)."""
    try:
        return grid_from_msg(msg)
    except ValueError as exc:
        logger.error(f"{what} ignored: {exc}")
        return None


def pose_xy_yaw(pose: Pose) -> tuple[float, float, float]:
    return float(pose.position.x), float(pose.position.y), yaw_of(pose.orientation)


def fill_pose(pose: Pose, x: float, y: float, theta: float) -> Pose:
    pose.position.x, pose.position.y, pose.position.z = float(x), float(y), 0.0
    o = pose.orientation
    o.x, o.y, o.z, o.w = yaw_quaternion(theta)
    return pose


def path_to_msg(points: np.ndarray, goal_yaw: float, frame_id: str, stamp) -> Path:
    """nav_msgs/Path with each pose facing along the path (the last one the goal heading)."""
    msg = Path()
    msg.header.frame_id = frame_id
    msg.header.stamp = stamp
    pts = np.asarray(points, dtype=float)
    for i, (x, y) in enumerate(pts):
        if i + 1 < len(pts):
            yaw = math.atan2(pts[i + 1, 1] - y, pts[i + 1, 0] - x)
        else:
            yaw = goal_yaw
        ps = PoseStamped()
        ps.header = msg.header
        fill_pose(ps.pose, x, y, yaw)
        msg.poses.append(ps)
    return msg


def transform_to_msg(value: Transform, parent: str, child: str, stamp) -> TransformStamped:
    ts = TransformStamped()
    ts.header.frame_id = parent
    ts.header.stamp = stamp
    ts.child_frame_id = child
    t = ts.transform.translation
    t.x, t.y, t.z = value.translation
    r = ts.transform.rotation
    r.x, r.y, r.z, r.w = value.rotation
    return ts


def quaternion_problem(q) -> Optional[str]:
    """Why a goal orientation cannot be used, or None."""
    values = (q.x, q.y, q.z, q.w)
    if not all(math.isfinite(v) for v in values):
        return "orientation has a NaN or infinite component"
    norm = math.sqrt(sum(v * v for v in values))
    if abs(norm - 1.0) > 0.05:
        return f"orientation is not a unit quaternion (norm {norm:.3f})"
    return None
