"""Record std, sensor and dec_interfaces messages, replay them: same messages, same order, same timing."""
import subprocess
import sys
import time

import numpy as np
import pytest
from sensor_msgs.msg import Image
from std_msgs.msg import String

from dec_common.messages import message_to_dict
from dec_common.qos import LATCHED_QOS, SENSOR_QOS
from dec_common.testing import NodeProcess, RosHarness, wait_for
from dec_interfaces.msg import Face, FaceDetection
from dec_launch.bag import (
    BagError,
    BagPlayer,
    BagRecorder,
    info_text,
    latched,
    open_reader,
    parse_remaps,
    replay_and_collect,
)

TOPICS = {"/bag_test/text": String, "/bag_test/image": Image, "/bag_test/faces": FaceDetection}


def make_messages():
    """(delay before publishing in s, topic, message) with distinct contents."""
    out = []
    for i in range(12):
        out.append((0.05, "/bag_test/text", String(data=f"line {i}")))
        if i % 3 == 0:
            img = Image(height=4, width=6, encoding="rgb8", step=18)
            img.data = (np.arange(72, dtype=np.uint8) + i).tobytes()
            img.header.frame_id = f"cam{i}"
            out.append((0.02, "/bag_test/image", img))
        if i % 4 == 0:
            det = FaceDetection(faces=[Face(label_id=str(i), width=20.0 + i, mutual_gaze=bool(i % 8))])
            det.header.frame_id = "camera"
            out.append((0.01, "/bag_test/faces", det))
    return out


def record(tmp_path, storage):
    path = tmp_path / f"bag_{storage}"
    messages = make_messages()
    with RosHarness() as harness:
        pub_node = harness.make_node("bag_test_publisher")
        pubs = {t: pub_node.create_publisher(c, t, 100) for t, c in TOPICS.items()}
        rec_node = harness.make_node("bag_test_recorder")
        recorder = BagRecorder(rec_node, path, list(TOPICS), storage=storage, discovery_period=0.05)
        assert wait_for(lambda: not recorder.missing() and all(p.get_subscription_count() for p in pubs.values()),
                        60.0), recorder.missing()
        sent_times = []
        for delay, topic, msg in messages:
            time.sleep(delay)
            pubs[topic].publish(msg)
            sent_times.append(time.perf_counter())
        assert wait_for(lambda: sum(recorder.counts.values()) == len(messages), 30.0), recorder.counts
        counts = recorder.close()
    return path, messages, sent_times, counts


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_record_then_replay_gives_same_messages_in_order_with_timing(tmp_path, storage):
    path, messages, sent_times, counts = record(tmp_path, storage)
    assert counts == {"/bag_test/text": 12, "/bag_test/image": 4, "/bag_test/faces": 3}
    assert (path / "metadata.yaml").is_file()
    assert any(p.suffix == (".mcap" if storage == "mcap" else ".db3") for p in path.iterdir())
    text = info_text(path)
    assert f"Storage id:        {storage}" in text and "Messages:          19" in text
    assert "Topic: /bag_test/faces | Type: dec_interfaces/msg/FaceDetection | Count: 3" in text

    got, stats = replay_and_collect(path, TOPICS)
    assert stats.published == counts
    # same messages, per topic in order
    for topic in TOPICS:
        expected = [message_to_dict(m) for _, t, m in messages if t == topic]
        assert [message_to_dict(m) for _, m in got[topic]] == expected, topic
    # same global order and timing: arrival gaps match the recorded gaps
    arrivals = sorted((stamp, topic, message_to_dict(m)) for topic, items in got.items() for stamp, m in items)
    assert [(t, d) for _, t, d in arrivals] == [(t, message_to_dict(m)) for _, t, m in messages]
    # the player's schedule is the recording's (the reception times the recorder stored), and it never
    # publishes a message before its time; how late a busy machine's threads wake up is the benchmark's
    # precision (bench_launch_bag), so the end-to-end tolerances below are loose on purpose
    reader = open_reader(path)
    recorded = np.array([stamp for _, stamp, _ in reader.messages()]) / 1e9
    reader.close()
    assert np.diff(stats.due_times) == pytest.approx(np.diff(recorded), abs=1e-6)
    assert min(stats.timing_errors) >= 0.0
    sent_gaps, recorded_gaps = np.diff(sent_times), np.diff(recorded)
    got_gaps = np.diff([a[0] for a in arrivals])
    for gaps, reference, what in ((recorded_gaps, sent_gaps, "recorded vs sent"),
                                  (got_gaps, recorded_gaps, "replayed vs recorded")):
        errors = np.abs(gaps - reference)
        assert np.median(errors) < 0.05 and np.max(errors) < 0.5, (what, reference, gaps)
        assert abs(np.sum(gaps) - np.sum(reference)) < 0.5, (what, reference, gaps)


