"""The attention controller's decisions under scripted inputs (no ROS)."""
import math

import pytest

from overt_attention.attention import (
    EXPLORE_ID,
    AttentionController,
    Candidate,
    HeadHistory,
    InhibitionOfReturn,
    Settings,
    angular_distance,
    pixel_to_head,
)


def face(id_, yaw, gaze=False, depth=2.0, score=0.9):
    return Candidate("face", id_, yaw, -0.1, score, gaze, depth)


def peak(yaw, score, pitch=-0.1):
    return Candidate("saliency", f"p{yaw}", yaw, pitch, score)


def test_a_face_beats_saliency_and_an_engaged_face_beats_an_unengaged_one():
    c = AttentionController(Settings())
    assert c.select([peak(0.5, 1.0), face("a", -0.3)], now=0.0).kind == "face"
    c = AttentionController(Settings())
    assert c.select([face("a", -0.3, gaze=False, depth=1.0), face("b", 0.3, gaze=True, depth=3.0)], 0.0).id == "b"


def test_face_switch_cooldown_holds():
    c = AttentionController(Settings(face_switch_cooldown=1.0))
    assert c.select([face("a", 0.0)], 0.0).id == "a"
    both = [face("a", 0.0), face("b", 0.4, gaze=True)]
    assert c.select(both, 0.5).id == "a"          # within the cooldown
    assert c.select(both, 1.2).id == "b"          # after it


def test_face_timeout_falls_back_to_saliency():
    c = AttentionController(Settings(face_timeout=2.0))
    c.select([face("a", 0.0)], 0.0)
    assert c.select([peak(0.6, 0.8)], 1.0).kind == "face"    # still looking where the face was
    assert c.select([peak(0.6, 0.8)], 2.5).kind == "saliency"


def test_saliency_cooldown_ratio_and_dwell():
    s = Settings(saliency_min_cooldown=1.5, switch_score_ratio=1.4, saliency_max_dwell=3.0)
    c = AttentionController(s)
    assert c.select([peak(0.5, 0.6)], 0.0).yaw == 0.5
    assert c.select([peak(0.5, 0.6), peak(-0.5, 0.95)], 1.0).yaw == 0.5    # cooldown holds
    assert c.select([peak(0.5, 0.6), peak(-0.5, 0.7)], 2.0).yaw == 0.5     # 0.7 < 1.4 x 0.6
    assert c.select([peak(0.5, 0.6), peak(-0.5, 0.9)], 2.1).yaw == -0.5    # 0.9 > 1.4 x 0.6
    assert c.select([peak(0.5, 0.6), peak(-0.5, 0.9)], 5.5).yaw == 0.5     # dwelled 3.4 s: moves on


def test_a_suppressed_location_is_not_revisited_until_it_decays():
    c = AttentionController(Settings(saliency_max_dwell=1.0, saliency_min_cooldown=0.1, ior_half_life=3.0))
    strong, weak = peak(0.5, 0.9), peak(-0.5, 0.5)
    assert c.select([strong, weak], 0.0) is strong
    assert c.select([strong, weak], 1.5) is weak        # dwell over: the strong place is now inhibited
    assert c.select([strong, weak], 2.0) is weak        # 0.9 x (1 - 0.9 x 0.5^(0.5/3)) < 0.5
    picks = [c.select([strong, weak], t).yaw for t in (8.0, 9.0)]
    assert 0.5 in picks                                  # after the suppression decays it comes back


def test_ior_bookkeeping():
    ior = InhibitionOfReturn(0.9, 3.0, math.radians(15))
    ior.add(0.0, 0.0, 0.0)
    assert ior.suppression(0.1, 0.0, 0.0) == pytest.approx(0.9)
    assert ior.suppression(0.1, 0.0, 3.0) == pytest.approx(0.45)
    assert ior.suppression(0.5, 0.0, 0.0) == 0.0                  # outside 15 degrees
    for i in range(30):
        ior.add(0.1 * i, 0.0, 1.0)
    assert len(ior.entries) == 20
    ior.cleanup(100.0)
    assert ior.entries == []                                      # decayed below 0.05
    ior.add(0.0, 0.0, 200.0, merge_radius=0.05)
    ior.add(0.03, 0.0, 201.0, merge_radius=0.05)                  # the same place: renewed, not added
    assert len(ior.entries) == 1 and ior.entries[0].t == 201.0 and ior.entries[0].yaw == 0.0


def test_pixel_to_angle_against_the_field_of_view():
    fx = 320 / math.tan(math.radians(55.2) / 2)
    yaw, pitch = pixel_to_head(640, 240, fx, fx, 320, 240, 0.0, 0.0)   # the right edge of the image
    assert yaw == pytest.approx(-math.radians(55.2) / 2)
    yaw, pitch = pixel_to_head(320, 0, fx, 589.0, 320, 240, 0.2, -0.1)
    assert yaw == pytest.approx(0.2) and pitch < -0.1                  # the top of the image: look up


def test_head_commands_are_smoothed_thresholded_and_limited():
    c = AttentionController(Settings(target_smoothing_alpha=0.4, min_angular_change_deg=2.0))
    yaw, pitch = c.head_command((1.0, -0.2), "face")
    assert yaw == pytest.approx(0.4)
    assert c.head_command((0.41, -0.2), "face") is None                # below 2 degrees
    c = AttentionController(Settings(target_smoothing_alpha=1.0))
    assert c.head_command((3.0, 1.0), "saliency") == (pytest.approx(1.2), pytest.approx(0.3))


