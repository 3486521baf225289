"""The topic map: logical robot and camera names -> ROS topic names, from config/pepper_topics.yaml."""
from __future__ import annotations

from pathlib import Path
from typing import Iterable, Mapping, Optional

import yaml

from .paths import config_dir

CAMERA_TYPES = ("pepper", "realsense")


class TopicMapError(KeyError):
    """An unknown logical name, camera type or malformed topic map file."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


class TopicMap:
    """Resolve logical names such as ``joint_states`` or ``color_image`` to ROS names."""

    def __init__(self, robot: Mapping[str, str], cameras: Mapping[str, Mapping[str, str]],
                 compressed_suffix: str = "/compressed", source: str = "<dict>"):
        self.robot = dict(robot)
        self.cameras = {k: dict(v) for k, v in cameras.items()}
        self.compressed_suffix = compressed_suffix
        self.source = source
        self.overrides: dict[str, str] = {}
        for name, topic in list(self.robot.items()) + [
                (n, t) for cams in self.cameras.values() for n, t in cams.items()]:
            if not isinstance(topic, str) or not topic.startswith("/"):
                raise TopicMapError(f"{source}: '{name}' must map to an absolute topic name, got {topic!r}")

    @classmethod
    def load(cls, path: Optional[str | Path] = None) -> "TopicMap":
        """Load a topic map file (default: config/pepper_topics.yaml)."""
        path = Path(path) if path else config_dir() / "pepper_topics.yaml"
        try:
            data = yaml.safe_load(path.read_text()) or {}
        except OSError as exc:
            raise TopicMapError(f"cannot read topic map {path}: {exc}") from exc
        except yaml.YAMLError as exc:
            raise TopicMapError(f"topic map {path} is not valid YAML: {exc}") from exc
        if not isinstance(data.get("robot"), dict) or not isinstance(data.get("cameras"), dict):
            raise TopicMapError(f"topic map {path} needs 'robot' and 'cameras' sections")
        return cls(data["robot"], data["cameras"], data.get("compressed_suffix", "/compressed"), str(path))

    def with_overrides(self, overrides: Iterable[str]) -> "TopicMap":
        """Apply ``logical=/ros/name`` strings (the topic_overrides parameter); bad entries raise."""
        for item in overrides:
            name, sep, topic = item.partition("=")
            name, topic = name.strip(), topic.strip()
            if not sep or not name or not topic.startswith("/"):
                raise TopicMapError(f"topic override '{item}' must look like 'logical_name=/ros/topic'")
            if name not in self.names():
                raise TopicMapError(f"topic override '{item}': unknown logical name '{name}' "
                                    f"(known: {', '.join(sorted(self.names()))})")
            self.overrides[name] = topic
        return self

    def names(self) -> set[str]:
        """Every logical name this map knows (robot and camera names)."""
        names = set(self.robot)
        for cams in self.cameras.values():
            names.update(cams)
        return names

    def resolve(self, name: str, camera_type: str = "pepper", compressed: bool = False) -> str:
        """The ROS topic for a logical name; camera names depend on camera_type.

        ``compressed`` appends the image_transport suffix (only for image topics).
        """
        if name in self.overrides:
            topic = self.overrides[name]
        elif name in self.robot:
            topic = self.robot[name]
        else:
            if camera_type not in self.cameras:
                raise TopicMapError(f"unknown camera_type '{camera_type}' "
                                    f"(known: {', '.join(sorted(self.cameras))}) in {self.source}")
            cams = self.cameras[camera_type]
            if name not in cams:
                raise TopicMapError(f"unknown topic name '{name}' for camera_type '{camera_type}' "
                                    f"(known: {', '.join(sorted(self.names()))}) in {self.source}")
            topic = cams[name]
        if compressed:
            if not name.endswith("_image"):
                raise TopicMapError(f"'{name}' is not an image topic; it has no compressed stream")
            topic += self.compressed_suffix
        return topic
