"""Every interface of dec_interfaces and naoqi_bridge_msgs imports, fills and survives serialisation."""
from pathlib import Path

import pytest
from rclpy.serialization import deserialize_message, serialize_message

from dec_common.messages import MessageError, fill_message, get_interface, message_from_yaml, message_to_dict

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("dec_interfaces", "naoqi_bridge_msgs")


def interface_names():
    names = []
    for pkg in PACKAGES:
        for kind in ("msg", "srv", "action"):
            for path in sorted((ROOT / pkg / kind).glob(f"*.{kind}")):
                names.append(f"{pkg}/{kind}/{path.stem}")
    return names


def message_classes(name):
    cls = get_interface(name)
    kind = name.split("/")[1]
    if kind == "msg":
        return [cls]
    if kind == "srv":
        return [cls.Request, cls.Response]
    return [cls.Goal, cls.Result, cls.Feedback]


def sample_value(ftype, depth, index):
    """A non-default value exactly representable in the field's type."""
    base = ftype.split("<")[0] if ftype.startswith("string<") else ftype
    if ftype.startswith("sequence<") or ftype.endswith("]"):
        element = ftype[len("sequence<"):-1].split(",")[0] if ftype.startswith("sequence<") \
            else ftype[:ftype.rindex("[")]
        count = int(ftype[ftype.rindex("[") + 1:-1]) if ftype.endswith("]") and ftype[-2] != "[" else 2
        return [sample_value(element, depth + 1, index + i) for i in range(count)]
    if "/" in ftype:
        pkg, _, cls_name = ftype.partition("/")
        return sample_fields(get_interface(f"{pkg}/msg/{cls_name}"), depth + 1)
    if base == "boolean":
        return True
    if base in ("float", "double"):
        return 1.5 + index
    if base in ("octet", "uint8", "byte", "char"):
        return 7 + index
    if base.startswith(("int", "uint")):
        return 3 + index
    if base == "string":
        return f"value{index}"
    raise AssertionError(f"no sample for {ftype}")


def sample_fields(cls, depth=0):
    return {name: sample_value(ftype, depth, i)
            for i, (name, ftype) in enumerate(cls.get_fields_and_field_types().items())}


@pytest.mark.parametrize("name", interface_names())
def test_interface_round_trips(name):
    for cls in message_classes(name):
        values = sample_fields(cls)
        msg = fill_message(cls(), values)
        back = deserialize_message(serialize_message(msg), cls)
        assert message_to_dict(back) == message_to_dict(msg), cls
        # every field that was set differs from the default, so the round trip proved something
        assert message_to_dict(back) != message_to_dict(cls()) or not values


def test_all_issue_interfaces_exist():
    expected = {
        "dec_interfaces/msg/Face", "dec_interfaces/msg/FaceDetection", "dec_interfaces/msg/Person",
        "dec_interfaces/msg/PersonDetection", "dec_interfaces/msg/SalientPoint",
        "dec_interfaces/msg/SaliencyPeaks", "dec_interfaces/msg/AttentionState", "dec_interfaces/msg/TourEvent",
        "dec_interfaces/srv/SetAttentionMode", "dec_interfaces/srv/SetLanguage", "dec_interfaces/srv/SetPose",
        "dec_interfaces/action/AnimateBehavior", "dec_interfaces/action/Gesture", "dec_interfaces/action/TTS",
        "dec_interfaces/action/SpeechRecognition", "dec_interfaces/action/ConversationManager",
        "dec_interfaces/action/NavigateToPose",
        "naoqi_bridge_msgs/msg/JointAnglesWithSpeed", "naoqi_bridge_msgs/msg/JointAngleTrajectory",
        "naoqi_bridge_msgs/msg/JointAnglesTrajectory", "naoqi_bridge_msgs/msg/AudioBuffer",
        "naoqi_bridge_msgs/msg/FadeRGB", "naoqi_bridge_msgs/action/SpeechWithFeedback",
        "naoqi_bridge_msgs/action/RunLed", "naoqi_bridge_msgs/action/PlayAudio",
        "naoqi_bridge_msgs/srv/LoadAudioFile", "naoqi_bridge_msgs/srv/UnloadAudioFile",
        "naoqi_bridge_msgs/srv/SendAudioBuffer",
    }
    assert expected <= set(interface_names())


def test_field_names_follow_the_dec_and_nav2_definitions():
    gesture = get_interface("dec_interfaces/action/Gesture")
    assert list(gesture.Goal.get_fields_and_field_types()) == [
        "gesture_type", "gesture_name", "gesture_duration", "bow_nod_angle",
        "location_x", "location_y", "location_z"]
    assert gesture.Goal.get_fields_and_field_types()["gesture_duration"] == "int64"
    nav = get_interface("dec_interfaces/action/NavigateToPose")
    assert list(nav.Goal.get_fields_and_field_types()) == ["pose", "behavior_tree"]
    assert list(nav.Feedback.get_fields_and_field_types()) == [
        "current_pose", "navigation_time", "estimated_time_remaining", "number_of_recoveries",
        "distance_remaining"]
    assert nav.Result.TIMEOUT == 9003
    audio = get_interface("naoqi_bridge_msgs/msg/AudioBuffer")
    assert audio.CHANNEL_REAR_LEFT == 3 and audio.get_fields_and_field_types()["data"] == "sequence<int16>"
    run_led = get_interface("naoqi_bridge_msgs/action/RunLed")
    assert run_led.Goal.MODE_RGB_FADE == 3


def test_every_interface_field_is_commented_with_meaning():
    # the issue asks for every field to carry its unit or meaning as a comment
    for pkg in PACKAGES:
        for path in (ROOT / pkg).glob("*/*.*"):
            if path.suffix not in (".msg", ".srv", ".action"):
                continue
            fields = [line for line in path.read_text().splitlines()
                      if line.strip() and not line.startswith("#") and line.strip() != "---"
                      and "=" not in line.split("#")[0]]
            uncommented = [line for line in fields if "#" not in line]
            assert not uncommented, f"{path.name}: fields without a comment: {uncommented}"


def test_yaml_filling_errors_name_the_field():
    face_detection = get_interface("dec_interfaces/msg/FaceDetection")
    msg = message_from_yaml(face_detection, "{header: {frame_id: cam}, faces: [{label_id: '3', width: 20}]}")
    assert msg.faces[0].label_id == "3" and msg.faces[0].width == 20.0
    with pytest.raises(MessageError, match="unknown field 'faces\\[0\\].colour'"):
        message_from_yaml(face_detection, "{faces: [{colour: red}]}")
    with pytest.raises(MessageError, match="'faces\\[0\\].mutual_gaze' expects a boolean"):
        message_from_yaml(face_detection, "{faces: [{mutual_gaze: 3}]}")
    with pytest.raises(MessageError, match="expects an integer"):
        message_from_yaml(get_interface("dec_interfaces/action/Gesture").Goal, "{gesture_duration: fast}")
    with pytest.raises(MessageError, match="no msg named"):
        get_interface("dec_interfaces/msg/Nope")
    stamped = message_from_yaml(face_detection, "{header: auto}")
    assert stamped.header.stamp.sec > 0
