"""Costmaps in Nav2's conventions (no rclpy): static layer, keep-out filter, obstacles, inflation.

Cost values: FREE 0, MAX_NON_OBSTACLE 252, INSCRIBED 253 (the robot's centre here touches an obstacle),
LETHAL 254, NO_INFORMATION 255. Inflation as Nav2's inflation layer: a cell at distance d (m) from the
nearest lethal cell costs INSCRIBED when d <= inscribed radius, else 252 * exp(-cost_scaling * (d - r)) up
to the inflation radius. The keep-out mask follows Nav2's filter-mask convention: an OccupancyGrid where
100 (black in a trinary image) is keep-out (lethal), 1..99 scale a cost in proportion, 0 and -1 add nothing.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional

import numpy as np
from scipy import ndimage

from dec_common.occupancy_map import OCCUPIED, UNKNOWN, OccupancyMap

FREE = 0
MAX_NON_OBSTACLE = 252
INSCRIBED = 253
LETHAL = 254
NO_INFORMATION = 255


@dataclass
class CostmapParams:
    """DEC's Nav2 values: robot radius 0.25 m, inflation 0.30 m (global) / 0.40 m (local), scaling 4.0."""
    robot_radius: float = 0.25
    inflation_radius: float = 0.30
    cost_scaling_factor: float = 4.0
    lethal_threshold: int = 100          # map values >= this are lethal
    track_unknown: bool = True           # unknown cells stay NO_INFORMATION (else free)
    trinary: bool = True                 # map values between free and lethal become FREE (Nav2 default)


def static_costs(occupancy: np.ndarray, params: CostmapParams) -> np.ndarray:
    """Nav2 static layer: map values (0..100, -1) to costs."""
    occ = np.asarray(occupancy)
    cost = np.zeros(occ.shape, dtype=np.uint8)
    if not params.trinary:
        between = (occ > 0) & (occ < params.lethal_threshold)
        cost[between] = np.round(occ[between] * MAX_NON_OBSTACLE / params.lethal_threshold).astype(np.uint8)
    cost[occ >= params.lethal_threshold] = LETHAL
    cost[occ == UNKNOWN] = NO_INFORMATION if params.track_unknown else FREE
    return cost


def keepout_costs(mask: np.ndarray) -> np.ndarray:
    """Nav2 keep-out filter: mask value 100 -> LETHAL, 1..99 -> a cost in proportion, else nothing."""
    m = np.asarray(mask)
    cost = np.zeros(m.shape, dtype=np.uint8)
    between = (m > 0) & (m < OCCUPIED)
    cost[between] = np.round(m[between] * MAX_NON_OBSTACLE / OCCUPIED).astype(np.uint8)
    cost[m >= OCCUPIED] = LETHAL
    return cost


def inflation_cost(distance_m: np.ndarray | float, params: CostmapParams) -> np.ndarray:
    """Nav2's inflation cost for distances (m) to the nearest lethal cell."""
    d = np.asarray(distance_m, dtype=float)
    eps = 1e-9   # distances are whole cells times the resolution: 6 * 0.05 must count as 0.30
    cost = np.where(d <= params.robot_radius + eps, INSCRIBED,
                    np.floor(MAX_NON_OBSTACLE * np.exp(-params.cost_scaling_factor * (d - params.robot_radius))))
    cost = np.where(d > params.inflation_radius + eps, FREE, cost)
    cost = np.where(d <= 0.0, LETHAL, cost)
    return cost.astype(np.uint8)


def inflate(cost: np.ndarray, resolution: float, params: CostmapParams) -> np.ndarray:
    """Costs with inflation around every LETHAL cell (the higher of both kept)."""
    lethal = cost == LETHAL
    if not lethal.any():
        return cost.copy()
    distance = ndimage.distance_transform_edt(~lethal) * resolution
    inflated = inflation_cost(distance, params)
    out = np.maximum(cost, inflated)
    out[cost == NO_INFORMATION] = NO_INFORMATION
    return out


