"""Launch profiles: YAML files in config/launch/ describing the nodes of a system (no rclpy).

A profile::

    description: text
    include: [other_profile]            # names under config/launch/ or paths; their nodes come first
    environment: {KEY: value}           # for every node of this profile
    nodes:
      - name: heartbeat                 # runtime node name (also the log prefix)
        package: dec_common
        executable: heartbeat
        namespace: ""
        params_files: [dec_common_configuration.yaml]   # package share config/, then config/
        parameters: {rate_hz: 2.0}       # applied after the params files
        remappings: {/from: /to}
        env: {KEY: value}
        arguments: []                   # extra command-line arguments before --ros-args
        managed: true                   # lifecycle node the launcher configures and activates
        respawn: true
        max_respawns: 3                 # restarts allowed before the launch fails
        respawn_delay: 1.0              # seconds before the first restart; doubles each time (max 30)
        order: 10                       # start order, lower first (default: file order)
        exit_ok: false                  # a process that may end on its own (exit 0) without failing
        ends_launch: false              # its exit 0 ends the whole launch (e.g. the tour is over); implies exit_ok
        startup_timeout: 20.0           # seconds to wait for the lifecycle services
    overrides: {heartbeat.rate_hz: 5}  # parameter overrides for nodes of included profiles
"""
from __future__ import annotations

import copy
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

import yaml

from dec_common.paths import config_dir, resolve_config_path


class ProfileError(ValueError):
    """A launch profile that cannot be used, with the file and the node named."""


_NODE_KEYS = {"name", "package", "executable", "namespace", "params_files", "parameters", "remappings",
              "env", "arguments", "managed", "respawn", "max_respawns", "respawn_delay", "order",
              "exit_ok", "ends_launch", "startup_timeout"}
_PROFILE_KEYS = {"description", "include", "environment", "nodes", "overrides"}


@dataclass
class NodeSpec:
    """One node of a profile, with everything needed to start it."""
    name: str
    package: str
    executable: str
    namespace: str = ""
    params_files: list[str] = field(default_factory=list)
    parameters: dict[str, Any] = field(default_factory=dict)
    remappings: dict[str, str] = field(default_factory=dict)
    env: dict[str, str] = field(default_factory=dict)
    arguments: list[str] = field(default_factory=list)
    managed: bool = True
    respawn: bool = False
    max_respawns: int = 3
    respawn_delay: float = 1.0
    order: float = 0.0
    exit_ok: bool = False
    ends_launch: bool = False
    startup_timeout: float = 20.0
    source: str = ""

    @property
    def fqn(self) -> str:
        """Fully qualified node name, e.g. /heartbeat or /robot/heartbeat."""
        ns = "/" + self.namespace.strip("/") if self.namespace.strip("/") else ""
        return f"{ns}/{self.name}"


@dataclass
class Profile:
    """A resolved profile: nodes in start order."""
    name: str
    path: Path
    description: str
    nodes: list[NodeSpec]

    def node(self, name: str) -> NodeSpec:
        for spec in self.nodes:
            if spec.name == name:
                return spec
        raise ProfileError(f"profile '{self.name}' has no node '{name}' "
                           f"(nodes: {', '.join(n.name for n in self.nodes) or 'none'})")


def _parse_value(text: str) -> Any:
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError:
        return text


def parse_set(items: list[str]) -> dict[str, Any]:
    """``--set node.param=value`` strings -> {"node.param": value} (values parsed as YAML)."""
    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or "." not in key or not key.split(".", 1)[0] or not key.split(".", 1)[1]:
            raise ProfileError(f"--set '{item}' must look like node.parameter=value")
        out[key.strip()] = _parse_value(value.strip())
    return out


def _node_from(data: Any, source: str, index: int, environment: dict) -> NodeSpec:
    where = f"{source}: nodes[{index}]"
    if not isinstance(data, dict):
        raise ProfileError(f"{where} must be a mapping")
    unknown = set(data) - _NODE_KEYS
    if unknown:
        raise ProfileError(f"{where} ({data.get('name', '?')}): unknown keys {sorted(unknown)} "
                           f"(allowed: {', '.join(sorted(_NODE_KEYS))})")
    for key in ("name", "package", "executable"):
        if not isinstance(data.get(key), str) or not data[key]:
            raise ProfileError(f"{where}: '{key}' is required and must be a string")
    where = f"{source}: node '{data['name']}'"
    spec = NodeSpec(name=data["name"], package=data["package"], executable=data["executable"],
                    order=float(index), source=source)
    typed = {"namespace": str, "params_files": list, "parameters": dict, "remappings": dict, "env": dict,
             "arguments": list, "managed": bool, "respawn": bool, "max_respawns": int,
             "respawn_delay": (int, float), "order": (int, float), "exit_ok": bool, "ends_launch": bool,
             "startup_timeout": (int, float)}
    for key, kind in typed.items():
        if key in data:
            value = data[key]
            if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
                raise ProfileError(f"{where}: '{key}' has the wrong type ({value!r})")
            setattr(spec, key, copy.deepcopy(value))
    if isinstance(spec.params_files, list) and not all(isinstance(p, str) for p in spec.params_files):
        raise ProfileError(f"{where}: params_files must be a list of file names")
    if spec.max_respawns < 0 or spec.respawn_delay < 0 or spec.startup_timeout <= 0:
        raise ProfileError(f"{where}: max_respawns, respawn_delay must be >= 0 and startup_timeout > 0")
    spec.order = float(spec.order)
    spec.env = {**{k: str(v) for k, v in environment.items()}, **{k: str(v) for k, v in spec.env.items()}}
    return spec


