"""The attention overlay draws faces, peaks and the target (no ROS)."""
import math

import numpy as np
from geometry_msgs.msg import Point

from dec_interfaces.msg import AttentionState, Face, FaceDetection, SaliencyPeaks, SalientPoint
from overt_attention.attention_visualization import draw_overlay


def test_overlay_marks_what_attention_sees():
    rgb = np.zeros((240, 320, 3), np.uint8)
    faces = FaceDetection(faces=[Face(label_id="3", centroid=Point(x=100.0, y=100.0, z=1.2), width=40.0,
                                      height=40.0, mutual_gaze=True)])
    peaks = SaliencyPeaks(peaks=[SalientPoint(x=250.0, y=60.0, score=0.8, depth=math.nan)])
    state = AttentionState(mode="social", target_kind="face", target_id="3", yaw=0.1, pitch=-0.2)
    fx = 160 / math.tan(math.radians(27.6))
    out = draw_overlay(rgb, faces, peaks, state, (fx, fx, 159.5, 119.5), (0.0, -0.2))
    assert out.shape == (240, 320, 3)
    assert (out[80:82, 80:120, 1] == 255).any()        # the green box of an engaged face
    assert (out[55:66, 245:256] == [255, 0, 255]).all(axis=2).any()   # the magenta peak marker
    assert (out[..., 2] == 255).any()                  # the red target circle


def test_overlay_blends_the_saliency_map():
    rgb = np.full((240, 320, 3), 100, np.uint8)
    saliency = np.zeros((120, 160), np.uint8)
    saliency[:60, 80:] = 255                                     # salient top-right quadrant
    plain = draw_overlay(rgb, None, None, None, None, (0.0, -0.2))
    blended = draw_overlay(rgb, None, None, None, None, (0.0, -0.2), saliency=saliency, saliency_alpha=0.5)
    top_right, bottom_left = blended[20:100, 180:300].astype(int), blended[140:220, 20:140].astype(int)
    assert (top_right[..., 2] - top_right[..., 0]).mean() > 40   # hot: red over blue
    assert (bottom_left[..., 0] - bottom_left[..., 2]).mean() > 40   # cold: blue over red
    assert np.abs(plain.astype(int) - 100).max() == 0            # without a map: the image as it was
    assert (draw_overlay(rgb, None, None, None, None, (0.0, -0.2), saliency=saliency, saliency_alpha=0.0)
            == plain).all()
