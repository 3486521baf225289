"""Occupancy maps in the Nav2 map_server format (YAML + image), as a numpy grid (no rclpy).

Interpretation as map_server does it (``interpret_image``): p = gray / 255 (1 - p unless negate); trinary:
p >= occupied_thresh -> 100, p <= free_thresh -> 0, else -1 (unknown); scale: in between -> 0..100 in
proportion; raw: the grey value when 0..100; a transparent pixel is unknown. Image row 0 is the top
of the map (largest y); the grid here is stored bottom-up so grid[row, col] is at y = origin_y + row * res.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
import yaml

OCCUPIED, FREE, UNKNOWN = 100, 0, -1


class MapError(ValueError):
    """A map YAML or image that cannot be used; the message names the file and the key."""


@dataclass
class OccupancyMap:
    """A 2-D grid: values 0 (free), 100 (occupied), -1 (unknown); cell (row, col) bottom-up."""
    grid: np.ndarray
    resolution: float
    origin: tuple[float, float, float]
    source: str = ""

    @property
    def width_m(self) -> float:
        return self.grid.shape[1] * self.resolution

    @property
    def height_m(self) -> float:
        return self.grid.shape[0] * self.resolution

    def world_to_cell(self, x, y):
        """(row, col) arrays of the cells holding world points (may be outside the grid)."""
        col = np.floor((np.asarray(x) - self.origin[0]) / self.resolution).astype(int)
        row = np.floor((np.asarray(y) - self.origin[1]) / self.resolution).astype(int)
        return row, col

    def occupied(self, x, y, unknown_is_occupied: bool = True) -> np.ndarray:
        """True where the world points fall on an occupied cell or outside the map."""
        row, col = self.world_to_cell(x, y)
        inside = (row >= 0) & (row < self.grid.shape[0]) & (col >= 0) & (col < self.grid.shape[1])
        values = np.full(np.shape(row), OCCUPIED, dtype=np.int16)
        values[inside] = self.grid[row[inside], col[inside]]
        blocked = values == OCCUPIED
        if unknown_is_occupied:
            blocked |= values == UNKNOWN
        return blocked

    def disc_is_free(self, x: float, y: float, radius: float) -> bool:
        """Whether a disc of ``radius`` at (x, y) touches no occupied or unknown cell."""
        dx, dy = _disc_offsets(radius, self.resolution)
        return not bool(self.occupied(x + dx, y + dy).any())


@lru_cache(maxsize=16)
def _disc_offsets(radius: float, resolution: float) -> tuple[np.ndarray, np.ndarray]:
    n = max(2, int(math.ceil(radius / resolution)))
    offsets = np.linspace(-radius, radius, 2 * n + 1)
    dx, dy = np.meshgrid(offsets, offsets)
    inside = dx ** 2 + dy ** 2 <= radius ** 2
    return dx[inside], dy[inside]


def _flag(value, key: str, path: Path) -> bool:
    """A YAML boolean given as bool, 0/1 or a word (map_server accepts all three)."""
    if isinstance(value, bool):
        return value
    if isinstance(value, (int, float)):
        return bool(value)
    if isinstance(value, str) and value.strip().lower() in ("0", "1", "true", "false", "yes", "no"):
        return value.strip().lower() in ("1", "true", "yes")
    raise MapError(f"{path}: '{key}' must be 0/1 or true/false, got {value!r}")


def interpret_image(gray: np.ndarray, alpha: np.ndarray | None, mode: str, negate: bool,
                    occupied_thresh: float, free_thresh: float) -> np.ndarray:
    """Occupancy values (top row first) of a grey image (0..255) as Nav2's map_server computes them.

    trinary: occupied (100) / free (0) / unknown (-1); scale: values between the thresholds become
    0..100 in proportion; raw: the grey value itself when it is 0..100, else unknown. A pixel that is not
    fully opaque is unknown in trinary and scale mode.
    """
    if mode == "raw":
        value = np.round(gray).astype(np.int16)
        return np.where((value >= 0) & (value <= 100), value, UNKNOWN).astype(np.int16)
    p = gray / 255.0
    if not negate:
        p = 1.0 - p
    grid = np.full(p.shape, UNKNOWN, dtype=np.int16)
    if mode == "scale":
        between = (p > free_thresh) & (p < occupied_thresh)
        grid[between] = np.rint(100.0 * (p[between] - free_thresh) / (occupied_thresh - free_thresh))
    grid[p >= occupied_thresh] = OCCUPIED
    grid[p <= free_thresh] = FREE
    if alpha is not None:
        grid[alpha < 255] = UNKNOWN
    return grid


def read_map_yaml(path: str | Path) -> dict:
    """The validated keys of a Nav2 map YAML (image resolved against the YAML's folder)."""
    path = Path(path)
    try:
        meta = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise MapError(f"{path}: cannot read map YAML: {exc}") from exc
    if not isinstance(meta, dict):
        raise MapError(f"{path}: a map YAML must be a mapping")
    for key in ("image", "resolution", "origin"):
        if key not in meta:
            raise MapError(f"{path}: missing key '{key}'")
    origin = meta["origin"]
    if not isinstance(origin, list) or len(origin) != 3:
        raise MapError(f"{path}: 'origin' must be [x, y, yaw] (exactly 3 values), got {origin!r}")
    try:
        origin = tuple(float(v) for v in origin)
        resolution = float(meta["resolution"])
        occupied_thresh = float(meta.get("occupied_thresh", 0.65))
        free_thresh = float(meta.get("free_thresh", 0.196))
    except (TypeError, ValueError) as exc:
        raise MapError(f"{path}: resolution, origin and thresholds must be numbers: {exc}") from exc
    if resolution <= 0:
        raise MapError(f"{path}: 'resolution' must be > 0")
    if not 0.0 <= free_thresh < occupied_thresh <= 1.0:
        raise MapError(f"{path}: need 0 <= free_thresh < occupied_thresh <= 1, got {free_thresh}, "
                       f"{occupied_thresh}")
    mode = meta.get("mode", "trinary")
    if mode not in ("trinary", "scale", "raw"):
        raise MapError(f"{path}: 'mode' must be trinary, scale or raw, got {mode!r}")
    image = Path(str(meta["image"]))
    return {"image": image if image.is_absolute() else path.parent / image, "resolution": resolution,
            "origin": origin, "occupied_thresh": occupied_thresh, "free_thresh": free_thresh, "mode": mode,
            "negate": _flag(meta.get("negate", 0), "negate", path)}


def resolve_map_yaml(value: str) -> Path:
    """A map YAML named by a parameter: a path, or a name under config/ (``maps/x``) or config/maps/ (``x``)."""
    from .paths import resolve_config_path
    try:
        return resolve_config_path(value, "", (".yaml",))
    except FileNotFoundError:
        return resolve_config_path(value, "maps", (".yaml",))


def load_map(path: str | Path) -> OccupancyMap:
    """Load a Nav2 map YAML and its image (PGM, PNG, ...); MapError names what is wrong."""
    import cv2
    path = Path(path)
    meta = read_map_yaml(path)
    image = cv2.imread(str(meta["image"]), cv2.IMREAD_UNCHANGED)
    if image is None:
        raise MapError(f"{path}: cannot read map image {meta['image']}")
    alpha = None
    if image.dtype == np.uint16:
        image = (image / 257.0)
    if image.ndim == 3:
        if image.shape[2] == 4:
            alpha = image[:, :, 3]
        elif image.shape[2] == 2:   # grey + alpha
            alpha = image[:, :, 1]
            image = image[:, :, :1]
        gray = image[:, :, :3].astype(float).mean(axis=2)
    else:
        gray = image.astype(float)
    grid = interpret_image(gray, alpha, meta["mode"], meta["negate"], meta["occupied_thresh"],
                           meta["free_thresh"])
    return OccupancyMap(grid=np.flipud(grid).copy(), resolution=meta["resolution"], origin=meta["origin"],
                        source=str(path))


def save_map(occupancy: OccupancyMap, yaml_path: str | Path, image_name: str | None = None) -> Path:
    """Write a trinary PGM + YAML pair (254 free, 0 occupied, 205 unknown)."""
    import cv2
    yaml_path = Path(yaml_path)
    image_name = image_name or yaml_path.with_suffix(".pgm").name
    img = np.full(occupancy.grid.shape, 205, dtype=np.uint8)
    img[occupancy.grid == FREE] = 254
    img[occupancy.grid == OCCUPIED] = 0
    cv2.imwrite(str(yaml_path.parent / image_name), np.flipud(img))
    yaml_path.write_text(yaml.safe_dump({
        "image": image_name, "mode": "trinary", "resolution": occupancy.resolution,
        "origin": list(occupancy.origin), "negate": 0, "occupied_thresh": 0.65, "free_thresh": 0.196},
        sort_keys=False))
    return yaml_path
