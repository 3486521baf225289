"""The launcher as a process: start-up to active, restart after a crash, clean SIGINT, failed configure."""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from dec_common.testing import LifecycleClient, NodeProcess, RosHarness, wait_for


def launch(profile, run_dir, *extra):
    return NodeProcess([sys.executable, "-m", "dec_launch.cli", "launch", profile, "--run-dir", str(run_dir),
                        *extra])


def pids_of(run_dir: Path) -> dict:
    """node name -> pid, from the launcher's own 'started' lines (latest wins)."""
    pids = {}
    text = (run_dir / "launch.log").read_text() if (run_dir / "launch.log").exists() else ""
    for line in text.splitlines():
        if line.startswith("[launch] started "):
            name = line.split()[2]
            pids[name] = int(line.split("(pid ")[1].split(")")[0])
    return pids


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:  # a zombie is not alive
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except OSError:
        return False


@pytest.mark.process
def test_trio_active_restart_and_clean_sigint(tmp_path):
    run_dir = tmp_path / "run"
    with launch("heartbeat_trio", run_dir) as proc, RosHarness() as harness:
        assert wait_for(lambda: "all 3 nodes up" in proc.output(), 40.0), proc.output()
        probe = harness.make_node("probe")
        clients = {n: LifecycleClient(probe, n) for n in ("/beat_a", "/beat_b", "/robot/beat_c")}
        for name, client in clients.items():
            assert client.wait_for_services(10.0), name
            assert client.get_state() == "active", name
        first = pids_of(run_dir)
        assert set(first) == {"beat_a", "beat_b", "beat_c"}

        os.kill(first["beat_a"], signal.SIGKILL)  # a crash
        assert wait_for(lambda: "beat_a restarted and active" in proc.output(), 30.0), proc.output()
        second = pids_of(run_dir)
        assert second["beat_a"] != first["beat_a"] and alive(second["beat_a"])
        assert wait_for(lambda: clients["/beat_a"].get_state() == "active", 10.0)
        assert (run_dir / "beat_a.log").read_text().count("activated") >= 2

        proc.signal(signal.SIGINT)
        proc.proc.wait(timeout=40)
        assert proc.proc.returncode == 0, proc.output()
    out = proc.output()
    # reverse order shutdown through the lifecycle
    assert out.index("beat_c: deactivate ok") < out.index("beat_b: deactivate ok") < out.index("beat_a: deactivate ok")
    assert "shut down" in out
    for pid in pids_of(run_dir).values():
        assert not alive(pid), f"pid {pid} survived the launcher"


@pytest.mark.process
def test_node_failing_configure_aborts_the_launch(tmp_path):
    run_dir = tmp_path / "run"
    with launch("heartbeat_trio", run_dir, "--set", "beat_b.mode=fail_configure") as proc:
        proc.proc.wait(timeout=60)
        out = proc.output()
    assert proc.proc.returncode == 1, out
    assert "FAILED: node 'beat_b' failed to configure: acquire failed: RuntimeError: mode is fail_configure" in out
    for pid in pids_of(run_dir).values():
        assert not alive(pid)


@pytest.mark.process
def test_crash_loop_past_the_limit_fails_the_launch(tmp_path):
    profile = tmp_path / "crashy.yaml"
    profile.write_text("""
nodes:
  - name: crashy
    package: dec_common
    executable: heartbeat
    managed: false
    arguments: ["--ros-args", "--params-file", "/nonexistent/params.yaml"]
    respawn: true
    max_respawns: 1
    respawn_delay: 0.2
""")
    with launch(str(profile), tmp_path / "run") as proc:
        proc.proc.wait(timeout=60)
        out = proc.output()
    assert proc.proc.returncode == 1, out
    assert "node 'crashy' kept crashing: 1 restart(s) allowed" in out
