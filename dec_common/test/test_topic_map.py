"""The topic map resolves logical names for both camera types and rejects unknown ones (no ROS)."""
import pytest

from dec_common.paths import config_dir, resolve_config_path
from dec_common.topic_map import TopicMap, TopicMapError


@pytest.fixture
def topic_map():
    return TopicMap.load()


def test_resolves_robot_and_both_camera_types(topic_map):
    assert topic_map.resolve("joint_states") == "/joint_states"
    assert topic_map.resolve("odom") == "/naoqi_driver/odom"
    assert topic_map.resolve("color_image", "pepper") == "/naoqi_driver/camera/front/image_raw"
    assert topic_map.resolve("color_image", "pepper", compressed=True) == \
        "/naoqi_driver/camera/front/image_raw/compressed"
    assert topic_map.resolve("color_image", "realsense") == "/camera/color/image_raw"
    assert topic_map.resolve("depth_image", "realsense") == "/camera/aligned_depth_to_color/image_raw"
    assert topic_map.resolve("color_info", "realsense") == "/camera/color/camera_info"


def test_unknown_names_fail_clearly(topic_map):
    with pytest.raises(TopicMapError, match="unknown topic name 'colour_image'.*known: .*color_image"):
        topic_map.resolve("colour_image")
    with pytest.raises(TopicMapError, match="unknown camera_type 'kinect'"):
        topic_map.resolve("color_image", "kinect")
    with pytest.raises(TopicMapError, match="not an image topic"):
        topic_map.resolve("joint_states", compressed=True)


def test_overrides(topic_map):
    topic_map.with_overrides(["joint_states=/robot/joint_states"])
    assert topic_map.resolve("joint_states") == "/robot/joint_states"
    with pytest.raises(TopicMapError, match="unknown logical name 'nope'"):
        topic_map.with_overrides(["nope=/x"])
    with pytest.raises(TopicMapError, match="must look like"):
        topic_map.with_overrides(["joint_states:/x"])


def test_bad_files(tmp_path):
    bad = tmp_path / "topics.yaml"
    bad.write_text("robot: {joint_states: relative/name}\ncameras: {}\n")
    with pytest.raises(TopicMapError, match="absolute topic name"):
        TopicMap.load(bad)
    bad.write_text("just: text\n")
    with pytest.raises(TopicMapError, match="needs 'robot' and 'cameras'"):
        TopicMap.load(bad)
    with pytest.raises(TopicMapError, match="cannot read"):
        TopicMap.load(tmp_path / "missing.yaml")


def test_config_paths(tmp_path):
    assert (config_dir() / "pepper_topics.yaml").is_file()
    assert resolve_config_path("pepper_topics", suffixes=(".yaml",)).name == "pepper_topics.yaml"
    direct = tmp_path / "x.yaml"
    direct.write_text("a: 1\n")
    assert resolve_config_path(str(direct)) == direct
    with pytest.raises(FileNotFoundError, match="tried"):
        resolve_config_path("no_such_file", "launch", (".yaml",))
