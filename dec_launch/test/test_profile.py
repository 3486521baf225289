"""Launch profiles: fields, includes, overrides and the errors a broken profile gives (no ROS)."""
import pytest

from dec_common.paths import config_dir
from dec_launch.executables import NotFoundError, find_executable, resolve_params_file
from dec_launch.launcher import node_command, node_environment
from dec_launch.profile import ProfileError, load_profile, parse_set


def write(tmp_path, name, text):
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return path


def test_shipped_profile_loads_in_order():
    profile = load_profile("heartbeat_trio")
    assert [n.name for n in profile.nodes] == ["beat_a", "beat_b", "beat_c"]
    a = profile.node("beat_a")
    assert a.respawn and a.max_respawns == 2 and a.respawn_delay == 0.5
    assert a.env["DEC_PROFILE"] == "heartbeat_trio"
    assert profile.node("beat_c").fqn == "/robot/beat_c"


def test_include_override_and_set(tmp_path):
    write(tmp_path, "base", """
nodes:
  - {name: one, package: dec_common, executable: heartbeat, parameters: {rate_hz: 1.0}}
  - {name: two, package: dec_common, executable: heartbeat, order: -5}
""")
    top = write(tmp_path, "top", """
include: [base]
overrides: {one.rate_hz: 3.0}
nodes:
  - {name: three, package: dec_common, executable: heartbeat, managed: false}
""")
    profile = load_profile(str(top), parse_set(["three.message=hi", "one.mode=normal"]))
    assert [n.name for n in profile.nodes] == ["two", "one", "three"]
    assert profile.node("one").parameters == {"rate_hz": 3.0, "mode": "normal"}
    assert profile.node("three").parameters == {"message": "hi"} and not profile.node("three").managed


def refused(path, text, match):
    """The profile ``text``, written to ``path``, is refused with an error that matches ``match``."""
    path.write_text(text)
    with pytest.raises(ProfileError, match=match):
        load_profile(str(path))


def test_errors_name_file_and_node(tmp_path):
    bad = tmp_path / "bad.yaml"
    refused(bad, "nodes:\n  - {name: x, package: p, executable: e, respwan: true}\n",
            r"bad.yaml: nodes\[0\] \(x\): unknown keys \['respwan'\]")
    refused(bad, "nodes:\n  - {name: x, package: p}\n", "'executable' is required")
    refused(bad, "nodes:\n  - {name: x, package: p, executable: e, max_respawns: many}\n",
            "node 'x': 'max_respawns' has the wrong type")
    refused(bad, "include: [bad]\n", "include cycle")
    refused(bad, "nodes:\n  - {name: x, package: p, executable: e}\noverrides: {y.a: 1}\n",
            "override 'y.a' names no node")
    with pytest.raises(ProfileError, match="no launch profile 'nope'.*available: .*heartbeat_trio"):
        load_profile("nope")
    with pytest.raises(ProfileError, match="must look like node.parameter=value or argument=value"):
        parse_set(["rate-hz=3"])
    with pytest.raises(ProfileError, match="must look like node.parameter=value"):
        parse_set([".rate=3"])
    with pytest.raises(ProfileError, match="heartbeat_trio' has no argument 'rate' \\(arguments: none"):
        load_profile("heartbeat_trio", parse_set(["rate=3"]))


