"""The launcher as a process: start-up to active, restart after a crash, clean SIGINT, failed configure."""
import os
import signal
import subprocess
import sys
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


def shm_files() -> set:
    """Fast DDS segments and their locks. Bare port files (fastrtps_port<N> without a lock) are left out:
    Fast DDS keeps them after a clean exit too and reuses them for the next participant on that port."""
    return {p.name for p in Path("/dev/shm").glob("fastrtps_*")
            if not (p.name.startswith("fastrtps_port") and p.name[len("fastrtps_port"):].isdigit())}


def held(lock_name: str) -> bool:
    """Whether a live process holds a Fast DDS segment's lock file (a segment of a dead process has none)."""
    import fcntl
    try:
        fd = os.open(f"/dev/shm/{lock_name}", os.O_RDWR)
    except OSError:
        return True   # gone meanwhile: nothing left behind
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)   # Fast DDS holds an flock while the segment lives
        fcntl.flock(fd, fcntl.LOCK_UN)
        return False
    except OSError:
        return True
    finally:
        os.close(fd)


def reapers(domain: str) -> list:
    """pids of launcher reapers started in this test's ROS domain."""
    found = []
    for entry in Path("/proc").iterdir():
        try:
            if entry.name.isdigit() and b"dec_launch.reaper" in (entry / "cmdline").read_bytes() and \
                    f"ROS_DOMAIN_ID={domain}".encode() in (entry / "environ").read_bytes().split(b"\0"):
                found.append(int(entry.name))
        except OSError:
            continue
    return found


@pytest.mark.process
def test_duplicate_launch_is_refused_and_a_killed_launcher_leaves_nothing(tmp_path):
    before = shm_files()
    with launch("heartbeat_trio", tmp_path / "first") as first:
        assert wait_for(lambda: "all 3 nodes up" in first.output(), 40.0), first.output()
        ours = shm_files() - before
        duplicate = subprocess.run([sys.executable, "-m", "dec_launch.cli", "launch", "heartbeat_trio", "--quiet",
                                    "--run-dir", str(tmp_path / "second"), "--duration", "5"],
                                   capture_output=True, text=True, timeout=90)
        assert duplicate.returncode == 1, duplicate.stdout
        # named: the duplicates discovery saw (on a loaded machine a participant can be announced late)
        assert "already run in ROS domain" in duplicate.stdout and any(
            name in duplicate.stdout for name in ("/beat_a", "/beat_b", "/robot/beat_c")), duplicate.stdout
        assert "started beat_a" not in duplicate.stdout     # refused before anything started
        pids = pids_of(tmp_path / "first")
        assert len(reapers(os.environ["ROS_DOMAIN_ID"])) == 1
        os.kill(first.pid, signal.SIGKILL)                    # no chance to shut down
        assert wait_for(lambda: not any(alive(p) for p in pids.values()), 20.0), "nodes outlived the launcher"
        assert wait_for(lambda: not reapers(os.environ["ROS_DOMAIN_ID"]), 30.0), "the reaper did not finish"
        left = sorted(name for name in ours & shm_files() if name.endswith("_el") and not held(name))
        assert not left, f"shared-memory files of dead processes left behind: {left}"


def test_a_name_in_the_graph_that_does_not_answer_is_not_a_duplicate(tmp_path, monkeypatch):
    """A killed node's participant can stay in the graph until its lease runs out: a name that does not answer
    get_state is warned about and started; one that answers refuses the launch."""
    import io

    from dec_launch.launcher import Launcher, LaunchError
    from dec_launch.profile import load_profile

    out = io.StringIO()
    launcher = Launcher(load_profile("heartbeat_trio"), run_dir=tmp_path, echo=False, out=out)
    monkeypatch.setattr("dec_launch.launcher.DISCOVERY_WAIT", 0.2)
    monkeypatch.setattr(launcher, "_running_names", lambda: ["/beat_a", "/dec_launch_1"])
    monkeypatch.setattr(launcher, "_answers", lambda fqn, timeout=3.0: False)
    launcher._refuse_duplicates()                               # a ghost: no error
    assert "/beat_a in the graph but not answering get_state" in out.getvalue()
    monkeypatch.setattr(launcher, "_answers", lambda fqn, timeout=3.0: True)
    with pytest.raises(LaunchError, match="already run in ROS domain"):
        launcher._refuse_duplicates()
