"""The attention controller's decisions without ROS: candidates from faces and saliency peaks, priority
arbitration with cooldowns and dwell, inhibition of return, pixel -> head angles, smoothing and limits."""
from __future__ import annotations

import bisect
import math
from collections import deque
from dataclasses import dataclass, field
from typing import Any, Iterable, Optional

from dec_common.pepper import JOINTS

IOR_CLEANUP = 0.05
EXPLORE_ID = "explore"           # the id of a target chosen by exploration (scanning with nothing in view)
EXPLORE_YAW_STEP = 0.35          # rad between exploration directions
EXPLORE_PITCHES = (-0.15, 0.0, 0.15)
IOR_MAX_ENTRIES = 20
FACE_YAW_LIMIT = (JOINTS["HeadYaw"].lower, JOINTS["HeadYaw"].upper)
FACE_PITCH_LIMIT = (JOINTS["HeadPitch"].lower, JOINTS["HeadPitch"].upper)


@dataclass
class Settings:
    engaged_priority_bonus: float = 2.0
    prefer_closer_faces: bool = True
    max_face_distance: float = 5.0
    face_switch_cooldown: float = 1.0
    face_timeout: float = 2.0
    face_max_dwell: float = 6.0          # s on a face without mutual gaze before it enters IOR
    saliency_min_score: float = 0.30
    saliency_min_cooldown: float = 1.5
    saliency_max_dwell: float = 3.0
    switch_score_ratio: float = 1.4
    same_target_threshold_deg: float = 5.0
    enable_ior: bool = True
    ior_max_suppression: float = 0.9
    ior_half_life: float = 3.0
    ior_radius_deg: float = 15.0
    min_angular_change_deg: float = 2.0
    target_smoothing_alpha: float = 0.4
    saliency_yaw_lim: float = 1.2
    saliency_pitch_up: float = 0.3
    saliency_pitch_dn: float = -0.3


@dataclass
class Candidate:
    kind: str           # face | saliency
    id: str
    yaw: float          # absolute head yaw that would centre it (rad)
    pitch: float        # absolute head pitch (rad, NAOqi sign: positive looks down)
    score: float
    mutual_gaze: bool = False
    depth: float = math.nan


def pixel_to_head(u: float, v: float, fx: float, fy: float, cx: float, cy: float, head_yaw: float,
                  head_pitch: float) -> tuple[float, float]:
    """Absolute head yaw/pitch that bring pixel (u, v) to the image centre, from the intrinsics and the
    current head angles (small-angle composition; exact for a camera on the head's rotation axes)."""
    return head_yaw - math.atan2(u - cx, fx), head_pitch + math.atan2(v - cy, fy)


Intrinsics = tuple[float, float, float, float]     # fx, fy, cx, cy (pixels)


def face_candidates(faces: Iterable[Any], intrinsics: Intrinsics, head: tuple[float, float]) -> list[Candidate]:
    """Candidates of dec_interfaces/Face entries (centroid in pixels, z the depth) seen with the head at
    ``head``; a confidence of 0 (not given) counts as 1."""
    out = []
    for f in faces:
        yaw, pitch = pixel_to_head(f.centroid.x, f.centroid.y, *intrinsics, *head)
        out.append(Candidate("face", f.label_id, yaw, pitch, float(f.confidence) or 1.0, f.mutual_gaze,
                             float(f.centroid.z)))
    return out


def peak_candidates(peaks: Iterable[Any], intrinsics: Intrinsics, head: tuple[float, float]) -> list[Candidate]:
    """Candidates of dec_interfaces/SalientPoint entries (pixels, score, depth), ids by rank."""
    out = []
    for i, p in enumerate(peaks):
        yaw, pitch = pixel_to_head(p.x, p.y, *intrinsics, *head)
        out.append(Candidate("saliency", str(i), yaw, pitch, float(p.score), depth=float(p.depth)))
    return out


HEAD_YAW_LIMIT = 2.0857


def sound_target(azimuth_deg: float, confidence: float, age_s: float, head_yaw: float, min_confidence: float = 0.3,
                 max_age_s: float = 0.5) -> Optional[float]:
    """The absolute head yaw that turns towards a voice heard ``age_s`` s ago at ``azimuth_deg`` in the head
    frame (positive left) while the head was at ``head_yaw``; None when the estimate is too old or unsure."""
    if not (math.isfinite(azimuth_deg) and math.isfinite(confidence)) or confidence < min_confidence or \
            age_s > max_age_s:
        return None
    return max(-HEAD_YAW_LIMIT, min(HEAD_YAW_LIMIT, head_yaw + math.radians(azimuth_deg)))


