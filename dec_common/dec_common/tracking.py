"""Multi-object tracking with ByteTrack semantics (numpy + scipy, no rclpy).

Two-stage association by IoU under a constant-velocity Kalman filter: confident detections are matched
to every live track first, then the remaining tracked (not lost) tracks take the low-score detections
that the first pass left over. A track that loses its detections is kept ``track_buffer`` frames (scaled
by ``frame_rate / 30``) for re-association, then dropped. Only confident detections start tracks, and a
new track is confirmed by a second matched frame (or at once on the very first frame).

Track ids are strings from a per-tracker counter and are never reused: a person who leaves and returns
after the buffer gets a new id. Every ``update`` call is one frame, with or without detections, so tracks
age on empty frames too. Detections of different classes never match.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional, Sequence

import numpy as np
from scipy.optimize import linear_sum_assignment

#: the lowest score the second association considers (ByteTrack's fixed 0.1)
LOW_SCORE_FLOOR = 0.1
#: a new track needs this much more than track_threshold (ByteTrack's det_thresh)
NEW_TRACK_MARGIN = 0.1
#: IoU-distance limits of the second pass (low-score detections) and of unconfirmed tracks
SECOND_MATCH_THRESHOLD = 0.5
UNCONFIRMED_MATCH_THRESHOLD = 0.7


# ---------------------------------------------------------------------- geometry
def iou_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """IoU of every box in ``a`` (N x 4, x1 y1 x2 y2) with every box in ``b`` (M x 4): N x M."""
    a = np.asarray(a, dtype=np.float64).reshape(-1, 4)
    b = np.asarray(b, dtype=np.float64).reshape(-1, 4)
    if len(a) == 0 or len(b) == 0:
        return np.zeros((len(a), len(b)))
    x1 = np.maximum(a[:, None, 0], b[None, :, 0])
    y1 = np.maximum(a[:, None, 1], b[None, :, 1])
    x2 = np.minimum(a[:, None, 2], b[None, :, 2])
    y2 = np.minimum(a[:, None, 3], b[None, :, 3])
    inter = np.clip(x2 - x1, 0, None) * np.clip(y2 - y1, 0, None)
    area_a = (a[:, 2] - a[:, 0]).clip(0) * (a[:, 3] - a[:, 1]).clip(0)
    area_b = (b[:, 2] - b[:, 0]).clip(0) * (b[:, 3] - b[:, 1]).clip(0)
    union = area_a[:, None] + area_b[None, :] - inter
    return np.where(union > 0, inter / np.maximum(union, 1e-12), 0.0)


def _xyah(box: np.ndarray) -> np.ndarray:
    w, h = box[2] - box[0], box[3] - box[1]
    return np.array([box[0] + w / 2, box[1] + h / 2, w / max(h, 1e-6), h])


def _xyxy(xyah: np.ndarray) -> np.ndarray:
    cx, cy, a, h = xyah[:4]
    w = a * h
    return np.array([cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2])


def assign(cost: np.ndarray, threshold: float) -> tuple[list[tuple[int, int]], list[int], list[int]]:
    """Optimal assignment of rows to columns with cost at most ``threshold``:
    (matched pairs, unmatched rows, unmatched columns)."""
    rows, cols = cost.shape
    if rows == 0 or cols == 0:
        return [], list(range(rows)), list(range(cols))
    big = threshold + 1e6
    r, c = linear_sum_assignment(np.where(cost > threshold, big, cost))
    pairs = [(i, j) for i, j in zip(r, c) if cost[i, j] <= threshold]
    matched_r, matched_c = {i for i, _ in pairs}, {j for _, j in pairs}
    return pairs, [i for i in range(rows) if i not in matched_r], [j for j in range(cols) if j not in matched_c]


# ---------------------------------------------------------------------- Kalman filter
class KalmanXYAH:
    """Constant-velocity Kalman filter on (centre x, centre y, aspect ratio, height), ByteTrack's noise
    model: position noise 1/20 and velocity noise 1/160 of the box height."""

    STD_POSITION = 1.0 / 20
    STD_VELOCITY = 1.0 / 160

    def __init__(self) -> None:
        self.F = np.eye(8)
        self.F[:4, 4:] = np.eye(4)
        self.H = np.eye(4, 8)

    def initiate(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        mean = np.r_[z, np.zeros(4)]
        h = z[3]
        std = [2 * self.STD_POSITION * h, 2 * self.STD_POSITION * h, 1e-2, 2 * self.STD_POSITION * h,
               10 * self.STD_VELOCITY * h, 10 * self.STD_VELOCITY * h, 1e-5, 10 * self.STD_VELOCITY * h]
        return mean, np.diag(np.square(std))

    def predict(self, mean: np.ndarray, cov: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        h = mean[3]
        std = [self.STD_POSITION * h, self.STD_POSITION * h, 1e-2, self.STD_POSITION * h,
               self.STD_VELOCITY * h, self.STD_VELOCITY * h, 1e-5, self.STD_VELOCITY * h]
        return self.F @ mean, self.F @ cov @ self.F.T + np.diag(np.square(std))

    def update(self, mean: np.ndarray, cov: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        h = mean[3]
        r = np.diag(np.square([self.STD_POSITION * h, self.STD_POSITION * h, 1e-1, self.STD_POSITION * h]))
        s = self.H @ cov @ self.H.T + r
        gain = np.linalg.solve(s, self.H @ cov).T
        mean = mean + gain @ (z - self.H @ mean)
        cov = cov - gain @ s @ gain.T
        return mean, cov


# ---------------------------------------------------------------------- tracks
@dataclass
class Track:
    """One tracked object; ``box`` is the filtered x1 y1 x2 y2 box of the last update."""
    track_id: str
    box: np.ndarray
    score: float
    class_id: int
    mean: np.ndarray = field(repr=False)
    cov: np.ndarray = field(repr=False)
    confirmed: bool = False
    lost: bool = False
    hits: int = 1
    frames_since_update: int = 0
    #: index of the detection that updated this track in the last frame (-1: predicted only)
    detection_index: int = -1

    @property
    def predicted_box(self) -> np.ndarray:
        return _xyxy(self.mean)


@dataclass
class TrackerSettings:
    """ByteTrack's keys (DEC: track_threshold 0.45, track_buffer 30, match_threshold 0.8)."""
    track_threshold: float = 0.45
    track_buffer: int = 30
    match_threshold: float = 0.8
    frame_rate: float = 30.0

    def __post_init__(self) -> None:
        if not 0.0 < self.track_threshold < 1.0:
            raise ValueError(f"track_threshold must be in (0, 1), got {self.track_threshold}")
        if self.track_buffer < 1:
            raise ValueError(f"track_buffer must be at least 1, got {self.track_buffer}")
        if not 0.0 < self.match_threshold <= 1.0:
            raise ValueError(f"match_threshold must be in (0, 1], got {self.match_threshold}")
        if self.frame_rate <= 0:
            raise ValueError(f"frame_rate must be positive, got {self.frame_rate}")

    @property
    def max_lost_frames(self) -> int:
        return max(1, int(round(self.frame_rate / 30.0 * self.track_buffer)))


