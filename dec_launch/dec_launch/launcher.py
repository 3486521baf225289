"""The launcher: start a profile's nodes as processes, bring managed nodes to active, watch, restart,
and shut everything down in reverse order. Like ros2 launch plus Nav2's lifecycle manager (autostart)."""
from __future__ import annotations

import ctypes
import os
import signal
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Optional, TextIO

from .executables import find_executable, resolve_params_file, write_params_file
from .profile import NodeSpec, Profile
from .shared_memory import clean_shared_memory

STOP_SIGNALS = ((signal.SIGINT, 5.0), (signal.SIGTERM, 3.0), (signal.SIGKILL, 2.0))
PR_SET_PDEATHSIG = 1
DISCOVERY_WAIT = 3.0   # s: how long start-up looks for nodes of the same names already running
# Every node's environment unless the caller's environment or the profile sets them. MALLOC_ARENA_MAX: glibc
# gives threads their own malloc arenas (up to 8 per core) and returns little of an arena's freed memory;
# text_to_speech, with a thread per utterance, grew about 0.1 MB per utterance for good, and flat with two
# arenas. These nodes are mostly GIL-bound, so fewer arenas cost them little lock contention.
NODE_ENV_DEFAULTS = {"PYTHONUNBUFFERED": "1", "RCUTILS_COLORIZED_OUTPUT": "0", "MALLOC_ARENA_MAX": "2"}


def _die_with_parent(parent: int) -> Callable[[], None]:
    """preexec_fn of node processes: SIGTERM when the launcher dies, even by SIGKILL."""
    def arm() -> None:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)
        if os.getppid() != parent:   # the launcher died before the signal was armed
            os._exit(1)
    return arm


class LaunchError(RuntimeError):
    """Start-up or supervision failed; the message names the node and the reason."""


def default_run_dir(profile: str) -> Path:
    """runs/<date>-<time>-<profile> in the workspace (or under $DEC_RUNS_DIR)."""
    from dec_common.paths import workspace_root
    base = Path(os.environ.get("DEC_RUNS_DIR") or workspace_root() / "runs")
    stamp = time.strftime("%Y%m%d-%H%M%S")
    path = base / f"{stamp}-{profile}"
    n = 1
    while path.exists():
        n += 1
        path = base / f"{stamp}-{profile}-{n}"
    return path


def node_environment(spec: NodeSpec, run_dir: Path, base: Optional[dict] = None) -> dict[str, str]:
    """A node's environment: ``base`` (default: this process's), the profile's ``env`` over it, the run
    folder, and NODE_ENV_DEFAULTS for what neither sets."""
    env = dict(os.environ if base is None else base)
    env.update(spec.env)
    env["DEC_RUN_DIR"] = str(run_dir)
    for key, value in NODE_ENV_DEFAULTS.items():
        env.setdefault(key, value)
    return env


def node_command(spec: NodeSpec, run_dir: Path) -> list[str]:
    """The command line that starts a node as the profile describes it."""
    cmd = [str(find_executable(spec.package, spec.executable)), *spec.arguments, "--ros-args",
           "-r", f"__node:={spec.name}"]
    if spec.namespace.strip("/"):
        cmd += ["-r", f"__ns:=/{spec.namespace.strip('/')}"]
    for name in spec.params_files:
        cmd += ["--params-file", str(resolve_params_file(name, spec.package))]
    if spec.parameters:
        generated = write_params_file(run_dir / "params" / f"{spec.name}.yaml", spec.fqn, spec.parameters)
        cmd += ["--params-file", str(generated)]
    for src, dst in spec.remappings.items():
        cmd += ["-r", f"{src}:={dst}"]
    return cmd


@dataclass
class NodeProcessState:
    """A profile node and the process that currently runs it."""
    spec: NodeSpec
    command: list[str]
    proc: Optional[subprocess.Popen] = None
    restarts: int = 0
    lifecycle: str = "unknown"
    expected_exit: bool = False
    reader: Optional[threading.Thread] = None
    restart_at: Optional[float] = None
    bringing_up: bool = False
    log: Optional[TextIO] = None
    history: list[str] = field(default_factory=list)

    @property
    def alive(self) -> bool:
        return self.proc is not None and self.proc.poll() is None


