"""Test-wide isolation: every test gets its own ROS domain, logs go to a temporary folder."""
import importlib
import itertools
import os
import tempfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("ROS_LOG_DIR", tempfile.mkdtemp(prefix="dec-roslog-"))
os.environ.setdefault("DEC_CONFIG_DIR", str(ROOT / "config"))

# pytest's importlib mode names <pkg>/test/test_x.py "<pkg>.test.test_x" and would insert an empty
# "<pkg>" module for the parent, shadowing the installed package: import the real ones first.
for _pkg_dir in sorted(ROOT.glob("*/package.xml")):
    _name = _pkg_dir.parent.name
    if (_pkg_dir.parent / _name / "__init__.py").is_file():
        importlib.import_module(_name)

_BASE_DOMAIN = int(os.environ.get("ROS_DOMAIN_ID", "42"))
# Linux allows domain ids 0..101 and 215..232 with the default port mapping; stay in 10..99
_domains = itertools.cycle([10 + (_BASE_DOMAIN + i) % 90 for i in range(90)])


@pytest.fixture(autouse=True)
def isolated_ros_domain(monkeypatch):
    """A fresh ROS_DOMAIN_ID per test, so nodes of one test never see those of another."""
    domain = next(_domains)
    monkeypatch.setenv("ROS_DOMAIN_ID", str(domain))
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    yield domain
