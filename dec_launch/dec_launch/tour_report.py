"""The tour report of a run folder (no rclpy): ``report.html``, one self-contained page (inline CSS, JS,
images and base64 audio; opens offline) with the map (robot path, exhibits, visitors' paths, navigation
goals), a timeline of what each module did, the transcript with the robot's and the visitors' audio, the
summary and tick statistics, warnings and errors; and ``report.png``, the map and path for terminals and CI
logs. ``dec report RUN_DIR`` writes both; the launcher does at the end of every tour."""
from __future__ import annotations

import base64
import html
import io
import json
import math
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from .run_folder import Clip, RunData, load_run

LANES = ("mission", "speech", "gesture", "attention", "navigation", "listening", "answers", "problems")
LANE_TITLES = {"mission": "Mission", "speech": "Robot speech (text_to_speech)",
               "gesture": "Gestures (gesture_execution)", "attention": "Attention (overt_attention)",
               "navigation": "Navigation", "listening": "Recognised speech (speech_event)",
               "answers": "Answers (conversation_manager)", "problems": "Warnings and errors"}
LANE_COLOURS = {"mission": "#6b7280", "speech": "#2563eb", "gesture": "#16a34a", "attention": "#9333ea",
                "navigation": "#ea580c", "listening": "#0891b2", "answers": "#ca8a04", "problems": "#dc2626"}
VISITOR_COLOURS = ("#db2777", "#0d9488", "#7c3aed", "#65a30d", "#b45309")
ATTENTION_NODES = ("SetOvertAttentionMode", "SetOvertAttention")
AUDIO_RATE = 16000
MAX_AUDIO_SECONDS = 900          # audio embedded in one report at most (about 30 MB of page)


@dataclass
class Entry:
    """One timeline item: a point (end None) or a span, in a lane."""
    t: float
    lane: str
    label: str
    end: Optional[float] = None
    source: str = ""
    level: str = "info"


def _tail(path: str, n: int = 2) -> str:
    return "/".join(path.split("/")[-n:])


def _float(value) -> Optional[float]:
    try:
        return float(value)
    except (TypeError, ValueError):
        return None


# ---------------------------------------------------------------------- what the mission asked for
def attention_modes(mission: Optional[Path]) -> dict[str, list[str]]:
    """Path suffix in the mission (tree id / names) -> the modes its SetOvertAttentionMode nodes set, in
    document order (several nodes can share a path: each activation takes the next)."""
    if mission is None or not mission.is_file():
        return {}
    try:
        root = ET.parse(mission).getroot()
    except (ET.ParseError, OSError):
        return {}
    out: dict[str, list[str]] = {}

    def walk(el, prefix):
        for child in el:
            name = child.get("name") or (child.get("ID") if child.tag in ("Action", "Condition") else None) \
                or child.tag
            path = f"{prefix}/{name}"
            if child.tag in ATTENTION_NODES or child.get("ID") in ATTENTION_NODES:
                if "mode" in child.attrib:
                    mode = child.get("mode")
                    if mode == "location":
                        mode += f" ({child.get('location_x', '?')}, {child.get('location_y', '?')})"
                else:
                    mode = "on" if child.get("enabled", "true").lower() == "true" else "off"
                out.setdefault(path, []).append(mode)
            walk(child, path)

    for tree in root.iter("BehaviorTree"):
        walk(tree, tree.get("ID", ""))
    return out


def _mode_for(source: str, modes: dict[str, list[str]], counts: dict[str, int]) -> str:
    for path, candidates in modes.items():
        if source.endswith(path):
            i = counts.get(path, 0)
            counts[path] = i + 1
            return candidates[i % len(candidates)]
    return ""


