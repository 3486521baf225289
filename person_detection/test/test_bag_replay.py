"""A bag recorded from the simulator (tools/record_sim_bag.py: JPEG colour, compressedDepth at 320 x 240,
camera_info and the simulator's ground truth) replayed into the node: every visitor in view is detected
in every frame after its track is confirmed, with one id per visitor for the whole bag and a depth within
10 % of the ground truth."""
from pathlib import Path

from nav_msgs.msg import Odometry
from rclpy.lifecycle import TransitionCallbackReturn
from rclpy.parameter import Parameter
from sensor_msgs.msg import CameraInfo, CompressedImage, JointState

from dec_common.geometry import yaw_of
from dec_common.testing import RosHarness
from dec_interfaces.msg import PersonDetection
from dec_launch.bag import replay_and_collect
from pepper_sim.projection import visitors_in_view
from person_detection.person_detection_node import PersonDetectionNode

BAG = Path(__file__).parent / "data" / "sim_visitors_bag"
COLOR = "/naoqi_driver/camera/front/image_raw/compressed"
U_TOLERANCE_PX = 60.0


def _t(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def _latest(items, t):
    """The last message stamped at or before t (a visitor present then is in the image rendered at t)."""
    before = [m for m in items if _t(m.header.stamp) <= t]
    return max(before, key=lambda m: _t(m.header.stamp)) if before else None


def expected_visitors(visitors: PersonDetection, pose: Odometry, joints: JointState, info: CameraInfo):
    """{visitor id: (image column, optical depth)} for the visitors in view of the camera."""
    p = pose.pose.pose
    head = dict(zip(joints.name, joints.position))
    return visitors_in_view((p.position.x, p.position.y, yaw_of(p.orientation)), head.get("HeadYaw", 0.0),
                            head.get("HeadPitch", 0.0), [(v.label_id, v.position.x, v.position.y)
                                                         for v in visitors.persons], info.k[0], info.k[2],
                            info.width)


def test_replayed_simulator_bag_tracks_every_visitor_with_one_id_and_true_depth():
    assert (BAG / "metadata.yaml").is_file(), "record it with tools/record_sim_bag.py"
    with RosHarness() as harness:
        node = harness.add_node(PersonDetectionNode(context=harness.context, parameter_overrides=[
            Parameter("use_compressed", value=True)]))
        assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS
        assert node.trigger_activate() == TransitionCallbackReturn.SUCCESS
        # half speed: the detector gets 200 ms per frame on a loaded 2-core machine
        got, _ = replay_and_collect(BAG, {"/person_detection/data": PersonDetection,
                                          "/sim/visitors": PersonDetection, "/sim/robot_pose": Odometry,
                                          "/joint_states": JointState, COLOR: CompressedImage,
                                          "/naoqi_driver/camera/front/camera_info": CameraInfo},
                                    rate=0.5, linger=2.0, harness=harness)
    frames = [m for _, m in got[COLOR]]
    data = [m for _, m in got["/person_detection/data"]]
    truth = {k: [m for _, m in got[k]] for k in ("/sim/visitors", "/sim/robot_pose", "/joint_states",
                                                 "/naoqi_driver/camera/front/camera_info")}
    assert len(frames) >= 30 and all(truth.values()), {k: len(v) for k, v in got.items()}
    # the node works on the newest frame: under load a frame can be skipped, not delayed (DEC asked 60 %)
    assert len(data) >= 0.6 * len(frames), f"{len(data)} messages for {len(frames)} frames"

    ids: dict[str, set] = {}
    seen_in_view: dict[str, int] = {}
    depth_checked = 0
    missed = []
    for msg in sorted(data, key=lambda m: _t(m.header.stamp)):
        t = _t(msg.header.stamp)
        known = [_latest(truth[k], t) for k in truth]
        if any(m is None for m in known):      # frames recorded before the first ground truth
            continue
        expected = expected_visitors(*known)
        persons = list(msg.persons)
        for vid, (u, depth) in sorted(expected.items()):
            seen_in_view[vid] = seen_in_view.get(vid, 0) + 1
            match = [p for p in persons if abs(p.centroid.x - u) < U_TOLERANCE_PX]
            if not match:
                # a track is confirmed on its second frame: only a visitor's first frame may lack it
                if seen_in_view[vid] > 1:
                    missed.append((round(t, 2), vid, round(u), [round(p.centroid.x) for p in persons]))
                continue
            assert len(match) == 1, f"{vid}: {len(match)} persons at u={u:.0f}"
            person = match[0]
            ids.setdefault(vid, set()).add(person.label_id)
            if person.centroid.z > 0:          # 0 only when a frame came before its depth
                assert abs(person.centroid.z - depth) <= 0.10 * depth, \
                    f"{vid}: depth {person.centroid.z:.2f} m, ground truth {depth:.2f} m"
                assert abs(person.position.z - person.centroid.z) < 1e-6
                depth_checked += 1
        assert len(persons) <= len(expected), f"a person where no visitor is: {persons}"
    assert not missed, f"visitors in view but not detected: {missed}"
    assert set(seen_in_view) == {"amina", "grace"}, seen_in_view
    assert all(len(v) == 1 for v in ids.values()), f"ids changed: {ids}"
    assert len({next(iter(v)) for v in ids.values()}) == 2, f"two visitors share an id: {ids}"
    assert depth_checked >= 0.9 * sum(len(m.persons) for m in data)
