"""face_detection on the committed simulator bag (tools/record_face_bag.py): recall of the visible faces,
mutual gaze against the simulator's ground truth, one stable id per visitor.

The bag: JPEG colour and compressedDepth of three visitors: amina faces the robot and looks at it, then
turns her head away; grace has her head turned away ("side": the simulator draws the photo on a head
turned by 45 degrees) throughout; the third looks at the robot and then turns and walks away.
"""
from collections import defaultdict
from pathlib import Path

import pytest

from dec_common.testing import NodeProcess, RosHarness, bring_up, wait_for
from dec_interfaces.msg import FaceDetection
from dec_launch.bag import replay_and_collect

pytestmark = pytest.mark.process

BAG = Path(__file__).parent / "data" / "sim_faces_bag"
TRUTH = "/sim/face_detection/data"
FACES = "/face_detection/data"


def stamp(msg) -> float:
    return round(msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9, 4)


def inside(face, truth) -> bool:
    """A detection whose centre lies in the ground-truth face box (widened by half its size)."""
    return abs(face.centroid.x - truth.centroid.x) < truth.width * 0.75 and \
        abs(face.centroid.y - truth.centroid.y) < truth.height * 0.75


def test_recall_gaze_and_ids_on_the_simulator_bag():
    args = ["-p", "use_compressed:=true", "-p", "require_person_detection:=false"]
    with NodeProcess.module("face_detection.face_detection_node", ros_args=args) as proc, \
            RosHarness() as harness:
        node = harness.make_node("bag_test_lifecycle")
        bring_up(node, "/face_detection", timeout=60.0)
        assert wait_for(lambda: node.count_publishers(FACES) > 0, 20.0), proc.output()
        # quarter speed: the node keeps up on a loaded two-core machine (it drops frames otherwise)
        got, stats = replay_and_collect(BAG, {FACES: FaceDetection, TRUTH: FaceDetection}, rate=0.25,
                                        linger=2.0, harness=harness)
    truth = {stamp(m): m for _, m in got[TRUTH]}
    found = {stamp(m): m for _, m in got[FACES]}
    answered = [s for s in truth if s in found]
    assert len(truth) >= 60, f"{len(truth)} ground-truth frames replayed ({stats})"
    assert len(answered) >= 0.8 * len(truth), f"faces for {len(answered)} of {len(truth)} frames\n{proc.output()}"

    visible = hits = gaze_right = 0
    ids = defaultdict(set)
    per_visitor = defaultdict(lambda: [0, 0, 0])          # visible, found, gaze right
    truth_states = set()
    phantoms = []
    for s in answered:
        for t in truth[s].faces:
            visible += 1
            per_visitor[t.label_id][0] += 1
            match = [f for f in found[s].faces if inside(f, t)]
            if not match:
                continue
            hits += 1
            per_visitor[t.label_id][1] += 1
            ids[t.label_id].add(match[0].label_id)
            truth_states.add(t.mutual_gaze)
            right = match[0].mutual_gaze == t.mutual_gaze
            gaze_right += right
            per_visitor[t.label_id][2] += right
        # no face where the simulator shows none (but the frame right after a visitor turned away: the
        # simulator turns him in one frame, and a face is followed by its landmarks until the next detector pass)
        phantoms += [(s, f.label_id) for f in found[s].faces if not any(inside(f, t) for t in truth[s].faces)]
    recall = hits / visible
    print(f"recall {recall:.3f} ({hits}/{visible}); gaze right on {gaze_right}/{hits} face-frames; per visitor "
          f"(visible, found, gaze right) {dict(per_visitor)}; ids {dict(ids)}; no visitor there {phantoms}")
    assert recall >= 0.95
    assert len(phantoms) <= 2, phantoms
    assert gaze_right >= 0.9 * hits
    assert truth_states == {True, False}                                # both kinds of frame were checked
    assert set(ids) == {"amina", "grace", "leaver"}
    assert all(len(v) == 1 for v in ids.values()), dict(ids)            # one id per visitor
    assert len(set().union(*ids.values())) == len(ids)                  # and no id shared
