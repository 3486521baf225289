"""Map messages to and from the cores' OccupancyMap; a bad grid is refused with a line naming it."""
import numpy as np
from builtin_interfaces.msg import Time

from dec_common.occupancy_map import OccupancyMap
from pepper_navmap.ros_convert import grid_or_none, grid_to_msg


class Logger:
    def __init__(self):
        self.errors = []

    def error(self, text: str) -> None:
        self.errors.append(text)


def test_a_grid_comes_back_as_sent():
    grid = np.zeros((4, 6), np.int16)
    grid[1, 2] = 100
    msg = grid_to_msg(OccupancyMap(grid=grid, resolution=0.05, origin=(1.0, -2.0, 0.0)), "map", Time())
    log = Logger()
    back = grid_or_none(msg, log)
    assert back is not None and not log.errors
    assert np.array_equal(back.grid, grid) and back.resolution == 0.05 and back.origin[:2] == (1.0, -2.0)


def test_a_grid_whose_size_and_data_disagree_is_ignored_with_a_reason():
    msg = grid_to_msg(OccupancyMap(grid=np.zeros((4, 6), np.int16), resolution=0.05, origin=(0.0, 0.0, 0.0)),
                      "map", Time())
    msg.data = msg.data[:-1]
    log = Logger()
    assert grid_or_none(msg, log, "keep-out mask") is None
    assert log.errors == ["keep-out mask ignored: occupancy grid of 6x4 cells with 23 values at resolution 0.05"]
