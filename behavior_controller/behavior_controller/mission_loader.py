"""Load a BehaviorTree.CPP v4 mission (XML) into a tree of BtNodes: main_tree_to_execute, several
BehaviorTrees, SubTree with port remapping and _autoremap, include, TreeNodesModel, `<Action ID=..>` /
`<Condition ID=..>` and bare-tag leaves. Every error names the file, the line and the node path."""
from __future__ import annotations

import re
import xml.sax
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

from py_trees.common import Status

from .blackboard import Blackboard, PortError, convert, reference
from .bt_node import POSTCONDITIONS, PRECONDITIONS, BtNode, ControlNode, Port, TreeContext
from .controls import CONTROLS, Parallel, ParallelAll, threshold
from .decorators import BUILTIN_LEAVES, DECORATORS
from .scripting import ScriptError, parse

WRAPPER_TAGS = {"Action", "Condition", "Control", "Decorator"}
RESERVED_ATTRIBUTES = {"ID", "name", "_autoremap", "_description", "_uid", "_fullpath"}
CONDITION_ATTRIBUTES = set(PRECONDITIONS) | set(POSTCONDITIONS)
MAX_WAKE_UPS = 1000          # re-ticks in one tick_once (BT.CPP: unbounded)
_INT = re.compile(r"^[-+]?\d+$")
_REAL = re.compile(r"^[-+]?(\d+\.\d*|\.\d+|\d+)([eE][-+]?\d+)?$")


class MissionError(ValueError):
    """A mission that cannot be loaded; the message has file:line and the node path."""


@dataclass
class Element:
    tag: str
    attrs: dict[str, str]
    line: int
    file: Path
    children: list["Element"] = field(default_factory=list)

    @property
    def where(self) -> str:
        return f"{self.file}:{self.line}"


class _Builder(xml.sax.ContentHandler):
    def __init__(self, file: Path):
        super().__init__()
        self.file = file
        self.stack: list[Element] = []
        self.root: Optional[Element] = None
        self.locator = None

    def setDocumentLocator(self, locator):
        self.locator = locator

    def startElement(self, name, attrs):
        el = Element(name, {k: attrs[k] for k in attrs.getNames()}, self.locator.getLineNumber(), self.file)
        if self.stack:
            self.stack[-1].children.append(el)
        else:
            self.root = el
        self.stack.append(el)

    def endElement(self, name):
        self.stack.pop()


def parse_xml(path: Path) -> Element:
    builder = _Builder(path)
    try:
        xml.sax.parse(str(path), builder)
    except xml.sax.SAXParseException as exc:
        raise MissionError(f"{path}:{exc.getLineNumber()}: not well-formed XML: {exc.getMessage()}") from None
    except OSError as exc:
        raise MissionError(f"{path}: cannot read the mission: {exc}") from None
    return builder.root


def parse_xml_text(text: str, name: Path) -> Element:
    builder = _Builder(name)
    try:
        xml.sax.parseString(text.encode(), builder)
    except xml.sax.SAXParseException as exc:
        raise MissionError(f"{name}:{exc.getLineNumber()}: not well-formed XML: {exc.getMessage()}") from None
    return builder.root


@dataclass
class NodeSpec:
    """A node type the loader can build: its class, category and ports."""
    id: str
    cls: type
    category: str
    ports: dict[str, Port]


class Registry:
    """Node types by ID: the built-in controls, decorators and leaves, plus a library (DEC leaves)."""

    def __init__(self, library: Optional[dict[str, type]] = None):
        self.specs: dict[str, NodeSpec] = {}
        self.enums: dict[str, int] = {}
        for table in (CONTROLS, DECORATORS, BUILTIN_LEAVES):
            for name, cls in table.items():
                self.register(name, cls)
        for name, cls in (library or {}).items():
            self.register(name, cls)

    def register(self, name: str, cls: type, ports: Optional[dict[str, Port]] = None) -> None:
        self.specs[name] = NodeSpec(name, cls, cls.CATEGORY, dict(ports if ports is not None else cls.PORTS))

    def register_enum(self, name: str, value: int) -> None:
        """A scripting enum (BT.CPP's registerScriptingEnum): ``name`` reads as ``value`` in scripts,
        Switch cases and numeric ports."""
        self.enums[name] = int(value)

    def register_enums(self, enum_type) -> None:
        """Every member of a Python Enum / IntEnum (BT.CPP's registerScriptingEnums<T>)."""
        for member in enum_type:
            self.register_enum(member.name, int(member.value))