class HeadHistory:
    """Recent head angles by time, so image detections are turned into head angles with the pose the
    head had when the image was taken (not the pose it has reached since)."""

    def __init__(self, horizon: float = 2.0):
        self.horizon = horizon
        self._t: deque[float] = deque()
        self._angles: deque[tuple[float, float]] = deque()

    def add(self, t: float, yaw: float, pitch: float) -> None:
        if self._t and t < self._t[-1]:
            self._t.clear()
            self._angles.clear()          # the clock went back (a replayed bag restarted): start over
        self._t.append(t)
        self._angles.append((yaw, pitch))
        while self._t and self._t[0] < t - self.horizon:
            self._t.popleft()
            self._angles.popleft()

    def latest(self) -> Optional[tuple[float, float]]:
        return self._angles[-1] if self._angles else None

    def at(self, t: float) -> Optional[tuple[float, float]]:
        """Head angles at time t, interpolated; the nearest end outside the history; None when empty."""
        if not self._t:
            return None
        times = list(self._t)
        i = bisect.bisect_left(times, t)
        if i == 0:
            return self._angles[0]
        if i == len(times):
            return self._angles[-1]
        t0, t1 = times[i - 1], times[i]
        (y0, p0), (y1, p1) = self._angles[i - 1], self._angles[i]
        w = (t - t0) / (t1 - t0) if t1 > t0 else 1.0
        return y0 + w * (y1 - y0), p0 + w * (p1 - p0)


def angular_distance(a: tuple[float, float], b: tuple[float, float]) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


@dataclass
class IorEntry:
    yaw: float
    pitch: float
    t: float
    kind: str = "saliency"    # what was attended there: saliency or face


@dataclass
class InhibitionOfReturn:
    """Attended locations, each suppressing nearby candidates by a weight that halves every half-life."""
    max_suppression: float
    half_life: float
    radius: float            # rad
    entries: list[IorEntry] = field(default_factory=list)

    def weight(self, entry: IorEntry, now: float) -> float:
        return self.max_suppression * 0.5 ** ((now - entry.t) / self.half_life)

    def add(self, yaw: float, pitch: float, now: float, merge_radius: float = 0.0, kind: str = "saliency") -> None:
        """Inhibit a place just attended; a place within ``merge_radius`` of an existing entry of the same
        kind is the same place: that entry is renewed instead of adding another."""
        self.cleanup(now)
        for e in self.entries:
            if e.kind == kind and angular_distance((yaw, pitch), (e.yaw, e.pitch)) <= merge_radius:
                e.t = now
                return
        self.entries.append(IorEntry(yaw, pitch, now, kind))
        del self.entries[:-IOR_MAX_ENTRIES]

    def cleanup(self, now: float) -> None:
        self.entries = [e for e in self.entries if self.weight(e, now) >= IOR_CLEANUP]

    def suppression(self, yaw: float, pitch: float, now: float, kind: Optional[str] = None) -> float:
        """The strongest suppression over entries (of ``kind``, None: all) within the radius
        (0..max_suppression); entries decayed below the cleanup threshold no longer count."""
        return max((w for e in self.entries if kind is None or e.kind == kind
                    if angular_distance((yaw, pitch), (e.yaw, e.pitch)) <= self.radius
                    for w in (self.weight(e, now),) if w >= IOR_CLEANUP), default=0.0)


