"""Find packages, executables and params files the way ros2 run and ros2 launch do (no rclpy)."""
from __future__ import annotations

import os
from pathlib import Path

import yaml

from dec_common.paths import config_dir


class NotFoundError(FileNotFoundError):
    """A package, executable or file that is not in the workspace."""


def prefixes() -> list[Path]:
    """The install prefixes on AMENT_PREFIX_PATH, first wins."""
    return [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]


def package_prefix(package: str) -> Path:
    """The prefix a package is installed in (it has share/ament_index/resource_index/packages/<pkg>)."""
    for prefix in prefixes():
        if (prefix / "share" / "ament_index" / "resource_index" / "packages" / package).exists():
            return prefix
    raise NotFoundError(f"package '{package}' not found (is the workspace built and sourced?)")


def package_share(package: str) -> Path:
    return package_prefix(package) / "share" / package


def executables_of(package: str) -> list[str]:
    folder = package_prefix(package) / "lib" / package
    if not folder.is_dir():
        return []
    return sorted(p.name for p in folder.iterdir() if p.is_file() and os.access(p, os.X_OK))


def find_executable(package: str, executable: str) -> Path:
    """lib/<package>/<executable> in the package's prefix; the error lists what the package has."""
    path = package_prefix(package) / "lib" / package / executable
    if path.is_file() and os.access(path, os.X_OK):
        return path
    have = executables_of(package)
    raise NotFoundError(f"package '{package}' has no executable '{executable}' "
                        f"(it has: {', '.join(have) or 'none'})")


def resolve_params_file(name: str, package: str) -> Path:
    """A params file: a path, else <share>/config/<name>, <share>/<name>, config/<name>, config/launch/<name>."""
    direct = Path(name).expanduser()
    if direct.is_absolute():
        if direct.is_file():
            return direct
        raise NotFoundError(f"params file {direct} does not exist")
    candidates = []
    try:
        share = package_share(package)
        candidates += [share / "config" / name, share / name]
    except NotFoundError:
        pass
    candidates += [config_dir() / name, config_dir() / "launch" / name, Path.cwd() / name]
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    raise NotFoundError(f"params file '{name}' not found (tried: {', '.join(map(str, candidates))})")


def write_params_file(path: Path, fqn: str, parameters: dict) -> Path:
    """A ROS 2 params file holding ``parameters`` for the node ``fqn``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump({fqn: {"ros__parameters": parameters}}, sort_keys=True))
    return path
