"""The workspace's Fast DDS profile: the setup puts it in the environment, Fast DDS parses it without an
error, it keeps Fast DDS's two transports with a 4 MiB shared-memory segment (512 KiB by default), and it
shortens the reliable writers' heartbeat (3 s by default) so a lost sample is resent fast."""
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

from dec_common.testing import ros_env

SOURCE = Path(__file__).resolve().parents[1] / "config" / "fastdds_profiles.xml"
NS = {"dds": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}


def test_sourcing_the_workspace_sets_the_profile_file():
    installed = Path(os.environ["FASTRTPS_DEFAULT_PROFILES_FILE"])
    assert installed.is_file()
    assert installed.read_bytes() == SOURCE.read_bytes()


def test_the_default_writer_heartbeats_every_100_ms():
    root = ET.parse(SOURCE).getroot()
    writers = root.findall("dds:profiles/dds:data_writer", NS)
    assert [w.get("is_default_profile") for w in writers] == ["true"]
    period = writers[0].find("dds:times/dds:heartbeatPeriod", NS)
    seconds = int(period.find("dds:sec", NS).text) + int(period.find("dds:nanosec", NS).text) / 1e9
    assert seconds == 0.1


def test_the_participants_use_shared_memory_with_a_4_mib_segment_then_udp():
    root = ET.parse(SOURCE).getroot()
    transports = {t.find("dds:transport_id", NS).text: t for t in
                  root.findall("dds:profiles/dds:transport_descriptors/dds:transport_descriptor", NS)}
    participant = root.find("dds:profiles/dds:participant", NS)
    assert participant.get("is_default_profile") == "true"
    used = [t.text for t in participant.findall("dds:rtps/dds:userTransports/dds:transport_id", NS)]
    assert [transports[t].find("dds:type", NS).text for t in used] == ["SHM", "UDPv4"]
    assert int(transports[used[0]].find("dds:segment_size", NS).text) == 4 * 1024 * 1024
    assert participant.find("dds:rtps/dds:useBuiltinTransports", NS).text == "false"


def test_fast_dds_loads_the_profile_without_a_parse_error():
    code = ("import rclpy; from std_msgs.msg import String; rclpy.init(); n = rclpy.create_node('profile_check');"
            "n.create_publisher(String, 'profile_check', 10); n.destroy_node(); rclpy.shutdown(); print('created')")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                          env=ros_env({"FASTRTPS_DEFAULT_PROFILES_FILE": str(SOURCE)}))
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0 and "created" in out, out
    assert "XMLPARSER" not in out, out
    # the check itself notices a broken profile
    broken = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                            env=ros_env({"FASTRTPS_DEFAULT_PROFILES_FILE": str(SOURCE.with_name("missing.xml"))}))
    assert "XMLPARSER" in broken.stdout + broken.stderr
