"""rosbag2 record / play / info on the rosbags library (mcap and sqlite3, as ros2 bag writes them).

Python API for tests and tools:

* ``BagRecorder(node, path, topics)`` records raw CDR bytes of chosen (or all) topics;
* ``BagPlayer(node, path, ...)`` republishes the recorded bytes with the recorded timing;
* ``replay_and_collect(path, collect)`` replays a bag and returns what the listed topics carried;
* ``read_info(path)`` reads a bag's metadata (``BagInfo``), ``info_text(path)`` formats it as ros2 bag info.

The command line (``dec bag record|play|info``) is in dec_launch.verbs.bag.
"""
from __future__ import annotations

import queue
import re
import sys
import threading
import time
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path
from typing import Any, Iterable, Optional

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from .interfaces import definition_file


class BagError(RuntimeError):
    """A bag that cannot be read or written, or a topic whose type is unknown here."""


STORAGES = ("mcap", "sqlite3")


# ---------------------------------------------------------------------- types
def make_typestore():
    """The Jazzy typestore; custom types are added on demand from their .msg files."""
    from rosbags.typesys import Stores, get_typestore
    return get_typestore(Stores.ROS2_JAZZY)


_FIELD_TYPE = re.compile(r"^\s*([A-Za-z0-9_/]+)(?:\[[^\]]*\]|<[^>]*>)?\s+\w+")
_PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
               "uint32", "int64", "uint64", "string", "wstring"}


def ensure_type(typestore, msgtype: str, _seen: Optional[set] = None) -> None:
    """Register ``msgtype`` (pkg/msg/Name) and the types it uses from the installed .msg files."""
    from rosbags.typesys import get_types_from_msg
    if msgtype in typestore.fielddefs:
        return
    seen = _seen if _seen is not None else set()
    if msgtype in seen:
        return
    seen.add(msgtype)
    try:
        text = definition_file(msgtype).read_text()
    except FileNotFoundError as exc:
        raise BagError(f"type {msgtype} is not known to this workspace: {exc}") from None
    pkg = msgtype.split("/")[0]
    for line in text.splitlines():
        body = line.split("#", 1)[0]
        m = _FIELD_TYPE.match(body)
        if not m or "=" in body:
            continue
        base = m.group(1)
        if base in _PRIMITIVES:
            continue
        nested = base if "/" in base else f"{pkg}/{base}"
        if base == "Header":
            nested = "std_msgs/Header"
        if nested.count("/") == 1:
            nested = nested.replace("/", "/msg/")
        ensure_type(typestore, nested, seen)
    typestore.register(get_types_from_msg(text, msgtype))


# ---------------------------------------------------------------------- QoS
def _subscription_qos(infos) -> QoSProfile:
    """What the recorder subscribes with: best effort if any publisher offers only that, transient local
    (a latched topic's last messages, e.g. /tf_static, even when published before the recorder came)
    if every publisher keeps them."""
    qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000)
    if infos and any(i.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT for i in infos):
        qos.reliability = ReliabilityPolicy.BEST_EFFORT
    if infos and all(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for i in infos):
        qos.durability = DurabilityPolicy.TRANSIENT_LOCAL
    return qos


def offered_qos(infos) -> list:
    """The publishers' QoS as rosbag2 records it (offered_qos_profiles, rosbags ``Qos``)."""
    from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime

    def enum(kind, value):
        return kind.__members__.get(getattr(value, "name", ""), kind.UNKNOWN)

    def time_of(duration) -> QosTime:
        sec, nsec = divmod(int(duration.nanoseconds), 1_000_000_000)
        return QosTime(sec, nsec)

    return [Qos(enum(QosHistory, q.history), int(q.depth), enum(QosReliability, q.reliability),
                enum(QosDurability, q.durability), time_of(q.deadline), time_of(q.lifespan),
                enum(QosLiveliness, q.liveliness), time_of(q.liveliness_lease_duration),
                bool(q.avoid_ros_namespace_conventions))
            for q in (i.qos_profile for i in infos)]


