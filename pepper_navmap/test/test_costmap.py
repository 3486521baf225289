"""Costmap layers in Nav2's conventions: static, keep-out mask, inflation values, rolling window."""
import math

import numpy as np

from dec_common.occupancy_map import FREE, OCCUPIED, UNKNOWN, OccupancyMap
from pepper_navmap.costmap import (
    INSCRIBED,
    LETHAL,
    NO_INFORMATION,
    CostmapParams,
    combine,
    global_costmap,
    inflation_cost,
    keepout_costs,
    rolling_costmap,
    static_costs,
)


def test_inflation_follows_nav2_formula():
    p = CostmapParams(robot_radius=0.25, inflation_radius=0.40, cost_scaling_factor=4.0)
    assert inflation_cost(0.0, p) == LETHAL
    assert inflation_cost(0.25, p) == INSCRIBED
    for d in (0.26, 0.30, 0.35, 0.40):
        assert inflation_cost(d, p) == math.floor(252 * math.exp(-4.0 * (d - 0.25)))
    assert inflation_cost(0.41, p) == FREE


def test_global_costmap_inflates_walls_with_radius_030():
    grid = np.zeros((40, 40), dtype=np.int16)
    grid[:, 20] = OCCUPIED
    cm = global_costmap(OccupancyMap(grid, 0.05, (0.0, 0.0, 0.0)))
    row = cm.cost[20]
    assert row[20] == LETHAL
    assert (row[15:20] == INSCRIBED).all() and (row[21:26] == INSCRIBED).all()   # up to 0.25 m
    assert row[14] == math.floor(252 * math.exp(-4.0 * 0.05))                    # 0.30 m
    assert row[13] == FREE and row[27] == FREE


def test_static_layer_and_unknown():
    occ = np.array([[FREE, 50, OCCUPIED, UNKNOWN]])
    assert static_costs(occ, CostmapParams()).tolist() == [[0, 0, LETHAL, NO_INFORMATION]]
    assert static_costs(occ, CostmapParams(trinary=False, track_unknown=False)).tolist() == [[0, 126, LETHAL, 0]]


def test_keepout_mask_convention():
    # filter mask: 100 (black) keep-out, 0 (white) free, in between a proportional cost, -1 nothing
    assert keepout_costs(np.array([[0, 50, 100, -1]])).tolist() == [[0, 126, LETHAL, 0]]
    grid = np.zeros((40, 40), dtype=np.int16)
    mask = np.zeros((20, 20), dtype=np.int16)
    mask[5:10, 5:10] = OCCUPIED                    # 0.5..1.0 m in a 0.1 m mask at origin (0, 0)
    cm = global_costmap(OccupancyMap(grid, 0.05, (0, 0, 0)), keepout=OccupancyMap(mask, 0.1, (0, 0, 0)))
    assert cm.cost_at(np.array([0.75]), np.array([0.75]))[0] == LETHAL
    assert cm.cost_at(np.array([1.1]), np.array([0.75]))[0] == INSCRIBED      # inflated like a wall
    assert cm.cost_at(np.array([1.8]), np.array([1.8]))[0] == FREE


def test_rolling_window_marks_points_and_people():
    grid = np.zeros((100, 100), dtype=np.int16)
    base = global_costmap(OccupancyMap(grid, 0.05, (0, 0, 0)))
    local = rolling_costmap(base, (2.5, 2.5), 3.0, points=np.array([[3.0, 2.5]]),
                            circles=[(2.5, 3.5, 0.5)], params=CostmapParams(inflation_radius=0.4))
    assert local.cost.shape == (60, 60)
    assert local.cost_at(np.array([3.0]), np.array([2.5]))[0] == LETHAL
    assert local.cost_at(np.array([2.8]), np.array([2.5]))[0] == INSCRIBED
    assert local.cost_at(np.array([2.5]), np.array([3.2]))[0] == LETHAL          # inside the person's disc
    assert local.cost_at(np.array([2.5]), np.array([2.8]))[0] == INSCRIBED      # 0.2 m outside it
    merged = combine(base, local)
    assert merged.cost_at(np.array([3.0]), np.array([2.5]))[0] == LETHAL
    assert base.cost_at(np.array([3.0]), np.array([2.5]))[0] == FREE            # the global map is untouched
