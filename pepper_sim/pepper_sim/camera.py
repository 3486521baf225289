"""Rendering the simulated exhibition for Pepper's cameras and laser (numpy, no rclpy).

The room walls come from the occupancy map (ray cast per azimuth, then looked up per pixel), the floor and
ceiling are planes, exhibits and visitors are upright textured quads z-tested against them. The camera
follows the base pose, the leg joints (hip and knee lean) and the head joints, so body motion moves what the
camera sees.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Mapping, Optional

import numpy as np

from dec_common import pepper_body
from dec_common.occupancy_map import FREE, OccupancyMap
from dec_common.pepper import CameraModel
from dec_common.robot_backend import ImageFace

from .scene import Scene

TORSO_HEIGHT = pepper_body.TORSO_HEIGHT   # torso above the floor at zero hip/knee angles (m)
NECK_OFFSET = pepper_body.NECK_OFFSET
CAMERA_TOP_OFFSET = pepper_body.CAMERA_OFFSETS["top"]


def rotation(yaw: float, pitch: float) -> np.ndarray:
    """World-from-body rotation for a heading ``yaw`` and a downward ``pitch`` (NAOqi HeadPitch sign)."""
    return pepper_body.rot_z(yaw) @ pepper_body.rot_y(pitch)


def camera_pose(x: float, y: float, theta: float, head_yaw: float, head_pitch: float,
                offset: np.ndarray = CAMERA_TOP_OFFSET,
                legs: Optional[Mapping[str, float]] = None) -> tuple[np.ndarray, np.ndarray]:
    """(position, world-from-camera-body rotation) of a head camera for a base pose, head angles and the
    leg angles in ``legs`` (HipRoll, HipPitch, KneePitch: the torso, head and cameras lean with them)."""
    angles = dict(legs or {}, HeadYaw=head_yaw, HeadPitch=head_pitch)
    p, r = pepper_body.head_in_world(x, y, theta, angles)
    return p + r @ np.asarray(offset, dtype=float), r


def cast_rays(room: OccupancyMap, x: float, y: float, angles: np.ndarray, max_range: float,
              step: Optional[float] = None, blocked: Optional[np.ndarray] = None) -> np.ndarray:
    """Distance from (x, y) along each angle to the boundary of the first non-free cell (max_range if none).

    Exact cell-boundary intersection (a vectorised DDA): the crossings of every beam with the vertical and
    with the horizontal grid lines up to ``max_range`` are computed at once, the cell entered at each is
    looked up, and the nearer first blocked one wins. Outside the map counts as a wall. ``step`` is
    accepted for callers of the former sampling version and ignored."""
    grid_blocked = blocked if blocked is not None else room.grid != FREE
    flat = (_padded(grid_blocked) if blocked is not None else _pad(grid_blocked)).ravel()
    h, w = grid_blocked.shape
    res = float(room.resolution)
    angles = np.asarray(angles, dtype=np.float64)
    px = (x - room.origin[0]) / res          # the position in cell units
    py = (y - room.origin[1]) / res
    limit = max_range / res
    c0, r0 = math.floor(px), math.floor(py)
    if not (0 <= c0 < w and 0 <= r0 < h) or grid_blocked[r0, c0]:
        return np.zeros(len(angles), dtype=np.float32)   # in a wall or off the map
    dx, dy = np.cos(angles), np.sin(angles)
    first = np.full(len(angles), np.float32(limit), dtype=np.float32)
    ray = np.arange(len(angles))
    stride = w + 2
    for along, across, p_along, p_across, start, n_cells, n_other in ((dx, dy, px, py, c0, w, h),
                                                                      (dy, dx, py, px, r0, h, w)):
        # the lines along = start + 1, start + 2, ... (going up) or start, start - 1, ... (going down); a beam
        # leaves the map (the padding: a wall) by the line max(n_cells - start, start + 1) - 1 at the latest,
        # so later crossings are never the first hit
        up = along >= 0
        inv = 1.0 / np.maximum(np.abs(along), 1e-9)
        n = min(int(math.ceil(limit * float(np.abs(along).max()))) + 2, max(n_cells - start, start + 1))
        k = np.arange(n, dtype=np.float32)
        t0 = np.where(up, start + 1 - p_along, p_along - start) * inv       # distance to the first line
        t = k[None, :] * inv.astype(np.float32)[:, None]
        t += t0.astype(np.float32)[:, None]
        other = t * across.astype(np.float32)[:, None]
        other += np.float32(p_across)
        np.floor(other, out=other)
        np.clip(other, -1, n_other, out=other)
        other_i = other.astype(np.int32)
        other_i += 1                                                       # the padded grid's index
        # the cell entered at each crossing, padded: start + 2 + k going up, start - k going down
        entered = np.where(up, start + 2, start)[:, None].astype(np.int32) + \
            np.where(up, 1, -1)[:, None].astype(np.int32) * np.arange(n, dtype=np.int32)[None, :]
        np.clip(entered, 0, n_cells + 1, out=entered)
        if n_cells == w:
            other_i *= stride
            other_i += entered
        else:
            entered *= stride
            other_i += entered
        hit = flat.take(other_i)
        idx = np.argmax(hit, axis=1)
        got = hit[ray, idx]
        first = np.where(got, np.minimum(first, t[ray, idx]), first)
    return np.minimum(first * np.float32(res), np.float32(max_range)).astype(np.float32)


_PADDED: dict = {}
_PADDED_MAX = 4     # the renderers' own blocked grids: a handful per process


def _pad(blocked: np.ndarray) -> np.ndarray:
    padded = np.ones((blocked.shape[0] + 2, blocked.shape[1] + 2), dtype=bool)
    padded[1:-1, 1:-1] = blocked
    return padded


def _padded(blocked: np.ndarray) -> np.ndarray:
    """The padded grid of a caller's long-lived blocked array, cached (a few arrays at most: the cache keeps
    each array alive, so a new array per call would grow it without bound)."""
    key = id(blocked)
    cached = _PADDED.get(key)
    if cached is None or cached[0] is not blocked:
        while len(_PADDED) >= _PADDED_MAX:
            _PADDED.pop(next(iter(_PADDED)))
        _PADDED[key] = cached = (blocked, _pad(blocked))
    return cached[1]


@dataclass
class Billboard:
    """A visitor drawn as an upright quad turned towards the camera."""
    x: float
    y: float
    height: float
    texture: np.ndarray
    width: float


class Renderer:
    """Colour and depth images of the scene for one camera model."""

    def __init__(self, scene: Scene, camera: CameraModel, max_range: float = 12.0,
                 background_scale: float = 0.5):
        """``background_scale``: resolution of the walls, floor and ceiling relative to the image (they
        carry little detail and are upscaled); exhibits and visitors are always drawn at full resolution."""
        self.scene = scene
        self.camera = camera
        self.max_range = max_range
        self._blocked = scene.room.grid != FREE
        self._full_dirs, self._full_inv_norm = self._body_dirs(camera.width, camera.height, 1.0)
        self.bg_size = (max(8, int(round(camera.width * background_scale))),
                        max(6, int(round(camera.height * background_scale))))
        self.bins = self.bg_size[0]
        bg_dirs, _ = self._body_dirs(self.bg_size[0], self.bg_size[1], self.bg_size[0] / camera.width)
        self._dirs_t = np.ascontiguousarray(bg_dirs.reshape(-1, 3).T)
        self._palette = np.array([scene.wall_color, scene.wall_color * 0.8, scene.floor_colors[0],
                                  scene.floor_colors[1], scene.ceiling_color], dtype=np.float32)
        self._background: Optional[tuple] = None   # (camera pose, the room rendered from it)

    def _body_dirs(self, width: int, height: int, scale: float) -> tuple[np.ndarray, np.ndarray]:
        """Unit body-frame ray directions (x forward, y left, z up) for an image of this size, and the
        optical-axis component (depth per unit range) of each."""
        cam = self.camera
        u = (np.arange(width, dtype=np.float32) + 0.5) / scale - 0.5
        v = (np.arange(height, dtype=np.float32) + 0.5) / scale - 0.5
        uu, vv = np.meshgrid(u, v)
        d = np.stack([np.ones_like(uu), -(uu - cam.cx) / cam.fx, -(vv - cam.cy) / cam.fy], axis=-1)
        norm = np.linalg.norm(d, axis=-1, keepdims=True)
        return (d / norm).astype(np.float32), (1.0 / norm[..., 0]).astype(np.float32)

    def render(self, position: np.ndarray, rot: np.ndarray, billboards: Iterable[Billboard] = ()) \
            -> tuple[np.ndarray, np.ndarray]:
        """(RGB uint8 H x W x 3, depth float32 metres along the optical axis, 0 = no return).

        The static room (walls, floor, ceiling and exhibits) depends only on the camera pose: it is kept for
        the last pose, so a frame where only visitors moved draws just their billboards over a copy of it."""
        key = (position.tobytes(), rot.tobytes())
        kept = self._background            # (pose, room): one attribute, read and replaced whole
        if kept is None or kept[0] != key:
            kept = self._background = (key, self._room(position, rot))
        room_img, room_depth, no_return = kept[1]
        billboards = list(billboards)
        if not billboards:
            return room_img.copy(), self._no_return_zeroed(room_depth.copy(), no_return)
        img, depth = room_img.copy(), room_depth.copy()
        for b in billboards:
            yaw = math.atan2(position[1] - b.y, position[0] - b.x)
            self._draw_quad(img, depth, position, rot, b.x, b.y, yaw, b.width, 0.0, b.height,
                            b.texture, two_sided=True)
        return img, self._no_return_zeroed(depth, no_return)

    def _no_return_zeroed(self, depth: np.ndarray, no_return: Optional[np.ndarray]) -> np.ndarray:
        """Pixels that saw nothing within range (and nothing drawn nearer over them) read 0."""
        if no_return is not None:
            flat = depth.reshape(-1)
            far = no_return[flat[no_return] > np.float32(self.max_range * 0.999)]
            flat[far] = 0.0
        return depth

    def _room(self, position: np.ndarray, rot: np.ndarray) \
            -> tuple[np.ndarray, np.ndarray, Optional[np.ndarray]]:
        """The static room from one camera pose: (RGB uint8, depth float32 before the no-return pixels are
        zeroed, the flat indices of those pixels or None).

        Written for speed on one core: flat arrays, a palette lookup instead of masked writes, in-place
        arithmetic (the same float32 operations in the same order as a plain version)."""
        cam = self.camera
        scene = self.scene
        d = rot.astype(np.float32) @ self._dirs_t          # world directions, 3 x N (rows contiguous)
        dx, dy, dz = d[0], d[1], d[2]
        horiz = dx * dx
        horiz += dy * dy
        np.sqrt(horiz, out=horiz)
        horiz += np.float32(1e-9)
        azimuth = np.arctan2(dy, dx)
        a_min, a_max = float(azimuth.min()), float(azimuth.max())
        if a_max - a_min > math.pi:  # the view straddles +-pi
            azimuth[azimuth < 0] += np.float32(2 * math.pi)
            a_min, a_max = float(azimuth.min()), float(azimuth.max())
        angles = np.linspace(a_min, a_max, self.bins, dtype=np.float32)
        wall_dist = cast_rays(scene.room, float(position[0]), float(position[1]), angles, self.max_range,
                              blocked=self._blocked)
        scale = np.float32((self.bins - 1) / max(a_max - a_min, 1e-9))
        azimuth -= np.float32(a_min)
        azimuth *= scale
        azimuth += np.float32(0.5)
        idx = azimuth.astype(np.int32)
        np.clip(idx, 0, self.bins - 1, out=idx)
        rng_wall = wall_dist.take(idx)
        rng_wall /= horiz
        cz = np.float32(position[2])
        down = dz < 0
        numer = np.where(down, -cz, np.float32(scene.wall_height) - cz)
        with np.errstate(divide="ignore"):
            rng_plane = np.divide(numer, dz, out=numer)
        rng_plane[~np.isfinite(rng_plane)] = np.float32(1e6)
        is_wall = rng_wall <= rng_plane
        rng = np.minimum(rng_wall, rng_plane, out=rng_wall)
        hx = dx * rng
        hx += np.float32(position[0])
        hy = dy * rng
        hy += np.float32(position[1])
        # labels: 0 wall, 1 wall panel joint, 2/3 floor tiles, 4 ceiling
        f = hx + hy
        f -= np.floor(f)
        hz = np.multiply(dz, rng, out=horiz)
        hz += cz - np.float32(1.0)
        joint = f < 0.03
        joint |= f > 0.97
        np.abs(hz, out=hz)
        joint |= hz < 0.02
        hx *= 2
        np.floor(hx, out=hx)
        hy *= 2
        np.floor(hy, out=hy)
        hx += hy
        checker = hx.astype(np.int32)
        checker &= 1
        label = checker.astype(np.uint8)
        label += np.uint8(2)
        label[~down] = 4
        np.copyto(label, joint, where=is_wall)
        color = self._palette.take(label, axis=0)
        shade = rng * np.float32(0.05)
        np.subtract(np.float32(1.15), shade, out=shade)
        np.clip(shade, 0.55, 1.0, out=shade)
        color *= shade[:, None]
        import cv2
        bw, bh = self.bg_size
        full = (cam.width, cam.height)
        img = cv2.resize(color.reshape(bh, bw, 3), full, interpolation=cv2.INTER_LINEAR)
        rng_img = cv2.resize(rng.reshape(bh, bw), full, interpolation=cv2.INTER_NEAREST)
        # nearest-neighbour upscaling only repeats samples: no sample beyond range, no pixel beyond range
        no_return = np.flatnonzero(rng_img > self.max_range) if bool((rng > self.max_range).any()) else None
        depth = np.multiply(rng_img, self._full_inv_norm, out=rng_img)
        for quad in scene.quads:
            self._draw_quad(img, depth, position, rot, quad.x, quad.y, quad.yaw, quad.width,
                            quad.z_min, quad.z_max, quad.texture, two_sided=False)
        rgb = np.empty(img.shape, dtype=np.uint8)
        np.clip(img, 0, 255, out=rgb, casting="unsafe")     # truncated, as astype would
        return rgb, depth, no_return

    def _draw_quad(self, img, depth, position, rot, qx, qy, yaw, width, z0, z1, texture,
                   two_sided: bool) -> None:
        """Draw an upright textured quad into ``img`` (float32 or uint8: drawn values are in 0..255 and
        truncated there, as the final conversion of a float image would): the texture is warped by the quad's
        homography (OpenCV) and z-tested per pixel; the plane's depth is a ratio of linear functions of the
        pixel coordinates."""
        import cv2
        cam = self.camera
        cos_yaw, sin_yaw = math.cos(yaw), math.sin(yaw)
        px, py = float(position[0]), float(position[1])
        if not two_sided and (px - qx) * cos_yaw + (py - qy) * sin_yaw <= 0:
            return  # seen from behind
        # corners: top-left, top-right, bottom-right, bottom-left as the viewer sees the front
        tx, ty = -sin_yaw * width / 2, cos_yaw * width / 2
        corners = np.array([[qx - tx, qy - ty, z1], [qx + tx, qy + ty, z1],
                            [qx + tx, qy + ty, z0], [qx - tx, qy - ty, z0]])
        body = (corners - np.asarray(position, dtype=float)) @ rot       # rows: rot.T @ (c - p)
        if (body[:, 0] <= 0.05).any():
            return  # crossing the image plane: too close to draw as a perspective warp
        uv = np.empty((4, 2), dtype=np.float32)
        uv[:, 0] = cam.cx - cam.fx * body[:, 1] / body[:, 0]
        uv[:, 1] = cam.cy - cam.fy * body[:, 2] / body[:, 0]
        u0, v0 = (math.floor(float(c)) for c in uv.min(axis=0))
        u1, v1 = (math.ceil(float(c)) for c in uv.max(axis=0))
        u0, v0, u1, v1 = max(u0, 0), max(v0, 0), min(u1, cam.width - 1), min(v1, cam.height - 1)
        if u0 > u1 or v0 > v1:
            return
        th, tw = texture.shape[:2]
        src = np.float32([[0, 0], [tw - 1, 0], [tw - 1, th - 1], [0, th - 1]])
        homography = cv2.getPerspectiveTransform(src, uv - np.float32([u0, v0]))
        box = (u1 - u0 + 1, v1 - v0 + 1)
        warped = cv2.warpPerspective(texture, homography, box, flags=cv2.INTER_LINEAR,
                                     borderMode=cv2.BORDER_CONSTANT, borderValue=(0, 0, 0, 0))
        draw = warped[..., 3] > 127                     # the texture's opaque pixels in the box
        if not draw.any():
            return
        # plane depth: z = ((q - p) . n) / (n_body . (1, -(u - cx)/fx, -(v - cy)/fy))
        nb = rot.T @ np.array([cos_yaw, sin_yaw, 0.0])
        num = (qx - px) * cos_yaw + (qy - py) * sin_yaw
        us = np.arange(u0, u1 + 1, dtype=np.float32)
        vs = np.arange(v0, v1 + 1, dtype=np.float32)
        den = (np.float32(nb[0]) - np.float32(nb[1]) * (us[None, :] - cam.cx) / np.float32(cam.fx)
               - np.float32(nb[2]) * (vs[:, None] - cam.cy) / np.float32(cam.fy))
        region_depth = depth[v0:v1 + 1, u0:u1 + 1]
        with np.errstate(divide="ignore", invalid="ignore"):
            z = np.divide(np.float32(num), den, out=den)
            draw &= z > 0
            draw &= z < region_depth
            if not draw.any():
                return
            shade = z * np.float32(0.05)
            np.subtract(np.float32(1.15), shade, out=shade)
            np.clip(shade, 0.6, 1.0, out=shade)
            colour = warped[..., :3] * shade[..., None]
            if img.dtype != colour.dtype:
                colour = colour.astype(img.dtype)       # values in 0..255: truncated as astype would
        # masked copies into the views (OpenCV writes the image's own memory)
        mask = draw.view(np.uint8)
        cv2.copyTo(colour, mask, img[v0:v1 + 1, u0:u1 + 1])
        cv2.copyTo(z, mask, region_depth)


@dataclass
class FaceTruth:
    """A visitor's face in the world (its centre and size in metres) and where it looks."""
    id: str
    centre: np.ndarray
    width: float
    height: float
    mutual_gaze: bool
    head_yaw: float