def latched(conn) -> bool:
    """Whether a bag connection is a latched (transient local) topic: as recorded, or for a bag recorded
    without QoS, a tf_static topic (tf2's convention)."""
    offered = getattr(conn.ext, "offered_qos_profiles", None) or []
    if offered:
        return getattr(offered[0].durability, "name", "") == "TRANSIENT_LOCAL"
    return conn.topic.rstrip("/").rsplit("/", 1)[-1] == "tf_static"


# ---------------------------------------------------------------------- record
def _received_ns(info) -> int:
    """When the middleware received the message (what rosbag2 records), not when a callback thread got to
    it: with a multi-threaded executor the callbacks of two topics can run in either order."""
    stamp = info.get("received_timestamp") if isinstance(info, dict) else None
    return int(stamp) if stamp else time.time_ns()


class BagRecorder:
    """Record topics of a running system into a rosbag2 bag (mcap by default, or sqlite3).

    ``topics=None`` records every topic (action and other hidden topics excluded); topics that appear
    later are picked up by a periodic discovery. ``compress``: zstd chunk compression (mcap only, as
    ros2 bag's zstd storage presets write it; any mcap reader reads it). Subscription callbacks only
    queue the bytes: one writer thread owns the bag (sqlite3 connections must stay in the thread that
    made them, and disk I/O must not hold up the executor).
    """

    def __init__(self, node: Node, path: str | Path, topics: Optional[Iterable[str]] = None,
                 storage: str = "mcap", discovery_period: float = 0.25, compress: bool = False):
        from rosbags.rosbag2 import StoragePlugin, Writer
        from rosbags.rosbag2.enums import CompressionFormat, CompressionMode
        if storage not in STORAGES:
            raise BagError(f"storage must be one of {', '.join(STORAGES)}, not '{storage}'")
        if compress and storage != "mcap":
            raise BagError("compression is for mcap storage only")
        self.node = node
        self.path = Path(path)
        self.wanted = None if topics is None else set(topics)
        self.typestore = make_typestore()
        plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
        try:
            self.writer = Writer(self.path, version=Writer.VERSION_LATEST, storage_plugin=plugin)
            if compress:
                self.writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
        except Exception as exc:
            raise BagError(f"cannot write bag {self.path}: {exc}") from None
        self.counts: dict[str, int] = {}
        self.errors: list[str] = []
        self._queue: queue.Queue = queue.Queue()
        self._subs = {}
        self._closed = False
        self._discover_lock = threading.Lock()   # the first discover() runs here while the timer may fire
        opened = threading.Event()
        self._thread = threading.Thread(target=self._writer_loop, args=(opened,), daemon=True)
        self._thread.start()
        opened.wait(10.0)
        if self.errors:
            raise BagError(self.errors[0])
        self._timer = node.create_timer(discovery_period, self.discover)
        self.discover()

    def _writer_loop(self, opened: threading.Event) -> None:
        try:
            self.writer.open()
        except Exception as exc:
            self.errors.append(f"cannot write bag {self.path}: {exc}")
            opened.set()
            return
        opened.set()
        connections = {}
        while True:
            item = self._queue.get()
            kind = item[0]
            try:
                if kind == "close":
                    self.writer.close()
                    return
                if kind == "connection":
                    _, topic, msgtype, qos = item
                    connections[topic] = self.writer.add_connection(topic, msgtype, typestore=self.typestore,
                                                                    offered_qos_profiles=qos)
                else:
                    _, topic, stamp, data = item
                    self.writer.write(connections[topic], stamp, data)
                    self.counts[topic] += 1
            except Exception as exc:  # keep recording the other topics
                self.errors.append(f"{kind} {item[1]}: {exc}")

    def discover(self) -> None:
        """Subscribe to wanted topics that have appeared since the last look."""
        with self._discover_lock:
            self._discover()

    def _discover(self) -> None:
        from dec_common.messages import get_interface
        if self._closed:
            return
        for topic, types in self.node.get_topic_names_and_types():
            if topic in self._subs or "/_action/" in topic:
                continue
            if self.wanted is not None and topic not in self.wanted:
                continue
            if self.wanted is None and topic in ("/rosout", "/parameter_events"):
                continue
            msgtype = types[0]
            try:
                ensure_type(self.typestore, msgtype)
                cls = get_interface(msgtype)
            except Exception as exc:
                self.node.get_logger().warning(f"not recording {topic}: {exc}")
                self._subs[topic] = None
                continue
            infos = self.node.get_publishers_info_by_topic(topic)
            self.counts[topic] = 0
            self._queue.put(("connection", topic, msgtype, offered_qos(infos)))
            self._subs[topic] = self.node.create_subscription(
                cls, topic, lambda data, info, t=topic: self._queue.put(("message", t, _received_ns(info), data)),
                _subscription_qos(infos), raw=True)

    def missing(self) -> list[str]:
        """Wanted topics not seen yet."""
        return sorted((self.wanted or set()) - {t for t, s in self._subs.items() if s is not None})

    def close(self) -> dict[str, int]:
        """Stop recording and finish the bag; returns messages per topic."""
        self.node.destroy_timer(self._timer)
        with self._discover_lock:
            for sub in self._subs.values():
                if sub is not None:
                    self.node.destroy_subscription(sub)
            self._subs = {topic: None for topic in self._subs}
        if not self._closed:
            self._closed = True
            self._queue.put(("close",))
            self._thread.join(timeout=30.0)
        if self.errors:
            self.node.get_logger().error(f"bag {self.path}: {len(self.errors)} write error(s), first: "
                                         f"{self.errors[0]}")
        return dict(self.counts)


