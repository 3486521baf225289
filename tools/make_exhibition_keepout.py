"""Write config/maps/dec_exhibition_keepout.{yaml,pgm}: the exhibition's keep-out filter mask (Nav2 format).

Same size and origin as the room map; black cells (mask value 100) are keep-out: the staff corner behind
the robotics lab (x 10.4..11.85, y 7.4..8.85) and a cable strip along the east wall of the first room
(x 6.5..6.85, y 0.15..2.4). Re-run after editing; the mask is committed.
"""
from pathlib import Path

import numpy as np

from dec_common.occupancy_map import FREE, OCCUPIED, OccupancyMap, save_map

RES = 0.05
W, H = 12.0, 9.0


def cells(x0, y0, x1, y1):
    return (slice(int(round(y0 / RES)), int(round(y1 / RES))), slice(int(round(x0 / RES)), int(round(x1 / RES))))


def main():
    mask = np.full((int(H / RES), int(W / RES)), FREE, dtype=np.int16)
    mask[cells(10.4, 7.4, 11.85, 8.85)] = OCCUPIED
    mask[cells(6.5, 0.15, 6.85, 2.4)] = OCCUPIED
    out = Path(__file__).resolve().parents[1] / "config" / "maps" / "dec_exhibition_keepout.yaml"
    save_map(OccupancyMap(mask, RES, (0.0, 0.0, 0.0)), out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