# ---------------------------------------------------------------------- timeline
def timeline(data: RunData) -> list[Entry]:
    """The timeline entries of a run, in time order."""
    entries: list[Entry] = []
    running: dict[str, Entry] = {}
    modes = attention_modes(data.mission_path)
    counts: dict[str, int] = {}
    asked: dict[str, str] = {}       # source -> the mode its attention_mode TourEvent named (preferred)
    clips = {round(c.t, 3): c for c in data.robot_clips}
    target = None
    for e in data.events:
        t, name, msg, src = float(e.get("t", 0.0)), e.get("event", ""), e.get("message", ""), e.get("source", "")
        level = e.get("level", "info")
        node = src.rsplit("/", 1)[-1]
        if name == "exhibit_selected":
            target = (data.locations.get(str(e.get("location_id", ""))) or {}).get("gesture_target")
        if name == "attention_mode":
            mode = e.get("mode") or msg
            if e.get("x") is not None and e.get("y") is not None:
                mode += f" ({e['x']}, {e['y']})"
            asked[src] = mode
            continue
        if name == "status":
            new = e.get("new", "")
            kind = "attention" if node in ATTENTION_NODES else "navigation" if node == "Navigate" else None
            if kind is None:
                continue
            if new == "RUNNING":
                label = "navigating" if kind == "navigation" else \
                    ("mode " + (asked.pop(src, "") or e.get("mode") or _mode_for(src, modes, counts) or "set"))
                if "{" in label and target and "x" in target and "y" in target:   # the exhibit pointed at
                    label = re.sub(r"\(.*\)", f"({target['x']}, {target['y']})", label)
                running[src] = Entry(t, kind, label, end=t, source=src)
                entries.append(running[src])
            elif new in ("SUCCESS", "FAILURE") and src in running:
                item = running.pop(src)
                item.end = t
                if new == "FAILURE":
                    item.label += " (failed)"
                    item.level = "warn"
            continue
        if level == "debug":
            continue
        if name == "robot_speech":
            clip = clips.get(round(t, 3))
            entries.append(Entry(t, "speech", msg, end=t + clip.duration if clip and clip.duration else None,
                                 source=src))
        elif name == "robot_gesture":
            entries.append(Entry(t, "gesture", msg, source=src))
        elif "navigat" in name or node == "Navigate":
            entries.append(Entry(t, "navigation", f"{name}: {msg}", source=src, level=level))
        elif "attention" in name:
            entries.append(Entry(t, "attention", f"{name}: {msg}", source=src, level=level))
        elif name == "visitor_speech":
            entries.append(Entry(t, "listening", f'heard "{msg}"', source=src))
        elif name in ("visitor_intent", "question_answered") or "answer" in name or "intent" in name:
            entries.append(Entry(t, "answers", f"{name}: {msg}", source=src))
        elif level in ("warn", "error"):
            entries.append(Entry(t, "problems", f"{name}: {msg}", source=src, level=level))
        else:
            entries.append(Entry(t, "mission", f"{name}: {msg}", source=src, level=level))
        if level in ("warn", "error") and entries[-1].lane != "problems":
            entries.append(Entry(t, "problems", f"{name}: {msg}", source=src, level=level))
    return sorted(entries, key=lambda x: x.t)


def navigation_goals(data: RunData) -> list[dict]:
    """Where the robot was sent: goal coordinates carried by navigation events, else the knowledge base pose
    of the exhibit selected last (the start after the tour has ended)."""
    goals, location, finished = [], None, False
    for e in data.events:
        name, src = e.get("event", ""), e.get("source", "")
        if name == "exhibit_selected":
            location = data.locations.get(str(e.get("location_id", "")))
        if name == "tour_finished":
            finished = True
        x = _float(e.get("goal_x", e.get("x")))
        y = _float(e.get("goal_y", e.get("y")))
        starts = (name == "status" and src.endswith("/Navigate") and e.get("new") == "RUNNING")
        if ("navigat" in name and "goal" in name) or (x is not None and y is not None and "navigat" in name):
            if x is None or y is None:
                m = re.search(r"\(?\s*(-?\d+(?:\.\d+)?)\s*,\s*(-?\d+(?:\.\d+)?)", e.get("message", ""))
                x, y = (float(m.group(1)), float(m.group(2))) if m else (None, None)
            if x is not None and y is not None:
                goals.append({"t": e.get("t", 0.0), "x": x, "y": y, "label": e.get("message", "")})
        elif starts:
            pose = None
            if finished and data.robot_start:
                pose, label = {"x": data.robot_start[0], "y": data.robot_start[1]}, "start"
            elif location:
                pose = location.get("robot_location_pose")
                label = str(location.get("robot_location_description", ""))
            if pose and "x" in pose and "y" in pose:
                goals.append({"t": e.get("t", 0.0), "x": float(pose["x"]), "y": float(pose["y"]), "label": label})
    seen, unique = set(), []
    for g in goals:          # the mission's retries repeat a goal
        key = (round(g["x"], 2), round(g["y"], 2), g["label"])
        if key not in seen:
            seen.add(key)
            unique.append(g)
    return unique


