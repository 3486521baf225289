"""The interface registry: logical names of every cross-node topic, service and action -> ROS names.

``config/interfaces.yaml`` lists each interface once with its kind, type, QoS profile, the nodes that
provide and use it, and (for camera topics) one name per camera type. Nodes resolve names here, never in
code (``DecLifecycleNode.interface``); ``dec graph check`` compares a running graph against it and
``docs/interfaces.md`` is rendered from it. No rclpy here.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Iterable, Mapping, Optional

import yaml

from .paths import config_dir

KINDS = ("topic", "service", "action")
QOS_PROFILES = ("sensor", "reliable_sensor", "command", "latched")
CAMERA_TYPES = ("pepper", "realsense")
REGISTRY_FILE = "interfaces.yaml"
_NAME_RE = re.compile(r"^/?[A-Za-z_~][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*$")
_TYPE_RE = re.compile(r"^[a-z][a-z0-9_]*/(msg|srv|action)/[A-Z][A-Za-z0-9]*$")
_KIND_OF_TYPE = {"msg": "topic", "srv": "service", "action": "action"}


class InterfaceError(KeyError):
    """An unknown logical name, a bad override or a malformed registry file."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


@dataclass(frozen=True)
class Interface:
    """One registry entry."""

    logical: str
    kind: str
    type: str
    names: Mapping[str, str]            # camera_type -> name; key "" for every camera type
    providers: tuple[str, ...] = ()
    users: tuple[str, ...] = ()
    qos: Optional[str] = None
    depth: Optional[int] = None
    compressed: Optional[str] = None
    optional: bool = False
    description: str = ""

    def name_for(self, camera_type: str = "pepper") -> Optional[str]:
        """The ROS name for a camera type (None when this camera has no such stream)."""
        if "" in self.names:
            return self.names[""]
        return self.names.get(camera_type)

    @property
    def camera_specific(self) -> bool:
        return "" not in self.names

    def involves(self, node: str) -> bool:
        return node in self.providers or node in self.users


@dataclass
class InterfaceRegistry:
    """Every interface of the system by logical name, plus the node table; ``overrides`` on top."""

    interfaces: dict[str, Interface]
    nodes: dict[str, dict] = field(default_factory=dict)
    source: str = "<dict>"
    overrides: dict[str, str] = field(default_factory=dict)

    # ------------------------------------------------------------------ loading
    @classmethod
    def load(cls, path: Optional[str | Path] = None) -> "InterfaceRegistry":
        """Read a registry file (default: config/interfaces.yaml); errors name the file and the entry."""
        path = Path(path) if path else config_dir() / REGISTRY_FILE
        try:
            data = yaml.safe_load(path.read_text()) or {}
        except OSError as exc:
            raise InterfaceError(f"cannot read interface registry {path}: {exc}") from exc
        except yaml.YAMLError as exc:
            raise InterfaceError(f"interface registry {path} is not valid YAML: {exc}") from exc
        return cls.from_dict(data, str(path))

    @classmethod
    def from_dict(cls, data: Mapping, source: str = "<dict>") -> "InterfaceRegistry":
        if not isinstance(data, Mapping) or not isinstance(data.get("interfaces"), Mapping):
            raise InterfaceError(f"{source}: needs an 'interfaces' mapping")
        nodes = data.get("nodes") or {}
        if not isinstance(nodes, Mapping):
            raise InterfaceError(f"{source}: 'nodes' must be a mapping of node name -> details")
        interfaces = {}
        for logical, entry in data["interfaces"].items():
            interfaces[logical] = _parse_entry(logical, entry, set(nodes), source)
        return cls(interfaces, {k: dict(v or {}) for k, v in nodes.items()}, source)

    # ------------------------------------------------------------------ lookup
    def __contains__(self, logical: str) -> bool:
        return logical in self.interfaces

    def get(self, logical: str) -> Interface:
        try:
            return self.interfaces[logical]
        except KeyError:
            raise InterfaceError(f"unknown interface '{logical}' in {self.source} "
                                 f"(known: {', '.join(sorted(self.interfaces))})") from None

    def with_overrides(self, overrides: Iterable[str]) -> "InterfaceRegistry":
        """A copy with ``logical=ros/name`` strings applied (a node's interface_overrides parameter)."""
        out = replace(self, overrides=dict(self.overrides))
        for item in overrides:
            logical, sep, name = (part.strip() for part in item.partition("="))
            if not sep or not logical or not name:
                raise InterfaceError(f"interface override '{item}' must look like 'logical_name=ros/name'")
            if logical not in self.interfaces:
                raise InterfaceError(f"interface override '{item}': unknown logical name '{logical}' "
                                     f"(known: {', '.join(sorted(self.interfaces))})")
            if not _NAME_RE.match(name):
                raise InterfaceError(f"interface override '{item}': '{name}' is not a valid ROS name")
            out.overrides[logical] = name
        return out

    def resolve(self, logical: str, camera_type: str = "pepper", compressed: bool = False) -> str:
        """The ROS name (relative unless the registry or an override makes it global).

        ``compressed`` gives the image_transport stream beside an image topic.
        """
        entry = self.get(logical)
        if camera_type not in CAMERA_TYPES:
            raise InterfaceError(f"unknown camera_type '{camera_type}' (known: {', '.join(CAMERA_TYPES)})")
        name = self.overrides.get(logical) or entry.name_for(camera_type)
        if name is None:
            raise InterfaceError(f"interface '{logical}' has no name for camera_type '{camera_type}' "
                                 f"in {self.source}")
        if compressed:
            if not entry.compressed:
                raise InterfaceError(f"'{logical}' is not an image topic with a compressed stream")
            name += entry.compressed
        return name

    def for_node(self, node: str) -> list[Interface]:
        """Entries a node provides or uses."""
        return [e for e in self.interfaces.values() if e.involves(node)]

    def expected(self, camera_type: str = "pepper") -> list[tuple[Interface, str, str]]:
        """(entry, ROS name, type) for every interface with a name for this camera type, compressed
        streams included (type sensor_msgs/msg/CompressedImage)."""
        out = []
        for entry in self.interfaces.values():
            name = self.overrides.get(entry.logical) or entry.name_for(camera_type)
            if name is None:
                continue
            out.append((entry, name, entry.type))
            if entry.compressed:
                out.append((replace(entry, optional=True), name + entry.compressed,
                            "sensor_msgs/msg/CompressedImage"))
        return out