@dataclass
class Mission:
    """A loaded mission: the root node, its blackboard, the tree definitions and the files read."""
    root: BtNode
    blackboard: Blackboard
    main_tree: str
    trees: dict[str, Element]
    model: dict[str, dict[str, Port]]
    files: list[Path]

    def nodes(self):
        return list(self.root.iterate())

    # ------------------------------------------------------------------ BT.CPP's Tree
    def tick_exactly_once(self) -> Status:
        """One tick of the root, no wake-up re-tick (BT.CPP's tickExactlyOnce)."""
        context = self.root.context
        context.wake_up = False
        status = self.root.execute_tick()
        if status is Status.SUCCESS or status is Status.FAILURE:
            self.root.reset_status()
        return status

    def tick_once(self) -> Status:
        """BT.CPP's tickOnce: the root is ticked again at once while it is RUNNING and a node asked for a
        wake-up (a Retry over a failing child, an AsyncSequence...), at most MAX_WAKE_UPS times; a root
        that completed is reset to IDLE."""
        context = self.root.context
        context.wake_up = False
        status = self.root.execute_tick()
        again = 0
        while status is Status.RUNNING and context.wake_up and again < MAX_WAKE_UPS:
            context.wake_up = False
            status = self.root.execute_tick()
            again += 1
        if status is Status.SUCCESS or status is Status.FAILURE:
            self.root.reset_status()
        return status

    def tick_while_running(self, max_ticks: int = 100_000, between=None) -> Status:
        """BT.CPP's tickWhileRunning (``between()`` runs between ticks instead of sleeping)."""
        status = self.tick_once()
        ticks = 1
        while status is Status.RUNNING and ticks < max_ticks:
            if between is not None:
                between()
            status = self.tick_once()
            ticks += 1
        return status

    def halt_tree(self) -> None:
        self.root.halt()


def _model_ports(el: Element, kinds: dict[str, type]) -> dict[str, Port]:
    ports = {}
    for p in el.children:
        if p.tag not in ("input_port", "output_port", "inout_port"):
            continue
        direction = p.tag.split("_")[0]
        declared = p.attrs.get("type", "")
        kind = (kinds.get(declared, str) if declared else object) if direction == "input" else object
        default = p.attrs.get("default")
        ports[p.attrs.get("name", "")] = Port(direction, kind, default, p.attrs.get("description", ""))
    return ports


TYPE_NAMES = {"int": int, "unsigned": int, "long": int, "double": float, "float": float, "bool": bool,
              "std::string": str, "string": str}


