"""Global planner (no rclpy): cost-aware 8-connected A* on a costmap, then line-of-sight smoothing.

Cells at or above INSCRIBED (the robot would touch an obstacle) are not traversable, nor unknown ones
unless ``allow_unknown``. A step costs its length times (1 + cost_weight * cost / 252), where the cost is
the costmap's or the planner's own inflation out to ``clearance_radius`` (DEC's global inflation of 0.30 m
leaves only 5 cm beyond the robot's radius; a path hugging corners that closely makes the robot touch
them with a few centimetres of localization error), so the path keeps away from obstacles where that is
cheap. Smoothing pulls the path taut: a waypoint is dropped
when the straight segment that replaces it crosses only traversable cells no costlier than the part of
the path it replaces or than ``smooth_cost_limit`` (default: any cell the robot does not touch an obstacle
in, which makes the smoothed path the taut any-angle path, like Theta*'s). The kernels are compiled with numba.
"""
from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass, field
from typing import Optional

import numba
import numpy as np
from scipy import ndimage

from .costmap import INSCRIBED, LETHAL, MAX_NON_OBSTACLE, NO_INFORMATION, Costmap

SQRT2 = math.sqrt(2.0)


class PlanningError(RuntimeError):
    """No path: the message says why (start or goal blocked, unreachable)."""


@dataclass
class PlannerParams:
    cost_weight: float = 0.5          # how much cost lengthens a step (0 = shortest path)
    clearance_radius: float = 0.55    # the planner's own inflation (m): steps closer than this to an
                                      # obstacle cost more, with the costmap's exponential formula
    goal_tolerance: float = 0.5       # NavFn's tolerance: a blocked goal is moved up to this far (m)
    min_clearance: float = 0.0        # cells closer than this to an obstacle (m, cell centres) are not
                                      # entered, except within this distance of the start and the goal;
                                      # where that leaves no path, the plan may come as close as the
                                      # costmap allows (0: off)
    allow_unknown: bool = False
    smooth: bool = True
    smooth_cost_limit: int = 0        # a shortcut may cross cells up to this planning cost, or up to
                                      # the costliest cell of the part it replaces


@dataclass
class Plan:
    """A path in the map frame (N x 2, m), its length (m) and the planning time (s)."""
    points: np.ndarray
    length: float
    planning_time: float
    min_clearance: float = math.inf   # smallest distance (m) of a cell the path crosses to an obstacle
    grid_path: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), dtype=np.int64))   # (row, col)


