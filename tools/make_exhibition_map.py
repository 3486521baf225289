"""Write config/maps/dec_exhibition.{yaml,pgm}: the exhibition room the simulated tour runs in.

A 12 m x 9 m hall (origin at its lower-left corner) with outer walls, a partition wall with a doorway,
and two pedestals. Re-run after editing; the map is committed.
"""
from pathlib import Path

import numpy as np

from dec_common.occupancy_map import FREE, OCCUPIED, OccupancyMap, save_map

RES = 0.05
W, H = 12.0, 9.0


def cells(x0, y0, x1, y1):
    return (slice(int(round(y0 / RES)), int(round(y1 / RES))), slice(int(round(x0 / RES)), int(round(x1 / RES))))


def main():
    grid = np.full((int(H / RES), int(W / RES)), FREE, dtype=np.int16)
    t = 0.15
    for box in ((0, 0, W, t), (0, H - t, W, H), (0, 0, t, H), (W - t, 0, W, H)):  # outer walls
        grid[cells(*box)] = OCCUPIED
    grid[cells(7.0, 0.0, 7.15, 3.2)] = OCCUPIED      # partition wall, doorway between y 3.2 and 5.0
    grid[cells(7.0, 5.0, 7.15, 9.0)] = OCCUPIED
    grid[cells(4.3, 6.3, 4.9, 6.9)] = OCCUPIED       # pedestal 1 (drone)
    grid[cells(9.6, 2.0, 10.2, 2.6)] = OCCUPIED      # pedestal 2 (3-D printer)
    out = Path(__file__).resolve().parents[1] / "config" / "maps" / "dec_exhibition.yaml"
    save_map(OccupancyMap(grid, RES, (0.0, 0.0, 0.0)), out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