def project_faces(camera: CameraModel, position: np.ndarray, rot: np.ndarray, depth: np.ndarray,
                  faces: Iterable[FaceTruth], occlusion_margin: float = 0.3) -> list[ImageFace]:
    """The faces whose centre is inside the image and not hidden behind something nearer in ``depth``."""
    out = []
    h, w = depth.shape
    for f in faces:
        b = rot.T @ (np.asarray(f.centre, dtype=float) - position)      # x forward, y left, z up
        if b[0] <= 0.1:
            continue
        u = camera.cx - camera.fx * b[1] / b[0]
        v = camera.cy - camera.fy * b[2] / b[0]
        if not (0 <= u < w and 0 <= v < h):
            continue
        seen = float(depth[int(v), int(u)])
        if seen > 0 and seen < b[0] - occlusion_margin:
            continue   # something stands between the camera and the face
        out.append(ImageFace(f.id, float(u), float(v), camera.fx * f.width / b[0], camera.fy * f.height / b[0],
                             float(b[0]), f.mutual_gaze, f.head_yaw))
    return out


def laser_scan(room: OccupancyMap, x: float, y: float, theta: float, angles: np.ndarray,
               obstacles: Iterable[tuple[float, float, float]] = (), max_range: float = 5.0,
               min_range: float = 0.1) -> np.ndarray:
    """Ranges of a planar laser at the base: walls from the map, visitors as circles (x, y, radius)."""
    world = angles + theta
    ranges = cast_rays(room, x, y, world, max_range)
    for ox, oy, radius in obstacles:
        # ray-circle intersection
        fx, fy = x - ox, y - oy
        dxs, dys = np.cos(world), np.sin(world)
        b = fx * dxs + fy * dys
        c = fx * fx + fy * fy - radius * radius
        disc = b * b - c
        hit = disc >= 0
        tt = -b - np.sqrt(np.where(hit, disc, 0.0))
        ranges = np.where(hit & (tt > 0) & (tt < ranges), tt, ranges)
    return np.clip(ranges, min_range, max_range).astype(np.float32)
