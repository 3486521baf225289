"""The simulated exhibition: room (occupancy map), exhibits, and visitor appearances (no rclpy).

A scene comes from a scene file (``load_scene``: a map reference, colours and an explicit ``exhibits:``
list, or an ``environment:`` knowledge base) or straight from a Nav2 map YAML and a DEC environment
knowledge base (``scene_from_environment``): walls are the map's occupied cells, one exhibit panel stands
at each exhibit's gesture target facing the robot's goal pose there, and the robot starts at the
knowledge base's start pose (its first tour location).

Visitors are drawn as upright cut-outs made from real photographs that ship in PyPI packages
(scikit-image's astronaut, matplotlib's Grace Hopper), so face and person detectors have real faces to find.
"""
from __future__ import annotations

import importlib.util
import math
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Optional

import numpy as np
import yaml

from dec_common.environment_kb import KnowledgeError, load_environment_kb
from dec_common.occupancy_map import MapError, OccupancyMap, load_map


class SceneError(ValueError):
    """A scene file that cannot be used; names the file and entry."""


@dataclass
class Quad:
    """An upright textured rectangle in the map frame (poster, exhibit panel)."""
    name: str
    x: float
    y: float
    yaw: float            # direction the front faces, radians
    width: float
    z_min: float
    z_max: float
    texture: np.ndarray   # H x W x 4 RGBA uint8


@dataclass
class Scene:
    room: OccupancyMap
    wall_height: float
    wall_color: np.ndarray
    floor_colors: tuple[np.ndarray, np.ndarray]
    ceiling_color: np.ndarray
    quads: list[Quad] = field(default_factory=list)
    exhibits: list[dict] = field(default_factory=list)
    #: the robot's start pose (x, y, theta in rad) from an environment knowledge base; None: the scenario's
    robot_start: Optional[tuple[float, float, float]] = None
    environment: str = ""          # the environment knowledge base the exhibits come from ("" : none)


def _color(value, where: str) -> np.ndarray:
    if not (isinstance(value, list) and len(value) == 3 and all(isinstance(v, (int, float)) for v in value)):
        raise SceneError(f"{where}: a colour must be [r, g, b] (0..255), got {value!r}")
    return np.array(value, dtype=np.float32)