def _parse_entry(logical: str, entry: object, nodes: set[str], source: str) -> Interface:
    where = f"{source}: interface '{logical}'"
    if not isinstance(entry, Mapping):
        raise InterfaceError(f"{where} must be a mapping")
    unknown = set(entry) - {"kind", "name", "names", "type", "qos", "depth", "providers", "users",
                            "compressed", "optional", "description"}
    if unknown:
        raise InterfaceError(f"{where}: unknown field(s) {', '.join(sorted(unknown))}")
    kind = entry.get("kind")
    if kind not in KINDS:
        raise InterfaceError(f"{where}: kind must be one of {', '.join(KINDS)}, got {kind!r}")
    itype = entry.get("type")
    if not isinstance(itype, str) or not _TYPE_RE.match(itype):
        raise InterfaceError(f"{where}: type must look like pkg/msg/Name, got {itype!r}")
    if _KIND_OF_TYPE[itype.split("/")[1]] != kind:
        raise InterfaceError(f"{where}: a {kind} cannot have type {itype}")
    if ("name" in entry) == ("names" in entry):
        raise InterfaceError(f"{where}: needs exactly one of 'name' or 'names' (per camera_type)")
    names = {"": entry["name"]} if "name" in entry else dict(entry["names"] or {})
    for camera, name in names.items():
        if camera and camera not in CAMERA_TYPES:
            raise InterfaceError(f"{where}: unknown camera_type '{camera}' (known: {', '.join(CAMERA_TYPES)})")
        if not isinstance(name, str) or not _NAME_RE.match(name):
            raise InterfaceError(f"{where}: '{name}' is not a valid ROS name")
    qos = entry.get("qos")
    if kind == "topic" and qos not in QOS_PROFILES:
        raise InterfaceError(f"{where}: a topic needs qos one of {', '.join(QOS_PROFILES)}, got {qos!r}")
    if kind != "topic" and qos is not None:
        raise InterfaceError(f"{where}: only topics have a qos profile")
    depth = entry.get("depth")
    if depth is not None and (not isinstance(depth, int) or depth < 1):
        raise InterfaceError(f"{where}: depth must be a positive integer")
    members = {}
    for role in ("providers", "users"):
        value = entry.get(role) or []
        if not isinstance(value, list) or not all(isinstance(n, str) for n in value):
            raise InterfaceError(f"{where}: {role} must be a list of node names")
        if nodes:
            stray = [n for n in value if n not in nodes]
            if stray:
                raise InterfaceError(f"{where}: {role} name unknown node(s) {', '.join(stray)} "
                                     f"(add them to 'nodes')")
        members[role] = tuple(value)
    compressed = entry.get("compressed")
    if compressed is not None and (not isinstance(compressed, str) or not compressed.startswith("/")):
        raise InterfaceError(f"{where}: compressed must be the stream's suffix, e.g. /compressed")
    return Interface(logical=logical, kind=kind, type=itype, names=names, qos=qos, depth=depth,
                     compressed=compressed, optional=bool(entry.get("optional", False)),
                     description=str(entry.get("description", "")), **members)


def qualify(name: str, namespace: str = "/") -> str:
    """The fully qualified form of a relative or global name in a namespace ('~' is not expanded)."""
    if name.startswith("/"):
        return name
    namespace = "/" + namespace.strip("/") if namespace.strip("/") else ""
    return f"{namespace}/{name}"