# ---------------------------------------------------------------------- play
def parse_remaps(items: Iterable[str]) -> dict[str, str]:
    """``from:=to`` pairs (as ros2 bag play --remap takes them) -> {from: to}; absolute topic names."""
    out = {}
    for item in items:
        old, sep, new = item.partition(":=")
        if not sep or not old.strip() or not new.strip():
            raise BagError(f"remap '{item}' must be FROM:=TO")
        old, new = ("/" + n.strip().lstrip("/") for n in (old, new))
        out[old] = new
    return out


@dataclass
class PlayStats:
    """What a play did: messages per topic, when each message was due (``time.perf_counter`` s: the first
    one's hand-off plus its recorded offset, scaled by the rate), the timing error of each publish (seconds,
    late > 0, taken when the message is handed to the middleware) and how long each publish call took."""
    published: dict[str, int] = field(default_factory=dict)
    due_times: list[float] = field(default_factory=list)
    timing_errors: list[float] = field(default_factory=list)
    publish_durations: list[float] = field(default_factory=list)
    loops: int = 0


def open_reader(path: str | Path):
    from rosbags.rosbag2 import Reader
    path = Path(path)
    if not (path / "metadata.yaml").is_file():
        raise BagError(f"{path} is not a rosbag2 bag (no metadata.yaml)")
    try:
        reader = Reader(path)
        reader.open()
    except Exception as exc:
        raise BagError(f"cannot read bag {path}: {exc}") from None
    return reader


