"""Faces matched to person boxes (ids from the person tracks) and face tracks of their own."""
import math

import numpy as np
import pytest

from face_detection.matching import FaceTracker, PersonBox, match_cost, person_face_ids
from face_detection.mediapipe_backend import FaceBox
from face_detection.pipeline import detect_tiled, region_depth


def person(pid, x1, y1, x2, y2, depth=math.nan):
    return PersonBox(pid, np.array([x1, y1, x2, y2], float), depth)


def face(cx, cy, size=40):
    return np.array([cx - size / 2, cy - size / 2, cx + size / 2, cy + size / 2], float)


def test_cost_favours_the_top_third_and_the_centre():
    p = person("3", 100, 50, 300, 450).box
    top, middle, low = face(200, 110), face(200, 250), face(200, 420)
    assert match_cost(top, p) < match_cost(middle, p) < match_cost(low, p)
    assert match_cost(face(200, 110), p) < match_cost(face(280, 110), p)
    assert match_cost(face(350, 110), p) == math.inf           # centre outside the box
    assert match_cost(face(200, 110, size=190), p) == math.inf  # as wide as the whole person
    assert match_cost(face(200, 110, size=5), p) == math.inf    # far too small for this box


def test_faces_take_their_persons_ids_by_optimal_assignment():
    persons = [person("3", 100, 50, 300, 450), person("8", 320, 60, 520, 460)]
    faces = [face(420, 120), face(200, 110), face(700, 100)]
    assert person_face_ids(faces, persons) == [("8", 1), ("3", 0), None]


def test_overlapping_boxes_assignment_is_global():
    # face A fits both boxes, face B only the first: the assignment gives B the first person and A the second
    persons = [person("1", 100, 50, 300, 450), person("2", 180, 40, 380, 440)]
    faces = [face(250, 100), face(150, 110)]
    assert person_face_ids(faces, persons) == [("2", 1), ("1", 0)]


def test_a_second_face_in_a_box_gets_a_suffix():
    persons = [person("3", 100, 50, 300, 450)]
    faces = [face(230, 200), face(190, 100), face(150, 160)]
    ids = person_face_ids(faces, persons)
    assert ids[1] == ("3", 0)                                    # the best placed face is the person's
    assert sorted(i[0] for i in (ids[0], ids[2])) == ["3_f2", "3_f3"]


def test_no_persons_no_ids():
    assert person_face_ids([face(100, 100)], []) == [None]
    assert person_face_ids([], [person("1", 0, 0, 100, 300)]) == []


def test_face_tracker_ids_are_stable_and_never_reused():
    tracker = FaceTracker()
    ids = None
    for k in range(20):     # two faces drifting to the right
        ids = tracker.update([face(100 + 3 * k, 100), face(400 + 2 * k, 120)], [0.9, 0.9])
        if k == 0:
            first = ids
    assert first == ["face_1", "face_2"] and ids == first
    for _ in range(80):     # both leave for longer than the track buffer
        assert tracker.update([], []) == []
    new = tracker.update([face(100, 100)], [0.9])
    new = tracker.update([face(101, 100)], [0.9])     # confirmed on its second frame
    assert new == ["face_3"]


def test_face_tracker_keeps_an_id_through_a_missed_frame():
    tracker = FaceTracker()
    assert tracker.update([face(100, 100)], [0.9]) == ["face_1"]
    assert tracker.update([], []) == []
    assert tracker.update([face(104, 100)], [0.9]) == ["face_1"]


def test_region_depth_median_with_another_depth_size_and_invalid_values():
    depth = np.full((240, 320), 3.0, np.float32)
    depth[50:70, 50:70] = 1.5          # the face at (100..140, 100..140) in a 640x480 image
    depth[60, 60] = np.nan
    depth[61, 61] = 0.0
    assert region_depth(depth, np.array([100, 100, 140, 140]), (480, 640), 0.2, 10.0) == pytest.approx(1.5)
    assert math.isnan(region_depth(np.zeros((240, 320)), np.array([100, 100, 140, 140]), (480, 640), 0.2, 10.0))
    assert math.isnan(region_depth(None, np.array([1, 1, 5, 5]), (480, 640), 0.2, 10.0))


class FixedDetector:
    """Returns the boxes whose centre lies in the image it is given (coordinates of the full image,
    shifted by the tile's offset the test tells it)."""

    def __init__(self, faces, full_shape):
        self.faces, self.full_shape, self.calls = faces, full_shape, []

    def detect(self, rgb):
        self.calls.append(rgb.shape[:2])
        if rgb.shape[:2] == self.full_shape:
            return [FaceBox(np.array(b, float), s) for b, s, where in self.faces if "full" in where]
        return [FaceBox(np.array(b, float), s) for b, s, where in self.faces if "tile" in where]


def test_tiled_detection_adds_tile_faces_and_merges_duplicates():
    faces = [([300, 100, 340, 140], 0.9, "full tile"), ([20, 50, 50, 80], 0.7, "tile")]
    det = FixedDetector(faces, (480, 640))
    found = detect_tiled(det, np.zeros((480, 640, 3), np.uint8), tiled=True)
    assert len(det.calls) == 3 and det.calls[1] == (300, 400)
    boxes = sorted(tuple(f.box.astype(int)) for f in found)
    # the full-image face seen again by the left tile merges; the right tile's copy is shifted by 240 px
    assert (300, 100, 340, 140) in boxes and (20, 50, 50, 80) in boxes and (260, 50, 290, 80) in boxes
    assert len(boxes) == 4       # (540, 100, 580, 140): the right tile's shifted copy of the first face
    assert len(detect_tiled(FixedDetector(faces, (480, 640)), np.zeros((480, 640, 3), np.uint8), False)) == 1


def bag_frames(count):
    """The first colour frames of the committed simulator bag (RGB arrays), read without ROS."""
    from pathlib import Path

    from dec_common.images import compressed_to_rgb
    from dec_launch.bag import ensure_type, make_typestore, open_reader
    reader = open_reader(Path(__file__).parent / "data" / "sim_faces_bag")
    store, frames = make_typestore(), []
    try:
        for conn, _, raw in reader.messages():
            if conn.topic.endswith("/compressed"):
                ensure_type(store, conn.msgtype)
                frames.append(compressed_to_rgb(store.deserialize_cdr(raw, conn.msgtype).data))
                if len(frames) == count:
                    break
    finally:
        reader.close()
    return frames


def test_a_face_only_the_tiles_find_is_followed_between_tile_passes():
    import cv2

    from face_detection.pipeline import FacePipeline, PipelineSettings
    frames = []
    for rgb in bag_frames(7):
        # the bag's frames shrunk to 0.8 on a grey image: the left visitor's face (about 38 px, near x = 68)
        # is too small for the whole image; the tiles find it
        small = cv2.resize(rgb, None, fx=0.8, fy=0.8, interpolation=cv2.INTER_AREA)
        frame = np.full_like(rgb, 128)
        frame[:small.shape[0], :small.shape[1]] = small
        frames.append(frame)
    for every, least, most in ((6, 6, 7), (0, 0, 0)):
        pipe = FacePipeline(PipelineSettings(require_person_detection=False, tile_every=every, detect_every=3))
        seen = 0
        for rgb in frames:
            seen += any(40 < f.centre[0] < 100 for f in pipe.process(rgb))
        pipe.close()
        # with tiles: every frame but the first (a new track is reported from its second frame on), followed
        # by its landmarks between the detector passes
        assert least <= seen <= most, (every, seen)
