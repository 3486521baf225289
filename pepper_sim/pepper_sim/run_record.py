"""What the simulator keeps in the run folder for the tour report (no rclpy): the world it built (map,
exhibits, obstacles, start pose), the true robot pose and the visitors' positions a few times a second
(``sim_truth.jsonl``), and each visitor utterance as a WAV file with its time and text
(``visitor_audio/``). Every line carries the wall-clock time, the common clock of all the run's records.

``sim_truth.jsonl``: a first line ``{"kind": "world", ...}``, then ``{"kind": "pose", "wall", "t", "robot":
[x, y, theta], "visitors": [{"id", "x", "y", "view"}]}`` (t: simulated seconds since the simulator started).
``visitor_audio/index.jsonl``: ``{"wall", "t", "visitor", "text", "file", "duration"}`` per utterance.
"""
from __future__ import annotations

import json
import math
import threading
import time
from pathlib import Path
from typing import Iterable, Optional

import numpy as np

from dec_common.audio import resample, write_wav

AUDIO_RATE = 16000      # the visitors' clips are kept at speech bandwidth (the report embeds them)


class SimRecord:
    """Appends to the run folder's simulator records; every call is cheap and never raises on I/O errors."""

    def __init__(self, run_dir: Optional[Path], rate: float = 2.0):
        self.run_dir = Path(run_dir) if run_dir else None
        self.period = 1.0 / rate if rate > 0 else math.inf
        self._next = 0.0
        self._count = 0
        self._lock = threading.Lock()
        self._truth = None
        if self.run_dir is not None:
            try:
                self.run_dir.mkdir(parents=True, exist_ok=True)
                self._truth = open(self.run_dir / "sim_truth.jsonl", "a", encoding="utf-8")
            except OSError:
                self._truth = None

    def _write(self, entry: dict) -> None:
        if self._truth is None:
            return
        try:
            self._truth.write(json.dumps(entry) + "\n")
            self._truth.flush()
        except (OSError, ValueError):
            pass

    def world(self, scenario: str, scene: str, map_source: str, exhibits: Iterable[dict],
              robot_start: tuple, obstacles: Iterable[dict] = (), speakers_t0_wall: Optional[float] = None) -> None:
        """The world the simulator built (first line of sim_truth.jsonl)."""
        with self._lock:
            self._write({"kind": "world", "wall": time.time(), "scenario": scenario, "scene": scene,
                         "map": map_source, "robot_start": list(robot_start),
                         "exhibits": [{"name": e.get("name", ""), "x": float(e["x"]), "y": float(e["y"])}
                                      for e in exhibits],
                         "obstacles": list(obstacles), "speakers_t0_wall": speakers_t0_wall})

    def pose(self, sim_time: float, robot: tuple[float, float, float], visitors: Iterable) -> None:
        """The true pose and the present visitors, at most ``rate`` times a second of simulated time."""
        if self._truth is None or sim_time < self._next:
            return
        self._next = sim_time + self.period
        with self._lock:
            self._write({"kind": "pose", "wall": round(time.time(), 3), "t": round(sim_time, 3),
                         "robot": [round(robot[0], 3), round(robot[1], 3), round(robot[2], 4)],
                         "visitors": [{"id": v.id, "x": round(v.x, 3), "y": round(v.y, 3), "view": v.view}
                                      for v in visitors]})

    def visitor_said(self, sim_time: float, visitor: str, text: str, samples: np.ndarray, rate: int) -> None:
        """A visitor's utterance as it left the mouth (before the room and the microphones)."""
        if self.run_dir is None:
            return
        with self._lock:
            self._count += 1
            safe = "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in visitor)[:30]
            name = f"{self._count:04d}_{safe}.wav"
            try:
                clip = resample(np.asarray(samples, dtype=np.float32), rate, AUDIO_RATE)
                write_wav(self.run_dir / "visitor_audio" / name, clip, AUDIO_RATE)
                with open(self.run_dir / "visitor_audio" / "index.jsonl", "a", encoding="utf-8") as index:
                    index.write(json.dumps({"wall": round(time.time(), 3), "t": round(sim_time, 3),
                                            "visitor": visitor, "text": text, "file": name,
                                            "duration": round(len(clip) / AUDIO_RATE, 3)}) + "\n")
            except (OSError, ValueError):
                pass

    def close(self) -> None:
        with self._lock:
            if self._truth is not None:
                self._truth.close()
                self._truth = None
