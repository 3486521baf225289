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