@numba.njit(cache=True)
def _astar(cost, blocked, start, goal, weight):
    rows, cols = cost.shape
    n = rows * cols
    g = np.full(n, np.inf)
    parent = np.full(n, -1, dtype=np.int64)
    closed = np.zeros(n, dtype=np.bool_)
    s = start[0] * cols + start[1]
    t = goal[0] * cols + goal[1]
    gr, gc = goal[0], goal[1]
    g[s] = 0.0
    heap = [(0.0, s)]
    dr = np.array([-1, -1, -1, 0, 0, 1, 1, 1])
    dc = np.array([-1, 0, 1, -1, 1, -1, 0, 1])
    dl = np.array([1.4142135623730951, 1.0, 1.4142135623730951, 1.0, 1.0,
                   1.4142135623730951, 1.0, 1.4142135623730951])
    found = False
    while len(heap) > 0:
        f, u = heapq.heappop(heap)
        if closed[u]:
            continue
        closed[u] = True
        if u == t:
            found = True
            break
        ur = u // cols
        uc = u - ur * cols
        gu = g[u]
        for k in range(8):
            vr = ur + dr[k]
            vc = uc + dc[k]
            if vr < 0 or vr >= rows or vc < 0 or vc >= cols:
                continue
            v = vr * cols + vc
            if closed[v] or blocked[vr, vc]:
                continue
            if dr[k] != 0 and dc[k] != 0 and (blocked[ur, vc] or blocked[vr, uc]):
                continue   # no corner cutting
            step = dl[k] * (1.0 + weight * cost[vr, vc] / 252.0)
            nv = gu + step
            if nv < g[v]:
                g[v] = nv
                parent[v] = u
                ar = abs(vr - gr)
                ac = abs(vc - gc)
                h = (ar + ac) + (1.4142135623730951 - 2.0) * min(ar, ac)
                heapq.heappush(heap, (nv + h, v))
    if not found:
        return np.zeros((0, 2), dtype=np.int64)
    count = 0
    u = t
    while u != -1:
        count += 1
        u = parent[u]
    out = np.zeros((count, 2), dtype=np.int64)
    u = t
    i = count - 1
    while u != -1:
        out[i, 0] = u // cols
        out[i, 1] = u - (u // cols) * cols
        i -= 1
        u = parent[u]
    return out


@numba.njit(cache=True)
def _segment_max_cost(cost, blocked, r0, c0, r1, c1):
    """Highest cost of every cell the segment between two cell centres passes through (exact grid
    traversal; through a corner both side cells count); 1000 when one of them is blocked."""
    dr = r1 - r0
    dc = c1 - c0
    step_r = 1 if dr > 0 else (-1 if dr < 0 else 0)
    step_c = 1 if dc > 0 else (-1 if dc < 0 else 0)
    t_delta_r = abs(1.0 / dr) if dr != 0 else np.inf
    t_delta_c = abs(1.0 / dc) if dc != 0 else np.inf
    t_max_r = 0.5 * t_delta_r
    t_max_c = 0.5 * t_delta_c
    r = r0
    c = c0
    worst = 0
    while True:
        if blocked[r, c]:
            return 1000
        if cost[r, c] > worst:
            worst = cost[r, c]
        if r == r1 and c == c1:
            break
        if abs(t_max_r - t_max_c) < 1e-12:
            for rr, cc in ((r + step_r, c), (r, c + step_c)):
                if blocked[rr, cc]:
                    return 1000
                if cost[rr, cc] > worst:
                    worst = cost[rr, cc]
            r += step_r
            c += step_c
            t_max_r += t_delta_r
            t_max_c += t_delta_c
        elif t_max_r < t_max_c:
            r += step_r
            t_max_r += t_delta_r
        else:
            c += step_c
            t_max_c += t_delta_c
    return worst


@numba.njit(cache=True)
def _smooth(cost, blocked, path, cost_limit):
    n = path.shape[0]
    if n <= 2:
        return path.copy()
    keep = [0]
    i = 0
    while i < n - 1:
        best = i + 1
        worst_along = max(cost[path[i, 0], path[i, 1]], cost[path[i + 1, 0], path[i + 1, 1]])
        j = i + 2
        while j < n:
            c = cost[path[j, 0], path[j, 1]]
            if c > worst_along:
                worst_along = c
            seg = _segment_max_cost(cost, blocked, path[i, 0], path[i, 1], path[j, 0], path[j, 1])
            if seg <= max(worst_along, cost_limit):
                best = j
            elif j - best > 40:
                break   # long past the last usable shortcut: stop looking further
            j += 1
        keep.append(best)
        i = best
    out = np.zeros((len(keep), 2), dtype=np.int64)
    for k in range(len(keep)):
        out[k, 0] = path[keep[k], 0]
        out[k, 1] = path[keep[k], 1]
    return out


def path_length(points: np.ndarray) -> float:
    """Length (same unit as the points) of a polyline."""
    pts = np.asarray(points, dtype=float)
    if len(pts) < 2:
        return 0.0
    return float(np.hypot(*np.diff(pts, axis=0).T).sum())


def blocked_cells(costmap: Costmap, allow_unknown: bool = False) -> np.ndarray:
    """Cells the robot's centre may not enter."""
    cost = costmap.cost
    blocked = (cost >= INSCRIBED) & (cost != NO_INFORMATION)
    if not allow_unknown:
        blocked |= cost == NO_INFORMATION
    return blocked


def _nearest_free(blocked: np.ndarray, cell: tuple[int, int], radius_cells: int) -> Optional[tuple[int, int]]:
    r0, c0 = cell
    rows, cols = blocked.shape
    lo_r, hi_r = max(0, r0 - radius_cells), min(rows, r0 + radius_cells + 1)
    lo_c, hi_c = max(0, c0 - radius_cells), min(cols, c0 + radius_cells + 1)
    if lo_r >= hi_r or lo_c >= hi_c:
        return None
    window = ~blocked[lo_r:hi_r, lo_c:hi_c]
    rr, cc = np.nonzero(window)
    if len(rr) == 0:
        return None
    d2 = (rr + lo_r - r0) ** 2 + (cc + lo_c - c0) ** 2
    k = int(np.argmin(d2))
    if d2[k] > radius_cells ** 2:
        return None
    return int(rr[k] + lo_r), int(cc[k] + lo_c)


class GlobalPlanner:
    """Plans on one costmap; ``plan(start, goal)`` gives a Plan or raises PlanningError."""

    def __init__(self, costmap: Costmap, params: Optional[PlannerParams] = None):
        self.params = params or PlannerParams()
        self.set_costmap(costmap)

    def set_costmap(self, costmap: Costmap, distance: Optional[np.ndarray] = None) -> None:
        """Plan on ``costmap``; ``distance`` (m to the nearest obstacle per cell) when already known."""
        self.costmap = costmap
        self.blocked = blocked_cells(costmap, self.params.allow_unknown)
        if distance is None:
            obstacles = costmap.cost == LETHAL
            if not self.params.allow_unknown:
                obstacles |= costmap.cost == NO_INFORMATION
            distance = (ndimage.distance_transform_edt(~obstacles) * costmap.resolution if obstacles.any()
                        else np.full(costmap.cost.shape, np.inf))
        self.distance = distance
        r = costmap.params.robot_radius
        extra = np.where(self.distance <= self.params.clearance_radius + 1e-9,
                         np.floor(MAX_NON_OBSTACLE * np.exp(-costmap.params.cost_scaling_factor
                                                            * np.maximum(self.distance - r, 0.0))), 0)
        cost = np.where(costmap.cost == NO_INFORMATION, 0, costmap.cost).astype(np.int32)
        self._cost = np.maximum(cost, np.minimum(extra, MAX_NON_OBSTACLE).astype(np.int32))

    def clearance_of(self, points: np.ndarray) -> float:
        """Smallest obstacle distance (m) of the cells a polyline crosses."""
        pts = densify(points, self.costmap.resolution / 4)
        r, c = self.costmap.world_to_cell(pts[:, 0], pts[:, 1])
        inside = self.costmap.inside(r, c)
        return float(self.distance[r[inside], c[inside]].min()) if inside.any() else math.inf

    def _endpoint(self, x: float, y: float, what: str, tolerance: float) -> tuple[int, int]:
        row, col = self.costmap.world_to_cell(x, y)
        row, col = int(row), int(col)
        if not self.costmap.inside(row, col):
            raise PlanningError(f"{what} ({x:.2f}, {y:.2f}) is outside the map")
        if not self.blocked[row, col]:
            return row, col
        near = _nearest_free(self.blocked, (row, col), int(math.ceil(tolerance / self.costmap.resolution)))
        if near is None:
            raise PlanningError(f"{what} ({x:.2f}, {y:.2f}) is in an obstacle or too close to one (no free "
                                f"cell within {tolerance:.2f} m)")
        return near

    def _keep_clear(self, start: tuple[int, int], goal: tuple[int, int]) -> np.ndarray:
        """The blocked cells plus those within ``min_clearance`` of an obstacle, the latter left open
        within that distance of the start and the goal cells (a goal near a wall stays reachable)."""
        clear = self.params.min_clearance
        tight = self.blocked | (self.distance < clear - 1e-9)
        n = int(math.ceil(clear / self.costmap.resolution))
        rows, cols = tight.shape
        for r0, c0 in (start, goal):
            lo_r, hi_r, lo_c, hi_c = max(0, r0 - n), min(rows, r0 + n + 1), max(0, c0 - n), min(cols, c0 + n + 1)
            rr, cc = np.ogrid[lo_r:hi_r, lo_c:hi_c]
            disc = (rr - r0) ** 2 + (cc - c0) ** 2 <= n * n
            window = tight[lo_r:hi_r, lo_c:hi_c]
            window[disc] = self.blocked[lo_r:hi_r, lo_c:hi_c][disc]
        return tight

    def plan(self, start: tuple[float, float], goal: tuple[float, float]) -> Plan:
        t0 = time.perf_counter()
        s = self._endpoint(start[0], start[1], "start", max(self.params.goal_tolerance, 0.5))
        g = self._endpoint(goal[0], goal[1], "goal", self.params.goal_tolerance)
        s_arr, g_arr = np.array(s, dtype=np.int64), np.array(g, dtype=np.int64)
        blocked = self.blocked
        cells = np.zeros((0, 2), dtype=np.int64)
        if self.params.min_clearance > 0:
            tight = self._keep_clear(s, g)
            cells = _astar(self._cost, tight, s_arr, g_arr, float(self.params.cost_weight))
            if len(cells):
                blocked = tight
        if len(cells) == 0:
            cells = _astar(self._cost, self.blocked, s_arr, g_arr, float(self.params.cost_weight))
        if len(cells) == 0:
            raise PlanningError(f"no path from ({start[0]:.2f}, {start[1]:.2f}) to ({goal[0]:.2f}, "
                                f"{goal[1]:.2f}): the goal is not reachable")
        grid_path = cells
        if self.params.smooth:
            cells = _smooth(self._cost, blocked, cells, int(self.params.smooth_cost_limit))
        x, y = self.costmap.cell_to_world(cells[:, 0], cells[:, 1])
        points = np.column_stack([x, y])
        # the exact start and (when reachable without moving it) goal instead of their cell centres
        points[0] = start
        gr, gc = self.costmap.world_to_cell(goal[0], goal[1])
        if (int(gr), int(gc)) == g:
            points[-1] = goal
        if len(points) == 1:
            points = np.vstack([points, points])
        return Plan(points=points, length=path_length(points), planning_time=time.perf_counter() - t0,
                    min_clearance=self.clearance_of(points),
                    grid_path=grid_path)


def warm_up() -> None:
    """Compile (or load from numba's cache) the planning kernels, so the first goal is not slow."""
    from .costmap import Costmap
    grid = np.zeros((8, 8), dtype=np.uint8)
    GlobalPlanner(Costmap(grid, 0.1, (0.0, 0.0))).plan((0.15, 0.15), (0.65, 0.55))


def densify(points: np.ndarray, spacing: float) -> np.ndarray:
    """Points every ``spacing`` m along a polyline (its vertices kept)."""
    pts = np.asarray(points, dtype=float)
    out = [pts[0]]
    for a, b in zip(pts[:-1], pts[1:]):
        n = max(1, int(math.ceil(math.hypot(*(b - a)) / spacing)))
        for k in range(1, n + 1):
            out.append(a + (b - a) * k / n)
    return np.array(out)


def grid_shortest_length(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> float:
    """Length (cells) of the shortest 8-connected path (no corner cutting) through unblocked cells; inf
    when unreachable. A plain Dijkstra in Python, the reference the planner is measured against."""
    rows, cols = blocked.shape
    dist = {start: 0.0}
    heap = [(0.0, start)]
    moves = [(-1, -1, SQRT2), (-1, 0, 1.0), (-1, 1, SQRT2), (0, -1, 1.0), (0, 1, 1.0), (1, -1, SQRT2),
             (1, 0, 1.0), (1, 1, SQRT2)]
    while heap:
        d, (r, c) = heapq.heappop(heap)
        if (r, c) == goal:
            return d
        if d > dist.get((r, c), math.inf):
            continue
        for dr, dc, length in moves:
            nr, nc = r + dr, c + dc
            if not (0 <= nr < rows and 0 <= nc < cols) or blocked[nr, nc]:
                continue
            if dr and dc and (blocked[r, nc] or blocked[nr, c]):
                continue
            nd = d + length
            if nd < dist.get((nr, nc), math.inf):
                dist[(nr, nc)] = nd
                heapq.heappush(heap, (nd, (nr, nc)))
    return math.inf


__all__ = ["GlobalPlanner", "Plan", "PlannerParams", "PlanningError", "densify", "path_length",
           "grid_shortest_length", "blocked_cells", "MAX_NON_OBSTACLE"]
