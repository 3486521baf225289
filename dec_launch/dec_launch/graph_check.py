"""Compare a running ROS graph with the interface registry (`dec graph check`).

Per registry entry: present, missing (its provider runs but the name is absent), type mismatch, or an
endpoint on a node the registry does not list for it; plus every name a registry node offers that the
registry does not know (unexpected extra). ``ground_truth_rows`` lists who subscribes to the simulator's
ground truth (sim/ topics) and fails where a module does. The comparison is ROS-free; ``snapshot`` reads a
live graph.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable, Optional

from dec_common.interfaces import InterfaceRegistry, qualify

from .graph import split_node_name

#: names every node has, relative to the node's own name
_NODE_PRIVATE = ("/change_state", "/get_state", "/get_available_states", "/get_available_transitions",
                 "/get_transition_graph", "/transition_event", "/describe_parameters", "/get_parameters",
                 "/get_parameter_types", "/list_parameters", "/set_parameters", "/set_parameters_atomically",
                 "/get_type_description")
_GLOBAL_INFRASTRUCTURE = ("/rosout", "/parameter_events")
FAILING = ("missing", "type mismatch", "unexpected extra", "missing node", "reads ground truth")
#: the simulator's ground truth, relative to the robot's namespace: for tests, recorders and the report only
GROUND_TRUTH = "sim/"


@dataclass
class Endpoints:
    """One name of the graph: its types and the nodes on each side (fully qualified node names)."""

    types: list[str]
    providers: set[str] = field(default_factory=set)   # publishers / servers
    users: set[str] = field(default_factory=set)       # subscribers / clients


@dataclass
class GraphSnapshot:
    nodes: set[str]
    topics: dict[str, Endpoints]
    services: dict[str, Endpoints]
    actions: dict[str, Endpoints]

    def of_kind(self, kind: str) -> dict[str, Endpoints]:
        return {"topic": self.topics, "service": self.services, "action": self.actions}[kind]


@dataclass
class Row:
    status: str
    kind: str
    name: str
    logical: str = ""
    detail: str = ""

    @property
    def failing(self) -> bool:
        return self.status in FAILING


def _node_fqn(name: str, namespace: str) -> str:
    return qualify(name, namespace)


def check(registry: InterfaceRegistry, graph: GraphSnapshot, namespace: str = "/",
          camera_type: str = "pepper", expected_nodes: Optional[Iterable[str]] = None) -> list[Row]:
    """Rows for every registry entry and every unexpected name under ``namespace``."""
    rows: list[Row] = []
    registry_nodes = {_node_fqn(n, namespace): n for n in registry.nodes}
    running = {registry_nodes[n] for n in graph.nodes if n in registry_nodes}
    for fqn in sorted(expected_nodes or ()):
        if fqn not in graph.nodes:
            rows.append(Row("missing node", "node", fqn, detail="in the profile but not in the graph"))
    known: set[tuple[str, str]] = set()
    for entry, name, itype in registry.expected(camera_type):
        full = qualify(name, namespace)
        known.add((entry.kind, full))
        found = graph.of_kind(entry.kind).get(full)
        if found is None:
            serving = [p for p in entry.providers if p in running]
            if serving and not entry.optional:
                rows.append(Row("missing", entry.kind, full, entry.logical,
                                f"{', '.join(serving)} runs but does not offer it"))
            elif serving:
                rows.append(Row("absent (optional)", entry.kind, full, entry.logical))
            else:
                rows.append(Row("not running", entry.kind, full, entry.logical,
                                f"provider: {', '.join(entry.providers) or 'outside the system'}"))
            continue
        if itype not in found.types:
            rows.append(Row("type mismatch", entry.kind, full, entry.logical,
                            f"expected {itype}, found {', '.join(found.types)}"))
            continue
        stray = [f"{side} {registry_nodes[n]}" for side, nodes, allowed in (
            ("provider", found.providers, entry.providers), ("user", found.users, entry.users))
            for n in sorted(nodes) if n in registry_nodes and registry_nodes[n] not in allowed]
        if stray:
            rows.append(Row("unexpected extra", entry.kind, full, entry.logical,
                            f"not in the registry: {', '.join(stray)}"))
        else:
            rows.append(Row("present", entry.kind, full, entry.logical))
    for kind in ("topic", "service", "action"):
        for full, found in sorted(graph.of_kind(kind).items()):
            if (kind, full) in known or _infrastructure(full, registry_nodes):
                continue
            owners = sorted(registry_nodes[n] for n in found.providers | found.users if n in registry_nodes)
            if owners and full.startswith(qualify("", namespace).rstrip("/") + "/"):
                rows.append(Row("unexpected extra", kind, full, detail=f"used by {', '.join(owners)}; "
                                "not in the registry"))
    return rows


def ground_truth_rows(registry: InterfaceRegistry, graph: GraphSnapshot, namespace: str = "/") -> list[Row]:
    """A row per topic under the namespace's ``sim/`` naming its subscribers: "reads ground truth" (failing)
    where one of them is a module (a node of the registry), "truth readers" where only other nodes listen
    (a test's probe, a bag recorder, the report), "no truth reader" where nobody does. The registry may
    list modules as users of sim/ topics for test profiles; a running tour must have none."""
    registry_nodes = {_node_fqn(n, namespace) for n in registry.nodes}
    prefix = qualify(GROUND_TRUTH, namespace)
    rows = []
    for name, found in sorted(graph.topics.items()):
        if not name.startswith(prefix):
            continue
        modules = sorted(n for n in found.users if n in registry_nodes)
        others = sorted(found.users - set(modules))
        if modules:
            rows.append(Row("reads ground truth", "topic", name, detail=f"subscribed by {', '.join(modules)}"
                            + (f" (and {', '.join(others)})" if others else "")))
        elif others:
            rows.append(Row("truth readers", "topic", name, detail=f"subscribed by {', '.join(others)}"))
        else:
            rows.append(Row("no truth reader", "topic", name))
    return rows


def _infrastructure(name: str, registry_nodes: dict[str, str]) -> bool:
    if name in _GLOBAL_INFRASTRUCTURE or name.endswith(tuple(_GLOBAL_INFRASTRUCTURE)):
        return True
    return any(name.startswith(node) and name[len(node):] in _NODE_PRIVATE for node in registry_nodes)


def format_rows(rows: list[Row], show_all: bool = False) -> str:
    """A table; rows that are neither failing nor present (nor a ground-truth check's) are shown with
    ``show_all``."""
    shown = [r for r in rows if show_all or r.status in ("present", "truth readers", "no truth reader", *FAILING)]
    width = max((len(r.name) for r in shown), default=10)
    lines = [f"{r.status:<18} {r.kind:<8} {r.name:<{width}}  {r.logical}{'  ' + r.detail if r.detail else ''}"
             .rstrip() for r in shown]
    failing = sum(r.failing for r in rows)
    present = sum(r.status == "present" for r in rows)
    lines.append(f"{present} present, {failing} mismatch{'es' if failing != 1 else ''}")
    return "\n".join(lines)


def snapshot(node) -> GraphSnapshot:
    """The live graph as seen by an rclpy node (call after discovery has settled)."""
    from rclpy.action import graph as action_graph

    nodes = {_node_fqn(n, ns) for n, ns in node.get_node_names_and_namespaces()}
    nodes.discard(_node_fqn(node.get_name(), node.get_namespace()))
    topics: dict[str, Endpoints] = {}
    for name, types in node.get_topic_names_and_types():
        if "/_action/" in name:
            continue
        ep = Endpoints(list(types))
        ep.providers = {_node_fqn(i.node_name, i.node_namespace) for i in node.get_publishers_info_by_topic(name)}
        ep.users = {_node_fqn(i.node_name, i.node_namespace) for i in node.get_subscriptions_info_by_topic(name)}
        topics[name] = ep
    services: dict[str, Endpoints] = {}
    actions: dict[str, Endpoints] = {}
    for fqn in nodes:
        name, ns = split_node_name(fqn)
        try:
            served = node.get_service_names_and_types_by_node(name, ns)
            used = node.get_client_names_and_types_by_node(name, ns)
            action_servers = action_graph.get_action_server_names_and_types_by_node(node, name, ns)
            action_clients = action_graph.get_action_client_names_and_types_by_node(node, name, ns)
        except Exception:   # the node left while we looked
            continue
        for table, entries, side in ((services, served, "providers"), (services, used, "users"),
                                     (actions, action_servers, "providers"), (actions, action_clients, "users")):
            for sname, types in entries:
                if "/_action/" in sname:
                    continue
                ep = table.setdefault(sname, Endpoints(list(types)))
                getattr(ep, side).add(fqn)
    return GraphSnapshot(nodes, topics, services, actions)
