"""Seeking mode without ROS: attend faces until one holds mutual gaze for ``gaze_duration`` (succeeded) or
``timeout`` passes without it (failed). The outcome stays until the mode is set again."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

from .attention import Candidate

SEARCHING, SUCCEEDED, FAILED = "searching", "succeeded", "failed"


@dataclass
class Seeking:
    timeout: float                        # s without established gaze before failing
    gaze_duration: float                  # s of continuous mutual gaze needed
    started: float = 0.0                  # when this search began (monotonic s)
    gaze_since: Optional[float] = None    # when the current mutual gaze began
    gaze_established: bool = False
    status: str = SEARCHING
    yaw_range: float = 1.0                # the scan sweeps head yaw over +-yaw_range (rad)
    pitches: tuple = (-0.1, 0.05)         # head pitches of the scan rows (rad, positive down)
    dwell: float = 1.0                    # s at each scan point (the face detector needs a look)
    yaw_step: float = 0.35                # rad between scan points

    def restart(self, now: float) -> None:
        """A new search (the mode was set): the gaze and the outcome are forgotten."""
        self.started, self.gaze_since, self.gaze_established, self.status = now, None, False, SEARCHING

    def resume(self, now: float) -> None:
        """The node became active again: the timeout counts from now, searching again."""
        self.started, self.status = now, SEARCHING

    def update(self, chosen: Optional[Candidate], now: float) -> Optional[str]:
        """Advance with the target attended this cycle (None: nothing); returns a line to log when the
        search is decided in this call, else None."""
        if self.status != SEARCHING:
            return None
        if chosen is not None and chosen.kind == "face" and chosen.mutual_gaze:
            self.gaze_since = self.gaze_since or now
            if now - self.gaze_since >= self.gaze_duration:
                self.gaze_established = True
                self.status = SUCCEEDED
                return f"seeking: mutual gaze with face {chosen.id} after {now - self.started:.1f} s"
        else:
            self.gaze_since = None
        if now - self.started > self.timeout:
            self.status = FAILED
            return f"seeking: no mutual gaze within {self.timeout:.1f} s"
        return None

    def scan_point(self, now: float) -> Optional[tuple[float, float]]:
        """Where the head looks while searching with no face in view: a sweep over +-yaw_range, row by row
        (back and forth), one point per ``dwell``; None once the search is decided."""
        if self.status != SEARCHING:
            return None
        n = max(1, int(math.ceil(2 * self.yaw_range / self.yaw_step)))
        yaws = [-self.yaw_range + 2 * self.yaw_range * i / n for i in range(n + 1)]
        pattern = [(y, p) for row, p in enumerate(self.pitches)
                   for y in (yaws if row % 2 == 0 else yaws[::-1])]
        # start from the middle of the first row so the head does not jump to one side at once
        k = int(max(0.0, now - self.started) / self.dwell) + n // 2
        return pattern[k % len(pattern)]
