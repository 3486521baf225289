"""A node's middleware floor: an empty rclpy lifecycle twin with the same subscriptions (topics, types, QoS)
whose callbacks do nothing, spun as every pepper-tour node is (DecExecutor, subscriptions inline), and, for
a node that publishes, the same publications: a pre-built message of each topic's type and size (a sample
taken from the live topic) published on a timer at the topic's rate. Its CPU beside the node's is what
rclpy and the DDS alone cost for those inputs and outputs; its RSS what an rclpy process costs before any
module code. Benchmarks read a node's endpoints from the live graph (:func:`node_subscriptions`,
:func:`node_publications`), sample the published topics (:class:`TopicSampler`) and start the twin in its
own process (:func:`floor_command`).

A twin publishes under :data:`MIRROR` (``/floor_mirror/camera/...``), never on the real topic: the real
nodes must not receive its stale samples. Twins of the nodes that subscribe to a mirrored topic subscribe
to the mirror instead (:func:`mirrored`), so a publishing twin has as many readers as the node it mirrors
and the real node does not pay for delivering to the twins.

Run: ``python -m dec_common.floor_node NAME SUBSCRIPTIONS_JSON [PUBLICATIONS_JSON]`` (subscriptions: a list
of [topic, type, reliable, transient_local, depth]; publications: the same plus [rate_hz, sample_file],
sample_file holding one serialized message; the topics as given, mirrored by the caller).
"""
from __future__ import annotations

import json
import sys
import threading
import time
from typing import Any, Mapping, Optional, Sequence

#: the graph's own topics a twin leaves out (lifecycle events, parameters, logging, action internals)
_SKIPPED_SUFFIXES = ("/transition_event", "/parameter_events")
_SKIPPED_TOPICS = ("/parameter_events", "/rosout")
#: the namespace twins publish in (and their subscribers read from) instead of the real topics
MIRROR = "/floor_mirror"


def mirrored(topic: str) -> str:
    """The name a twin uses for ``topic``."""
    return MIRROR + topic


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


def _skipped(topic: str) -> bool:
    return "/_action/" in topic or topic.endswith(_SKIPPED_SUFFIXES) or topic in _SKIPPED_TOPICS \
        or topic.startswith(MIRROR + "/")


def _endpoints(node: Any, name: str, namespace: str, depths: Optional[Mapping[str, int]],
               publishers: bool) -> list[list]:
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy

    try:
        topics = (node.get_publisher_names_and_types_by_node if publishers
                  else node.get_subscriber_names_and_types_by_node)(name, namespace)
    except Exception:
        return []
    depths = registry_depths(name) if depths is None else depths
    out = []
    for topic, types in topics:
        if _skipped(topic):
            continue
        infos = (node.get_publishers_info_by_topic if publishers else node.get_subscriptions_info_by_topic)(topic)
        infos = [i for i in infos if i.node_name == name]
        qos = infos[0].qos_profile if infos else None
        out.append([topic, types[0],
                    qos is None or qos.reliability == ReliabilityPolicy.RELIABLE,
                    qos is not None and qos.durability == DurabilityPolicy.TRANSIENT_LOCAL,
                    int(depths.get(topic) or (qos.depth if qos is not None and qos.depth else 10))])
    return out


def node_subscriptions(node: Any, name: str, namespace: str = "/",
                       depths: Optional[Mapping[str, int]] = None) -> list[list]:
    """``name``'s subscriptions as the graph seen by ``node`` (an rclpy node) shows them:
    [topic, type, reliable, transient_local, depth] each. The depth comes from ``depths`` (by topic; the
    registry's, :func:`registry_depths`, when not given), else 10."""
    return _endpoints(node, name, namespace, depths, publishers=False)


def node_publications(node: Any, name: str, namespace: str = "/",
                      depths: Optional[Mapping[str, int]] = None) -> list[list]:
    """``name``'s publishers, as :func:`node_subscriptions` gives its subscriptions."""
    return _endpoints(node, name, namespace, depths, publishers=True)


