"""The interface registry: the shipped file is complete and consistent, names resolve for both camera
types, overrides and bad files fail clearly (no ROS)."""
import importlib

import pytest

from dec_common.interfaces import InterfaceError, InterfaceRegistry, qualify
from dec_common.paths import config_dir, resolve_config_path


@pytest.fixture(scope="module")
def registry():
    return InterfaceRegistry.load()


def test_resolves_robot_names_and_both_camera_types(registry):
    assert registry.resolve("joint_states") == "joint_states"
    assert registry.resolve("odom") == "naoqi_driver/odom"
    assert registry.resolve("color_image", "pepper") == "naoqi_driver/camera/front/image_raw"
    assert registry.resolve("color_image", "pepper", compressed=True) == \
        "naoqi_driver/camera/front/image_raw/compressed"
    assert registry.resolve("depth_image", "pepper", compressed=True) == \
        "naoqi_driver/camera/depth/image_raw/compressedDepth"
    assert registry.resolve("color_image", "realsense") == "camera/color/image_raw"
    assert registry.resolve("depth_image", "realsense") == "camera/aligned_depth_to_color/image_raw"
    assert registry.resolve("color_info", "realsense") == "camera/color/camera_info"
    assert registry.resolve("tts_action") == "text_to_speech"
    assert registry.resolve("speech_set_enabled") == "speech_event/set_enabled"


def test_unknown_names_fail_clearly(registry):
    with pytest.raises(InterfaceError, match="unknown interface 'colour_image'.*known: .*color_image"):
        registry.resolve("colour_image")
    with pytest.raises(InterfaceError, match="unknown camera_type 'kinect'"):
        registry.resolve("color_image", "kinect")
    with pytest.raises(InterfaceError, match="not an image topic"):
        registry.resolve("joint_states", compressed=True)
    with pytest.raises(InterfaceError, match="no name for camera_type 'realsense'"):
        registry.resolve("bottom_image", "realsense")


def test_overrides_make_a_copy(registry):
    moved = registry.with_overrides(["joint_states=/robot/joint_states", "faces = sim/face_detection/data"])
    assert moved.resolve("joint_states") == "/robot/joint_states"
    assert moved.resolve("faces") == "sim/face_detection/data"
    assert registry.resolve("joint_states") == "joint_states"
    with pytest.raises(InterfaceError, match="unknown logical name 'nope'"):
        registry.with_overrides(["nope=/x"])
    with pytest.raises(InterfaceError, match="must look like"):
        registry.with_overrides(["joint_states:/x"])
    with pytest.raises(InterfaceError, match="not a valid ROS name"):
        registry.with_overrides(["joint_states=/bad name"])


def test_shipped_registry_is_consistent(registry):
    nodes = set(registry.nodes)
    assert {"naoqi_bridge", "behavior_controller", "person_detection", "navigator"} <= nodes
    for entry in registry.interfaces.values():
        assert entry.description, f"{entry.logical} has no description"
        assert set(entry.providers) | set(entry.users) <= nodes
        if entry.camera_specific:
            assert "pepper" in entry.names, entry.logical
        for name in entry.names.values():
            assert not name.startswith("/"), f"{entry.logical}: names are relative so namespaces apply"
    names = [(e.kind, n) for e, n, _ in registry.expected("pepper")]
    assert len(names) == len(set(names)), "two entries share a ROS name"


def test_shipped_types_exist_where_their_package_is_built(registry):
    """Every type of a package this workspace has must import (tf2_msgs has no wheel)."""
    checked = 0
    for entry in registry.interfaces.values():
        package, sub, name = entry.type.split("/")
        try:
            module = importlib.import_module(f"{package}.{sub}")
        except ImportError:
            assert package in ("tf2_msgs",), f"{entry.logical}: package {package} is not available"
            continue
        assert hasattr(module, name), f"{entry.logical}: {entry.type} does not exist"
        checked += 1
    assert checked > 60


@pytest.mark.parametrize("text, message", [
    ("just: text\n", "needs an 'interfaces' mapping"),
    ("interfaces: {a: {kind: pipe, name: a, type: std_msgs/msg/String}}\n", "kind must be one of"),
    ("interfaces: {a: {kind: topic, name: a, type: String, qos: command}}\n", "type must look like"),
    ("interfaces: {a: {kind: service, name: a, type: std_msgs/msg/String}}\n", "cannot have type"),
    ("interfaces: {a: {kind: topic, type: std_msgs/msg/String, qos: command}}\n", "exactly one of"),
    ("interfaces: {a: {kind: topic, name: 'a b', type: std_msgs/msg/String, qos: command}}\n",
     "not a valid ROS name"),
    ("interfaces: {a: {kind: topic, name: a, type: std_msgs/msg/String}}\n", "needs qos"),
    ("interfaces: {a: {kind: topic, name: a, type: std_msgs/msg/String, qos: fast}}\n", "needs qos"),
    ("interfaces: {a: {kind: topic, name: a, type: std_msgs/msg/String, qos: command, colour: red}}\n",
     "unknown field"),
    ("nodes: {x: {}}\ninterfaces: {a: {kind: topic, name: a, type: std_msgs/msg/String, qos: command, "
     "providers: [y]}}\n", "unknown node"),
    ("interfaces: {a: {kind: topic, names: {kinect: a}, type: std_msgs/msg/String, qos: command}}\n",
     "unknown camera_type 'kinect'"),
])
def test_bad_files_name_the_entry(tmp_path, text, message):
    path = tmp_path / "interfaces.yaml"
    path.write_text(text)
    with pytest.raises(InterfaceError, match=message):
        InterfaceRegistry.load(path)


def test_missing_file(tmp_path):
    with pytest.raises(InterfaceError, match="cannot read"):
        InterfaceRegistry.load(tmp_path / "missing.yaml")


def test_qualify():
    assert qualify("joint_states") == "/joint_states"
    assert qualify("joint_states", "/pepper1") == "/pepper1/joint_states"
    assert qualify("/map", "/pepper1") == "/map"
    assert qualify("a/b", "pepper2/") == "/pepper2/a/b"


def test_config_paths(tmp_path):
    assert (config_dir() / "interfaces.yaml").is_file()
    assert resolve_config_path("interfaces", suffixes=(".yaml",)).name == "interfaces.yaml"
    direct = tmp_path / "x.yaml"
    direct.write_text("a: 1\n")
    assert resolve_config_path(str(direct)) == direct
    with pytest.raises(FileNotFoundError, match="tried"):
        resolve_config_path("no_such_file", "launch", (".yaml",))
