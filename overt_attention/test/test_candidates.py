"""Detections -> attention candidates without ROS (faces and saliency peaks in pixels, head at the image)."""
import math
from types import SimpleNamespace

import pytest

from overt_attention.attention import face_candidates, peak_candidates, pixel_to_head

INTR = (500.0, 500.0, 320.0, 240.0)


def face(x, y, z=1.5, label="7", confidence=0.8, gaze=False):
    return SimpleNamespace(centroid=SimpleNamespace(x=x, y=y, z=z), label_id=label, confidence=confidence,
                           mutual_gaze=gaze)


def test_faces_become_absolute_head_angles_with_their_depth():
    (c,) = face_candidates([face(420.0, 190.0, gaze=True)], INTR, (0.2, -0.1))
    assert (c.kind, c.id, c.mutual_gaze) == ("face", "7", True)
    assert (c.yaw, c.pitch) == pytest.approx(pixel_to_head(420.0, 190.0, *INTR, 0.2, -0.1))
    assert c.yaw == pytest.approx(0.2 - math.atan2(100.0, 500.0))     # right of centre: smaller yaw
    assert c.pitch == pytest.approx(-0.1 + math.atan2(-50.0, 500.0))  # above centre: look up
    assert (c.score, c.depth) == pytest.approx((0.8, 1.5))


def test_a_face_without_confidence_counts_as_certain():
    (c,) = face_candidates([face(320.0, 240.0, confidence=0.0)], INTR, (0.0, 0.0))
    assert c.score == 1.0 and (c.yaw, c.pitch) == pytest.approx((0.0, 0.0))


def test_peaks_are_ranked_saliency_candidates():
    peaks = [SimpleNamespace(x=320.0, y=240.0, score=0.9, depth=2.0),
             SimpleNamespace(x=100.0, y=300.0, score=0.4, depth=math.nan)]
    first, second = peak_candidates(peaks, INTR, (0.5, 0.0))
    assert (first.kind, first.id, second.id) == ("saliency", "0", "1")
    assert (first.yaw, first.pitch, first.score, first.depth) == pytest.approx((0.5, 0.0, 0.9, 2.0))
    assert second.yaw > 0.5 and second.pitch > 0.0 and math.isnan(second.depth)
    assert face_candidates([], INTR, (0.0, 0.0)) == [] and peak_candidates([], INTR, (0.0, 0.0)) == []