# ---------------------------------------------------------------------- audio and images
def wav_data_uri(samples, rate: int) -> str:
    """A 16 kHz 16-bit mono WAV as a data: URI."""
    import numpy as np

    from dec_common.audio import resample, wav_bytes
    mono = np.asarray(samples, dtype=np.float32)
    if rate != AUDIO_RATE:
        mono = resample(mono, rate, AUDIO_RATE)
    return "data:audio/wav;base64," + base64.b64encode(wav_bytes(mono, AUDIO_RATE)).decode()


def map_image_uri(occupancy) -> str:
    """The occupancy grid as a PNG data: URI (free white, occupied dark, unknown grey; row 0 at the top)."""
    import numpy as np
    from PIL import Image
    grid = occupancy.grid[::-1]
    img = np.full(grid.shape, 205, dtype=np.uint8)
    img[grid == 0] = 255
    img[grid >= 65] = 40
    buf = io.BytesIO()
    Image.fromarray(img, mode="L").save(buf, format="PNG", optimize=True)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode()


def _bounds(data: RunData) -> tuple[float, float, float, float]:
    if data.occupancy is not None:
        ox, oy = data.occupancy.origin[0], data.occupancy.origin[1]
        return ox, oy, ox + data.occupancy.width_m, oy + data.occupancy.height_m
    xs = [p.x for p in data.robot_path] + [e["x"] for e in data.exhibits]
    ys = [p.y for p in data.robot_path] + [e["y"] for e in data.exhibits]
    for path in data.visitor_paths.values():
        xs += [p.x for p in path]
        ys += [p.y for p in path]
    if not xs:
        return 0.0, 0.0, 10.0, 10.0
    return min(xs) - 1, min(ys) - 1, max(xs) + 1, max(ys) + 1


