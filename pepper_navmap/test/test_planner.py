"""Global planner: optimality against the shortest 8-connected grid path on mazes, clearance, errors."""
import numpy as np
import pytest
from scipy import ndimage

from dec_common.occupancy_map import OCCUPIED, OccupancyMap
from pepper_navmap.costmap import global_costmap
from pepper_navmap.planner import GlobalPlanner, PlannerParams, PlanningError, densify, grid_shortest_length


def maze(seed: int, size: int = 80, res: float = 0.05) -> OccupancyMap:
    """A room with random wall segments (with gaps) and boxes."""
    rng = np.random.default_rng(seed)
    grid = np.zeros((size, size), dtype=np.int16)
    grid[0, :] = grid[-1, :] = grid[:, 0] = grid[:, -1] = OCCUPIED
    for k in range(3):
        c = 16 + 20 * k
        grid[:, c] = OCCUPIED
        gap = rng.integers(5, size - 22)
        grid[gap:gap + 16, c] = 0
    for _ in range(8):
        r, c = rng.integers(3, size - 8, 2)
        grid[r:r + 4, c:c + 4] = OCCUPIED
    return OccupancyMap(grid, res, (0.0, 0.0, 0.0))


def free_cell_world(cm, blocked, rng):
    while True:
        r, c = rng.integers(0, cm.shape[0]), rng.integers(0, cm.shape[1])
        if not blocked[r, c]:
            x, y = cm.cell_to_world(r, c)
            return (float(x), float(y)), (int(r), int(c))


def segment_clear(cm, blocked, a, b):
    pts = densify(np.array([a, b]), cm.resolution / 20)
    r, c = cm.world_to_cell(pts[:, 0], pts[:, 1])
    return not blocked[r, c].any()


@pytest.mark.parametrize("seed", range(8))
def test_path_is_within_5_percent_of_the_shortest_grid_path(seed):
    cm = global_costmap(maze(seed))
    planner = GlobalPlanner(cm)
    rng = np.random.default_rng(100 + seed)
    labels, _ = ndimage.label(~planner.blocked)   # 4-connected: diagonal steps never cut corners
    checked = 0
    for _ in range(200):
        if checked >= 15:
            break
        (s, sc), (g, gc) = free_cell_world(cm, planner.blocked, rng), free_cell_world(cm, planner.blocked, rng)
        if checked < 12 and labels[sc] != labels[gc]:
            continue    # mostly pairs that are connected
        if labels[sc] != labels[gc]:
            with pytest.raises(PlanningError, match="not reachable"):
                planner.plan(s, g)
            continue
        plan = planner.plan(s, g)
        # the reference: the shortest 8-connected path through the cells at least as far from obstacles
        # as the nearest the planned path comes (within a cell: the clearance is sampled along the path)
        same_clearance = planner.blocked | (planner.distance < plan.min_clearance - cm.resolution)
        best = grid_shortest_length(same_clearance, sc, gc) * cm.resolution
        assert np.isfinite(best)
        assert plan.length <= best * 1.05 + 1e-6, (s, g, plan.length, best)
        assert np.allclose(plan.points[0], s) and np.allclose(plan.points[-1], g)
        # the smoothed path never enters a cell the robot would touch an obstacle in
        for a, b in zip(plan.points[:-1], plan.points[1:]):
            assert segment_clear(cm, planner.blocked, a, b)
        checked += 1
    assert checked >= 12