class TopicSampler:
    """Rates and one serialized sample of topics, read by raw subscriptions on ``node`` (an rclpy node that
    some executor spins). ``topics``: [topic, type, reliable, transient_local, ...] of their publishers; a
    latched topic (transient local) is read reliably and with that durability, so its sample arrives."""

    def __init__(self, node: Any, topics: Sequence[Sequence]):
        from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

        from dec_common.messages import get_interface

        self._node, self._lock = node, threading.Lock()
        self.samples: dict[str, bytes] = {}
        self._counts: dict[str, int] = {}
        self._subs = []
        self._since = time.monotonic()
        self._sequence: dict[str, list] = {}     # topic -> [first, last, one writer] publication numbers
        for topic, type_name, _reliable, transient, *_ in topics:
            qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=50,
                             reliability=ReliabilityPolicy.RELIABLE if transient else ReliabilityPolicy.BEST_EFFORT,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL if transient else DurabilityPolicy.VOLATILE)
            self._counts[topic] = 0
            self._subs.append(node.create_subscription(
                get_interface(type_name), topic, lambda data, info, t=topic: self._received(t, data, info), qos,
                raw=True))

    def _received(self, topic: str, data: bytes, info: Mapping[str, Any]) -> None:
        seq = info.get("publication_sequence_number") if isinstance(info, Mapping) else None
        with self._lock:
            self.samples[topic] = data
            self._counts[topic] += 1
            if seq is None:
                return
            entry = self._sequence.setdefault(topic, [seq, seq, True])
            entry[2] = entry[2] and seq >= entry[1]      # numbers going back: several writers
            entry[1] = max(entry[1], seq)

    def restart(self) -> None:
        """Count from now (the samples stay): call once discovery is done and latched samples are in."""
        with self._lock:
            self._counts = dict.fromkeys(self._counts, 0)
            self._sequence = {}
            self._since = time.monotonic()

    def rates(self) -> dict[str, float]:
        """Messages per second of each topic since :meth:`restart` (every publisher of it together). With
        one writer its publication numbers count what a busy reader dropped too (its history overwritten)."""
        with self._lock:
            elapsed = max(time.monotonic() - self._since, 1e-3)
            out = {}
            for topic, count in self._counts.items():
                first, last, one_writer = self._sequence.get(topic, (0, 0, False))
                out[topic] = max(count, last - first + 1 if one_writer and count else 0) / elapsed
            return out

    def close(self) -> None:
        for sub in self._subs:
            self._node.destroy_subscription(sub)
        self._subs = []


def floor_command(name: str, subscriptions: Sequence[Sequence],
                  publications: Sequence[Sequence] = ()) -> list[str]:
    """The command line of a twin process named ``name`` with these subscriptions and publications."""
    command = [sys.executable, "-m", "dec_common.floor_node", name, json.dumps([list(s) for s in subscriptions])]
    if publications:
        command.append(json.dumps([list(p) for p in publications]))
    return command


def floor_node(name: str, subscriptions: Sequence[Sequence], publications: Sequence[Sequence] = ()) -> None:
    """Spin an empty lifecycle node with the given subscriptions and publications (configured and active)
    until interrupted."""
    from pathlib import Path

    import rclpy
    from rclpy._rclpy_pybind11 import RCLError
    from rclpy.exceptions import InvalidHandle
    from rclpy.executors import ExternalShutdownException
    from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
    from rclpy.serialization import deserialize_message

    from dec_common.executor import DecExecutor
    from dec_common.messages import get_interface

    def qos(reliable: bool, transient: bool, depth: int) -> QoSProfile:
        return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=max(1, depth),
                          reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL if transient else DurabilityPolicy.VOLATILE)

    def send(pub: Any, msg: Any) -> None:
        try:
            pub.publish(msg)
        except (RCLError, InvalidHandle):
            if rclpy.ok():
                raise        # not the shutdown (Ctrl-C or terminate) racing a timer

    class FloorNode(LifecycleNode):
        def on_configure(self, state):
            self._twin_pubs, self._twin_timers = [], []
            for topic, type_name, reliable, transient, depth, rate, sample_file in publications:
                kind = get_interface(type_name)
                # a message object, as the node publishes one: rclpy converts and serializes it each time
                msg = deserialize_message(Path(sample_file).read_bytes(), kind)
                pub = self.create_publisher(kind, topic, qos(reliable, transient, depth))
                self._twin_pubs.append((pub, msg, transient))
                if rate > 0:
                    self._twin_timers.append(self.create_timer(1.0 / rate, lambda p=pub, m=msg: send(p, m),
                                                               autostart=False))
            return TransitionCallbackReturn.SUCCESS

        def on_activate(self, state):
            self._twin_subs = [self.create_subscription(get_interface(type_name), topic, lambda m: None,
                                                        qos(reliable, transient, depth))
                               for topic, type_name, reliable, transient, depth in subscriptions]
            for pub, msg, transient in self._twin_pubs:
                if transient:
                    pub.publish(msg)     # the latched sample, once
            for timer in self._twin_timers:
                timer.reset()
            return TransitionCallbackReturn.SUCCESS

    rclpy.init()
    node, executor = None, DecExecutor()
    try:
        node = FloorNode(name)
        node.trigger_configure()
        node.trigger_activate()
        executor.add_node(node)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RCLError:
        if rclpy.ok():
            raise            # a terminate while the twin was still starting ends it quietly
    finally:
        executor.shutdown(timeout_sec=2.0)     # no timer callback runs on the publishers being destroyed
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if len(args) not in (2, 3):
        print("usage: python -m dec_common.floor_node NAME SUBSCRIPTIONS_JSON [PUBLICATIONS_JSON]", file=sys.stderr)
        return 2
    floor_node(args[0], json.loads(args[1]), json.loads(args[2]) if len(args) == 3 else ())
    return 0


if __name__ == "__main__":
    sys.exit(main())
