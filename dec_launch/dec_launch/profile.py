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
    arguments:                          # profile arguments: `dec launch P --set map=PATH` sets each target
      map:
        description: text
        sets:                           # node.param: value, where "{map}" is the argument's value
          map_server.yaml_filename: "{map}"
          conversation_manager.knowledge_files: ["knowledge/extra.json", "{map}"]

An argument given on the command line (``--set NAME=VALUE``, NAME without a dot) sets every target of its
``sets`` before the ``--set node.param=value`` overrides (the more specific wins); an argument not given
changes nothing (the nodes keep their own defaults). A value that names an existing file relative to the
current folder or to config/ (``maps/x.yaml``) becomes an absolute path: the nodes do not run in that
folder, and each resolves bare names under its own config/ subfolder. Arguments of included
profiles are arguments of the including one (a later definition of a name replaces an earlier one).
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
_PROFILE_KEYS = {"description", "include", "environment", "nodes", "overrides", "arguments"}
_ARGUMENT_KEYS = {"description", "sets"}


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
class ProfileArgument:
    """A named profile argument and the node parameters it sets."""
    name: str
    description: str
    sets: dict[str, Any]
    source: str = ""


@dataclass
class Profile:
    """A resolved profile: nodes in start order."""
    name: str
    path: Path
    description: str
    nodes: list[NodeSpec]
    arguments: dict[str, ProfileArgument] = field(default_factory=dict)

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
    """``--set node.param=value`` and ``--set argument=value`` strings -> {"node.param": value, "argument":
    value} (values parsed as YAML; an argument name has no dot)."""
    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        key = key.strip()
        node, dot, param = key.partition(".")
        if not sep or not key or (dot and (not node or not param)) or (not dot and not key.isidentifier()):
            raise ProfileError(f"--set '{item}' must look like node.parameter=value or argument=value")
        out[key] = _parse_value(value.strip())
    return out


def _arguments_from(data: Any, source: str) -> dict[str, ProfileArgument]:
    if not isinstance(data, dict):
        raise ProfileError(f"{source}: 'arguments' must map argument names to their description and sets")
    out = {}
    for name, entry in data.items():
        where = f"{source}: argument '{name}'"
        if not isinstance(name, str) or not name.isidentifier():
            raise ProfileError(f"{where}: a name must be a word without dots")
        if not isinstance(entry, dict) or set(entry) - _ARGUMENT_KEYS:
            raise ProfileError(f"{where}: needs a mapping with only {', '.join(sorted(_ARGUMENT_KEYS))}")
        sets = entry.get("sets")
        if not isinstance(sets, dict) or not sets:
            raise ProfileError(f"{where}: 'sets' must map node.parameter to a value (\"{{{name}}}\" for the argument)")
        for key in sets:
            node, _, param = str(key).partition(".")
            if not node or not param:
                raise ProfileError(f"{where}: target '{key}' must look like node.parameter")
        out[name] = ProfileArgument(name, " ".join(str(entry.get("description", "")).split()),
                                    copy.deepcopy(sets), source)
    return out


def _substitute(template: Any, name: str, value: Any) -> Any:
    """The template with "{name}" replaced by the value (a whole-string placeholder keeps the value's type)."""
    placeholder = "{" + name + "}"
    if isinstance(template, str):
        if template == placeholder:
            return value
        return template.replace(placeholder, str(value))
    if isinstance(template, list):
        return [_substitute(item, name, value) for item in template]
    if isinstance(template, dict):
        return {k: _substitute(v, name, value) for k, v in template.items()}
    return template


def _absolute_if_file(value: Any) -> Any:
    """A value naming an existing file relative to the current folder or to config/, as an absolute path."""
    if not isinstance(value, str) or not value or Path(value).is_absolute():
        return value
    for base in (Path.cwd(), config_dir()):
        if (base / value).is_file():
            return str((base / value).resolve())
    return value


def argument_overrides(arguments: dict[str, ProfileArgument], given: dict[str, Any],
                       profile: str = "profile") -> dict[str, Any]:
    """The node.param overrides of the given profile arguments; an unknown argument is an error."""
    out: dict[str, Any] = {}
    for name, value in given.items():
        if name not in arguments:
            raise ProfileError(f"--set {name}=...: {profile} has no argument '{name}' (arguments: "
                               f"{', '.join(sorted(arguments)) or 'none'}; a node parameter is node.parameter=value)")
        value = _absolute_if_file(value)
        for key, template in arguments[name].sets.items():
            out[key] = _substitute(copy.deepcopy(template), name, value)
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


def _load_file(path: Path, stack: tuple[Path, ...],
               arguments: Optional[dict[str, ProfileArgument]] = None) -> list[NodeSpec]:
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
        nodes.extend(_load_file(inc_path, stack + (path,), arguments))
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
    if arguments is not None and data.get("arguments") is not None:
        arguments.update(_arguments_from(data["arguments"], str(path)))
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
    arguments: dict[str, ProfileArgument] = {}
    nodes = _load_file(path.resolve(), (), arguments)
    names = {n.name for n in nodes}
    for argument in arguments.values():
        for key in argument.sets:
            if str(key).partition(".")[0] not in names:
                raise ProfileError(f"{argument.source}: argument '{argument.name}' sets '{key}', which names no "
                                   f"node of this profile")
    if overrides:
        given = {k: v for k, v in overrides.items() if "." not in str(k)}
        apply_overrides(nodes, argument_overrides(arguments, given, f"profile '{path.stem}'"), "argument")
        apply_overrides(nodes, {k: v for k, v in overrides.items() if "." in str(k)})
    names = [n.fqn for n in nodes]
    dupes = {n for n in names if names.count(n) > 1}
    if dupes:
        raise ProfileError(f"{path}: node names used twice: {sorted(dupes)}")
    nodes.sort(key=lambda n: n.order)
    description = (yaml.safe_load(path.read_text()) or {}).get("description", "")
    return Profile(name=path.stem, path=path, description=description, nodes=nodes, arguments=arguments)
