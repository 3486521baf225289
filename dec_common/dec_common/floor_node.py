"""A node's middleware floor: an empty rclpy lifecycle twin with the same subscriptions (topics, types, QoS)
whose callbacks do nothing, spun as every pepper-tour node is (DecExecutor, subscriptions inline). Its CPU
beside the node's, fed the same messages, is what rclpy and the DDS alone cost for those inputs; its RSS what
an rclpy process costs before any module code. Benchmarks read a node's subscriptions from the live graph
(:func:`node_subscriptions`) and start the twin in its own process (:func:`floor_command`).

Run: ``python -m dec_common.floor_node NAME SUBSCRIPTIONS_JSON`` (a list of [topic, type, reliable,
transient_local, depth]).
"""
from __future__ import annotations

import json
import sys
from typing import Any, Mapping, Optional, Sequence

#: the graph's own topics a twin leaves out (lifecycle events, parameters, action internals)
_SKIPPED_SUFFIXES = ("/transition_event", "/parameter_events")


def registry_depths(name: str) -> dict[str, int]:
    """History depth by fully qualified topic name (raw and compressed streams) of the topics the interface
    registry lists for node ``name`` (the graph does not carry the depth: DDS does not announce it)."""
    from dec_common.interfaces import CAMERA_TYPES, InterfaceRegistry, qualify
    from dec_common.qos import profile

    try:
        registry = InterfaceRegistry.load()
    except Exception:
        return {}
    out: dict[str, int] = {}
    for entry in registry.for_node(name):
        if entry.kind != "topic" or not entry.qos:
            continue
        depth = profile(entry.qos, entry.depth).depth
        for camera_type in CAMERA_TYPES:
            for compressed in (False, True) if entry.compressed else (False,):
                try:
                    out[qualify(registry.resolve(entry.logical, camera_type, compressed))] = depth
                except Exception:
                    continue
    return out


def node_subscriptions(node: Any, name: str, namespace: str = "/",
                       depths: Optional[Mapping[str, int]] = None) -> list[list]:
    """``name``'s subscriptions as the graph seen by ``node`` (an rclpy node) shows them:
    [topic, type, reliable, transient_local, depth] each. The depth comes from ``depths`` (by topic; the
    registry's, :func:`registry_depths`, when not given), else 10."""
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy

    try:
        topics = node.get_subscriber_names_and_types_by_node(name, namespace)
    except Exception:
        return []
    depths = registry_depths(name) if depths is None else depths
    subs = []
    for topic, types in topics:
        if "/_action/" in topic or topic.endswith(_SKIPPED_SUFFIXES) or topic == "/parameter_events":
            continue
        infos = [i for i in node.get_subscriptions_info_by_topic(topic) if i.node_name == name]
        qos = infos[0].qos_profile if infos else None
        subs.append([topic, types[0],
                     qos is None or qos.reliability == ReliabilityPolicy.RELIABLE,
                     qos is not None and qos.durability == DurabilityPolicy.TRANSIENT_LOCAL,
                     int(depths.get(topic) or (qos.depth if qos is not None and qos.depth else 10))])
    return subs


def floor_command(name: str, subscriptions: Sequence[Sequence]) -> list[str]:
    """The command line of a twin process named ``name`` with these subscriptions."""
    return [sys.executable, "-m", "dec_common.floor_node", name, json.dumps([list(s) for s in subscriptions])]


def floor_node(name: str, subscriptions: Sequence[Sequence]) -> None:
    """Spin an empty lifecycle node with the given subscriptions (configured and active) until interrupted."""
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    from dec_common.executor import DecExecutor
    from dec_common.messages import get_interface

    class FloorNode(LifecycleNode):
        def on_activate(self, state):
            self.subs = []
            for topic, type_name, reliable, transient, depth in subscriptions:
                qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=max(1, depth),
                                 reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
                                 durability=(DurabilityPolicy.TRANSIENT_LOCAL if transient
                                             else DurabilityPolicy.VOLATILE))
                self.subs.append(self.create_subscription(get_interface(type_name), topic, lambda m: None, qos))
            return TransitionCallbackReturn.SUCCESS

    rclpy.init()
    node = FloorNode(name)
    node.trigger_configure()
    node.trigger_activate()
    executor = DecExecutor()
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if len(args) != 2:
        print("usage: python -m dec_common.floor_node NAME SUBSCRIPTIONS_JSON", file=sys.stderr)
        return 2
    floor_node(args[0], json.loads(args[1]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