class BagPlayer:
    """Publish a bag's recorded bytes with its timing (scaled by ``rate``)."""

    def __init__(self, node: Node, path: str | Path, rate: float = 1.0, topics: Optional[Iterable[str]] = None,
                 start_offset: float = 0.0, loop: bool = False, clock_hz: Optional[float] = None,
                 remap: Optional[dict[str, str]] = None):
        """``topics`` selects by the bag's names; ``remap`` (bag topic -> published topic) renames at play
        time, e.g. a robot bag's /camera/color/image_raw/compressed to this system's camera topic."""
        from dec_common.messages import get_interface
        if rate <= 0:
            raise BagError("rate must be > 0")
        self.node = node
        self.reader = open_reader(path)
        self.rate = rate
        self.start_offset = start_offset
        self.loop = loop
        self.clock_hz = clock_hz
        wanted = set(topics) if topics else None
        self.connections = [c for c in self.reader.connections if wanted is None or c.topic in wanted]
        if wanted and not self.connections:
            raise BagError(f"none of {sorted(wanted)} is in the bag (topics: "
                           f"{', '.join(sorted({c.topic for c in self.reader.connections}))})")
        self.remap = dict(remap or {})
        unknown = sorted(set(self.remap) - {c.topic for c in self.reader.connections})
        if unknown:
            raise BagError(f"cannot remap {', '.join(unknown)}: not in the bag (topics: "
                           f"{', '.join(sorted({c.topic for c in self.reader.connections}))})")
        self.publishers = {}
        self.profiles: dict[str, QoSProfile] = {}        # bag topic -> the QoS it is played with
        self.latched = {c.topic for c in self.connections if latched(c)}
        for conn in self.connections:
            if conn.topic in self.publishers:
                continue
            try:
                cls = get_interface(conn.msgtype)
            except Exception as exc:
                raise BagError(f"cannot play {conn.topic}: type {conn.msgtype} unknown here ({exc})") from None
            name = self.remap.get(conn.topic, conn.topic)
            self.profiles[conn.topic] = self._qos(conn)
            try:
                self.publishers[conn.topic] = node.create_publisher(cls, name, self.profiles[conn.topic])
            except Exception as exc:       # an invalid target name
                raise BagError(f"cannot publish {conn.topic} as {name}: {exc}") from None
        self._clock_pub = None
        self._bag_now_ns = 0
        if clock_hz:
            from rosgraph_msgs.msg import Clock
            self._clock_pub = node.create_publisher(Clock, "/clock", 10)

    @staticmethod
    def _qos(conn) -> QoSProfile:
        """The recorded publisher's reliability and durability: a latched topic is played latched, so a
        subscriber that comes after its message was played still gets it."""
        qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100)
        offered = getattr(conn.ext, "offered_qos_profiles", None) or []
        if offered and getattr(offered[0].reliability, "name", "") == "BEST_EFFORT":
            qos.reliability = ReliabilityPolicy.BEST_EFFORT
        if latched(conn):
            qos.durability = DurabilityPolicy.TRANSIENT_LOCAL
        return qos

    def wait_for_subscribers(self, timeout: float, settle: float = 0.25) -> bool:
        """Wait until every topic has a subscriber, then ``settle`` s more: a publisher sees the match
        before the subscriber has matched it back, and what is sent in between is not taken. Latched
        topics are not waited for (a late subscriber gets their messages), unless the bag has nothing else."""
        waited = [p for t, p in self.publishers.items() if t not in self.latched] or list(self.publishers.values())
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if all(p.get_subscription_count() > 0 for p in waited):
                time.sleep(settle)
                return True
            time.sleep(0.02)
        return False

    def wait_for_acknowledgements(self, timeout: float = 2.0) -> bool:
        """Wait (bounded) until the reliable subscribers acknowledged everything played: a player that
        exits at once would drop the last messages that needed resending."""
        from rclpy.duration import Duration
        end = time.monotonic() + timeout
        return all(pub.wait_for_all_acked(Duration(seconds=max(0.0, end - time.monotonic())))
                   for pub in self.publishers.values())

    def _clock_loop(self, stop: threading.Event) -> None:
        from rosgraph_msgs.msg import Clock

        from dec_common.time_stamps import stamp_from_ns
        period = 1.0 / self.clock_hz
        while not stop.wait(period):
            ns = self._bag_now_ns
            if ns:
                self._clock_pub.publish(Clock(clock=stamp_from_ns(ns)))

    def play(self, stop: Optional[threading.Event] = None) -> PlayStats:
        """Play once (or until stopped when looping); returns timing statistics."""
        stop = stop or threading.Event()
        stats = PlayStats(published={t: 0 for t in self.publishers})
        clock_stop = threading.Event()
        clock_thread = None
        if self._clock_pub is not None:
            clock_thread = threading.Thread(target=self._clock_loop, args=(clock_stop,), daemon=True)
            clock_thread.start()
        start_ns = self.reader.start_time + int(self.start_offset * 1e9)
        self._publish_latched_before(start_ns, stats)
        # the read-ahead thread must not hold the GIL for long when a message is due
        switch_interval = sys.getswitchinterval()
        sys.setswitchinterval(0.0005)
        try:
            while not stop.is_set():
                wall0 = None
                for conn, stamp, data in self._prefetched(start_ns, stop):
                    if wall0 is None:  # the clock starts with the first message in hand
                        wall0 = time.perf_counter() - (stamp - start_ns) / 1e9 / self.rate
                    target = wall0 + (stamp - start_ns) / 1e9 / self.rate
                    while True:
                        remaining = target - time.perf_counter()
                        if remaining <= 0 or stop.is_set():
                            break
                        # sleep coarsely, then spin the last millisecond for precise timing
                        time.sleep(remaining - 0.001 if remaining > 0.002 else 0)
                    if stop.is_set():
                        break
                    self._bag_now_ns = stamp
                    handed = time.perf_counter()
                    stats.due_times.append(target)
                    stats.timing_errors.append(handed - target)  # when it is handed to DDS
                    self.publishers[conn.topic].publish(data)
                    stats.publish_durations.append(time.perf_counter() - handed)
                    stats.published[conn.topic] += 1
                stats.loops += 1
                if not self.loop:
                    break
        finally:
            sys.setswitchinterval(switch_interval)
            clock_stop.set()
            if clock_thread is not None:
                clock_thread.join(timeout=1.0)
        return stats

    def _publish_latched_before(self, start_ns: int, stats: PlayStats) -> None:
        """Played from an offset, a latched topic's messages from before it are published first (as
        the recorded system held them for late joiners): /tf_static comes once, at the start."""
        if start_ns <= self.reader.start_time:
            return
        conns = [c for c in self.connections if c.topic in self.latched]
        if not conns:
            return
        for conn, _, data in self.reader.messages(conns, stop=start_ns):
            self.publishers[conn.topic].publish(bytes(data))
            stats.published[conn.topic] += 1

    def _prefetched(self, start_ns: int, stop: threading.Event, depth: int = 64):
        """The bag's messages, read ahead by a thread: storage reads come in chunks, and reading a chunk
        inline would delay the messages behind it."""
        items: queue.Queue = queue.Queue(maxsize=depth)
        done = object()

        def read() -> None:
            try:
                for conn, stamp, data in self.reader.messages(self.connections, start=start_ns):
                    while not stop.is_set():
                        try:
                            items.put((conn, stamp, bytes(data)), timeout=0.1)
                            break
                        except queue.Full:
                            continue
                    if stop.is_set():
                        return
            finally:
                items.put(done)

        reader = threading.Thread(target=read, daemon=True)
        reader.start()
        while True:
            item = items.get()
            if item is done:
                break
            yield item
        reader.join(timeout=1.0)

    def close(self) -> None:
        for pub in self.publishers.values():
            self.node.destroy_publisher(pub)
        if self._clock_pub is not None:
            self.node.destroy_publisher(self._clock_pub)
        self.reader.close()