class Launcher:
    """Run one profile. ``run()`` returns the exit code: 0 only for a clean run."""

    def __init__(self, profile: Profile, run_dir: Optional[Path] = None, echo: bool = True,
                 # echo: print the nodes' output (always written to their log files)
                 out: TextIO = sys.stdout, transition_timeout: float = 15.0, allow_duplicates: bool = False):
        self.profile = profile
        self.allow_duplicates = allow_duplicates
        self.run_dir = Path(run_dir) if run_dir else default_run_dir(profile.name)
        self.echo = echo
        self.out = out
        self.transition_timeout = transition_timeout
        self.nodes: list[NodeProcessState] = []
        self.stop_event = threading.Event()
        self.failure: Optional[str] = None
        self._out_lock = threading.Lock()
        self._ros = None
        self._ros_node = None
        self._clients = {}
        self._launch_log: Optional[TextIO] = None
        self.ready = threading.Event()
        # the parent-death signal follows the thread that forked: every node is forked from this one
        # long-lived thread, never from a restart thread that ends
        self._spawner = ThreadPoolExecutor(max_workers=1, thread_name_prefix="dec_launch_spawner")
        self._reaper: Optional[subprocess.Popen] = None
        self._reaper_pipe: Optional[int] = None

    # ------------------------------------------------------------------ output
    def say(self, message: str) -> None:
        line = f"[launch] {message}"
        with self._out_lock:
            print(line, file=self.out, flush=True)
            if self._launch_log is not None:
                self._launch_log.write(line + "\n")
                self._launch_log.flush()

    def _pump(self, node: NodeProcessState, stream) -> None:
        prefix = f"[{node.spec.name}] "
        for raw in iter(stream.readline, b""):
            text = raw.decode(errors="replace").rstrip("\n")
            with self._out_lock:
                if self.echo:
                    print(prefix + text, file=self.out, flush=True)
                if node.log is not None and not node.log.closed:
                    node.log.write(text + "\n")
                    node.log.flush()
        stream.close()

    # ------------------------------------------------------------------ processes
    def _log_path(self, node: NodeProcessState) -> Path:
        """The node's output log in the run folder."""
        return self.run_dir / f"{node.spec.name}.log"

    def _spawn(self, node: NodeProcessState) -> None:
        env = node_environment(node.spec, self.run_dir)
        if node.log is None or node.log.closed:
            node.log = open(self._log_path(node), "a")
        node.proc = self._spawner.submit(
            subprocess.Popen, node.command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL, env=env, start_new_session=True,
            preexec_fn=_die_with_parent(os.getpid())).result()
        self._tell_reaper(f"pgid {node.proc.pid}")
        node.expected_exit = False
        node.lifecycle = "starting"
        node.reader = threading.Thread(target=self._pump, args=(node, node.proc.stdout), daemon=True)
        node.reader.start()
        self.say(f"started {node.spec.name} (pid {node.proc.pid}): {' '.join(node.command)}")

    def _stop_process(self, node: NodeProcessState) -> None:
        node.expected_exit = True
        for sig, wait in STOP_SIGNALS:
            if not node.alive:
                break
            try:
                os.killpg(node.proc.pid, sig)
            except ProcessLookupError:
                break
            try:
                node.proc.wait(timeout=wait)
            except subprocess.TimeoutExpired:
                if sig != signal.SIGKILL:
                    self.say(f"{node.spec.name} did not stop on {signal.Signals(sig).name}; escalating")
        if node.proc is not None:
            try:  # children of the node that outlived it
                os.killpg(node.proc.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
        if node.reader is not None:
            node.reader.join(timeout=2.0)

    def _start_reaper(self) -> None:
        """The process that cleans up after a launcher killed without warning (dec_launch.reaper)."""
        read_fd, write_fd = os.pipe()
        self._reaper = subprocess.Popen([sys.executable, "-m", "dec_launch.reaper", str(read_fd)],
                                        pass_fds=(read_fd,), start_new_session=True, stdin=subprocess.DEVNULL)
        os.close(read_fd)
        self._reaper_pipe = write_fd

    def _tell_reaper(self, line: str) -> None:
        if self._reaper_pipe is not None:
            try:
                os.write(self._reaper_pipe, (line + "\n").encode())
            except OSError:
                pass

    def _stop_reaper(self) -> None:
        if self._reaper_pipe is None:
            return
        self._tell_reaper("done")
        os.close(self._reaper_pipe)
        self._reaper_pipe = None
        try:
            self._reaper.wait(timeout=5.0)
        except subprocess.TimeoutExpired:
            self._reaper.kill()

    def _running_names(self) -> list[str]:
        """Every node name in the graph, once per node (two nodes of one name appear twice)."""
        return [(ns.rstrip("/") + "/" + n) for n, ns in self._ros_node.get_node_names_and_namespaces()]

    def _duplicate_error(self, found: set[str]) -> LaunchError:
        domain = os.environ.get("ROS_DOMAIN_ID", "0")
        return LaunchError(
            f"nodes with the names {', '.join(sorted(found))} already run in ROS domain {domain}: another "
            f"launch of this system is probably running. Stop it, use another ROS_DOMAIN_ID or a "
            f"namespace, or pass --allow-duplicates to start anyway")

    def _refuse_duplicates(self) -> None:
        """Fail start-up when nodes of this profile's names already run in this ROS domain."""
        wanted = {spec.fqn for spec in self.profile.nodes}
        found: set[str] = set()
        deadline = time.monotonic() + DISCOVERY_WAIT
        while time.monotonic() < deadline and found != wanted:
            names = set(self._running_names())
            if wanted & names and not found:   # the others follow within an announcement period or two
                deadline = time.monotonic() + 2 * DISCOVERY_WAIT
            found = wanted & names
            time.sleep(0.1)
        ghosts = {fqn for fqn in found if fqn in self._managed_names() and not self._answers(fqn)}
        if ghosts:   # a killed process's participant stays in the graph until its lease runs out
            self.say(f"WARNING {', '.join(sorted(ghosts))} in the graph but not answering get_state (a node that "
                     f"died without leaving): not a running duplicate")
        if found - ghosts:
            raise self._duplicate_error(found - ghosts)

    def _managed_names(self) -> set[str]:
        return {spec.fqn for spec in self.profile.nodes if spec.managed}

    def _answers(self, fqn: str, timeout: float = 3.0) -> bool:
        """Whether a lifecycle node of this name answers get_state within ``timeout`` s."""
        from dec_common.lifecycle_client import LifecycleClient
        client = LifecycleClient(self._ros_node, fqn)
        try:
            client.get_state(timeout=timeout)
            return True
        except TimeoutError:
            return False
        finally:
            client.destroy()

    def _duplicates_seen_late(self) -> set[str]:
        """After a failed start-up: this profile's names that the graph now shows twice (ours and another
        launch's), i.e. duplicates that discovery had not announced within the start-up wait."""
        names = self._running_names()
        return {fqn for fqn in (spec.fqn for spec in self.profile.nodes) if names.count(fqn) > 1}

    # ------------------------------------------------------------------ lifecycle
    def _start_ros(self) -> None:
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import MultiThreadedExecutor
        self._ros = Context()
        rclpy.init(context=self._ros, args=[])
        self._ros_node = rclpy.create_node(f"dec_launch_{os.getpid()}", context=self._ros,
                                           start_parameter_services=False)
        self._executor = MultiThreadedExecutor(num_threads=2, context=self._ros)
        self._executor.add_node(self._ros_node)
        self._spin_thread = threading.Thread(target=self._spin, daemon=True)
        self._spin_thread.start()

    def _spin(self) -> None:
        try:
            self._executor.spin()
        except Exception:
            pass

    def _stop_ros(self) -> None:
        if self._ros is None:
            return
        import rclpy
        self._executor.shutdown(timeout_sec=2.0)
        self._ros_node.destroy_node()
        rclpy.try_shutdown(context=self._ros)
        self._spin_thread.join(timeout=3.0)
        self._ros = None

    def _client(self, node: NodeProcessState):
        from dec_common.lifecycle_client import LifecycleClient
        key = node.spec.fqn
        if key not in self._clients:
            self._clients[key] = LifecycleClient(self._ros_node, key)
            self._subscribe_transitions(node)
        return self._clients[key]

    def _subscribe_transitions(self, node: NodeProcessState) -> None:
        from lifecycle_msgs.msg import TransitionEvent

        def on_event(msg: TransitionEvent) -> None:
            label = msg.goal_state.label  # transition.label is empty in rclpy 7.1.6
            if node.lifecycle == "active" and label not in ("active", "deactivating") and \
                    not node.expected_exit and not self.stop_event.is_set():
                self.say(f"WARNING {node.spec.name} left active: now {label}")
            node.lifecycle = label

        self._ros_node.create_subscription(TransitionEvent, f"{node.spec.fqn}/transition_event", on_event, 10)

    def _wait_for_lifecycle(self, node: NodeProcessState) -> None:
        client = self._client(node)
        deadline = time.monotonic() + node.spec.startup_timeout
        while time.monotonic() < deadline:
            if not node.alive:
                raise LaunchError(f"node '{node.spec.name}' exited with code {node.proc.returncode} "
                                  f"before its lifecycle services appeared (log: {self._log_path(node)})")
            if self.stop_event.is_set():
                raise LaunchError("launch interrupted")
            if client._change.wait_for_service(timeout_sec=0.1) and client._get.wait_for_service(timeout_sec=0.1):
                return
        raise LaunchError(f"node '{node.spec.name}' did not offer {node.spec.fqn}/change_state within "
                          f"{node.spec.startup_timeout:.0f} s")

    def _transition(self, node: NodeProcessState, transition: str) -> None:
        client = self._client(node)
        try:
            ok = client.change_state(transition, timeout=self.transition_timeout)
        except TimeoutError as exc:
            raise LaunchError(f"node '{node.spec.name}' did not answer {transition}: {exc}") from exc
        if not ok:
            reason = self._last_error_line(node)
            raise LaunchError(f"node '{node.spec.name}' failed to {transition}"
                              + (f": {reason}" if reason else ""))
        node.lifecycle = {"configure": "inactive", "activate": "active", "deactivate": "inactive",
                          "cleanup": "unconfigured", "shutdown": "finalized"}[transition]
        self.say(f"{node.spec.name}: {transition} ok -> {node.lifecycle}")

    def _last_error_line(self, node: NodeProcessState) -> str:
        time.sleep(0.2)  # let the reader thread write the node's own error line
        try:
            lines = self._log_path(node).read_text(errors="replace").splitlines()
        except OSError:
            return ""
        for line in reversed(lines[-40:]):
            if "ERROR" in line or "error" in line.lower():
                return line.split("]: ", 1)[-1].strip()
        return ""

    def _current_state(self, node: NodeProcessState, timeout: float) -> str:
        """get_state, retried: after a restart the graph may still show the dead process's service for a
        while, and a request sent before the new server matched is lost."""
        client = self._client(node)
        deadline = time.monotonic() + timeout
        while True:
            if not node.alive:
                raise LaunchError(f"node '{node.spec.name}' exited with code {node.proc.returncode}")
            try:
                return client.get_state(timeout=1.0)
            except TimeoutError:
                if time.monotonic() > deadline or self.stop_event.is_set():
                    raise LaunchError(f"node '{node.spec.name}' does not answer get_state") from None

    def _bring_up(self, node: NodeProcessState) -> None:
        """Wait for the node's services, then configure and activate it."""
        self._wait_for_lifecycle(node)
        state = self._current_state(node, node.spec.startup_timeout)
        if state == "unconfigured":
            self._transition(node, "configure")
        if state in ("unconfigured", "inactive"):
            self._transition(node, "activate")

    # ------------------------------------------------------------------ phases
    def start(self) -> None:
        """Start every process, then configure all managed nodes in order, then activate them in order."""
        self.run_dir.mkdir(parents=True, exist_ok=True)
        self._launch_log = open(self.run_dir / "launch.log", "a")
        self.say(f"profile '{self.profile.name}' ({self.profile.path}); run folder {self.run_dir}")
        for spec in self.profile.nodes:
            try:
                command = node_command(spec, self.run_dir)
            except FileNotFoundError as exc:
                raise LaunchError(f"node '{spec.name}': {exc}") from exc
            self.nodes.append(NodeProcessState(spec=spec, command=command))
        self._start_ros()
        if not self.allow_duplicates:
            self._refuse_duplicates()
        self._start_reaper()
        try:
            self._start_nodes()
        except LaunchError:
            late = set() if self.allow_duplicates else self._duplicates_seen_late()
            if late:
                raise self._duplicate_error(late) from None
            raise

    def _start_nodes(self) -> None:
        t0 = time.monotonic()
        for node in self.nodes:
            self._spawn(node)
        managed = [n for n in self.nodes if n.spec.managed]
        for node in managed:
            self._wait_for_lifecycle(node)
            self._current_state(node, node.spec.startup_timeout)
        for node in managed:
            self._transition(node, "configure")
        for node in managed:
            self._transition(node, "activate")
        for node in self.nodes:
            if not node.spec.managed:
                node.lifecycle = "running"
        self.say(f"all {len(self.nodes)} nodes up ({len(managed)} managed, active) in "
                 f"{time.monotonic() - t0:.2f} s")
        self.ready.set()

    def supervise(self, duration: Optional[float] = None) -> None:
        """Watch processes until stopped, the duration passes, or a node fails past its limit."""
        end = time.monotonic() + duration if duration else None
        while not self.stop_event.is_set():
            if end is not None and time.monotonic() >= end:
                self.say(f"duration of {duration:.1f} s reached")
                return
            for node in self.nodes:
                self._check(node)
            if self.failure:
                return
            self.stop_event.wait(0.1)

    def _check(self, node: NodeProcessState) -> None:
        if node.bringing_up:
            return
        if node.restart_at is not None:
            if time.monotonic() >= node.restart_at:
                node.restart_at = None
                node.bringing_up = True
                threading.Thread(target=self._restart, args=(node,), daemon=True).start()
            return
        if node.proc is None or node.alive or node.expected_exit:
            return
        code = node.proc.returncode
        node.lifecycle = "exited"
        if code == 0 and (node.spec.exit_ok or node.spec.ends_launch):
            self.say(f"{node.spec.name} finished (exit 0)")
            node.expected_exit = True
            if node.spec.ends_launch:
                self.say(f"{node.spec.name} ends the launch")
                self.stop_event.set()
            return
        self.say(f"{node.spec.name} died (exit code {code})")
        if not node.spec.respawn:
            self.failure = f"node '{node.spec.name}' died with exit code {code} and respawn is off"
            return
        if node.restarts >= node.spec.max_respawns:
            self.failure = (f"node '{node.spec.name}' kept crashing: {node.restarts} restart(s) allowed "
                            f"(max_respawns) and all used")
            return
        delay = min(30.0, node.spec.respawn_delay * (2 ** node.restarts))
        node.restarts += 1
        node.restart_at = time.monotonic() + delay
        self.say(f"restarting {node.spec.name} in {delay:.1f} s (restart {node.restarts} of "
                 f"{node.spec.max_respawns})")

    def _restart(self, node: NodeProcessState) -> None:
        t0 = time.monotonic()
        try:
            self._spawn(node)
            if node.spec.managed:
                self._bring_up(node)
            else:
                node.lifecycle = "running"
            self.say(f"{node.spec.name} restarted and {node.lifecycle} in {time.monotonic() - t0:.2f} s")
        except LaunchError as exc:
            self.say(f"restart of {node.spec.name} failed: {exc}")
            if node.alive:
                self._stop_process(node)
            node.expected_exit = False  # counts as another crash
        finally:
            node.bringing_up = False

    def shutdown(self) -> None:
        """Deactivate, clean up and shut down managed nodes in reverse order, then stop every process."""
        self.stop_event.set()
        live = [n for n in reversed(self.nodes) if n.alive]
        if self._ros is not None:
            for node in live:
                if not node.spec.managed:
                    continue
                node.expected_exit = True
                steps = {"active": ["deactivate", "cleanup", "shutdown"], "inactive": ["cleanup", "shutdown"],
                         "unconfigured": ["shutdown"]}.get(node.lifecycle, [])
                for step in steps:
                    try:
                        self._transition(node, step)
                    except LaunchError as exc:
                        self.say(f"shutdown: {exc}")
                        break
        for node in live:
            self._stop_process(node)
            code = node.proc.returncode
            self.say(f"{node.spec.name} stopped (exit code {code})")
        self._stop_ros()
        for node in self.nodes:
            if node.log is not None:
                node.log.close()
        clean_shared_memory()
        self._stop_reaper()
        self._spawner.shutdown(wait=False)
        self.say("shut down")
        if self._launch_log is not None:
            self._launch_log.close()
            self._launch_log = None

    def run(self, duration: Optional[float] = None, install_signal_handlers: bool = True) -> int:
        """Start, supervise, shut down. 0 only when everything started and nothing failed."""
        if install_signal_handlers:
            for sig in (signal.SIGINT, signal.SIGTERM):
                signal.signal(sig, lambda *_: self.stop_event.set())
        code = 0
        try:
            self.start()
            self.supervise(duration)
            if self.failure:
                self.say(f"FAILED: {self.failure}")
                code = 1
        except LaunchError as exc:
            self.failure = str(exc)
            self.say(f"FAILED: {exc}")
            code = 1
        finally:
            self.shutdown()
        return code
