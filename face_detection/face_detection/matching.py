"""Face identities: faces matched to tracked person boxes, or tracked on their own (numpy + scipy).

With person detection a face takes its person's track id: optimal assignment (one face per person) with a
cost that favours a face centred horizontally in the top third of a person box whose size fits the face;
a second face inside the same box (a child carried, a visitor behind) becomes ``<id>_f2``, then ``_f3``.
Faces outside every plausible box are dropped. Without person detection the ByteTrack tracker of
dec_common gives ``face_<n>`` ids, never reused.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Sequence

import numpy as np

from dec_common.tracking import ByteTracker, TrackerSettings, assign

#: a face is this fraction of its person's box at most / at least (width and height)
FACE_WIDTH_FRACTION = (0.08, 0.9)
FACE_HEIGHT_FRACTION = (0.03, 0.5)
#: assignment costs above this are not matches
MAX_COST = 1.0


@dataclass
class PersonBox:
    """A tracked person from person_detection: box x1 y1 x2 y2 in pixels, depth at its centre (m, NaN)."""
    label_id: str
    box: np.ndarray
    depth: float = float("nan")


def match_cost(face_box: np.ndarray, person_box: np.ndarray) -> float:
    """Cost of giving a face to a person (0 best); ``inf`` when the face centre is outside the box or the
    sizes do not fit. Faces in the top third cost little; lower faces cost more; off-centre faces more."""
    fx1, fy1, fx2, fy2 = [float(v) for v in face_box]
    px1, py1, px2, py2 = [float(v) for v in person_box]
    pw, ph = px2 - px1, py2 - py1
    if pw <= 0 or ph <= 0:
        return float("inf")
    cx, cy = (fx1 + fx2) / 2, (fy1 + fy2) / 2
    if not (px1 <= cx <= px2 and py1 <= cy <= py2):
        return float("inf")
    wf, hf = (fx2 - fx1) / pw, (fy2 - fy1) / ph
    if not (FACE_WIDTH_FRACTION[0] <= wf <= FACE_WIDTH_FRACTION[1]
            and FACE_HEIGHT_FRACTION[0] <= hf <= FACE_HEIGHT_FRACTION[1]):
        return float("inf")
    v = (cy - py1) / ph                       # 0 top .. 1 bottom
    u = abs(cx - (px1 + px2) / 2) / (pw / 2)  # 0 centred .. 1 at the edge
    return 0.3 * u + 0.2 * min(v, 1 / 3) * 3 + 2.0 * max(0.0, v - 1 / 3)


def match_faces_to_persons(face_boxes: Sequence[np.ndarray],
                           persons: Sequence[PersonBox]) -> list[Optional[tuple[int, int]]]:
    """For each face: (person index, rank within that person: 1 for the assigned face, 2.. for further faces
    in the same box), or None when no person box takes it."""
    n, m = len(face_boxes), len(persons)
    out: list[Optional[tuple[int, int]]] = [None] * n
    if n == 0 or m == 0:
        return out
    cost = np.array([[match_cost(f, p.box) for p in persons] for f in face_boxes], dtype=np.float64)
    finite = np.where(np.isfinite(cost), cost, MAX_COST + 1e3)
    pairs, left, _ = assign(finite, MAX_COST)
    for fi, pi in pairs:
        out[fi] = (pi, 1)
    # further faces inside a person box: ranked by cost after the assigned one
    extra: dict[int, list[tuple[float, int]]] = {}
    for fi in left:
        pi = int(np.argmin(finite[fi]))
        if finite[fi, pi] <= MAX_COST:
            extra.setdefault(pi, []).append((float(finite[fi, pi]), fi))
    for pi, faces in extra.items():
        rank = 2 if any(o is not None and o[0] == pi for o in out) else 1
        for _, fi in sorted(faces):
            out[fi] = (pi, rank)
            rank += 1
    return out


def person_face_ids(face_boxes: Sequence[np.ndarray],
                    persons: Sequence[PersonBox]) -> list[Optional[tuple[str, int]]]:
    """For each face: (face id, person index) from ``match_faces_to_persons``, or None."""
    ids: list[Optional[tuple[str, int]]] = []
    for m in match_faces_to_persons(face_boxes, persons):
        if m is None:
            ids.append(None)
        else:
            pi, rank = m
            pid = persons[pi].label_id
            ids.append((pid if rank == 1 else f"{pid}_f{rank}", pi))
    return ids


class FaceTracker:
    """``face_<n>`` ids from ByteTrack over face boxes; ``update`` gives one id (or None while a new track
    is not yet confirmed) per face of the frame."""

    def __init__(self, settings: Optional[TrackerSettings] = None):
        self.tracker = ByteTracker(settings, id_prefix="face_")

    def update(self, boxes: Sequence[np.ndarray], scores: Sequence[float]) -> list[Optional[str]]:
        tracks = self.tracker.update(np.asarray(boxes, dtype=np.float64).reshape(-1, 4),
                                     np.asarray(scores, dtype=np.float64).reshape(-1))
        ids: list[Optional[str]] = [None] * len(scores)
        for t in tracks:
            if 0 <= t.detection_index < len(ids):
                ids[t.detection_index] = t.track_id
        return ids

    def reset(self) -> None:
        self.tracker.reset()
