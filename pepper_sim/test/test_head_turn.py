"""A visitor's turned head: the frontal photo textured onto an ellipsoid and rotated (pepper_sim.scene)."""
import math

import numpy as np
import pytest

from pepper_sim.scene import HAIR, HEADS, SIDE_HEAD_YAW_DEG, _photo, turned_head, view_head_angles, visitor_texture


def test_an_unturned_head_is_the_photo():
    img = _photo("astronaut")[0]
    assert np.array_equal(turned_head(img, *HEADS["astronaut"], 0.0, 0.0, HAIR["astronaut"]), img)


@pytest.mark.parametrize("photo", ["astronaut", "grace_hopper"])
@pytest.mark.parametrize("yaw", [25.0, SIDE_HEAD_YAW_DEG])
def test_the_face_centre_moves_towards_the_image_left_by_the_yaw(photo, yaw):
    img = _photo(photo)[0].astype(np.float32)
    (hx, hy), (a, _) = HEADS[photo]
    turned = turned_head(img, (hx, hy), (a, HEADS[photo][1][1]), yaw, 0.0, HAIR[photo])
    # the point of the head nearest the viewer (its depth semi-axis is a) is drawn a sin(yaw) to the left
    shift = round(a * math.sin(math.radians(yaw)))
    patch = img[hy - 6:hy + 6, hx - 6:hx + 6]
    moved = turned[hy - 6:hy + 6, hx - shift - 6:hx - shift + 6]
    stayed = turned[hy - 6:hy + 6, hx - 6:hx + 6]
    assert np.abs(moved - patch).mean() < 0.5 * np.abs(stayed - patch).mean()


def test_a_head_turned_the_other_way_is_the_mirror_image():
    img = _photo("grace_hopper")[0]
    (hx, hy), axes = HEADS["grace_hopper"]
    w = img.shape[1]
    hair = HAIR["grace_hopper"]
    left = turned_head(img, (hx, hy), axes, 30.0, 0.0, hair)
    mirrored = img[:, ::-1]
    right = turned_head(mirrored, (w - 1 - hx, hy), axes, -30.0, 0.0, (w - hair[2], hair[1], w - hair[0], hair[3]))
    diff = np.abs(left[:, ::-1].astype(int) - right.astype(int))
    assert np.median(diff) <= 2 and diff.mean() < 6


def test_a_head_looking_down_moves_its_face_down():
    img = _photo("astronaut")[0].astype(np.float32)
    (hx, hy), (a, b) = HEADS["astronaut"]
    down = turned_head(img, (hx, hy), (a, b), 0.0, 20.0, HAIR["astronaut"])
    shift = round(a * math.sin(math.radians(20.0)))
    patch = img[hy - 6:hy + 6, hx - 6:hx + 6]
    assert np.abs(down[hy + shift - 6:hy + shift + 6, hx - 6:hx + 6] - patch).mean() < \
        0.5 * np.abs(down[hy - 6:hy + 6, hx - 6:hx + 6] - patch).mean()


def test_side_visitors_are_drawn_turned_and_front_ones_are_not():
    assert view_head_angles("front") == (0.0, 0.0) and view_head_angles("side") == (SIDE_HEAD_YAW_DEG, 0.0)
    front, side = visitor_texture("astronaut", "front"), visitor_texture("astronaut", "side")
    assert front.shape == side.shape
    assert np.array_equal(front[..., 3], side[..., 3])            # the same outline
    top = front.shape[0] // 4                                   # the head lies in the top quarter
    assert np.abs(front[:top, :, :3].astype(int) - side[:top, :, :3].astype(int)).mean() > 5
    assert np.array_equal(front[top * 2:], side[top * 2:])      # the body is not turned