class MissionLoader:
    """``load(path)`` reads a mission and its includes, checks it against the registry and the
    TreeNodesModel, and builds the tree (a fresh blackboard per tree instance)."""

    def __init__(self, registry: Registry, context: Optional[TreeContext] = None):
        self.registry = registry
        self.context = context or TreeContext()

    def load_text(self, text: str, main_tree: str = "", name: str = "<text>") -> Mission:
        """A mission from a string (BT.CPP's createTreeFromText); includes are relative to the cwd."""
        self._text = text
        try:
            return self.load(Path(name), main_tree)
        finally:
            self._text = None

    def load(self, path: str | Path, main_tree: str = "") -> Mission:
        path = Path(path)
        trees: dict[str, Element] = {}
        model: dict[str, dict[str, Port]] = {}
        files: list[Path] = []
        self._unnamed = 0
        main = self._read(path, trees, model, files, set())
        for tree_id, el in trees.items():
            if tree_id in self.registry.specs:
                raise MissionError(f"{el.where}: BehaviorTree ID '{tree_id}' is the ID of a registered node; "
                                   f"a tree needs a name of its own")
        main = main_tree or main
        if not main:
            if len(trees) == 1:
                main = next(iter(trees))
            else:
                raise MissionError(f"{path}: several BehaviorTrees and no main_tree_to_execute "
                                   f"(trees: {', '.join(sorted(trees))})")
        if main not in trees:
            raise MissionError(f"{path}: main_tree_to_execute '{main}' is not defined "
                               f"(trees: {', '.join(sorted(trees)) or 'none'})")
        self._model = model
        self._trees = trees
        self.context.enums = dict(self.registry.enums)
        blackboard = Blackboard()
        root = self._build_tree(main, blackboard, main, [main])
        return Mission(root, blackboard, main, trees, model, files)

    # ------------------------------------------------------------------ reading
    def _read(self, path: Path, trees: dict, model: dict, files: list, seen: set) -> str:
        resolved = path.resolve()
        if resolved in seen:
            raise MissionError(f"{path}: included twice (an include cycle?)")
        seen.add(resolved)
        files.append(path)
        text = getattr(self, "_text", None)
        if text is not None and not files[:-1]:
            root = parse_xml_text(text, path)
        else:
            root = parse_xml(path)
        if root.tag != "root":
            raise MissionError(f"{root.where}: the document element must be <root>, got <{root.tag}>")
        fmt = root.attrs.get("BTCPP_format", "4")
        if fmt != "4":
            raise MissionError(f"{root.where}: BTCPP_format=\"{fmt}\" is not supported (only 4)")
        for el in root.children:
            if el.tag == "include":
                inc = el.attrs.get("path")
                if not inc:
                    raise MissionError(f"{el.where}: <include> needs a path")
                target = (path.parent / inc) if not Path(inc).is_absolute() else Path(inc)
                if not target.is_file():
                    raise MissionError(f"{el.where}: included file {target} does not exist")
                self._read(target, trees, model, files, seen)
            elif el.tag == "BehaviorTree":
                tree_id = el.attrs.get("ID")
                if not tree_id:                    # BT.CPP names it
                    tree_id = f"BehaviorTree_{self._unnamed}"
                    self._unnamed += 1
                if tree_id in trees:
                    raise MissionError(f"{el.where}: BehaviorTree '{tree_id}' is defined twice "
                                       f"(also at {trees[tree_id].where})")
                if len(el.children) != 1:
                    raise MissionError(f"{el.where}: BehaviorTree '{tree_id}' must have exactly one root node, "
                                       f"has {len(el.children)}")
                trees[tree_id] = el
            elif el.tag == "TreeNodesModel":
                for node in el.children:
                    model[node.attrs.get("ID", "")] = _model_ports(node, TYPE_NAMES)
        return root.attrs.get("main_tree_to_execute", "")

    # ------------------------------------------------------------------ building
    def _build_tree(self, tree_id: str, blackboard: Blackboard, path: str, stack: list[str]) -> BtNode:
        el = self._trees[tree_id]
        return self._build(el.children[0], blackboard, path, stack)

    def _build(self, el: Element, blackboard: Blackboard, parent_path: str, stack: list[str]) -> BtNode:
        node_id = el.attrs.get("ID") if el.tag in WRAPPER_TAGS else el.tag
        if el.tag in WRAPPER_TAGS and not node_id:
            raise MissionError(f"{el.where}: <{el.tag}> needs an ID ({parent_path})")
        label = el.attrs.get("name") or (el.attrs.get("ID", node_id) if node_id == "SubTree" else node_id)
        path = f"{parent_path}/{label}"
        if node_id == "SubTree":
            return self._build_subtree(el, blackboard, path, stack)
        spec = self.registry.specs.get(node_id)
        if spec is None:
            known = ", ".join(sorted(self.registry.specs))
            raise MissionError(f"{el.where}: unknown node ID '{node_id}' at {path} (known: {known})")
        ports = dict(spec.ports)
        for name, port in self._model.get(node_id, {}).items():      # the model's defaults win
            base = ports.get(name)
            ports[name] = Port(port.direction, base.kind if base else port.kind,
                               port.default if port.default is not None else (base.default if base else None),
                               port.description or (base.description if base else ""))
        attrs, conditions = self._split_attributes(el, path)
        for key in attrs:
            if key not in ports:
                raise MissionError(f"{el.where}: {path}: '{node_id}' has no port '{key}' "
                                   f"(ports: {', '.join(sorted(ports)) or 'none'})")
            if attrs[key].strip() in ("{=}", "="):             # BT.CPP: the entry named like the port
                attrs[key] = "{" + key + "}"
        for name, port in ports.items():
            if port.required and name not in attrs:
                raise MissionError(f"{el.where}: {path}: required port '{name}' of '{node_id}' is missing")
            raw = attrs.get(name)
            if raw is not None and port.direction == "input" and reference(raw) is None:
                try:
                    convert(raw, port.kind, name, self.registry.enums)
                except PortError as exc:
                    raise MissionError(f"{el.where}: {path}: bad value for port {exc}") from None
            if raw is not None and port.direction == "output" and reference(raw) is None:
                raise MissionError(f"{el.where}: {path}: output port '{name}' must be a {{key}}, got {raw!r}")
        is_parent = issubclass(spec.cls, ControlNode)
        if not is_parent and el.children:
            raise MissionError(f"{el.where}: {path}: '{node_id}' is a leaf and cannot have children")
        if is_parent:
            lo, hi = spec.cls.MIN_CHILDREN, spec.cls.MAX_CHILDREN
            if not lo <= len(el.children) <= hi:
                count = f"exactly {lo}" if lo == hi else f"{lo} to {hi}" if hi < 10_000 else f"at least {lo}"
                raise MissionError(f"{el.where}: {path}: '{node_id}' needs {count} children, has {len(el.children)}")
        if issubclass(spec.cls, (Parallel, ParallelAll)):
            self._check_thresholds(el, path, attrs, ports, len(el.children))
        try:
            node = spec.cls(label, attributes=attrs, blackboard=blackboard, context=self.context, ports=ports,
                            path=path)
        except (ValueError, TypeError) as exc:
            raise MissionError(f"{el.where}: {path}: {exc}") from None
        node.line = el.line
        node.node_id = node_id
        node.conditions = conditions
        for raw in attrs.values():
            key = reference(raw)
            if key is not None:
                blackboard.declare(key)
        names = set()
        for child in el.children:
            if child.tag == "SubTree" and child.attrs.get("name"):
                if child.attrs["name"] in names:
                    raise MissionError(f"{child.where}: {path}: two SubTrees named '{child.attrs['name']}' "
                                       f"under the same parent")
                names.add(child.attrs["name"])
            node.add_child(self._build(child, blackboard, path, stack))
        return node

    def _split_attributes(self, el: Element, path: str) -> tuple[dict[str, str], dict]:
        """Port attributes, and the pre/post-condition scripts compiled once."""
        attrs, conditions = {}, {}
        for key, value in el.attrs.items():
            if key in RESERVED_ATTRIBUTES:
                continue
            if key in CONDITION_ATTRIBUTES:
                try:
                    conditions[key] = parse(value, self.registry.enums)
                except ScriptError as exc:
                    raise MissionError(f"{el.where}: {path}: {key}: {exc}") from None
            elif key.startswith("_"):          # BT.CPP keeps other _attributes for the user, unread
                continue
            else:
                attrs[key] = value
        return attrs, conditions

    @staticmethod
    def _check_thresholds(el: Element, path: str, attrs: dict, ports: dict, n: int) -> None:
        for name in ("success_count", "failure_count", "max_failures"):
            if name not in ports:
                continue
            raw = attrs.get(name, ports[name].default)
            if reference(raw) is None and threshold(int(float(raw)), n) > n:
                raise MissionError(f"{el.where}: {path}: {name}={raw} needs more than its {n} children")

    def _build_subtree(self, el: Element, blackboard: Blackboard, path: str, stack: list[str]) -> BtNode:
        tree_id = el.attrs.get("ID")
        if not tree_id:
            raise MissionError(f"{el.where}: <SubTree> needs an ID ({path})")
        if tree_id not in self._trees:
            raise MissionError(f"{el.where}: {path}: SubTree '{tree_id}' is not defined "
                               f"(trees: {', '.join(sorted(self._trees))})")
        if tree_id in stack:
            raise MissionError(f"{el.where}: {path}: SubTree '{tree_id}' includes itself ({' -> '.join(stack)})")
        autoremap = convert(el.attrs.get("_autoremap", "false"), bool, "_autoremap")
        remap, conditions = self._split_attributes(el, path)
        model = self._model.get(tree_id, {})
        for name, port in model.items():                  # the model's defaults for ports not given
            if name not in remap and port.default is not None:
                remap[name] = port.default
        scope = Blackboard(blackboard, {}, autoremap)
        for name, raw in remap.items():
            if raw.strip() in ("{=}", "="):
                raw = remap[name] = "{" + name + "}"
            if reference(raw) is not None:
                scope.remap[name] = raw
                blackboard.declare(reference(raw))
            else:                                          # a literal: an entry of the SubTree's own
                scope._entries[name] = self._literal(raw, model.get(name), el, path, name)
        node = SubTreeNode(el.attrs.get("name") or tree_id, attributes=remap, blackboard=scope,
                           context=self.context, ports={}, path=path)
        node.line, node.node_id, node.tree_id = el.line, "SubTree", tree_id
        node.conditions = conditions
        node.condition_blackboard = blackboard             # its scripts run on the parent's blackboard
        node.add_child(self._build_tree(tree_id, scope, path, stack + [tree_id]))
        return node

    def _literal(self, raw: str, port: Optional[Port], el: Element, path: str, name: str):
        """A SubTree literal keeps its type: the model's port type, else a number where it reads as one."""
        if port is not None and port.kind is not str and port.direction == "input":
            try:
                return convert(raw, port.kind, name, self.registry.enums)
            except PortError as exc:
                raise MissionError(f"{el.where}: {path}: bad value for port {exc}") from None
        text = raw.strip()
        if port is None or port.kind is not str:
            if _INT.match(text):
                return int(text)
            if _REAL.match(text):
                return float(text)
        return raw


class SubTreeNode(ControlNode):
    """A SubTree instance: its own blackboard scope around the referenced tree's root."""
    CATEGORY = "subtree"
    MIN_CHILDREN = MAX_CHILDREN = 1

    def update(self):
        status = self.children[0].execute_tick()
        if status is Status.SUCCESS or status is Status.FAILURE:
            self.children[0].reset_status()
        return status