def test_planning_through_a_doorway_and_errors():
    grid = np.zeros((60, 100), dtype=np.int16)
    grid[:, 50] = OCCUPIED
    grid[25:38, 50] = 0                       # a 0.65 m doorway
    cm = global_costmap(OccupancyMap(grid, 0.05, (0.0, 0.0, 0.0)))
    planner = GlobalPlanner(cm)
    plan = planner.plan((1.0, 0.5), (4.0, 0.5))
    assert any(1.25 < y < 1.9 and 2.4 < x < 2.7 for x, y in densify(plan.points, 0.05))
    with pytest.raises(PlanningError, match="outside the map"):
        planner.plan((1.0, 0.5), (40.0, 0.5))
    with pytest.raises(PlanningError, match="in an obstacle"):
        GlobalPlanner(cm, PlannerParams(goal_tolerance=0.1)).plan((1.0, 0.5), (2.52, 0.5))
    # a goal next to the wall is moved to the nearest free cell within the tolerance
    moved = planner.plan((1.0, 0.5), (2.4, 0.5))
    assert np.hypot(*(moved.points[-1] - [2.4, 0.5])) <= 0.5
    grid[25:38, 50] = OCCUPIED
    closed = GlobalPlanner(global_costmap(OccupancyMap(grid, 0.05, (0.0, 0.0, 0.0))))
    with pytest.raises(PlanningError, match="not reachable"):
        closed.plan((1.0, 0.5), (4.0, 0.5))


def test_unknown_space_is_avoided_unless_allowed():
    grid = np.zeros((20, 60), dtype=np.int16)
    grid[:, 30] = -1
    cm = global_costmap(OccupancyMap(grid, 0.05, (0.0, 0.0, 0.0)))
    with pytest.raises(PlanningError):
        GlobalPlanner(cm).plan((0.5, 0.5), (2.5, 0.5))
    assert GlobalPlanner(cm, PlannerParams(allow_unknown=True)).plan((0.5, 0.5), (2.5, 0.5)).length == \
        pytest.approx(2.0, abs=0.01)


def test_min_clearance_keeps_hairpins_off_a_wall_end_but_not_off_a_goal_or_a_narrow_door():
    """A U-turn round the end of a thin wall keeps min_clearance from it, a goal next to a wall is still
    reached, and a passage narrower than twice min_clearance is planned through as before."""
    grid = np.zeros((100, 100), dtype=np.int16)
    grid[0, :] = grid[-1, :] = grid[:, 0] = grid[:, -1] = OCCUPIED
    grid[:60, 50:52] = OCCUPIED                  # a thin wall from the bottom, its end at y 3.0
    cm = global_costmap(OccupancyMap(grid, 0.05, (0.0, 0.0, 0.0)))
    start, goal = (3.0, 1.0), (2.0, 1.0)         # either side of the wall, round its end
    plain = GlobalPlanner(cm).plan(start, goal)
    kept = GlobalPlanner(cm, PlannerParams(min_clearance=0.4)).plan(start, goal)
    wall_end = GlobalPlanner(cm).distance

    def end_clearance(plan):
        pts = densify(plan.points, 0.01)
        r, c = cm.world_to_cell(pts[:, 0], pts[:, 1])
        return float(wall_end[r, c][pts[:, 1] > 2.5].min())
    assert end_clearance(plain) < 0.4 <= end_clearance(kept) + 1e-9
    # a goal 0.30 m from the outer wall: the last cells may come closer, the rest keeps away
    near_wall = GlobalPlanner(cm, PlannerParams(min_clearance=0.4)).plan((1.0, 1.0), (4.0, 4.675))
    assert np.hypot(*(near_wall.points[-1] - [4.0, 4.675])) < 1e-9
    # a 0.6 m door in a full wall: no path keeps 0.4 m, so the plan goes through it regardless
    grid[:60, 50:52] = 0
    grid[:, 50:52] = OCCUPIED
    grid[40:52, 50:52] = 0
    door = GlobalPlanner(global_costmap(OccupancyMap(grid, 0.05, (0.0, 0.0, 0.0))), PlannerParams(min_clearance=0.4))
    through = door.plan(start, goal)
    assert through.min_clearance < 0.4


def test_random_goals_are_reachable_and_repeat_for_a_seed():
    from pepper_navmap.evaluation import random_goals
    planner = GlobalPlanner(global_costmap(maze(3)))
    goals = random_goals(planner, 12, seed=5)
    assert goals == random_goals(planner, 12, seed=5) and goals != random_goals(planner, 12, seed=6)
    for x, y, theta in goals:
        r, c = planner.costmap.world_to_cell(x, y)
        assert not planner.blocked[r, c] and -np.pi <= theta < np.pi