def _load_file(path: Path, stack: tuple[Path, ...]) -> list[NodeSpec]:
    if path in stack:
        raise ProfileError(f"include cycle: {' -> '.join(str(p) for p in stack + (path,))}")
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as exc:
        raise ProfileError(f"{path}: not valid YAML: {exc}") from exc
    if not isinstance(data, dict):
        raise ProfileError(f"{path}: a profile must be a mapping")
    unknown = set(data) - _PROFILE_KEYS
    if unknown:
        raise ProfileError(f"{path}: unknown keys {sorted(unknown)} (allowed: {', '.join(sorted(_PROFILE_KEYS))})")
    nodes: list[NodeSpec] = []
    includes = data.get("include") or []
    if isinstance(includes, str):
        includes = [includes]
    for inc in includes:
        try:
            inc_path = _find(inc, path.parent)
        except FileNotFoundError as exc:
            raise ProfileError(f"{path}: include '{inc}': {exc}") from exc
        nodes.extend(_load_file(inc_path, stack + (path,)))
    environment = data.get("environment") or {}
    if not isinstance(environment, dict):
        raise ProfileError(f"{path}: 'environment' must be a mapping")
    raw_nodes = data.get("nodes") or []
    if not isinstance(raw_nodes, list):
        raise ProfileError(f"{path}: 'nodes' must be a list")
    base = len(nodes)
    for i, raw in enumerate(raw_nodes):
        spec = _node_from(raw, str(path), i, environment)
        if "order" not in raw:
            spec.order = float(base + i)
        existing = [n for n in nodes if n.fqn == spec.fqn]
        if existing:  # a later definition of the same node replaces the included one
            nodes.remove(existing[0])
        nodes.append(spec)
    overrides = data.get("overrides") or {}
    if not isinstance(overrides, dict):
        raise ProfileError(f"{path}: 'overrides' must be a mapping of node.parameter: value")
    apply_overrides(nodes, overrides, str(path))
    return nodes


def _find(name: str, relative_to: Optional[Path] = None) -> Path:
    if relative_to is not None:
        for candidate in (relative_to / name, relative_to / f"{name}.yaml"):
            if candidate.is_file():
                return candidate
    return resolve_config_path(name, "launch", (".yaml",))


def apply_overrides(nodes: list[NodeSpec], overrides: dict[str, Any], source: str = "--set") -> None:
    """Set ``node.param`` values on the named nodes; an unknown node name is an error."""
    for key, value in overrides.items():
        node_name, _, param = str(key).partition(".")
        targets = [n for n in nodes if n.name == node_name]
        if not targets or not param:
            raise ProfileError(f"{source}: override '{key}' names no node of this profile "
                               f"(nodes: {', '.join(n.name for n in nodes) or 'none'})")
        for target in targets:
            target.parameters[param] = value


def load_profile(name: str, overrides: Optional[dict[str, Any]] = None) -> Profile:
    """Load a profile by name (config/launch/<name>.yaml) or path, with includes and overrides."""
    try:
        path = _find(name)
    except FileNotFoundError as exc:
        available = sorted(p.stem for p in (config_dir() / "launch").glob("*.yaml"))
        raise ProfileError(f"no launch profile '{name}' ({exc}); available: {', '.join(available)}") from exc
    nodes = _load_file(path.resolve(), ())
    if overrides:
        apply_overrides(nodes, overrides)
    names = [n.fqn for n in nodes]
    dupes = {n for n in names if names.count(n) > 1}
    if dupes:
        raise ProfileError(f"{path}: node names used twice: {sorted(dupes)}")
    nodes.sort(key=lambda n: n.order)
    description = (yaml.safe_load(path.read_text()) or {}).get("description", "")
    return Profile(name=path.stem, path=path, description=description, nodes=nodes)
