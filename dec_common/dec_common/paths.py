"""Where the deployment content (top-level config/) is, and how names in parameters become paths."""
from __future__ import annotations

import os
from pathlib import Path
from typing import Optional

CONFIG_ENV = "DEC_CONFIG_DIR"
_MARKER = "interfaces.yaml"


def _search_up(start: Path) -> Optional[Path]:
    for folder in [start, *start.parents]:
        candidate = folder / "config"
        if (candidate / _MARKER).is_file():
            return candidate
    return None


def config_dir() -> Path:
    """The deployment config folder: $DEC_CONFIG_DIR, else the workspace's config/ above this install."""
    env = os.environ.get(CONFIG_ENV)
    if env:
        path = Path(env).expanduser()
        if not (path / _MARKER).is_file():
            raise FileNotFoundError(f"{CONFIG_ENV}={env} does not hold {_MARKER}")
        return path
    for start in (Path(__file__).resolve().parent, Path.cwd().resolve()):
        found = _search_up(start)
        if found is not None:
            return found
    raise FileNotFoundError(
        f"cannot find the pepper-tour config/ folder (with {_MARKER}); set {CONFIG_ENV}")


def workspace_root() -> Path:
    """The folder holding config/ (the colcon workspace in a source checkout)."""
    return config_dir().parent


def resolve_config_path(value: str, subdir: str = "", suffixes: tuple[str, ...] = ()) -> Path:
    """A parameter naming a file: an existing path as given, else a name under config/<subdir>/.

    ``suffixes`` are tried in turn when the bare name has none (e.g. ``tour_sim`` -> ``tour_sim.yaml``).
    Raises FileNotFoundError listing the places that were tried.
    """
    if not value:
        raise FileNotFoundError("empty file name")
    direct = Path(value).expanduser()
    if direct.is_file():
        return direct
    tried = [str(direct)]
    if not direct.is_absolute():
        base = config_dir() / subdir if subdir else config_dir()
        names = [value] + [value + s for s in suffixes if not value.endswith(s)]
        for name in names:
            candidate = base / name
            if candidate.is_file():
                return candidate
            tried.append(str(candidate))
    raise FileNotFoundError(f"file '{value}' not found (tried: {', '.join(tried)})")


def package_data_file(package: str, relative: str, source_file: str) -> Path:
    """A file shipped in a package's share folder (e.g. data/gesture.yaml), or next to its source when
    the package runs from the source tree. ``source_file`` is the caller's __file__ (inside <pkg>/<pkg>/)."""
    try:
        from ament_index_python.packages import get_package_share_directory
        installed = Path(get_package_share_directory(package)) / relative
        if installed.exists():
            return installed
    except Exception:
        pass
    return Path(source_file).resolve().parents[1] / relative
