"""The simulated exhibition: room (occupancy map), exhibits, and visitor appearances (no rclpy).

Visitors are drawn as upright cut-outs made from real photographs that ship in PyPI packages
(scikit-image's astronaut, matplotlib's Grace Hopper), so face and person detectors have real faces to find.
"""
from __future__ import annotations

import importlib.util
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np
import yaml

from dec_common.occupancy_map import OccupancyMap, load_map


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


def load_scene(path: str | Path) -> Scene:
    """Load a scene YAML (map reference, colours, exhibits)."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except (OSError, yaml.YAMLError) as exc:
        raise SceneError(f"{path}: cannot read scene: {exc}") from exc
    if "map" not in data:
        raise SceneError(f"{path}: missing key 'map'")
    map_path = Path(data["map"]) if Path(data["map"]).is_absolute() else path.parent / data["map"]
    room = load_map(map_path)
    scene = Scene(room=room, wall_height=float(data.get("wall_height", 2.5)),
                  wall_color=_color(data.get("wall_color", [205, 200, 190]), f"{path}: wall_color"),
                  floor_colors=(_color(data.get("floor_color", [125, 110, 95]), f"{path}: floor_color"),
                                _color(data.get("floor_color_2", [105, 92, 80]), f"{path}: floor_color_2")),
                  ceiling_color=_color(data.get("ceiling_color", [235, 235, 232]), f"{path}: ceiling_color"))
    for i, ex in enumerate(data.get("exhibits") or []):
        where = f"{path}: exhibits[{i}]"
        for key in ("name", "x", "y", "yaw", "width", "z_min", "z_max", "color"):
            if key not in ex:
                raise SceneError(f"{where} ({ex.get('name', '?')}): missing key '{key}'")
        scene.quads.append(Quad(name=str(ex["name"]), x=float(ex["x"]), y=float(ex["y"]), yaw=float(ex["yaw"]),
                                width=float(ex["width"]), z_min=float(ex["z_min"]), z_max=float(ex["z_max"]),
                                texture=poster_texture(_color(ex["color"], where), i)))
        scene.exhibits.append(dict(ex))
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


@lru_cache(maxsize=None)
def visitor_texture(photo: str, view: str = "front", shirt: tuple = (60, 70, 120),
                    trousers: tuple = (40, 40, 50)) -> np.ndarray:
    """RGBA cut-out of a whole standing visitor, 2.5 px per cm (about 180 x 430 px for 1.7 m).

    view: "front" (faces the viewer, looks at them), "side" (face turned about 45 degrees away),
    "back" (seen from behind: no face).
    """
    import cv2
    img, (hx, hy), (ax, ay), _ = _photo(photo)
    h_img, w_img = img.shape[:2]
    mask = _cutout_mask(photo).copy()
    upper = img.copy()
    if view == "back":
        hair = np.array([70, 55, 40], np.uint8)
        upper[:] = np.array(shirt, np.uint8)
        head = np.zeros_like(mask)
        cv2.ellipse(head, (hx, hy), (ax, ay), 0, 0, 360, 255, -1)
        upper[head > 0] = hair
    elif view == "side":
        # turn the head: squeeze the face horizontally towards one side (a yaw of roughly 45 degrees)
        x0, x1 = max(0, hx - ax), min(w_img, hx + ax)
        y0, y1 = max(0, hy - ay), min(h_img, hy + ay)
        face = upper[y0:y1, x0:x1]
        fw = x1 - x0
        src = np.float32([[0, 0], [fw, 0], [fw, y1 - y0], [0, y1 - y0]])
        dst = np.float32([[fw * 0.25, (y1 - y0) * 0.05], [fw * 0.95, 0], [fw * 0.95, y1 - y0],
                          [fw * 0.25, (y1 - y0) * 0.95]])
        warped = cv2.warpPerspective(face, cv2.getPerspectiveTransform(src, dst), (fw, y1 - y0),
                                     borderMode=cv2.BORDER_REPLICATE)
        upper[y0:y1, x0:x1] = warped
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
