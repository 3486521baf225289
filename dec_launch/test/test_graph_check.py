"""graph check's comparison on constructed graphs (no ROS): every status it can report."""
from dec_common.interfaces import InterfaceRegistry
from dec_launch.graph_check import Endpoints, GraphSnapshot, check, format_rows, ground_truth_rows


def registry():
    return InterfaceRegistry.from_dict({
        "nodes": {"bridge": {}, "gesture": {}, "tour": {}, "navigator": {}},
        "interfaces": {
            "joint_states": {"kind": "topic", "name": "joint_states", "type": "sensor_msgs/msg/JointState",
                             "qos": "reliable_sensor", "providers": ["bridge"], "users": ["gesture"]},
            "image": {"kind": "topic", "names": {"pepper": "cam/image", "realsense": "camera/image"},
                      "type": "sensor_msgs/msg/Image", "qos": "sensor", "compressed": "/compressed",
                      "providers": ["bridge"], "users": []},
            "gesture_action": {"kind": "action", "name": "gesture_execution",
                               "type": "dec_interfaces/action/Gesture", "providers": ["gesture"],
                               "users": ["tour"]},
            "nav": {"kind": "action", "name": "navigate_to_pose", "type": "dec_interfaces/action/NavigateToPose",
                    "providers": ["navigator"], "users": ["tour"]},
            "sim_pose": {"kind": "topic", "name": "sim/pose", "type": "nav_msgs/msg/Odometry", "qos": "sensor",
                         "providers": ["bridge"], "optional": True},
        },
    })


def graph(ns="", **changes):
    topics = {
        f"{ns}/joint_states": Endpoints(["sensor_msgs/msg/JointState"], {f"{ns}/bridge"}, {f"{ns}/gesture"}),
        f"{ns}/cam/image": Endpoints(["sensor_msgs/msg/Image"], {f"{ns}/bridge"}),
        f"{ns}/bridge/transition_event": Endpoints(["lifecycle_msgs/msg/TransitionEvent"], {f"{ns}/bridge"}),
        "/rosout": Endpoints(["rcl_interfaces/msg/Log"], {f"{ns}/bridge"}),
    }
    actions = {f"{ns}/gesture_execution": Endpoints(["dec_interfaces/action/Gesture"], {f"{ns}/gesture"},
                                                    {f"{ns}/tour"})}
    services = {f"{ns}/gesture/get_state": Endpoints(["lifecycle_msgs/srv/GetState"], {f"{ns}/gesture"})}
    snap = GraphSnapshot({f"{ns}/bridge", f"{ns}/gesture", f"{ns}/tour", "/dec_cli_1"}, topics, services, actions)
    for key, value in changes.items():
        getattr(snap, key).update(value)
    return snap


def by_name(rows):
    return {r.name: r for r in rows}


def test_a_matching_graph_passes():
    rows = check(registry(), graph())
    table = by_name(rows)
    assert table["/joint_states"].status == "present"
    assert table["/gesture_execution"].status == "present"
    assert table["/cam/image/compressed"].status == "absent (optional)"
    assert table["/sim/pose"].status == "absent (optional)"
    assert table["/navigate_to_pose"].status == "not running"
    assert not any(r.failing for r in rows)
    assert "0 mismatches" in format_rows(rows)


def test_missing_type_mismatch_and_extras_fail():
    snap = graph(topics={"/joint_states": Endpoints(["std_msgs/msg/String"], {"/bridge"}),
                         "/debug_stuff": Endpoints(["std_msgs/msg/String"], {"/gesture"})})
    del snap.actions["/gesture_execution"]
    snap.topics["/cam/image"].users.add("/tour")
    table = by_name(check(registry(), snap))
    assert table["/joint_states"].status == "type mismatch"
    assert "expected sensor_msgs/msg/JointState" in table["/joint_states"].detail
    assert table["/gesture_execution"].status == "missing"
    assert table["/debug_stuff"].status == "unexpected extra"
    assert table["/cam/image"].status == "unexpected extra" and "user tour" in table["/cam/image"].detail
    text = format_rows(check(registry(), snap))
    assert "4 mismatches" in text


def test_namespaces_and_camera_types():
    rows = check(registry(), graph("/pepper1"), namespace="/pepper1")
    assert by_name(rows)["/pepper1/joint_states"].status == "present"
    assert not any(r.failing for r in rows)
    # the other robot's graph is not this one's
    rows = check(registry(), graph("/pepper1"), namespace="/pepper2")
    assert by_name(rows)["/pepper2/joint_states"].status == "not running"
    realsense = by_name(check(registry(), graph(), camera_type="realsense"))
    assert "/camera/image" in realsense and realsense["/cam/image"].status == "unexpected extra"


def test_expected_nodes_from_a_profile():
    rows = check(registry(), graph(), expected_nodes=["/bridge", "/navigator"])
    assert by_name(rows)["/navigator"].status == "missing node"


def test_ground_truth_read_by_a_module_fails_and_other_readers_are_listed():
    """sim/ topics: a module subscribed fails even where the registry lists it as a user (test profiles);
    a test probe or recorder is listed by name and passes; a topic nobody reads is listed too."""
    odometry = "nav_msgs/msg/Odometry"
    clean = graph(topics={"/sim/pose": Endpoints([odometry], {"/bridge"}, {"/tour_probe", "/dec_bag_record"}),
                          "/sim/leds": Endpoints(["diagnostic_msgs/msg/DiagnosticStatus"], {"/bridge"})})
    rows = by_name(ground_truth_rows(registry(), clean))
    assert set(rows) == {"/sim/pose", "/sim/leds"}           # /joint_states and the rest are not ground truth
    assert rows["/sim/pose"].status == "truth readers" and not rows["/sim/pose"].failing
    assert rows["/sim/pose"].detail == "subscribed by /dec_bag_record, /tour_probe"
    assert rows["/sim/leds"].status == "no truth reader" and not rows["/sim/leds"].failing
    assert "0 mismatches" in format_rows(ground_truth_rows(registry(), clean))

    cheating = graph(topics={"/sim/pose": Endpoints([odometry], {"/bridge"}, {"/gesture", "/tour_probe"})})
    rows = ground_truth_rows(registry(), cheating)
    assert [(r.status, r.detail) for r in rows] == [
        ("reads ground truth", "subscribed by /gesture (and /tour_probe)")]
    assert rows[0].failing and "1 mismatch" in format_rows(rows)
    # in a robot's namespace: its own sim/ topics, its own modules
    ns = graph("/pepper1", topics={"/pepper1/sim/pose": Endpoints([odometry], {"/pepper1/bridge"},
                                                                  {"/pepper1/navigator"}),
                                   "/sim/pose": Endpoints([odometry], {"/bridge"}, {"/navigator"})})
    rows = by_name(ground_truth_rows(registry(), ns, namespace="/pepper1"))
    assert set(rows) == {"/pepper1/sim/pose"} and rows["/pepper1/sim/pose"].status == "reads ground truth"
