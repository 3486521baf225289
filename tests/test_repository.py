"""The repository stands alone: generated docs match the registry, nothing points outside the repository."""
import importlib.util
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TEXT_SUFFIXES = {".py", ".md", ".yaml", ".yml", ".xml", ".txt", ".sh", ".cfg", ".toml", ".in", ".msg", ".srv",
                 ".action", ".json", ""}


def tracked_text_files():
    names = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    for name in names.splitlines():
        path = ROOT / name
        if path.suffix in TEXT_SUFFIXES and path.is_file() and path.stat().st_size < 2_000_000:
            try:
                yield path, path.read_text()
            except UnicodeDecodeError:
                continue


def load_render_docs():
    spec = importlib.util.spec_from_file_location("render_docs", ROOT / "tools" / "render_docs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_interface_docs_match_the_registry():
    render_docs = load_render_docs()
    assert render_docs.main(["--check"]) == 0, "docs/interfaces.md is stale: ./dec python tools/render_docs.py"
    assert (ROOT / "docs" / "system_map.png").stat().st_size > 10_000


OUTSIDE = (".." + "/shared", "/work" + "/shared")   # spelled apart so this file does not match itself


def test_nothing_points_outside_the_repository():
    offenders = [f"{path.relative_to(ROOT)}:{n}" for path, text in tracked_text_files()
                 for n, line in enumerate(text.splitlines(), 1) if any(o in line for o in OUTSIDE)]
    assert not offenders, f"references to files users do not have: {offenders}"


ENDPOINT_CALLS = {"create_publisher": 1, "create_lifecycle_publisher": 1, "create_subscription": 1,
                  "create_service": 1, "create_client": 1, "DecActionServer": 2, "DecActionClient": 2,
                  "ActionServer": 2, "ActionClient": 2}
ROS_STANDARD_NAMES = {"/clock"}   # ROS's own global names (the bag player's simulated time)


def test_node_code_spells_no_cross_node_name():
    """Every topic, service and action name in package code comes from the interface registry: a string
    literal is allowed only for the node's private names (~/...) and ROS's own (/clock)."""
    import ast
    offenders = []
    for path in sorted(ROOT.glob("*/*/*.py")):
        if path.parts[-3] in ("tests", "tools", "build", "install") or "/test/" in str(path) or "/bench/" in str(path):
            continue
        for call in (n for n in ast.walk(ast.parse(path.read_text())) if isinstance(n, ast.Call)):
            name = getattr(call.func, "attr", getattr(call.func, "id", ""))
            index = ENDPOINT_CALLS.get(name)
            if index is None or len(call.args) <= index:
                continue
            arg = call.args[index]
            if isinstance(arg, ast.Constant) and isinstance(arg.value, str) and not arg.value.startswith("~") \
                    and arg.value not in ROS_STANDARD_NAMES:
                offenders.append(f"{path.relative_to(ROOT)}:{call.lineno}: {name}(..., {arg.value!r})")
    assert not offenders, "names to take from config/interfaces.yaml:\n" + "\n".join(offenders)


def test_the_licence_file_matches_the_packages():
    import re
    declared = {re.search(r"<license>(.*?)</license>", p.read_text()).group(1)
                for p in ROOT.glob("*/package.xml")}
    assert declared == {"Apache-2.0"}, declared
    text = (ROOT / "LICENSE").read_text()
    assert "Apache License" in text and "Version 2.0, January 2004" in text


def test_no_project_management_words_in_code_and_configs():
    """Parameters and code say what things mean, not where a document defined them."""
    import re
    words = re.compile("|".join([r"\bWP ?\d\b", "deliver" + "able", r"\bD[35]\.\d\b", "work " + "package",
                                 r"\bTable \d+"]), re.IGNORECASE)   # spelled apart: this file must not match
    offenders = [f"{path.relative_to(ROOT)}:{n}" for path, text in tracked_text_files()
                 if path.suffix in (".py", ".yaml", ".xml", ".md", ".cfg", ".msg", ".srv", ".action")
                 and path.parts[len(ROOT.parts)] != "bench"
                 for n, line in enumerate(text.splitlines(), 1) if words.search(line)]
    assert not offenders, offenders