def map_svg(data: RunData, goals: list[dict], scale: float = 60.0) -> str:
    """The map as inline SVG: grid image, obstacles, exhibits, stops, goals, visitors' and robot's paths."""
    x0, y0, x1, y1 = _bounds(data)
    w, h = (x1 - x0) * scale, (y1 - y0) * scale

    def px(x, y):
        return f"{(x - x0) * scale:.1f},{(y1 - y) * scale:.1f}"

    parts = [f'<svg id="map" xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w:.0f} {h:.0f}" '
             f'width="{w:.0f}" height="{h:.0f}" data-x0="{x0}" data-y1="{y1}" data-scale="{scale}">']
    if data.occupancy is not None:
        parts.append(f'<image class="grid" href="{map_image_uri(data.occupancy)}" x="0" y="0" width="{w:.0f}" '
                     f'height="{h:.0f}" style="image-rendering:pixelated"/>')
    for ob in data.obstacles:
        bx, by = (ob["x_min"] - x0) * scale, (y1 - ob["y_max"]) * scale
        bw, bh = (ob["x_max"] - ob["x_min"]) * scale, (ob["y_max"] - ob["y_min"]) * scale
        parts.append(f'<rect class="obstacle" x="{bx:.1f}" y="{by:.1f}" width="{bw:.1f}" height="{bh:.1f}">'
                     f'<title>obstacle (not on the robot\'s map)</title></rect>')
    for lid, loc in data.locations.items():
        pose = loc.get("robot_location_pose") or {}
        if "x" in pose and "y" in pose:
            x, y = px(pose["x"], pose["y"]).split(",")
            parts.append(f'<g class="stop"><rect x="{float(x) - 6:.1f}" y="{float(y) - 6:.1f}" width="12" '
                         f'height="12"/>'
                         f'<text x="{float(x) + 8:.1f}" y="{float(y) + 4:.1f}">{html.escape(lid)}</text>'
                         f'<title>stop {html.escape(lid)}: '
                         f'{html.escape(str(loc.get("robot_location_description", "")))}</title></g>')
    for ex in data.exhibits:
        x, y = px(ex["x"], ex["y"]).split(",")
        parts.append(f'<g class="exhibit" data-name="{html.escape(ex["name"])}"><circle cx="{x}" cy="{y}" r="9"/>'
                     f'<text x="{float(x) + 12:.1f}" y="{float(y) - 8:.1f}">{html.escape(ex["name"])}</text></g>')
    for g in goals:
        x, y = (float(v) for v in px(g["x"], g["y"]).split(","))
        parts.append(f'<g class="goal"><path d="M{x - 8:.1f},{y - 8:.1f}L{x + 8:.1f},{y + 8:.1f}M{x - 8:.1f},'
                     f'{y + 8:.1f}L{x + 8:.1f},{y - 8:.1f}"/><title>navigation goal at {g["t"]:.1f} s: '
                     f'{html.escape(g["label"])} ({g["x"]:.2f}, {g["y"]:.2f})</title></g>')
    for i, (vid, path) in enumerate(sorted(data.visitor_paths.items())):
        colour = VISITOR_COLOURS[i % len(VISITOR_COLOURS)]
        points = " ".join(px(p.x, p.y) for p in path)
        parts.append(f'<polyline class="visitor-path" data-visitor="{html.escape(vid)}" points="{points}" '
                     f'stroke="{colour}"><title>visitor {html.escape(vid)}</title></polyline>')
        if path:
            x, y = px(path[-1].x, path[-1].y).split(",")
            parts.append(f'<circle class="visitor-end" cx="{x}" cy="{y}" r="5" fill="{colour}"/>'
                         f'<text class="visitor-label" x="{x}" y="{float(y) + 18:.1f}" fill="{colour}">'
                         f'{html.escape(vid)}</text>')
    if data.robot_path:
        points = " ".join(px(p.x, p.y) for p in data.robot_path)
        parts.append(f'<polyline class="robot-path" points="{points}"><title>robot path '
                     f'({html.escape(data.path_source)})</title></polyline>')
    if data.robot_start:
        x, y = px(data.robot_start[0], data.robot_start[1]).split(",")
        parts.append(f'<circle class="start" cx="{x}" cy="{y}" r="6"><title>start</title></circle>')
    parts.append('<g id="now"></g></svg>')
    return "".join(parts)


def timeline_svg(entries: list[Entry], duration: float, width: float = 1200.0) -> str:
    """Lanes of spans and points against the tour clock."""
    lanes = [lane for lane in LANES if any(e.lane == lane for e in entries)] or ["mission"]
    left, row, top = 230.0, 34.0, 24.0
    span = max(duration, 1.0)
    scale = (width - left - 20) / span
    height = top + row * len(lanes) + 10
    parts = [f'<svg id="timeline" xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {width:.0f} {height:.0f}" '
             f'width="{width:.0f}" height="{height:.0f}" data-left="{left}" data-scale="{scale:.5f}">']
    step = next(s for s in (1, 2, 5, 10, 15, 30, 60, 120, 300, 600, 1e9) if span / s <= 12)
    t = 0.0
    while t <= span:
        x = left + t * scale
        parts.append(f'<line class="tick" x1="{x:.1f}" y1="{top - 6}" x2="{x:.1f}" y2="{height - 8:.0f}"/>'
                     f'<text class="ticklabel" x="{x:.1f}" y="{top - 10}">{t:.0f} s</text>')
        t += step
    for i, lane in enumerate(lanes):
        y = top + i * row
        parts.append(f'<text class="lane" x="6" y="{y + row / 2 + 4:.1f}">{html.escape(LANE_TITLES[lane])}</text>'
                     f'<line class="lane-line" x1="{left}" y1="{y + row:.1f}" x2="{width - 10}" y2="{y + row:.1f}"/>')
        colour = LANE_COLOURS[lane]
        for e in (e for e in entries if e.lane == lane):
            x = left + e.t * scale
            fill = LANE_COLOURS["problems"] if e.level in ("warn", "error") else colour
            tip = f"<title>{e.t:.1f} s{'–%.1f s' % e.end if e.end else ''}: {html.escape(e.label)}</title>"
            if e.end is not None and e.end > e.t:
                parts.append(f'<rect class="entry" data-lane="{lane}" data-t="{e.t:.3f}" x="{x:.1f}" y="{y + 7:.1f}" '
                             f'width="{max(2.0, (e.end - e.t) * scale):.1f}" height="{row - 14:.1f}" '
                             f'fill="{fill}">{tip}</rect>')
            else:
                parts.append(f'<circle class="entry" data-lane="{lane}" data-t="{e.t:.3f}" cx="{x:.1f}" '
                             f'cy="{y + row / 2:.1f}" r="5" fill="{fill}">{tip}</circle>')
    parts.append(f'<line id="cursor" x1="{left}" y1="{top - 6}" x2="{left}" y2="{height - 8:.0f}"/></svg>')
    return "".join(parts)


