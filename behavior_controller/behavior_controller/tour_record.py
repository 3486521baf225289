"""The tour's record: every TourEvent as a JSON line, a readable transcript of what the robot says and
does, and the summary printed when the mission ends (no ROS)."""
from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Optional

TRANSCRIPT = {
    "robot_speech": lambda e: f'Pepper says: "{e["message"]}"',
    "robot_gesture": lambda e: f"Pepper gestures: {e['message']}",
    "exhibit_selected": lambda e: f"-- next exhibit: {e['message']}",
    "exhibit_presented": lambda e: f"-- presented: {e['message']}",
    "visitor_discovered": lambda e: f"(a visitor is there: {e['message']})",
    "mutual_gaze": lambda e: f"({e['message']})",
    "visitor_speech": lambda e: f'Visitor says: "{e["message"]}"',
    "mission_started": lambda e: f"== {e['message']}",
    "mission_finished": lambda e: f"== {e['message']}",
}


class TourRecord:
    def __init__(self, run_dir: Optional[Path] = None):
        self.run_dir = Path(run_dir) if run_dir else None
        self.events: list[dict] = []
        self.started = time.monotonic()
        self.tick_stats: dict = {}
        self._file = None
        self._transcript = None
        if self.run_dir is not None:
            self.run_dir.mkdir(parents=True, exist_ok=True)
            self._file = open(self.run_dir / "tour_events.jsonl", "a", encoding="utf-8")
            self._transcript = open(self.run_dir / "transcript.txt", "a", encoding="utf-8")

    def add(self, level: str, source: str, event: str, message: str, values: dict) -> Optional[str]:
        """Record an event; returns its transcript line, if it has one."""
        entry = {"t": round(time.monotonic() - self.started, 3), "level": level, "source": source,
                 "event": event, "message": message, **{k: str(v) for k, v in values.items()}}
        self.events.append(entry)
        if self._file is not None:
            self._file.write(json.dumps(entry) + "\n")
            self._file.flush()
        fmt = TRANSCRIPT.get(event)
        line = None
        if fmt is not None:
            line = f"[{entry['t']:7.1f} s] {fmt(entry)}"
        elif level in ("warn", "error"):
            line = f"[{entry['t']:7.1f} s] ({level}) {source}: {message}"
        if line and self._transcript is not None:
            self._transcript.write(line + "\n")
            self._transcript.flush()
        return line

    def summary(self, outcome: str) -> str:
        said = [e for e in self.events if e["event"] == "robot_speech"]
        words = sum(len(e["message"].split()) for e in said)
        presented = [e["message"] for e in self.events if e["event"] == "exhibit_presented"]
        problems = [e for e in self.events if e["level"] in ("warn", "error") and e["event"] != "mission_finished"]
        lines = [f"Tour summary: {outcome} after {time.monotonic() - self.started:.1f} s",
                 f"  exhibits presented: {len(presented)}" + (f" ({', '.join(presented)})" if presented else ""),
                 f"  robot utterances: {len(said)} ({words} words)",
                 f"  warnings and errors: {len(problems)}"]
        lines += [f"    {e['source']}: {e['message']}" for e in problems[:10]]
        if self.tick_stats:
            t = self.tick_stats
            lines.append(f"  tree ticks: {t['ticks']}, period p50 {t['p50_ms']:.1f} ms, p99 {t['p99_ms']:.1f} ms, "
                         f"max {t['max_ms']:.1f} ms, jitter {t['jitter_ms']:.1f} ms")
        if self.run_dir is not None:
            audio_dir = self.run_dir / "robot_audio"
            audio = sorted(audio_dir.glob("*.wav")) if audio_dir.is_dir() else []
            lines.append(f"  run folder: {self.run_dir} (tour_events.jsonl, transcript.txt, "
                         f"{len(audio)} robot audio file(s))")
            (self.run_dir / "summary.txt").write_text("\n".join(lines) + "\n", encoding="utf-8")
            (self.run_dir / "tick_stats.json").write_text(json.dumps(self.tick_stats), encoding="utf-8")
        return "\n".join(lines)

    def close(self) -> None:
        for f in (self._file, self._transcript):
            if f is not None:
                f.close()
        self._file = self._transcript = None