def test_head_converges_within_the_threshold_of_a_still_target():
    c = AttentionController(Settings(target_smoothing_alpha=0.4, min_angular_change_deg=2.0), 0.0, 0.0)
    sent = [cmd for cmd in (c.head_command((0.5, 0.0), "face") for _ in range(40)) if cmd is not None]
    assert abs(sent[-1][0] - 0.5) < math.radians(2.0)       # not stuck a smoothing step short
    assert len(sent) < 10                                    # and small corrections are not sent


def test_a_place_just_left_is_not_eligible_and_scanning_explores_when_nothing_else_is_in_view():
    s = Settings(saliency_max_dwell=1.0, saliency_min_cooldown=0.5, ior_radius_deg=15.0)
    c = AttentionController(s, 0.0, 0.0)
    only = peak(0.2, 0.9, pitch=0.0)
    assert c.select([only], 0.0, explore=True) is only
    nxt = c.select([only], 1.5, explore=True)               # dwell over and nothing else in view
    assert nxt.id == EXPLORE_ID and angular_distance((nxt.yaw, nxt.pitch), (0.2, 0.0)) > math.radians(15)
    assert c.select([only], 1.7, explore=True) is nxt        # the camera gets time to see the new direction
    assert c.select([only], 2.5, explore=True).id == EXPLORE_ID    # the old place is still inhibited
    without = AttentionController(s, 0.0, 0.0)               # social / no explore: stays on the only place
    without.select([only], 0.0)
    assert without.select([only], 1.5) is only


def test_exploration_visits_the_least_inhibited_directions_in_turn():
    s = Settings(saliency_max_dwell=1.0, saliency_min_cooldown=0.5, saliency_yaw_lim=1.0)
    c = AttentionController(s, 0.0, 0.0)
    visited = []
    t = 0.0
    for _ in range(6):
        target = c.select([], t, explore=True)
        assert target is not None and target.id == EXPLORE_ID
        if not visited or (target.yaw, target.pitch) != visited[-1]:
            visited.append((target.yaw, target.pitch))
        c.smoothed = (target.yaw, target.pitch)              # the head got there
        t += 0.6
    assert len(visited) >= 5
    for i, a in enumerate(visited):                          # none revisited while still inhibited
        assert all(angular_distance(a, b) > 1e-6 for b in visited[i + 1:]), visited
    assert all(abs(y) <= 1.0 + 1e-9 for y, _ in visited)


def test_head_history_gives_the_pose_at_the_image_time():
    h = HeadHistory(horizon=1.0)
    assert h.at(5.0) is None
    h.add(10.0, 0.0, 0.0)
    h.add(10.1, 0.2, -0.1)
    assert h.at(10.05) == (pytest.approx(0.1), pytest.approx(-0.05))
    assert h.at(9.0) == (0.0, 0.0) and h.at(11.0) == (0.2, -0.1)
    h.add(12.0, 0.3, 0.0)                                    # older than the horizon is forgotten
    assert h.at(10.05) == (0.3, 0.0)
    h.add(1.0, -0.4, 0.0)                                    # the clock went back (a bag restarted)
    assert h.latest() == (-0.4, 0.0) and h.at(12.0) == (-0.4, 0.0)


def test_a_face_attended_long_enough_enters_ior_and_the_head_moves_on():
    c = AttentionController(Settings(face_max_dwell=4.0, face_switch_cooldown=0.5, ior_half_life=3.0))
    anna, ben = face("anna", 0.5, score=0.95), face("ben", -0.5, score=0.6)
    assert c.select([anna, ben], 0.0) is anna
    assert c.select([anna, ben], 3.9) is anna            # within the dwell
    assert c.select([anna, ben], 4.1) is ben             # dwelled: anna is inhibited, ben is attended
    assert any(e.kind == "face" for e in c.ior.entries)
    assert c.select([anna, ben], 6.0) is ben             # anna stays suppressed for her IOR time
    assert not c.eligible(anna, 10.0)
    assert c.eligible(anna, 18.0)                        # 0.9 x 0.5^(13.9/3) < 0.05: back in the pool


def test_a_face_in_mutual_gaze_is_never_inhibited():
    c = AttentionController(Settings(face_max_dwell=2.0))
    engaged, other = face("anna", 0.5, gaze=True), face("ben", -0.5)
    for t in (0.0, 1.0, 3.0, 6.0, 9.0):
        assert c.select([engaged, other], t) is engaged
    assert not any(e.kind == "face" for e in c.ior.entries)


def test_an_inhibited_face_alone_is_not_attended_again_at_once():
    c = AttentionController(Settings(face_max_dwell=2.0))
    anna = face("anna", 0.5)
    assert c.select([anna], 0.0, faces_only=True) is anna
    assert c.select([anna], 2.5, faces_only=True) is None
    assert c.select([anna], 4.0, faces_only=True) is None
    assert c.select([face("anna", -0.6)], 4.5, faces_only=True).yaw == -0.6   # elsewhere: a new place


def test_sound_target_turns_towards_a_fresh_confident_voice():
    from overt_attention.attention import sound_target
    assert sound_target(30.0, 0.8, 0.1, 0.2) == pytest.approx(0.2 + math.radians(30.0))
    assert sound_target(-150.0, 0.9, 0.1, -1.5) == pytest.approx(-2.0857)        # clamped to the joint
    assert sound_target(30.0, 0.1, 0.1, 0.0) is None                             # unsure
    assert sound_target(30.0, 0.8, 2.0, 0.0) is None                             # too old
    assert sound_target(float("nan"), 0.8, 0.1, 0.0) is None