# ---------------------------------------------------------------------- transcript
def transcript_rows(data: RunData) -> list[tuple[float, str, str, Optional[Clip], str]]:
    """(t, who, text, clip, kind) rows: the robot's speech, what the visitors said (the simulator's record,
    with audio) and what speech_event recognised."""
    rows = []
    clips = {round(c.t, 3): c for c in data.robot_clips}
    for e in data.events:
        t = float(e.get("t", 0.0))
        if e.get("event") == "robot_speech":
            rows.append((t, "Pepper", e.get("message", ""), clips.get(round(t, 3)), "robot"))
        elif e.get("event") == "visitor_speech":
            rows.append((t, "heard", e.get("message", ""), None, "heard"))
    for c in data.visitor_clips:
        rows.append((c.t, f"Visitor {c.speaker}", c.text, c, "visitor"))
    return sorted(rows, key=lambda r: r[0])


# ---------------------------------------------------------------------- the page
CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;margin:0;color:#111827;background:#f9fafb}
header{background:#1f2937;color:#fff;padding:14px 24px}header h1{margin:0;font-size:22px}
header p{margin:4px 0 0;color:#d1d5db;font-size:14px}
section{background:#fff;margin:16px 24px;padding:14px 18px;border:1px solid #e5e7eb;border-radius:8px}
h2{font-size:18px;margin:0 0 10px}.row{display:flex;gap:18px;flex-wrap:wrap;align-items:flex-start}
#map{max-width:100%;height:auto;border:1px solid #d1d5db;background:#fff}
#map .robot-path{fill:none;stroke:#1d4ed8;stroke-width:3;stroke-linejoin:round}
#map .visitor-path{fill:none;stroke-width:2;stroke-dasharray:6 4}
#map .exhibit circle{fill:#f59e0b;stroke:#78350f;stroke-width:2}#map text{font-size:14px;paint-order:stroke;
stroke:#fff;stroke-width:3px}#map .stop rect{fill:#e0e7ff;stroke:#4338ca}#map .goal path{stroke:#ea580c;
stroke-width:3}#map .obstacle{fill:#dc2626;fill-opacity:.55;stroke:#7f1d1d}#map .start{fill:#111827}
#timeline{max-width:100%;height:auto}#timeline .lane{font-size:13px}#timeline .tick{stroke:#e5e7eb}
#timeline .ticklabel{font-size:11px;fill:#6b7280;text-anchor:middle}#timeline .lane-line{stroke:#f3f4f6}
#timeline #cursor{stroke:#111827;stroke-width:1.5}#timeline .entry{cursor:pointer;opacity:.85}
table{border-collapse:collapse;width:100%;font-size:13px}td,th{border-bottom:1px solid #e5e7eb;padding:4px 6px;
text-align:left;vertical-align:top}th{background:#f3f4f6}td.t{white-space:nowrap;color:#6b7280}
tr.robot td.who{color:#1d4ed8;font-weight:600}tr.visitor td.who{color:#db2777;font-weight:600}
tr.heard td{color:#0e7490;font-style:italic}tr.warn td{background:#fffbeb}tr.error td{background:#fef2f2}
audio{height:28px;vertical-align:middle}pre{background:#f3f4f6;padding:10px;overflow:auto;font-size:13px}
.legend span{display:inline-block;margin-right:14px;font-size:13px}.legend i{display:inline-block;width:18px;
height:4px;margin-right:5px;vertical-align:middle}#scrub{width:100%}.muted{color:#6b7280;font-size:13px}
"""

JS = """
(function(){
  var path = JSON.parse(document.getElementById('path-data').textContent);
  var svg = document.getElementById('map'), tl = document.getElementById('timeline');
  var scrub = document.getElementById('scrub'), label = document.getElementById('scrub-t');
  var x0 = +svg.dataset.x0, y1 = +svg.dataset.y1, s = +svg.dataset.scale;
  function at(track, t){ if(!track.length) return null; var best = track[0];
    for(var i=0;i<track.length;i++){ if(track[i][0] <= t) best = track[i]; else break; } return best; }
  function show(t){
    label.textContent = t.toFixed(1) + ' s';
    var g = document.getElementById('now'), out = '';
    var r = at(path.robot, t);
    if(r){ var x=(r[1]-x0)*s, y=(y1-r[2])*s, a=r[3];
      out += '<circle cx="'+x+'" cy="'+y+'" r="10" fill="#1d4ed8" fill-opacity=".8"/>' +
             '<line x1="'+x+'" y1="'+y+'" x2="'+(x+18*Math.cos(a))+'" y2="'+(y-18*Math.sin(a))+
             '" stroke="#1d4ed8" stroke-width="3"/>'; }
    for(var id in path.visitors){ var v = at(path.visitors[id], t);
      if(v) out += '<circle cx="'+(v[1]-x0)*s+'" cy="'+(y1-v[2])*s+'" r="8" fill="#db2777" fill-opacity=".7">' +
                   '<title>'+id+'</title></circle>'; }
    g.innerHTML = out;
    var c = document.getElementById('cursor'), cx = +tl.dataset.left + t * +tl.dataset.scale;
    c.setAttribute('x1', cx); c.setAttribute('x2', cx);
  }
  scrub.addEventListener('input', function(){ show(+scrub.value); });
  Array.prototype.forEach.call(tl.querySelectorAll('.entry'), function(el){
    el.addEventListener('click', function(){ scrub.value = el.dataset.t; show(+el.dataset.t); }); });
  Array.prototype.forEach.call(document.querySelectorAll('audio[data-t]'), function(el){
    el.addEventListener('play', function(){ scrub.value = el.dataset.t; show(+el.dataset.t); }); });
  show(0);
})();
"""


def _fmt_ms(value) -> str:
    return f"{value:.1f}" if isinstance(value, (int, float)) else html.escape(str(value))


def render_html(data: RunData) -> str:
    """The report page of a loaded run folder."""
    entries = timeline(data)
    goals = navigation_goals(data)
    duration = data.duration
    finished = [e for e in data.events if e.get("event") == "mission_finished"]
    outcome = finished[-1].get("status", "?") if finished else "not finished"
    presented = [e.get("message", "") for e in data.events if e.get("event") == "exhibit_presented"]
    title = f"Tour report: {data.run_dir.name}"
    scenario = data.world.get("scenario")
    subtitle = (f"outcome {outcome} · {duration:.0f} s · {len(presented)} exhibit(s) presented"
                + (f" · scenario {scenario}" if scenario else "") + f" · {data.run_dir}")
    out = [f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
           f"<style>{CSS}</style></head><body><header><h1>{html.escape(title)}</h1>"
           f"<p>{html.escape(subtitle)}</p></header>"]
    # map
    path_json = {"robot": [[round(p.t, 2), p.x, p.y, round(p.theta, 3)] for p in data.robot_path],
                 "visitors": {vid: [[round(p.t, 2), p.x, p.y] for p in path]
                              for vid, path in data.visitor_paths.items()}}
    legend = ('<div class="legend"><span><i style="background:#1d4ed8"></i>robot path'
              f'{" (" + html.escape(data.path_source) + ")" if data.path_source else " (none recorded)"}</span>'
              '<span><i style="background:#db2777"></i>visitors</span><span><i style="background:#f59e0b"></i>'
              'exhibits</span><span><i style="background:#4338ca"></i>robot stops (knowledge base)</span>'
              '<span><i style="background:#ea580c"></i>navigation goals</span>'
              + ('<span><i style="background:#dc2626"></i>obstacles</span>' if data.obstacles else "") + "</div>")
    out.append(f"<section id='map-section'><h2>Map</h2>{legend}{map_svg(data, goals)}"
               f"<p class='muted'>map {html.escape(str(data.map_path or 'unknown'))}; "
               f"{len(data.robot_path)} path points, {len(data.visitor_paths)} visitor(s), {len(goals)} "
               f"navigation goal(s)</p>"
               f"<label>time <input id='scrub' type='range' min='0' max='{max(duration, 1.0):.1f}' step='0.1' "
               f"value='0'> <span id='scrub-t'>0.0 s</span></label>"
               f"<script type='application/json' id='path-data'>{json.dumps(path_json)}</script></section>")
    # timeline
    rows = "".join(f"<tr class='{e.level}'><td class='t'>{e.t:.1f}{' – %.1f' % e.end if e.end else ''}</td>"
                   f"<td>{html.escape(LANE_TITLES[e.lane])}</td><td>{html.escape(e.label)}</td>"
                   f"<td class='muted'>{html.escape(_tail(e.source))}</td></tr>" for e in entries)
    out.append(f"<section id='timeline-section'><h2>Timeline</h2>{timeline_svg(entries, duration)}"
               f"<table id='timeline-table'><tr><th>time (s)</th><th>module</th><th>what</th><th>mission node</th>"
               f"</tr>{rows}</table></section>")
    # transcript
    budget = MAX_AUDIO_SECONDS
    trows = []
    for t, who, text, clip, kind in transcript_rows(data):
        player = ""
        if clip is not None and clip.samples is not None and clip.duration > 0 and budget > 0:
            budget -= clip.duration
            player = (f"<audio controls preload='none' data-t='{t:.2f}' data-speaker='{html.escape(clip.speaker)}' "
                      f"src='{wav_data_uri(clip.samples, clip.rate)}'></audio>")
        trows.append(f"<tr class='{kind}'><td class='t'>{t:.1f}</td><td class='who'>{html.escape(who)}</td>"
                     f"<td>{html.escape(text)}</td><td>{player}</td></tr>")
    note = "" if budget > 0 else f"<p class='muted'>audio beyond {MAX_AUDIO_SECONDS} s is left out</p>"
    out.append(f"<section id='transcript'><h2>Transcript</h2><table><tr><th>time (s)</th><th>who</th>"
               f"<th>said</th><th>audio</th></tr>{''.join(trows)}</table>{note}</section>")
    # summary and ticks
    stats = "".join(f"<tr><td>{html.escape(str(k))}</td><td>{_fmt_ms(v)}</td></tr>"
                    for k, v in data.tick_stats.items() if not isinstance(v, (list, dict)))
    out.append(f"<section id='summary'><h2>Summary</h2><pre>{html.escape(data.summary or 'no summary.txt')}</pre>"
               f"<h2>Tick statistics</h2><table id='tick-stats'>{stats or '<tr><td>no tick_stats.json</td></tr>'}"
               f"</table></section>")
    # problems
    prob = "".join(f"<tr class='{'error' if 'ERROR' in line or 'error' in where else 'warn'}'>"
                   f"<td>{html.escape(where)}</td><td>{html.escape(line)}</td></tr>" for where, line in data.problems)
    out.append(f"<section id='problems'><h2>Warnings and errors ({len(data.problems)})</h2>"
               f"<table>{prob or '<tr><td>none</td></tr>'}</table></section>")
    out.append(f"<script>{JS}</script></body></html>")
    return "".join(out)


def render_png(data: RunData, path: Path) -> Path:
    """The map with the robot's and visitors' paths, exhibits and goals, for terminals and CI logs."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    x0, y0, x1, y1 = _bounds(data)
    fig, ax = plt.subplots(figsize=(max(4.0, (x1 - x0) * 0.9), max(3.0, (y1 - y0) * 0.9)), dpi=90)
    if data.occupancy is not None:
        import numpy as np
        grid = data.occupancy.grid
        img = np.where(grid == 0, 1.0, np.where(grid >= 65, 0.15, 0.8))
        ax.imshow(img, cmap="gray", vmin=0, vmax=1, origin="lower", extent=(x0, x1, y0, y1),
                  interpolation="nearest")
    for ob in data.obstacles:
        ax.add_patch(matplotlib.patches.Rectangle((ob["x_min"], ob["y_min"]), ob["x_max"] - ob["x_min"],
                                                  ob["y_max"] - ob["y_min"], color="#dc2626", alpha=0.6))
    for ex in data.exhibits:
        ax.plot(ex["x"], ex["y"], "o", color="#f59e0b", markeredgecolor="#78350f", markersize=9)
        ax.annotate(ex["name"], (ex["x"], ex["y"]), textcoords="offset points", xytext=(6, 6), fontsize=8)
    for loc in data.locations.values():
        pose = loc.get("robot_location_pose") or {}
        if "x" in pose and "y" in pose:
            ax.plot(pose["x"], pose["y"], "s", color="#c7d2fe", markeredgecolor="#4338ca", markersize=6)
    for g in navigation_goals(data):
        ax.plot(g["x"], g["y"], "x", color="#ea580c", markersize=10, markeredgewidth=2.5)
    for i, (vid, track) in enumerate(sorted(data.visitor_paths.items())):
        colour = VISITOR_COLOURS[i % len(VISITOR_COLOURS)]
        ax.plot([p.x for p in track], [p.y for p in track], "--", color=colour, linewidth=1.5, label=f"visitor {vid}")
        ax.plot(track[-1].x, track[-1].y, "o", color=colour, markersize=6)
    if data.robot_path:
        ax.plot([p.x for p in data.robot_path], [p.y for p in data.robot_path], "-", color="#1d4ed8", linewidth=2.5,
                label="robot")
        last = data.robot_path[-1]
        ax.arrow(last.x, last.y, 0.3 * math.cos(last.theta), 0.3 * math.sin(last.theta), width=0.04,
                 color="#1d4ed8")
    if data.robot_start:
        ax.plot(data.robot_start[0], data.robot_start[1], "ks", markersize=6, label="start")
    finished = [e for e in data.events if e.get("event") == "mission_finished"]
    ax.set_title(f"{data.run_dir.name}: {finished[-1].get('status', '?') if finished else 'not finished'}",
                 fontsize=10)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def write_report(run_dir: Path, png: bool = True) -> tuple[Path, Optional[Path]]:
    """Write report.html (and report.png) into the run folder; returns their paths."""
    run_dir = Path(run_dir)
    data = load_run(run_dir)
    page = run_dir / "report.html"
    page.write_text(render_html(data), encoding="utf-8")
    image = render_png(data, run_dir / "report.png") if png else None
    return page, image


# ---------------------------------------------------------------------- a real browser, where installed
BROWSERS = ("chromium", "chromium-headless-shell", "chromium-browser", "google-chrome", "google-chrome-stable",
            "firefox")


def find_browser() -> Optional[str]:
    for name in BROWSERS:
        found = shutil.which(name)
        if found:
            return found
    return None


def screenshot(page: Path, out: Path, browser: Optional[str] = None, size: tuple[int, int] = (1400, 2400),
               timeout: float = 90.0) -> Optional[Path]:
    """Render the page in a headless browser and save a screenshot; None without a browser."""
    browser = browser or find_browser()
    if browser is None:
        return None
    url = Path(page).resolve().as_uri()
    if "firefox" in Path(browser).name:
        cmd = [browser, "--headless", "--screenshot", str(out), f"--window-size={size[0]},{size[1]}", url]
    else:
        cmd = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
               f"--screenshot={out}", f"--window-size={size[0]},{size[1]}", url]
    subprocess.run(cmd, capture_output=True, timeout=timeout, check=False)
    return Path(out) if Path(out).is_file() else None