# ---------------------------------------------------------------------- info
@dataclass
class TopicInfo:
    """One topic of a bag."""
    name: str
    msgtype: str
    count: int


@dataclass
class BagInfo:
    """What a bag holds (its metadata): files, size, storage, time span (ns; 0 when empty), topics."""
    path: Path
    files: list[str]
    size_bytes: int
    storage: str
    duration_ns: int
    start_ns: int
    end_ns: int
    message_count: int
    topics: list[TopicInfo]


def read_info(path: str | Path) -> BagInfo:
    """A bag's metadata as data (BagError when ``path`` is not a readable bag)."""
    path = Path(path)
    reader = open_reader(path)
    try:
        files = sorted(p.name for p in path.iterdir() if p.suffix in (".mcap", ".db3"))
        empty = not reader.message_count
        return BagInfo(
            path=path, files=files, size_bytes=sum(p.stat().st_size for p in path.rglob("*") if p.is_file()),
            storage="mcap" if any(f.endswith(".mcap") for f in files) else "sqlite3",
            duration_ns=reader.duration, start_ns=0 if empty else reader.start_time,
            end_ns=0 if empty else reader.end_time, message_count=reader.message_count,
            topics=[TopicInfo(topic, info.msgtype, info.msgcount) for topic, info in sorted(reader.topics.items())])
    finally:
        reader.close()


