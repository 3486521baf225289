"""face_detection on the committed simulator bag (tools/record_face_bag.py): recall of the visible faces,
mutual gaze against the simulator's ground truth, one stable id per visitor.

The bag: JPEG colour and compressedDepth of three visitors: amina faces the robot and looks at it, grace
has her face turned ("side"), the third looks at the robot and then turns and walks away. The simulator
draws a turned face as the frontal photo squeezed sideways (no turn of the face itself), which a head-pose
model reads as frontal: grace's mutual gaze is reported separately and is not held to the ground truth
(the simulator has to render a real turn first).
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
#: the simulator renders this visitor's turned face as a squeezed frontal photo (see the module docstring)
SQUEEZED_TURNED = {"grace"}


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
        # half speed: the node keeps up on a loaded two-core machine (it drops frames otherwise)
        got, stats = replay_and_collect(BAG, {FACES: FaceDetection, TRUTH: FaceDetection}, rate=0.5,
                                        linger=2.0, harness=harness)
    truth = {stamp(m): m for _, m in got[TRUTH]}
    found = {stamp(m): m for _, m in got[FACES]}
    answered = [s for s in truth if s in found]
    assert len(truth) >= 60, f"{len(truth)} ground-truth frames replayed ({stats})"
    assert len(answered) >= 0.8 * len(truth), f"faces for {len(answered)} of {len(truth)} frames\n{proc.output()}"

    visible = hits = gaze_checked = gaze_right = 0
    ids = defaultdict(set)
    squeezed_gaze = []
    for s in answered:
        for t in truth[s].faces:
            visible += 1
            match = [f for f in found[s].faces if inside(f, t)]
            if not match:
                continue
            hits += 1
            ids[t.label_id].add(match[0].label_id)
            if t.label_id in SQUEEZED_TURNED:
                squeezed_gaze.append(match[0].mutual_gaze == t.mutual_gaze)
                continue
            gaze_checked += 1
            gaze_right += match[0].mutual_gaze == t.mutual_gaze
        for f in found[s].faces:   # no face where the simulator shows none
            assert any(inside(f, t) for t in truth[s].faces), f"{s}: {f.label_id} at {f.centroid} is no visitor"
    recall = hits / visible
    print(f"recall {recall:.3f} ({hits}/{visible}); gaze {gaze_right}/{gaze_checked}; squeezed-turned "
          f"visitor's gaze matches the ground truth on {sum(squeezed_gaze)}/{len(squeezed_gaze)}; ids {dict(ids)}")
    assert recall >= 0.95
    assert gaze_right >= 0.9 * gaze_checked and gaze_checked >= 0.5 * visible
    assert set(ids) == {"amina", "grace", "leaver"}
    assert all(len(v) == 1 for v in ids.values()), dict(ids)            # one id per visitor
    assert len(set().union(*ids.values())) == len(ids)                  # and no id shared
