"""ByteTrack tracker: assignment, stable ids, re-association, track start and ageing."""
import numpy as np
import pytest

from dec_common.tracking import ByteTracker, TrackerSettings, assign, iou_matrix


def box(cx, cy, w=60.0, h=160.0):
    return [cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2]


def ids(tracks):
    return sorted(t.track_id for t in tracks)


def test_iou_matrix():
    a = np.array([[0, 0, 10, 10], [0, 0, 0, 0]])
    b = np.array([[0, 0, 10, 10], [5, 0, 15, 10], [20, 20, 30, 30]])
    m = iou_matrix(a, b)
    assert m.shape == (2, 3)
    assert m[0, 0] == pytest.approx(1.0)
    assert m[0, 1] == pytest.approx(50 / 150)
    assert m[0, 2] == 0.0 and not m[1].any()     # a degenerate box overlaps nothing
    assert iou_matrix(np.zeros((0, 4)), b).shape == (0, 3)


def test_assignment_is_optimal_not_greedy():
    # greedy would take (0, 0) at 0.1 and then be left with (1, 1) at 0.9 (total 1.0);
    # the optimum is (0, 1) + (1, 0) at 0.2 + 0.2
    cost = np.array([[0.1, 0.2], [0.2, 0.9]])
    pairs, rows, cols = assign(cost, 0.8)
    assert sorted(pairs) == [(0, 1), (1, 0)] and rows == [] and cols == []


def test_assignment_respects_threshold():
    pairs, rows, cols = assign(np.array([[0.9, 0.95], [0.3, 0.85]]), 0.8)
    assert pairs == [(1, 0)] and rows == [0] and cols == [1]
    assert assign(np.zeros((0, 3)), 0.8) == ([], [], [0, 1, 2])


def test_first_frame_starts_confirmed_tracks_with_string_ids():
    tracker = ByteTracker()
    out = tracker.update([box(100, 200), box(400, 200)], [0.9, 0.8])
    assert ids(out) == ["1", "2"]
    assert all(isinstance(t.track_id, str) for t in out)
    assert [t.detection_index for t in sorted(out, key=lambda t: t.track_id)] == [0, 1]


def test_later_tracks_need_a_second_frame():
    tracker = ByteTracker()
    tracker.update([box(100, 200)], [0.9])
    out = tracker.update([box(102, 200), box(400, 200)], [0.9, 0.9])
    assert ids(out) == ["1"]                     # the newcomer is unconfirmed
    out = tracker.update([box(104, 200), box(401, 200)], [0.9, 0.9])
    assert ids(out) == ["1", "2"]


def test_low_scores_never_start_a_track():
    tracker = ByteTracker(TrackerSettings(track_threshold=0.45))
    for _ in range(10):
        # 0.5 is confident enough to match but below track_threshold + 0.1 to start a track
        assert tracker.update([box(100, 200), box(300, 200)], [0.3, 0.5]) == []
    assert tracker.tracks == []


def test_low_score_detections_keep_a_track_alive():
    tracker = ByteTracker()
    tracker.update([box(100, 200)], [0.9])
    for i in range(5):                            # partly occluded: scores drop below track_threshold
        out = tracker.update([box(100 + i, 200)], [0.3])
        assert ids(out) == ["1"]


def test_crossing_people_keep_their_ids():
    tracker = ByteTracker()
    seen = {}
    for f in range(40):
        a = box(100 + 10 * f, 240, 70, 180)          # walks right, nearer (bigger)
        b = box(500 - 10 * f, 230, 55, 150)          # walks left, farther
        order = "ba" if f % 2 else "ab"              # detector output order changes from frame to frame
        out = tracker.update([b, a] if f % 2 else [a, b], [0.9, 0.85])
        assert len(out) == 2
        for t in out:
            seen.setdefault(order[t.detection_index], set()).add(t.track_id)
    assert seen["a"] == {"1"} and seen["b"] == {"2"}


def test_reassociation_after_a_short_dropout():
    tracker = ByteTracker(TrackerSettings(track_buffer=30))
    for f in range(5):
        tracker.update([box(100 + 5 * f, 200)], [0.9])
    for _ in range(8):                            # occluded for 8 frames
        assert tracker.update([], []) == []
    out = tracker.update([box(100 + 5 * 13, 200)], [0.9])     # reappears where it was heading
    assert ids(out) == ["1"]


def test_a_returning_person_gets_a_new_id_and_ids_are_never_reused():
    tracker = ByteTracker(TrackerSettings(track_buffer=5, frame_rate=30))
    tracker.update([box(100, 200)], [0.9])
    for _ in range(6):                           # tracks age on empty frames too
        tracker.update([], [])
    assert tracker.tracks == []
    tracker.update([box(100, 200)], [0.9])
    out = tracker.update([box(100, 200)], [0.9])
    assert ids(out) == ["2"]
    tracker.reset()
    tracker.update([box(100, 200)], [0.9])
    assert ids(tracker.update([box(100, 200)], [0.9])) == ["3"]


def test_buffer_scales_with_frame_rate():
    assert TrackerSettings(track_buffer=30, frame_rate=15).max_lost_frames == 15
    assert TrackerSettings(track_buffer=30, frame_rate=30).max_lost_frames == 30


def test_classes_never_match_each_other():
    tracker = ByteTracker()
    tracker.update([box(100, 200)], [0.9], [0])
    out = tracker.update([box(100, 200)], [0.9], [1])
    assert out == []                              # the class-0 track is lost, the class-1 one unconfirmed
    out = tracker.update([box(100, 200)], [0.9], [1])
    assert [(t.track_id, t.class_id) for t in out] == [("2", 1)]


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="2 boxes, 1 scores"):
        ByteTracker().update([box(1, 1), box(2, 2)], [0.9])
    with pytest.raises(ValueError, match="track_threshold"):
        TrackerSettings(track_threshold=1.5)
