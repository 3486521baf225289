"""Views of a loaded mission: an ASCII tree with statuses (verbose mode), Groot2-compatible XML with its
TreeNodesModel, and a rendered image (matplotlib)."""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from py_trees.common import Status

from .bt_node import BtNode
from .mission_loader import Mission, Registry, SubTreeNode

MARKS = {Status.SUCCESS: "+", Status.FAILURE: "x", Status.RUNNING: "*", Status.INVALID: " "}
COLOURS = {Status.SUCCESS: "#8fd18f", Status.FAILURE: "#f08a8a", Status.RUNNING: "#f5d76e", Status.INVALID: "#e6e6e6"}
TYPE_NAMES = {int: "int", float: "double", bool: "bool", str: "std::string", list: "std::vector<int>", object: ""}


def render_ascii(root: BtNode) -> str:
    """One line per node: [status mark] name (ID)."""
    lines = []

    def walk(node: BtNode, depth: int) -> None:
        node_id = getattr(node, "node_id", type(node).__name__)
        label = node.name if node.name == node_id else f"{node.name} ({node_id})"
        if isinstance(node, SubTreeNode):
            label = f"{node.name} (SubTree {node.tree_id})"
        lines.append(f"[{MARKS.get(node.status, '?')}] {'  ' * depth}{label}")
        for child in getattr(node, "children", []):
            walk(child, depth + 1)

    walk(root, 0)
    return "\n".join(lines)


def _model_element(registry: Registry, used: set[str]) -> ET.Element:
    model = ET.Element("TreeNodesModel")
    for node_id in sorted(used):
        spec = registry.specs.get(node_id)
        if spec is None or spec.cls.__module__.endswith((".controls", ".decorators")):
            continue
        tag = {"condition": "Condition", "control": "Control", "decorator": "Decorator"}.get(spec.category, "Action")
        el = ET.SubElement(model, tag, ID=node_id)
        for name, port in spec.ports.items():
            attrs = {"name": name}
            if TYPE_NAMES.get(port.kind):
                attrs["type"] = TYPE_NAMES[port.kind]
            if port.default is not None:
                attrs["default"] = str(port.default)
            ET.SubElement(el, f"{port.direction}_port", attrs).text = port.description or None
    return model


def to_groot_xml(mission: Mission, registry: Registry) -> str:
    """The mission as BT.CPP v4 XML (every BehaviorTree, with a TreeNodesModel of the custom nodes used)."""
    root = ET.Element("root", BTCPP_format="4", main_tree_to_execute=mission.main_tree)
    used: set[str] = set()

    def copy(el, parent):
        out = ET.SubElement(parent, el.tag, el.attrs)
        used.add(el.attrs.get("ID", el.tag) if el.tag in ("Action", "Condition", "Control", "Decorator") else el.tag)
        for child in el.children:
            copy(child, out)

    for tree_id, tree in mission.trees.items():
        bt = ET.SubElement(root, "BehaviorTree", ID=tree_id)
        for child in tree.children:
            copy(child, bt)
    root.append(_model_element(registry, used))
    ET.indent(root)
    return ET.tostring(root, encoding="unicode")


def render_image(root: BtNode, path: str | Path, dpi: int = 110) -> Path:
    """Draw the tree (boxes coloured by status) to a PNG/SVG file with matplotlib."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    positions, edges, labels, colours = {}, [], {}, {}
    leaf_x = [0]

    def place(node: BtNode, depth: int) -> float:
        kids = getattr(node, "children", [])
        if kids:
            xs = [place(child, depth + 1) for child in kids]
            for child in kids:
                edges.append((id(node), id(child)))
            x = sum(xs) / len(xs)
        else:
            x = leaf_x[0]
            leaf_x[0] += 1
        positions[id(node)] = (x, -depth)
        node_id = getattr(node, "node_id", type(node).__name__)
        labels[id(node)] = node.name if node.name == node_id else f"{node.name}\n({node_id})"
        colours[id(node)] = COLOURS.get(node.status, "#ffffff")
        return x

    place(root, 0)
    width = max(6.0, leaf_x[0] * 1.3)
    depth = max(-y for _, y in positions.values()) + 1
    fig, ax = plt.subplots(figsize=(width, depth * 1.1 + 1))
    for a, b in edges:
        (x0, y0), (x1, y1) = positions[a], positions[b]
        ax.plot([x0, x1], [y0, y1], color="#777777", linewidth=0.8, zorder=1)
    for key, (x, y) in positions.items():
        ax.text(x, y, labels[key], ha="center", va="center", fontsize=6, zorder=2,
                bbox=dict(boxstyle="round,pad=0.3", facecolor=colours[key], edgecolor="#444444"))
    ax.set_axis_off()
    ax.set_xlim(-1, leaf_x[0])
    ax.set_ylim(-depth, 1)
    path = Path(path)
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return path