def _size(total: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB"):
        if total < 1024 or unit == "GiB":
            return f"{total:.1f} {unit}" if unit != "B" else f"{total} B"
        total /= 1024
    return ""


def _stamp(ns: int) -> str:
    if not ns:
        return "-"
    return f"{datetime.fromtimestamp(ns / 1e9).strftime('%b %d %Y %H:%M:%S.%f')[:-3]} ({ns / 1e9:.9f})"


def info_text(path: str | Path) -> str:
    """What ros2 bag info prints: files, size, storage, duration, start, end, messages, topics."""
    info = read_info(path)
    lines = [f"Files:             {' '.join(info.files)}",
             f"Bag size:          {_size(info.size_bytes)}",
             f"Storage id:        {info.storage}",
             f"Duration:          {info.duration_ns / 1e9:.9f}s",
             f"Start:             {_stamp(info.start_ns)}",
             f"End:               {_stamp(info.end_ns)}",
             f"Messages:          {info.message_count}"]
    for i, topic in enumerate(info.topics):
        head = "Topic information: " if i == 0 else "                   "
        lines.append(f"{head}Topic: {topic.name} | Type: {topic.msgtype} | Count: {topic.count} | "
                     f"Serialization Format: cdr")
    if not info.topics:
        lines.append("Topic information: ")
    return "\n".join(lines)


# ---------------------------------------------------------------------- test helpers
def replay_and_collect(path: str | Path, collect: dict[str, Any], rate: float = 1.0,
                       settle: float = 0.5, linger: float = 0.5, harness=None,
                       remap: Optional[dict[str, str]] = None,
                       arrival_timeout: float = 15.0) -> tuple[dict, PlayStats]:
    """Replay a bag and return {topic: [(receive time in s, message), ...]} for the topics in ``collect``
    (topic -> message class), e.g. to feed recorded sensor data into nodes and read their output. After
    the play it waits (up to ``arrival_timeout`` s: a loaded machine runs the callbacks late) until every
    played topic that is collected has all its messages, then ``linger`` s for the others."""
    from dec_common.testing import RosHarness
    own = harness is None
    harness = harness or RosHarness()
    try:
        node = harness.make_node("bag_replay_collector")
        got: dict[str, list] = {t: [] for t in collect}
        player = BagPlayer(node, path, rate=rate, remap=remap)
        # a topic recorded best effort is played best effort: a reliable subscription would not match it
        best_effort = {player.remap.get(t, t) for t, qos in player.profiles.items()
                       if qos.reliability == ReliabilityPolicy.BEST_EFFORT}
        for topic, cls in collect.items():
            qos = QoSProfile(depth=1000)
            if topic in best_effort:
                qos.reliability = ReliabilityPolicy.BEST_EFFORT
            # the middleware's reception time: a callback thread that stalls on a loaded machine would
            # otherwise reorder messages of different topics
            node.create_subscription(cls, topic,
                                     lambda m, info, t=topic: got[t].append((_received_ns(info) / 1e9, m)), qos)
        player.wait_for_subscribers(5.0, settle=settle)
        stats = player.play()
        player.wait_for_acknowledgements()
        played = {player.remap.get(t, t): n for t, n in stats.published.items() if player.remap.get(t, t) in got}
        end = time.monotonic() + arrival_timeout
        while time.monotonic() < end and any(len(got[t]) < n for t, n in played.items()):
            time.sleep(0.02)
        time.sleep(linger)
        player.close()
        return got, stats
    finally:
        if own:
            harness.close()