def test_play_options_rate_topics_offset(tmp_path):
    path, messages, sent_times, _ = record(tmp_path, "mcap")
    duration = sent_times[-1] - sent_times[0]
    with RosHarness() as harness:
        node = harness.make_node("player")
        player = BagPlayer(node, path, rate=2.0, topics=["/bag_test/text"])
        t0 = time.perf_counter()
        stats = player.play()
        elapsed = time.perf_counter() - t0
        player.close()
        assert stats.published == {"/bag_test/text": 12}
        reader = open_reader(path)
        total = reader.duration / 1e9
        text = [c for c in reader.connections if c.topic == "/bag_test/text"]
        recorded = np.array([stamp for _, stamp, _ in reader.messages(text)]) / 1e9
        reader.close()
        # twice as fast: due at half the recorded offsets, none handed before its time
        assert np.diff(stats.due_times) == pytest.approx(np.diff(recorded) / 2.0, abs=1e-6)
        assert min(stats.timing_errors) >= 0.0 and elapsed >= (recorded[-1] - recorded[0]) / 2.0
        assert stats.due_times[-1] - stats.due_times[0] < duration * 0.75
        player = BagPlayer(node, path, start_offset=total / 2)
        stats = player.play()
        player.close()
        assert 0 < sum(stats.published.values()) < 19
        with pytest.raises(BagError, match="none of \\['/nope'\\] is in the bag"):
            BagPlayer(node, path, topics=["/nope"])
    with pytest.raises(BagError, match="not a rosbag2 bag"):
        open_reader(tmp_path)


def test_play_remaps_topics(tmp_path):
    """A topic is published under its remapped name only; the other topics keep theirs."""
    path, messages, _, _ = record(tmp_path, "sqlite3")
    remap = parse_remaps(["/bag_test/text:=/renamed/text", "bag_test/faces:=renamed/faces"])
    assert remap == {"/bag_test/text": "/renamed/text", "/bag_test/faces": "/renamed/faces"}
    got, stats = replay_and_collect(path, {"/renamed/text": String, "/bag_test/text": String,
                                           "/renamed/faces": FaceDetection, "/bag_test/image": Image},
                                    remap=remap)
    assert [m.data for _, m in got["/renamed/text"]] == [f"line {i}" for i in range(12)]
    assert got["/bag_test/text"] == [] and len(got["/renamed/faces"]) == 3 and len(got["/bag_test/image"]) == 4
    assert stats.published["/bag_test/text"] == 12      # counted under the bag's name
    for bad in ("/bag_test/text", "a:=", ":=b"):
        with pytest.raises(BagError, match="must be FROM:=TO"):
            parse_remaps([bad])
    with RosHarness() as harness:
        with pytest.raises(BagError, match="cannot remap /nope: not in the bag"):
            BagPlayer(harness.make_node("remap_player"), path, remap={"/nope": "/x"})


def test_a_latched_topic_is_recorded_and_played_latched(tmp_path):
    """A transient-local topic (tf_static's QoS) published before the recorder came is recorded with its
    QoS (into zstd-compressed mcap chunks); played, a subscriber that comes after its message still gets
    it, the player does not wait for one, and a play from an offset publishes it first."""
    path = tmp_path / "latched"
    with RosHarness() as harness:
        pub_node = harness.make_node("latched_publisher")
        static = pub_node.create_publisher(String, "/bag_test/static", LATCHED_QOS)
        text = pub_node.create_publisher(String, "/bag_test/text", 100)
        static.publish(String(data="mounts"))
        recorder = BagRecorder(harness.make_node("latched_recorder"), path, ["/bag_test/static", "/bag_test/text"],
                               discovery_period=0.05, compress=True)
        assert wait_for(lambda: recorder.counts.get("/bag_test/static") == 1 and text.get_subscription_count(),
                        60.0), recorder.counts
        for i in range(10):
            text.publish(String(data=f"line {i}"))
            time.sleep(0.05)
        assert wait_for(lambda: recorder.counts.get("/bag_test/text") == 10, 30.0), recorder.counts
        assert recorder.close() == {"/bag_test/static": 1, "/bag_test/text": 10}
    reader = open_reader(path)
    conns = {c.topic: c for c in reader.connections}
    total = reader.duration / 1e9
    reader.close()
    assert latched(conns["/bag_test/static"]) and not latched(conns["/bag_test/text"])
    assert b"zstd" in next(path.glob("*.mcap")).read_bytes()          # the chunks' compression
    with pytest.raises(BagError, match="mcap storage only"):
        with RosHarness() as harness:
            BagRecorder(harness.make_node("sqlite_recorder"), tmp_path / "z", ["/x"], storage="sqlite3", compress=True)
    with RosHarness() as harness:
        node = harness.make_node("latched_player")
        listener = harness.make_node("late_listener")
        texts = []
        listener.create_subscription(String, "/bag_test/text", lambda m: texts.append(m.data), 100)
        player = BagPlayer(node, path)
        t0 = time.monotonic()
        assert player.wait_for_subscribers(10.0)       # /bag_test/static has none: not waited for
        assert time.monotonic() - t0 < 5.0
        assert player.play().published == {"/bag_test/static": 1, "/bag_test/text": 10}
        late = []
        listener.create_subscription(String, "/bag_test/static", lambda m: late.append(m.data), LATCHED_QOS)
        assert wait_for(lambda: late == ["mounts"], 10.0), late
        player.close()
        player = BagPlayer(node, path, start_offset=total / 2)
        stats = player.play()
        player.close()
        assert stats.published["/bag_test/static"] == 1 and 0 < stats.published["/bag_test/text"] < 10


