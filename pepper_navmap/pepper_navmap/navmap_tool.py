"""navmap_tool: plan on and draw any Nav2 map without ROS.

    navmap_tool plan MAP.yaml --start X Y --goal X Y [--keepout MASK.yaml] [--json]
    navmap_tool render MAP.yaml -o OUT.png [--start X Y --goal X Y] [--keepout MASK.yaml] [--scale N]

``plan`` prints the path (map frame, m), its length and the planning time (the planner is compiled on the
first call of a process; the time printed is that of a second, warm call). ``render`` draws the map with
the inflated costmap, the keep-out zones and, given start and goal, the path.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Optional

import numpy as np

from dec_common.occupancy_map import MapError, OccupancyMap, load_map

from .costmap import INSCRIBED, LETHAL, NO_INFORMATION, CostmapParams, global_costmap, keepout_costs, resample_to
from .planner import GlobalPlanner, Plan, PlannerParams, PlanningError


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="navmap_tool", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    for name, help_text in (("plan", "plan a path and print it"), ("render", "draw map, costmap and path")):
        p = sub.add_parser(name, help=help_text)
        p.add_argument("map", help="Nav2 map YAML")
        p.add_argument("--start", nargs=2, type=float, metavar=("X", "Y"), required=(name == "plan"))
        p.add_argument("--goal", nargs=2, type=float, metavar=("X", "Y"), required=(name == "plan"))
        p.add_argument("--keepout", help="keep-out filter mask YAML (Nav2 format)")
        p.add_argument("--robot-radius", type=float, default=0.25)
        p.add_argument("--inflation-radius", type=float, default=0.30)
        p.add_argument("--cost-scaling", type=float, default=4.0)
        if name == "plan":
            p.add_argument("--json", action="store_true", help="print one JSON object")
        else:
            p.add_argument("-o", "--output", required=True, help="PNG to write")
            p.add_argument("--scale", type=int, default=0, help="pixels per cell (0: about 1000 px wide)")
    return parser


def _plan(occupancy: OccupancyMap, keepout: Optional[OccupancyMap], args) -> tuple[Plan, object]:
    params = CostmapParams(robot_radius=args.robot_radius, inflation_radius=args.inflation_radius,
                           cost_scaling_factor=args.cost_scaling)
    costmap = global_costmap(occupancy, params, keepout)
    planner = GlobalPlanner(costmap, PlannerParams())
    planner.plan(tuple(args.start), tuple(args.goal))           # compiles the kernels (first call)
    return planner.plan(tuple(args.start), tuple(args.goal)), costmap


def render(occupancy: OccupancyMap, costmap, keepout: Optional[OccupancyMap], plan: Optional[Plan],
           start=None, goal=None, scale: int = 0) -> np.ndarray:
    """An RGB image (top row = largest y): free white, walls black, unknown grey, inflation shaded
    orange to red, keep-out zones violet, the path blue with a green start and a red goal."""
    import cv2
    grid = occupancy.grid
    img = np.full(grid.shape + (3,), 255, dtype=np.uint8)
    cost = costmap.cost
    shade = (cost > 0) & (cost < LETHAL)
    strength = cost[shade].astype(float) / INSCRIBED
    img[shade] = np.column_stack([np.full(strength.shape, 255), 230 - 150 * strength,
                                  200 - 170 * strength]).astype(np.uint8)
    if keepout is not None:
        zone = keepout_costs(resample_to(keepout, occupancy)) > 0
        img[zone] = (img[zone] * 0.4 + np.array([150, 60, 200]) * 0.6).astype(np.uint8)
    img[grid == -1] = (160, 160, 160)
    img[grid >= 100] = (0, 0, 0)
    img[(cost == NO_INFORMATION) & (grid != -1)] = (160, 160, 160)
    scale = scale or max(1, int(round(1000 / max(grid.shape[1], 1))))
    img = np.flipud(img)
    img = cv2.resize(img, (grid.shape[1] * scale, grid.shape[0] * scale), interpolation=cv2.INTER_NEAREST)
    h = img.shape[0]

    def px(x, y):
        return (int(round((x - occupancy.origin[0]) / occupancy.resolution * scale)),
                int(round(h - (y - occupancy.origin[1]) / occupancy.resolution * scale)))
    if plan is not None:
        pts = np.array([px(x, y) for x, y in plan.points], dtype=np.int32)
        cv2.polylines(img, [pts], False, (30, 80, 230), max(1, scale // 2), cv2.LINE_AA)
    radius = max(3, int(0.15 / occupancy.resolution * scale))
    if start is not None:
        cv2.circle(img, px(*start), radius, (20, 170, 40), -1, cv2.LINE_AA)
    if goal is not None:
        cv2.circle(img, px(*goal), radius, (220, 30, 30), -1, cv2.LINE_AA)
    return img


def main(argv: Optional[list[str]] = None) -> int:
    args = _parser().parse_args(argv)
    try:
        occupancy = load_map(args.map)
        keepout = load_map(args.keepout) if args.keepout else None
    except MapError as exc:
        print(f"navmap_tool: {exc}", file=sys.stderr)
        return 2
    try:
        if args.command == "plan":
            plan, _ = _plan(occupancy, keepout, args)
            if args.json:
                print(json.dumps({"map": str(args.map), "start": args.start, "goal": args.goal,
                                  "length_m": round(plan.length, 4),
                                  "planning_time_ms": round(plan.planning_time * 1000, 3),
                                  "min_clearance_m": round(plan.min_clearance, 3),
                                  "path": [[round(float(x), 4), round(float(y), 4)] for x, y in plan.points]}))
            else:
                print(f"path: {len(plan.points)} points, {plan.length:.3f} m, planned in "
                      f"{plan.planning_time * 1000:.2f} ms (closest obstacle {plan.min_clearance:.2f} m)")
                for x, y in plan.points:
                    print(f"  {x:8.3f} {y:8.3f}")
            return 0
        import cv2
        plan = None
        if args.start and args.goal:
            plan, costmap = _plan(occupancy, keepout, args)
        else:
            costmap = global_costmap(occupancy, CostmapParams(args.robot_radius, args.inflation_radius,
                                                              args.cost_scaling), keepout)
        img = render(occupancy, costmap, keepout, plan, args.start, args.goal, args.scale)
        out = Path(args.output)
        if not cv2.imwrite(str(out), cv2.cvtColor(img, cv2.COLOR_RGB2BGR)):
            print(f"navmap_tool: cannot write {out}", file=sys.stderr)
            return 1
        print(f"wrote {out} ({img.shape[1]}x{img.shape[0]})" + (f", path {plan.length:.2f} m" if plan else ""))
        return 0
    except PlanningError as exc:
        print(f"navmap_tool: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