class ByteTracker:
    """ByteTrack over per-frame detections; ``update`` returns the confirmed, currently matched tracks."""

    def __init__(self, settings: Optional[TrackerSettings] = None, id_prefix: str = ""):
        self.settings = settings or TrackerSettings()
        self.id_prefix = id_prefix
        self.kf = KalmanXYAH()
        self.tracks: list[Track] = []       # confirmed or unconfirmed, tracked or lost
        self.frame = 0
        self._next_id = 1

    def reset(self) -> None:
        """Forget every track (ids keep counting: they are never reused)."""
        self.tracks = []

    def _new_id(self) -> str:
        tid = f"{self.id_prefix}{self._next_id}"
        self._next_id += 1
        return tid

    def update(self, boxes: np.ndarray, scores: np.ndarray,
               class_ids: Optional[Sequence[int]] = None) -> list[Track]:
        """One frame: ``boxes`` N x 4 (x1 y1 x2 y2 pixels), ``scores`` N, optional ``class_ids`` N."""
        s = self.settings
        self.frame += 1
        boxes = np.asarray(boxes, dtype=np.float64).reshape(-1, 4)
        scores = np.asarray(scores, dtype=np.float64).reshape(-1)
        classes = np.zeros(len(boxes), int) if class_ids is None else np.asarray(class_ids, int).reshape(-1)
        if not len(boxes) == len(scores) == len(classes):
            raise ValueError(f"{len(boxes)} boxes, {len(scores)} scores and {len(classes)} class ids")
        for t in self.tracks:
            t.mean, t.cov = self.kf.predict(t.mean, t.cov)
            t.frames_since_update += 1
            t.detection_index = -1
        high = np.flatnonzero(scores >= s.track_threshold)
        low = np.flatnonzero((scores >= LOW_SCORE_FLOOR) & (scores < s.track_threshold))

        confirmed = [t for t in self.tracks if t.confirmed]
        unconfirmed = [t for t in self.tracks if not t.confirmed]
        # first pass: confident detections against every confirmed track, tracked or lost
        pairs, left_tracks, left_high = self._match(confirmed, high, boxes, classes, s.match_threshold)
        for ti, di in pairs:
            self._apply(confirmed[ti], high[di], boxes, scores)
        # second pass: low-score detections keep tracked (not lost) tracks alive
        still = [confirmed[i] for i in left_tracks if not confirmed[i].lost]
        pairs, left_still, _ = self._match(still, low, boxes, classes, SECOND_MATCH_THRESHOLD)
        for ti, di in pairs:
            self._apply(still[ti], low[di], boxes, scores)
        for i in left_still:
            still[i].lost = True
        # unconfirmed tracks (one frame old) take the confident detections left over, or go
        remaining = high[left_high]
        pairs, left_unconf, left_high = self._match(unconfirmed, remaining, boxes, classes,
                                                    UNCONFIRMED_MATCH_THRESHOLD)
        for ti, di in pairs:
            self._apply(unconfirmed[ti], remaining[di], boxes, scores)
            unconfirmed[ti].confirmed = True
        dropped = {id(unconfirmed[i]) for i in left_unconf}
        # new tracks from confident, unmatched detections
        first_frame = self.frame == 1
        for di in remaining[left_high]:
            if scores[di] < s.track_threshold + NEW_TRACK_MARGIN:
                continue
            mean, cov = self.kf.initiate(_xyah(boxes[di]))
            track = Track(self._new_id(), boxes[di].copy(), float(scores[di]), int(classes[di]), mean, cov,
                          confirmed=first_frame, detection_index=int(di))
            self.tracks.append(track)
        self.tracks = [t for t in self.tracks if id(t) not in dropped
                       and t.frames_since_update <= s.max_lost_frames]
        return [t for t in self.tracks if t.confirmed and not t.lost]

    def _match(self, tracks: list[Track], det_idx: np.ndarray, boxes: np.ndarray, classes: np.ndarray,
               threshold: float) -> tuple[list[tuple[int, int]], list[int], list[int]]:
        if not tracks or len(det_idx) == 0:
            return [], list(range(len(tracks))), list(range(len(det_idx)))
        predicted = np.array([t.predicted_box for t in tracks])
        cost = 1.0 - iou_matrix(predicted, boxes[det_idx])
        same_class = np.array([t.class_id for t in tracks])[:, None] == classes[det_idx][None, :]
        cost = np.where(same_class, cost, np.inf)
        return assign(cost, threshold)

    def _apply(self, track: Track, di: int, boxes: np.ndarray, scores: np.ndarray) -> None:
        track.mean, track.cov = self.kf.update(track.mean, track.cov, _xyah(boxes[di]))
        track.box = _xyxy(track.mean)
        track.score = float(scores[di])
        track.lost = False
        track.hits += 1
        track.frames_since_update = 0
        track.detection_index = int(di)


def tracker_parameters(frame_rate: float = 30.0, what: str = "track") -> tuple:
    """The tracker's keys as a node's ParamSpecs (track_threshold, track_buffer, match_threshold,
    frame_rate), so person and face detection declare them alike."""
    from .parameters import ParamSpec
    return (
        ParamSpec("track_threshold", 0.45, f"ByteTrack: scores from here are confident (a new {what} needs 0.1 "
                  "more).", minimum=0.05, maximum=0.95),
        ParamSpec("track_buffer", 30, f"ByteTrack: frames a lost {what} is kept (at frame_rate 30).",
                  minimum=1, maximum=600),
        ParamSpec("match_threshold", 0.8, "ByteTrack: largest 1 - IoU of a match.", minimum=0.05, maximum=1.0),
        ParamSpec("frame_rate", frame_rate, "ByteTrack: frame rate the buffer is scaled by.", minimum=1.0,
                  maximum=120.0),
    )


def tracker_settings(params: dict) -> TrackerSettings:
    """TrackerSettings from a node's tracker_parameters values."""
    return TrackerSettings(params["track_threshold"], params["track_buffer"], params["match_threshold"],
                           params["frame_rate"])