def test_profile_arguments_set_their_targets(tmp_path, monkeypatch):
    write(tmp_path, "base", """
nodes:
  - {name: one, package: dec_common, executable: heartbeat, parameters: {message: own}}
  - {name: two, package: dec_common, executable: heartbeat}
arguments:
  site:
    description: the site file
    sets: {one.file: "{site}", two.files: ["fixed.json", "{site}"], two.label: "site {site}"}
""")
    top = write(tmp_path, "top", """
include: [base]
arguments:
  rate: {description: how fast, sets: {one.rate_hz: "{rate}", two.rate_hz: "{rate}"}}
""")
    profile = load_profile(str(top))
    assert set(profile.arguments) == {"site", "rate"} and profile.arguments["site"].description == "the site file"
    assert profile.node("one").parameters == {"message": "own"} and profile.node("two").parameters == {}
    (tmp_path / "gallery.yaml").write_text("x: 1\n")
    monkeypatch.chdir(tmp_path)          # an existing relative file becomes absolute; a name stays as it is
    profile = load_profile(str(top), parse_set(["site=gallery.yaml", "rate=2.5", "two.rate_hz=9.0"]))
    site = str(tmp_path / "gallery.yaml")
    assert profile.node("one").parameters == {"message": "own", "file": site, "rate_hz": 2.5}   # the value's type kept
    assert profile.node("two").parameters == {"files": ["fixed.json", site], "label": f"site {site}",
                                              "rate_hz": 9.0}       # node.param beats the argument
    assert load_profile(str(top), parse_set(["site=hall"])).node("one").parameters["file"] == "hall"
    one = load_profile(str(top), parse_set(["site=maps/dec_exhibition.yaml"])).node("one")
    assert one.parameters["file"] == str((config_dir() / "maps" / "dec_exhibition.yaml").resolve())   # under config/
    with pytest.raises(ProfileError, match="has no argument 'size' \\(arguments: rate, site"):
        load_profile(str(top), parse_set(["size=3"]))
    bad = tmp_path / "bad.yaml"
    refused(bad, """
nodes: [{name: one, package: dec_common, executable: heartbeat}]
arguments: {site: {sets: {ghost.file: "{site}"}}}
""", "argument 'site' sets 'ghost.file', which names no node")
    refused(bad, "nodes: []\narguments: {site: {sets: {}}}\n", "argument 'site': 'sets' must map node.parameter")
    refused(bad, "nodes: []\narguments: {site: {sets: {one: 1}, default: 2}}\n",
            "argument 'site': needs a mapping with only description, sets")


def test_command_line_and_lookup(tmp_path):
    profile = load_profile("heartbeat_trio")
    cmd = node_command(profile.node("beat_b"), tmp_path)
    assert cmd[0].endswith("lib/dec_common/heartbeat")
    assert ["-r", "__node:=beat_b"] == cmd[2:4] and "/beat_b/beat:=/heartbeats/b" in cmd
    params = tmp_path / "params" / "beat_b.yaml"
    assert "message: b" in params.read_text() and str(params) in cmd
    assert ["-r", "__ns:=/robot"] == node_command(profile.node("beat_c"), tmp_path)[4:6]
    assert resolve_params_file("dec_common_configuration.yaml", "dec_common").is_file()
    with pytest.raises(NotFoundError, match="has no executable 'nope' \\(it has: heartbeat\\)"):
        find_executable("dec_common", "nope")
    with pytest.raises(NotFoundError, match="package 'no_pkg' not found"):
        find_executable("no_pkg", "x")
    with pytest.raises(NotFoundError, match="params file 'missing.yaml' not found"):
        resolve_params_file("missing.yaml", "dec_common")


def test_node_environment_defaults_yield_to_the_caller_and_the_profile(tmp_path):
    node = load_profile("heartbeat_trio").node("beat_a")
    env = node_environment(node, tmp_path, base={"PATH": "/bin"})
    assert env["MALLOC_ARENA_MAX"] == "2" and env["PYTHONUNBUFFERED"] == "1"      # glibc arenas: see launcher.py
    assert env["DEC_RUN_DIR"] == str(tmp_path) and env["DEC_PROFILE"] == "heartbeat_trio" and env["PATH"] == "/bin"
    assert node_environment(node, tmp_path, base={"MALLOC_ARENA_MAX": "8"})["MALLOC_ARENA_MAX"] == "8"
    node.env["MALLOC_ARENA_MAX"] = "4"
    assert node_environment(node, tmp_path, base={"MALLOC_ARENA_MAX": "8"})["MALLOC_ARENA_MAX"] == "4"