def poster_texture(color: np.ndarray, seed: int, size: tuple[int, int] = (96, 128)) -> np.ndarray:
    """A poster: a framed panel with a bold pattern (salient on a plain wall)."""
    h, w = size
    rng = np.random.default_rng(seed)
    tex = np.zeros((h, w, 4), dtype=np.uint8)
    tex[..., :3] = 30
    tex[..., 3] = 255
    inner = tex[4:-4, 4:-4, :3]
    inner[:] = color.astype(np.uint8)
    for _ in range(3):  # a few blocks of a contrasting colour
        y0, x0 = rng.integers(8, h // 2), rng.integers(8, w // 2)
        inner[y0:y0 + h // 4, x0:x0 + w // 3] = (255 - color).astype(np.uint8)
    return tex


#: distinct panel colours for exhibits made from a knowledge base (cycled)
EXHIBIT_COLORS = ((40, 150, 60), (220, 170, 20), (30, 90, 200), (200, 50, 50), (150, 60, 170),
                  (20, 160, 170), (230, 110, 30), (110, 70, 40), (240, 90, 160), (90, 170, 240))
PANEL_WIDTH = 1.0          # m, an exhibit panel made from a knowledge base
PANEL_HALF_HEIGHT = 0.55   # m above and below the gesture target (not below the floor)
WALL_GAP = 0.03            # m between a wall and a panel hung on it
DEFAULT_LOOKS = {"wall_height": 2.5, "wall_color": [205, 200, 190], "floor_color": [125, 110, 95],
                 "floor_color_2": [105, 92, 80], "ceiling_color": [235, 235, 232]}


def _empty_scene(room: OccupancyMap, looks: dict, where: str) -> Scene:
    looks = {**DEFAULT_LOOKS, **{k: v for k, v in looks.items() if k in DEFAULT_LOOKS}}
    return Scene(room=room, wall_height=float(looks["wall_height"]),
                 wall_color=_color(looks["wall_color"], f"{where}: wall_color"),
                 floor_colors=(_color(looks["floor_color"], f"{where}: floor_color"),
                               _color(looks["floor_color_2"], f"{where}: floor_color_2")),
                 ceiling_color=_color(looks["ceiling_color"], f"{where}: ceiling_color"))


def _add_exhibit(scene: Scene, ex: dict) -> None:
    index = len(scene.quads)
    scene.quads.append(Quad(name=str(ex["name"]), x=float(ex["x"]), y=float(ex["y"]), yaw=float(ex["yaw"]),
                            width=float(ex["width"]), z_min=float(ex["z_min"]), z_max=float(ex["z_max"]),
                            texture=poster_texture(np.array(ex["color"], dtype=np.float32), index)))
    scene.exhibits.append(dict(ex))


def panel_position(room: OccupancyMap, target: tuple[float, float], toward: tuple[float, float]) -> tuple[float, float]:
    """Where a panel for a gesture target stands: the target itself on a free cell; a target inside a wall
    (or in unknown space behind it) moves toward the robot to the wall's face, ``WALL_GAP`` in front of it."""
    tx, ty = target
    dx, dy = toward[0] - tx, toward[1] - ty
    dist = math.hypot(dx, dy)
    if not bool(room.occupied(tx, ty)) or dist < 1e-6:
        return tx, ty
    step = room.resolution / 4.0
    for i in range(1, int(dist / step) + 1):
        x, y = tx + dx / dist * step * i, ty + dy / dist * step * i
        if not bool(room.occupied(x, y)):
            return x + dx / dist * WALL_GAP, y + dy / dist * WALL_GAP
    return tx, ty


def exhibits_from_environment(room: OccupancyMap, environment: str | Path) -> tuple[list[dict], tuple]:
    """The exhibit panels (scene file ``exhibits:`` entries, with ``location``, ``target`` and ``robot_pose``
    added) of an environment knowledge base's exhibits, and its start pose (x, y, theta in rad)."""
    try:
        kb = load_environment_kb(environment)
    except KnowledgeError as exc:
        raise SceneError(str(exc)) from None
    exhibits = []
    for i, loc in enumerate(kb.exhibits()):
        tx, ty, tz = loc.target
        x, y = panel_position(room, (tx, ty), (loc.x, loc.y))
        if math.hypot(loc.x - tx, loc.y - ty) < 1e-6:
            yaw = loc.theta + math.pi      # the robot stands on the target: the panel faces along its heading back
        else:
            yaw = math.atan2(loc.y - ty, loc.x - tx)
        z_min = max(0.0, tz - PANEL_HALF_HEIGHT)
        exhibits.append({"name": loc.description, "x": x, "y": y, "yaw": yaw, "width": PANEL_WIDTH,
                         "z_min": z_min, "z_max": max(z_min + 0.3, tz + PANEL_HALF_HEIGHT),
                         "color": list(EXHIBIT_COLORS[i % len(EXHIBIT_COLORS)]), "location": loc.id,
                         "target": [tx, ty, tz], "robot_pose": [loc.x, loc.y, loc.theta]})
    start = kb.start()
    return exhibits, (start.x, start.y, start.theta)


def scene_from_environment(map_yaml: str | Path, environment: str | Path, looks: Optional[dict] = None) -> Scene:
    """The world of a Nav2 map and a DEC environment knowledge base: walls where the map is occupied, a panel
    per exhibit at its gesture target, the robot's start pose from the knowledge base (``looks``: the
    scene file colour keys)."""
    try:
        room = load_map(map_yaml)
    except MapError as exc:
        raise SceneError(f"cannot build the simulated room: {exc}") from None
    scene = _empty_scene(room, looks or {}, str(map_yaml))
    exhibits, scene.robot_start = exhibits_from_environment(room, environment)
    for ex in exhibits:
        _add_exhibit(scene, ex)
    scene.environment = str(environment)
    return scene


def load_scene(path: str | Path) -> Scene:
    """Load a scene YAML: a map reference, colours, and an explicit ``exhibits:`` list and/or an
    ``environment:`` knowledge base (its exhibits and start pose); paths are relative to the file."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except (OSError, yaml.YAMLError) as exc:
        raise SceneError(f"{path}: cannot read scene: {exc}") from exc
    if "map" not in data:
        raise SceneError(f"{path}: missing key 'map'")
    map_path = Path(data["map"]) if Path(data["map"]).is_absolute() else path.parent / data["map"]
    try:
        room = load_map(map_path)
    except MapError as exc:
        raise SceneError(f"{path}: {exc}") from None
    scene = _empty_scene(room, data, str(path))
    for i, ex in enumerate(data.get("exhibits") or []):
        where = f"{path}: exhibits[{i}]"
        for key in ("name", "x", "y", "yaw", "width", "z_min", "z_max", "color"):
            if key not in ex:
                raise SceneError(f"{where} ({ex.get('name', '?')}): missing key '{key}'")
        _color(ex["color"], where)
        _add_exhibit(scene, ex)
    if data.get("environment"):
        env = Path(data["environment"])
        env = env if env.is_absolute() else path.parent / env
        exhibits, scene.robot_start = exhibits_from_environment(room, env)
        for ex in exhibits:
            _add_exhibit(scene, ex)
        scene.environment = str(env)
    return scene


# ---------------------------------------------------------------------- visitor appearances
PHOTOS = ("astronaut", "grace_hopper")


def _package_file(package: str, relative: str) -> Path:
    """A data file shipped inside an installed package, found without importing the package (importing
    scikit-image and matplotlib for two pictures would cost the simulator some 50 MB of memory)."""
    spec = importlib.util.find_spec(package)
    if spec is None or not spec.submodule_search_locations:
        raise SceneError(f"visitor photos need the package '{package}' installed")
    path = Path(list(spec.submodule_search_locations)[0]) / relative
    if not path.is_file():
        raise SceneError(f"visitor photo {path} is missing from the installed '{package}'")
    return path


def _read_rgb(path: Path) -> np.ndarray:
    import cv2
    img = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if img is None:
        raise SceneError(f"visitor photo {path} could not be read")
    return cv2.cvtColor(img, cv2.COLOR_BGR2RGB)


@lru_cache(maxsize=None)
def _photo(name: str) -> tuple[np.ndarray, tuple, tuple, tuple]:
    """(RGB image, head ellipse centre, head ellipse axes, torso box x0, y0, x1) of a shipped photo."""
    if name == "astronaut":     # scikit-image's data.astronaut()
        return _read_rgb(_package_file("skimage", "data/astronaut.png")), (225, 108), (80, 102), (25, 205, 365)
    if name == "grace_hopper":  # matplotlib's sample data
        path = _package_file("matplotlib", "mpl-data/sample_data/grace_hopper.jpg")
        return _read_rgb(path), (262, 200), (118, 178), (15, 330, 512)
    raise SceneError(f"unknown visitor photo '{name}' (available: {', '.join(PHOTOS)})")


@lru_cache(maxsize=None)
def _cutout_mask(photo: str) -> np.ndarray:
    """The head-and-shoulders cut-out of a shipped photo (255 inside)."""
    import cv2
    img, (hx, hy), (ax, ay), (tx0, ty0, tx1) = _photo(photo)
    h_img, w_img = img.shape[:2]
    mask = np.zeros((h_img, w_img), np.uint8)
    cv2.ellipse(mask, (hx, hy), (ax, ay), 0, 0, 360, 255, -1)
    cv2.rectangle(mask, (tx0, ty0), (tx1, h_img - 1), 255, -1)
    cv2.ellipse(mask, ((tx0 + tx1) // 2, ty0 + 10), ((tx1 - tx0) // 2, 60), 0, 180, 360, 255, -1)
    return mask


#: each photo's head (hair to chin) as an ellipsoid: centre (x, y) and semi-axes (x, y) in photo pixels; its
#: depth semi-axis equals the x one, so a turn about the vertical keeps the head's outline
HEADS = {"astronaut": ((228, 95), (74, 88)), "grace_hopper": ((262, 185), (102, 150))}
#: where each photo shows the hair (or hat) that the back of its turned head takes (x0, y0, x1, y1)
HAIR = {"astronaut": (200, 20, 260, 45), "grace_hopper": (160, 100, 220, 125)}
#: the head yaw of a "side" visitor (degrees; positive: the face turns towards the viewer's left)
SIDE_HEAD_YAW_DEG = 45.0


def turned_head(img: np.ndarray, centre: tuple[float, float], axes: tuple[float, float], yaw_deg: float,
                pitch_deg: float = 0.0, hair: tuple[int, int, int, int] = (0, 0, 1, 1)) -> np.ndarray:
    """The photo with its head turned by ``yaw_deg`` (positive: the face turns towards the image's left, the
    person's right) and ``pitch_deg`` (positive: looking down).

    The frontal photo is taken as the orthographic view of an ellipsoid (``centre``, semi-axes ``axes`` and
    a depth semi-axis equal to the horizontal one): each pixel's ray is intersected with the rotated
    ellipsoid and the photo is sampled where the hit point lies when unrotated. The back of the head takes
    the median colour of the photo's ``hair`` box (x0, y0, x1, y1); a Lambert factor (light from the
    viewer, relative to the photo's own) darkens the side turned away. A head at 0, 0 is the photo itself.
    """
    import cv2
    if abs(yaw_deg) < 1e-6 and abs(pitch_deg) < 1e-6:
        return img.copy()
    (hx, hy), (a, b) = centre, axes
    c = float(a)
    h_img, w_img = img.shape[:2]
    x0, x1 = max(0, int(hx - a) - 1), min(w_img, int(hx + a) + 2)
    y0, y1 = max(0, int(hy - b) - 1), min(h_img, int(hy + b) + 2)
    xs, ys = np.meshgrid(np.arange(x0, x1, dtype=np.float64) - hx, np.arange(y0, y1, dtype=np.float64) - hy)
    cy, sy = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    cp, sp = math.cos(math.radians(pitch_deg)), math.sin(math.radians(pitch_deg))
    # view-from-head rotation (x right, y down, z towards the viewer): yaw about y, then pitch about x
    r_yaw = np.array([[cy, 0.0, -sy], [0.0, 1.0, 0.0], [sy, 0.0, cy]])
    r_pitch = np.array([[1.0, 0.0, 0.0], [0.0, cp, sp], [0.0, -sp, cp]])
    inv = (r_pitch @ r_yaw).T                      # head-from-view
    scale = np.array([1 / a, 1 / b, 1 / c])
    # the ray (x, y, t) in head coordinates, scaled to the unit sphere: p0 + t d
    p0 = (inv[:, 0][:, None, None] * xs + inv[:, 1][:, None, None] * ys) * scale[:, None, None]
    d = inv[:, 2] * scale
    qa = float(d @ d)
    qb = 2 * np.tensordot(d, p0, axes=1)
    qc = (p0 * p0).sum(axis=0) - 1.0
    disc = qb * qb - 4 * qa * qc
    hit = disc >= 0
    t = (-qb + np.sqrt(np.where(hit, disc, 0.0))) / (2 * qa)      # the root nearest the viewer
    unit = p0 + t * d[:, None, None]                                # hit point on the unit sphere
    px, py, pz = unit[0] * a, unit[1] * b, unit[2] * c
    map_x = (px + hx).astype(np.float32)
    map_y = (py + hy).astype(np.float32)
    region = cv2.remap(img, map_x, map_y, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE).astype(np.float32)
    hx0, hy0, hx1, hy1 = hair
    region[pz < 0] = np.median(img[hy0:hy1, hx0:hx1].reshape(-1, img.shape[2]), axis=0)
    # Lambert shading relative to the photo's: the normal of the unit sphere point, in head and view frames
    normal = unit / np.linalg.norm(unit, axis=0, keepdims=True).clip(1e-9)
    n_view_z = np.tensordot((r_pitch @ r_yaw)[2], normal, axes=1)
    n_photo_z = np.clip(normal[2], 0.0, 1.0)
    shade = (0.55 + 0.45 * np.clip(n_view_z, 0.0, 1.0)) / (0.55 + 0.45 * n_photo_z)
    region *= np.clip(shade, 0.5, 1.0)[..., None]
    out = img.copy()
    patch = out[y0:y1, x0:x1]
    patch[hit] = np.clip(region[hit], 0, 255).astype(img.dtype)
    return out


def view_head_angles(view: str) -> tuple[float, float]:
    """(yaw, pitch) in degrees of a visitor's head relative to the line to the viewer for a view."""
    return (SIDE_HEAD_YAW_DEG, 0.0) if view == "side" else (0.0, 0.0)


@lru_cache(maxsize=None)
def visitor_texture(photo: str, view: str = "front", shirt: tuple = (60, 70, 120),
                    trousers: tuple = (40, 40, 50)) -> np.ndarray:
    """RGBA cut-out of a whole standing visitor, 2.5 px per cm (about 180 x 430 px for 1.7 m).

    view: "front" (faces the viewer, looks at them), "side" (head turned SIDE_HEAD_YAW_DEG away, rendered
    by ``turned_head``), "back" (seen from behind: no face). The visitor's billboard always faces the
    camera, so the head's turn relative to the camera is the view's and one texture per view serves.
    """
    import cv2
    img, (hx, hy), (ax, ay), _ = _photo(photo)
    mask = _cutout_mask(photo).copy()
    upper = img.copy()
    if view == "back":
        hair = np.array([70, 55, 40], np.uint8)
        upper[:] = np.array(shirt, np.uint8)
        head = np.zeros_like(mask)
        cv2.ellipse(head, (hx, hy), (ax, ay), 0, 0, 360, 255, -1)
        upper[head > 0] = hair
    elif view != "front":
        upper = turned_head(img, *HEADS[photo], *view_head_angles(view), hair=HAIR[photo])
    # crop to the mask's bounding box and scale to 2.5 px/cm: the photo covers the top 0.75 m of the person
    ys, xs = np.nonzero(mask)
    rows, cols = slice(ys.min(), ys.max() + 1), slice(xs.min(), xs.max() + 1)
    upper, mask = upper[rows, cols], mask[rows, cols]
    top_h = int(0.75 * 250)
    scale = top_h / upper.shape[0]
    top_w = int(upper.shape[1] * scale)
    upper = cv2.resize(upper, (top_w, top_h), interpolation=cv2.INTER_AREA)
    mask = cv2.resize(mask, (top_w, top_h), interpolation=cv2.INTER_NEAREST)
    legs_h = int(0.95 * 250)
    total = np.zeros((top_h + legs_h, top_w, 4), np.uint8)
    total[:top_h, :, :3] = upper
    total[:top_h, :, 3] = mask
    leg_w = top_w // 5
    cx = top_w // 2
    for x0 in (cx - leg_w - 4, cx + 4):  # two legs and shoes
        total[top_h:, x0:x0 + leg_w, :3] = np.array(trousers, np.uint8)
        total[top_h:, x0:x0 + leg_w, 3] = 255
        total[-12:, x0 - 3:x0 + leg_w + 3, :3] = 20
        total[-12:, x0 - 3:x0 + leg_w + 3, 3] = 255
    return total


@lru_cache(maxsize=None)
def face_in_texture(photo: str) -> tuple[float, float, float, float]:
    """Where the face lies in ``visitor_texture(photo)``: centre u, centre v, width and height, each as a
    fraction of the texture's width or height (the texture's crop and scale; the face is the inner 80 %
    of the head ellipse)."""
    _, (hx, hy), (ax, ay), _ = _photo(photo)
    ys, xs = np.nonzero(_cutout_mask(photo))
    crop_w, crop_h = xs.max() - xs.min() + 1, ys.max() - ys.min() + 1
    upper_fraction = 0.75 / 1.70       # the photo is the top 0.75 m of a 1.70 m texture
    return ((hx - xs.min()) / crop_w, (hy - ys.min()) / crop_h * upper_fraction,
            2 * ax * 0.8 / crop_w, 2 * ay * 0.8 / crop_h * upper_fraction)


def scale_texture_height(texture: np.ndarray, height_m: float) -> tuple[np.ndarray, float]:
    """The texture and the visitor's width in metres for a standing height in metres."""
    px_per_m = texture.shape[0] / height_m
    return texture, texture.shape[1] / px_per_m
