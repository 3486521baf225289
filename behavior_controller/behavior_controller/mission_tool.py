"""Check, export and render missions without ROS:

    python -m behavior_controller.mission_tool check dec_tour              # load + validate, print the tree
    python -m behavior_controller.mission_tool export dec_tour -o out.xml  # Groot2 XML with TreeNodesModel
    python -m behavior_controller.mission_tool render dec_tour -o tree.png # an image of the tree
"""
from __future__ import annotations

import argparse
import sys
import time

from dec_common.paths import resolve_config_path

from .bt_node import TreeContext
from .library import DEC_LIBRARY
from .mission_loader import MissionError, MissionLoader, Registry
from .tree_view import render_ascii, render_image, to_groot_xml


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("command", choices=("check", "export", "render"))
    parser.add_argument("mission", help="a path, or a name under config/tour/")
    parser.add_argument("-o", "--output", help="output file (export: stdout when absent)")
    args = parser.parse_args(argv)
    registry = Registry(DEC_LIBRARY)
    try:
        path = resolve_config_path(args.mission, "tour", (".xml",))
        t0 = time.perf_counter()
        mission = MissionLoader(registry, TreeContext()).load(path)
    except (MissionError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    if args.command == "check":
        print(render_ascii(mission.root))
        print(f"ok: {path} ({len(mission.nodes())} nodes) in {(time.perf_counter() - t0) * 1000:.1f} ms")
    elif args.command == "export":
        xml = to_groot_xml(mission, registry)
        if args.output:
            open(args.output, "w", encoding="utf-8").write(xml + "\n")
        else:
            print(xml)
    else:
        out = render_image(mission.root, args.output or f"{mission.main_tree}.png")
        print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