class AttentionController:
    """Picks the target each cycle and produces smoothed, limited head commands."""

    def __init__(self, settings: Settings, default_yaw: float = 0.0, default_pitch: float = -0.2):
        self.s = settings
        self.ior = InhibitionOfReturn(settings.ior_max_suppression, settings.ior_half_life,
                                      math.radians(settings.ior_radius_deg))
        self.target: Optional[Candidate] = None
        self.target_since = 0.0
        self.last_switch = -math.inf
        self.last_face_seen = -math.inf
        self.command = (default_yaw, default_pitch)     # the last head command sent
        self.smoothed = self.command                     # the smoothed target (may lead the command)

    # ------------------------------------------------------------------ priorities
    def face_priority(self, c: Candidate) -> float:
        p = c.score * (self.s.engaged_priority_bonus if c.mutual_gaze else 1.0)
        if self.s.prefer_closer_faces and math.isfinite(c.depth) and c.depth > 0:
            p *= 1.0 + max(0.0, self.s.max_face_distance - c.depth) / self.s.max_face_distance
        return p + 10.0    # any face ranks above any saliency peak

    def priority(self, c: Candidate, now: float) -> float:
        base = self.face_priority(c) if c.kind == "face" else c.score
        if self.s.enable_ior and c.kind == "saliency":
            base *= 1.0 - self.ior.suppression(c.yaw, c.pitch, now)
        return base

    def eligible(self, c: Candidate, now: float) -> bool:
        """Faces within max_face_distance; peaks whose score, after inhibition of return, still reaches
        saliency_min_score (so a place just attended is not chosen again at once)."""
        if c.kind == "face":
            if math.isfinite(c.depth) and c.depth > self.s.max_face_distance:
                return False
            # a face attended long enough stays suppressed for its IOR time, unless it looks at the robot
            return c.mutual_gaze or not self.s.enable_ior or self.ior.suppression(c.yaw, c.pitch, now, "face") == 0.0
        return c.score >= self.s.saliency_min_score and self.priority(c, now) >= self.s.saliency_min_score

    def explore_target(self, now: float) -> Candidate:
        """Where to look when nothing in view is worth attending: the least inhibited direction of a grid
        over the saliency limits, nearest the current gaze among equals, but outside the IOR radius of it."""
        yaw_lim = self.s.saliency_yaw_lim
        steps = max(1, int(round(2 * yaw_lim / EXPLORE_YAW_STEP)))
        yaws = [-yaw_lim + 2 * yaw_lim * i / steps for i in range(steps + 1)]
        pitches = sorted({max(-self.s.saliency_pitch_up, min(-self.s.saliency_pitch_dn, p))
                          for p in EXPLORE_PITCHES})
        here = self.smoothed
        options = [(y, p) for y in yaws for p in pitches
                   if angular_distance((y, p), here) > self.ior.radius] or [(y, p) for y in yaws for p in pitches]
        yaw, pitch = min(options, key=lambda o: (round(self.ior.suppression(o[0], o[1], now), 2),
                                                 angular_distance(o, here)))
        return Candidate("saliency", EXPLORE_ID, yaw, pitch, 0.0)

    # ------------------------------------------------------------------ selection
    def select(self, candidates: list[Candidate], now: float, faces_only: bool = False,
               explore: bool = False) -> Optional[Candidate]:
        """The candidate to attend now (or the current one), applying cooldowns, dwell and IOR. With
        ``explore`` (scanning), the head moves on to the least inhibited direction when nothing in view is
        eligible after saliency_min_cooldown, or when the current place has been attended for
        saliency_max_dwell and nothing else is in view."""
        faces = [c for c in candidates if c.kind == "face" and self.eligible(c, now)]
        if faces:
            self.last_face_seen = now
        if faces or faces_only or now - self.last_face_seen < self.s.face_timeout:
            pool = faces
        else:
            pool = [c for c in candidates if c.kind == "saliency" and self.eligible(c, now)]
        exploring = self.target is not None and self.target.id == EXPLORE_ID
        if exploring and now - self.last_switch < self.s.saliency_min_cooldown and not faces:
            return self.target            # give the camera time to see the new direction
        if not pool:
            if self.target is not None and self.target.kind == "face" and \
                    now - self.last_face_seen < self.s.face_timeout:
                return self.target        # keep looking where the face was for a while
            if explore and not faces_only and now - self.last_switch >= self.s.saliency_min_cooldown:
                return self._switch(self.explore_target(now), now)
            if explore and self.target is not None and self.target.kind == "saliency":
                return self.target
            self.target = None
            return None
        best = max(pool, key=lambda c: self.priority(c, now))
        current = self._same_as_current(pool)
        if current is None and self.target is not None and self.target.kind == best.kind == "saliency" and \
                now - self.last_switch < self.s.saliency_min_cooldown:
            return self.target            # not re-detected in this frame: hold it for the cooldown anyway
        if current is not None and current.kind == "face" and not current.mutual_gaze and self.s.enable_ior and \
                now - self.target_since > self.s.face_max_dwell:
            # attended long enough without mutual gaze: inhibit it and move on (nothing else: stay put)
            self.ior.add(current.yaw, current.pitch, now, math.radians(self.s.same_target_threshold_deg), "face")
            self.target = None
            others = [c for c in pool if c is not current and self.eligible(c, now)]
            return self._switch(max(others, key=lambda c: self.priority(c, now)), now) if others else None
        if current is not None:
            if current.kind == "saliency" and now - self.target_since > self.s.saliency_max_dwell:
                # dwelled long enough: move on to another place, or explore when there is none in view
                same = math.radians(self.s.same_target_threshold_deg)
                if self.s.enable_ior:
                    self.ior.add(current.yaw, current.pitch, now, same)
                self.target = None
                others = [c for c in pool
                          if angular_distance((c.yaw, c.pitch), (current.yaw, current.pitch)) > same
                          and self.eligible(c, now)]
                if others:
                    return self._switch(max(others, key=lambda c: self.priority(c, now)), now)
                if explore:
                    return self._switch(self.explore_target(now), now)
                self.target_since = now
                self.target = current
                return current
            cooldown = self.s.face_switch_cooldown if current.kind == "face" else self.s.saliency_min_cooldown
            if best is current or now - self.last_switch < cooldown:
                self.target = current
                return current
            if current.kind == "saliency" and best.kind == "saliency" and \
                    self.priority(best, now) < self.s.switch_score_ratio * self.priority(current, now):
                self.target = current
                return current
            if current.kind == "face" and best.kind == "face" and \
                    self.face_priority(best) <= self.face_priority(current):
                self.target = current
                return current
        return self._switch(best, now)

    def _same_as_current(self, pool: list[Candidate]) -> Optional[Candidate]:
        """The candidate that is the current target: the same face id, or the saliency peak nearest the
        current target within same_target_threshold_deg."""
        if self.target is None:
            return None
        if self.target.kind == "face":
            return next((c for c in pool if c.kind == "face" and c.id == self.target.id), None)
        near = [(angular_distance((c.yaw, c.pitch), (self.target.yaw, self.target.pitch)), i)
                for i, c in enumerate(pool) if c.kind == "saliency"]
        near = [(d, i) for d, i in near if d <= math.radians(self.s.same_target_threshold_deg)]
        return pool[min(near)[1]] if near else None

    def _switch(self, candidate: Candidate, now: float) -> Candidate:
        if self.target is not None and self.target.kind == "saliency" and self.s.enable_ior:
            self.ior.add(self.target.yaw, self.target.pitch, now, math.radians(self.s.same_target_threshold_deg))
        self.target, self.target_since, self.last_switch = candidate, now, now
        return candidate

    # ------------------------------------------------------------------ head command
    def head_command(self, target: tuple[float, float], kind: str) -> Optional[tuple[float, float]]:
        """Smoothed, limited (yaw, pitch) toward target; None when it differs from the last command sent by
        less than the threshold (the smoothed value keeps converging, so the head ends within the threshold
        of the target rather than stopping short by the smoothing's last step)."""
        a = self.s.target_smoothing_alpha
        yaw = self.smoothed[0] + a * (target[0] - self.smoothed[0])
        pitch = self.smoothed[1] + a * (target[1] - self.smoothed[1])
        if kind == "saliency":
            yaw = max(-self.s.saliency_yaw_lim, min(self.s.saliency_yaw_lim, yaw))
            # NAOqi pitch is positive down: "up" 0.3 is pitch -0.3, "down" -0.3 is pitch +0.3
            pitch = max(-self.s.saliency_pitch_up, min(-self.s.saliency_pitch_dn, pitch))
        yaw = max(FACE_YAW_LIMIT[0], min(FACE_YAW_LIMIT[1], yaw))
        pitch = max(FACE_PITCH_LIMIT[0], min(FACE_PITCH_LIMIT[1], pitch))
        self.smoothed = (yaw, pitch)
        if angular_distance((yaw, pitch), self.command) < math.radians(self.s.min_angular_change_deg):
            return None
        self.command = (yaw, pitch)
        return self.command

    def reset_command(self, yaw: float, pitch: float) -> None:
        """The head was sent to (yaw, pitch) by someone else (the default pose): continue from there."""
        self.command = self.smoothed = (yaw, pitch)