def test_a_best_effort_topic_is_recorded_and_replayed_best_effort(tmp_path):
    """A sensor stream (best effort) keeps its QoS in the bag; replay_and_collect matches it."""
    path = tmp_path / "sensor"
    with RosHarness() as harness:
        pub = harness.make_node("sensor_publisher").create_publisher(String, "/bag_test/sensor", SENSOR_QOS)
        recorder = BagRecorder(harness.make_node("sensor_recorder"), path, ["/bag_test/sensor"], discovery_period=0.05)
        assert wait_for(lambda: not recorder.missing() and pub.get_subscription_count(), 60.0)
        for i in range(8):
            pub.publish(String(data=f"reading {i}"))
            time.sleep(0.05)
        assert wait_for(lambda: recorder.counts.get("/bag_test/sensor") == 8, 30.0), recorder.counts
        recorder.close()
    reader = open_reader(path)
    assert reader.connections[0].ext.offered_qos_profiles[0].reliability.name == "BEST_EFFORT"
    reader.close()
    got, _ = replay_and_collect(path, {"/bag_test/sensor": String})
    assert [m.data for _, m in got["/bag_test/sensor"]] == [f"reading {i}" for i in range(8)]


@pytest.mark.process
def test_cli_record_info_play(tmp_path):
    out = tmp_path / "cli_bag"
    with NodeProcess([sys.executable, "-m", "dec_launch.cli", "topic", "pub", "/bag_cli", "std_msgs/msg/String",
                      "{data: from cli}", "--rate", "20"]):
        rec = subprocess.run([sys.executable, "-m", "dec_launch.cli", "bag", "record", "/bag_cli", "-o", str(out),
                              "-s", "sqlite3", "--duration", "3"], capture_output=True, text=True, timeout=60)
    assert rec.returncode == 0, rec.stdout + rec.stderr
    info = subprocess.run([sys.executable, "-m", "dec_launch.cli", "bag", "info", str(out)], capture_output=True,
                          text=True, timeout=60)
    assert "Storage id:        sqlite3" in info.stdout and "Topic: /bag_cli | Type: std_msgs/msg/String" in info.stdout
    count = int(info.stdout.split("Count: ")[1].split()[0])
    assert count >= 10
    with RosHarness() as harness:
        got = []
        harness.make_node("l").create_subscription(String, "/bag_cli", lambda m: got.append(m.data), 100)
        play = subprocess.run([sys.executable, "-m", "dec_launch.cli", "bag", "play", str(out), "--clock", "50",
                               "--wait-for-subscribers", "5"], capture_output=True, text=True, timeout=60)
        assert play.returncode == 0, play.stdout + play.stderr
        assert wait_for(lambda: len(got) == count, 30.0) and set(got) == {"from cli"}
        renamed = []
        harness.make_node("r").create_subscription(String, "/bag_cli_renamed", lambda m: renamed.append(m.data), 100)
        play = subprocess.run([sys.executable, "-m", "dec_launch.cli", "bag", "play", str(out), "--remap",
                               "/bag_cli:=/bag_cli_renamed", "--wait-for-subscribers", "5"], capture_output=True,
                              text=True, timeout=60)
        assert play.returncode == 0, play.stdout + play.stderr
        assert wait_for(lambda: len(renamed) == count, 30.0) and len(got) == count
