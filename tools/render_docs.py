#!/usr/bin/env python3
"""Render docs/interfaces.md and docs/system_map.png from the interface registry (config/interfaces.yaml).

    ./dec python tools/render_docs.py          # rewrite both
    ./dec python tools/render_docs.py --check  # exit 1 when docs/interfaces.md is out of date

tests/test_docs.py keeps the Markdown in sync with the registry.
"""
from __future__ import annotations

import argparse
import sys
from collections import defaultdict
from pathlib import Path

from dec_common.interfaces import Interface, InterfaceRegistry

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
KIND_TITLES = {"topic": "Topics", "service": "Services", "action": "Actions"}
#: rows of the system map, top to bottom
LAYERS = (
    ("mission", ("behavior_controller",)),
    ("understanding", ("conversation_manager", "speech_event", "face_detection", "person_detection",
                       "saliency_node", "attention_visualization")),
    ("acting", ("text_to_speech", "gesture_execution", "animate_behavior", "overt_attention", "navigator",
                "localization", "map_server")),
    ("robot", ("naoqi_bridge",)),
)


def _names(entry: Interface) -> str:
    if not entry.camera_specific:
        name = f"`{entry.names['']}`"
    else:
        name = "<br>".join(f"{camera}: `{n}`" for camera, n in entry.names.items())
    if entry.compressed:
        name += f" (+ `{entry.compressed}`)"
    return name


def render_markdown(registry: InterfaceRegistry) -> str:
    """The interface table, one section per kind, in registry order."""
    lines = [
        "# Interfaces",
        "",
        "Generated from `config/interfaces.yaml` by `tools/render_docs.py`; do not edit by hand.",
        "",
        "Every name is relative: a node started in a namespace (`--ros-args -r __ns:=/pepper1`) finds its",
        "robot's graph under it. Camera topics depend on the node's `camera_type` parameter. A node renames an",
        "entry with its `interface_overrides` parameter (`logical=ros/name`); ROS remapping applies on top.",
        "`./dec graph check` compares a running system with this table.",
        "",
        "## Nodes",
        "",
        "| node | package | what it does |",
        "|---|---|---|",
    ]
    for name, details in registry.nodes.items():
        lines.append(f"| {name} | {details.get('package', '')} | {details.get('description', '')} |")
    for kind, title in KIND_TITLES.items():
        provider, user = ("publishers", "subscribers") if kind == "topic" else ("server", "clients")
        lines += ["", f"## {title}", ""]
        header = f"| logical name | ROS name | type | {'QoS | ' if kind == 'topic' else ''}{provider} | {user} | " \
                 "what it carries |"
        lines += [header, "|" + "---|" * (header.count("|") - 1)]
        for entry in registry.interfaces.values():
            if entry.kind != kind:
                continue
            qos = ""
            if kind == "topic":
                qos = f"{entry.qos}{f' (depth {entry.depth})' if entry.depth else ''} | "
            optional = " (optional)" if entry.optional else ""
            lines.append(f"| {entry.logical} | {_names(entry)} | `{entry.type}` | {qos}"
                         f"{', '.join(entry.providers) or '(outside)'} | {', '.join(entry.users) or '-'} | "
                         f"{entry.description}{optional} |")
    return "\n".join(lines) + "\n"


def edges(registry: InterfaceRegistry) -> dict[tuple[str, str, str], list[str]]:
    """(from, to, 'data'|'call') -> logical names: data flows from publisher to subscriber; calls go from
    client to server."""
    out: dict[tuple[str, str, str], list[str]] = defaultdict(list)
    for entry in registry.interfaces.values():
        for provider in entry.providers:
            for user in entry.users:
                if provider == user:
                    continue
                key = (provider, user, "data") if entry.kind == "topic" else (user, provider, "call")
                out[key].append(entry.logical)
    return out


def render_map(registry: InterfaceRegistry, path: Path) -> None:
    """The system map: nodes in layers, blue arrows for data (topics), orange for calls."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyArrowPatch

    positions = {}
    for row, (_, names) in enumerate(LAYERS):
        for col, name in enumerate(names):
            positions[name] = ((col + 0.5) / len(names), 1.0 - row / (len(LAYERS) - 1))
    fig, ax = plt.subplots(figsize=(16, 9), dpi=100)
    ax.set_xlim(-0.05, 1.05)
    ax.set_ylim(-0.12, 1.12)
    ax.axis("off")
    colours = {"data": "#1f77b4", "call": "#ff7f0e"}
    for (src, dst, style), names in sorted(edges(registry).items()):
        if src not in positions or dst not in positions:
            continue
        curve = 0.15 if style == "call" else -0.15
        ax.add_patch(FancyArrowPatch(positions[src], positions[dst], arrowstyle="-|>", mutation_scale=14,
                                     color=colours[style], alpha=0.55, lw=0.8 + 0.4 * len(names),
                                     connectionstyle=f"arc3,rad={curve}", shrinkA=28, shrinkB=28))
    for name, (x, y) in positions.items():
        package = registry.nodes.get(name, {}).get("package", "")
        ax.text(x, y, f"{name}\n({package})", ha="center", va="center", fontsize=9,
                bbox={"boxstyle": "round,pad=0.5", "fc": "#f4f4f4", "ec": "#333333"})
    for row, (label, _) in enumerate(LAYERS):
        ax.text(-0.04, 1.0 - row / (len(LAYERS) - 1), label, rotation=90, va="center", fontsize=10,
                color="#666666")
    ax.plot([], [], color=colours["data"], label="topic: data flows publisher -> subscriber")
    ax.plot([], [], color=colours["call"], label="service / action: client -> server")
    ax.legend(loc="lower right", fontsize=9, frameon=False)
    ax.set_title("pepper-tour: who talks to whom (from config/interfaces.yaml)")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="only check that docs/interfaces.md is current")
    args = parser.parse_args(argv)
    registry = InterfaceRegistry.load(ROOT / "config" / "interfaces.yaml")
    text = render_markdown(registry)
    target = DOCS / "interfaces.md"
    if args.check:
        if not target.is_file() or target.read_text() != text:
            print(f"{target} is out of date: run ./dec python tools/render_docs.py", file=sys.stderr)
            return 1
        return 0
    DOCS.mkdir(exist_ok=True)
    target.write_text(text)
    render_map(registry, DOCS / "system_map.png")
    print(f"wrote {target} and {DOCS / 'system_map.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
