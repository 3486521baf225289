"""Write config/maps/gallery_l.{yaml,pgm}: a small L-shaped gallery, the second site the tour runs on.

A 7 m x 3 m hall with a 3 m x 3.5 m wing off its east end (walls 0.15 m), a pedestal in the wing, and
unknown space around the L (as a SLAM map has it). The origin is not the corner: the map's lower-left cell
lies at (-1, -1), so code that assumes a zero origin shows. Its environment knowledge base is
config/tour/gallery_environment.yaml. Re-run after editing; the map is committed.
"""
from pathlib import Path

import numpy as np

from dec_common.occupancy_map import FREE, OCCUPIED, UNKNOWN, OccupancyMap, save_map

RES = 0.05
ORIGIN = (-1.0, -1.0, 0.0)
W, H = 9.0, 8.5            # extent of the image from the origin (m)
WALL = 0.15


def cells(x0: float, y0: float, x1: float, y1: float) -> tuple[slice, slice]:
    """The grid rows and columns of a box in map coordinates."""
    ox, oy, _ = ORIGIN
    return (slice(int(round((y0 - oy) / RES)), int(round((y1 - oy) / RES))),
            slice(int(round((x0 - ox) / RES)), int(round((x1 - ox) / RES))))


def gallery_grid() -> np.ndarray:
    grid = np.full((int(round(H / RES)), int(round(W / RES))), UNKNOWN, dtype=np.int16)
    hall, wing = (0.0, 0.0, 7.0, 3.0), (4.0, 3.0, 7.0, 6.5)
    for box in (hall, wing):                              # the walls: the L's outline
        grid[cells(*box)] = OCCUPIED
    for x0, y0, x1, y1 in (hall, (wing[0], hall[1], wing[2], wing[3])):   # the floor inside it
        grid[cells(x0 + WALL, y0 + WALL, x1 - WALL, y1 - WALL)] = FREE
    grid[cells(4.3, 3.8, 4.7, 4.2)] = OCCUPIED            # the pedestal of the talking drum
    return grid


def main() -> None:
    out = Path(__file__).resolve().parents[1] / "config" / "maps" / "gallery_l.yaml"
    save_map(OccupancyMap(gallery_grid(), RES, ORIGIN), out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