@dataclass
class Costmap:
    """A cost grid (uint8, row 0 at the bottom like OccupancyMap) with its placement in the map frame."""
    cost: np.ndarray
    resolution: float
    origin: tuple[float, float]          # world (x, y) of cell (0, 0)'s lower-left corner
    params: CostmapParams = field(default_factory=CostmapParams)

    @property
    def shape(self) -> tuple[int, int]:
        return self.cost.shape

    def world_to_cell(self, x, y):
        """(row, col) of world points (may be outside the grid)."""
        col = np.floor((np.asarray(x, dtype=float) - self.origin[0]) / self.resolution).astype(int)
        row = np.floor((np.asarray(y, dtype=float) - self.origin[1]) / self.resolution).astype(int)
        return row, col

    def cell_to_world(self, row, col):
        """World (x, y) of cell centres."""
        return (self.origin[0] + (np.asarray(col) + 0.5) * self.resolution,
                self.origin[1] + (np.asarray(row) + 0.5) * self.resolution)

    def inside(self, row, col) -> np.ndarray:
        row, col = np.asarray(row), np.asarray(col)
        return (row >= 0) & (row < self.cost.shape[0]) & (col >= 0) & (col < self.cost.shape[1])

    def cost_at(self, x, y, outside: int = NO_INFORMATION) -> np.ndarray:
        """Costs at world points (``outside`` beyond the grid)."""
        row, col = self.world_to_cell(x, y)
        inside = self.inside(row, col)
        out = np.full(np.shape(row), outside, dtype=np.uint8)
        out[inside] = self.cost[row[inside], col[inside]]
        return out

    def copy(self) -> "Costmap":
        return Costmap(self.cost.copy(), self.resolution, self.origin, self.params)


def global_costmap(occupancy: OccupancyMap, params: Optional[CostmapParams] = None,
                   keepout: Optional[OccupancyMap] = None) -> Costmap:
    """Static + keep-out + inflation on the map's grid (the keep-out mask is resampled onto it)."""
    params = params or CostmapParams()
    cost = static_costs(occupancy.grid, params)
    if keepout is not None:
        cost = np.maximum(cost, keepout_costs(resample_to(keepout, occupancy)))
        cost[occupancy.grid == UNKNOWN] = NO_INFORMATION if params.track_unknown else cost[occupancy.grid == UNKNOWN]
    cost = inflate(cost, occupancy.resolution, params)
    return Costmap(cost, occupancy.resolution, (occupancy.origin[0], occupancy.origin[1]), params)


def resample_to(mask: OccupancyMap, onto: OccupancyMap) -> np.ndarray:
    """The mask's values at the centres of ``onto``'s cells (0 outside the mask; origins' yaw ignored)."""
    rows, cols = np.indices(onto.grid.shape)
    x = onto.origin[0] + (cols + 0.5) * onto.resolution
    y = onto.origin[1] + (rows + 0.5) * onto.resolution
    r, c = mask.world_to_cell(x, y)
    inside = (r >= 0) & (r < mask.grid.shape[0]) & (c >= 0) & (c < mask.grid.shape[1])
    out = np.zeros(onto.grid.shape, dtype=np.int16)
    out[inside] = mask.grid[r[inside], c[inside]]
    return out


def rolling_costmap(base: Costmap, center: tuple[float, float], size_m: float,
                    points: Optional[np.ndarray] = None, circles: Optional[list[tuple[float, float, float]]] = None,
                    params: Optional[CostmapParams] = None) -> Costmap:
    """A local window (size_m square, centred on the robot) of ``base``'s static costs plus obstacles.

    ``points``: N x 2 obstacle points in the map frame (laser hits); ``circles``: (x, y, radius) marked
    lethal (people with their social distance). Inflated with ``params`` (the local inflation radius).
    """
    params = params or base.params
    res = base.resolution
    n = max(4, int(round(size_m / res)))
    ox = math.floor((center[0] - size_m / 2) / res) * res
    oy = math.floor((center[1] - size_m / 2) / res) * res
    rows, cols = np.indices((n, n))
    x = ox + (cols + 0.5) * res
    y = oy + (rows + 0.5) * res
    raw = base.cost_at(x, y, outside=NO_INFORMATION)
    # only the lethal (static + keep-out) part of the base map: it is inflated again with local params
    cost = np.where(raw >= LETHAL, raw, FREE).astype(np.uint8)
    local = Costmap(cost, res, (ox, oy), params)
    if points is not None and len(points):
        pts = np.asarray(points, dtype=float)
        r, c = local.world_to_cell(pts[:, 0], pts[:, 1])
        keep = local.inside(r, c)
        local.cost[r[keep], c[keep]] = LETHAL
    for cx, cy, radius in circles or ():
        local.cost[(x - cx) ** 2 + (y - cy) ** 2 <= radius ** 2] = LETHAL
    local.cost = inflate(local.cost, res, params)
    return local


def combine(global_map: Costmap, local: Costmap) -> Costmap:
    """The global costmap with the local window's costs laid over it (the higher of both)."""
    out = global_map.copy()
    rows, cols = np.indices(local.cost.shape)
    x, y = local.cell_to_world(rows, cols)
    r, c = out.world_to_cell(x, y)
    inside = out.inside(r, c)
    cur = out.cost[r[inside], c[inside]]
    new = local.cost[rows[inside], cols[inside]]
    merged = np.where(cur == NO_INFORMATION, cur, np.maximum(cur, np.where(new == NO_INFORMATION, 0, new)))
    out.cost[r[inside], c[inside]] = merged
    return out
