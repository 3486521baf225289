"""Fixtures of the behaviour tree tests."""
import pytest

from behavior_controller.bt_node import TreeContext
from behavior_controller.bt_testing import FakeClock


@pytest.fixture
def ctx():
    """A tree context on a fake clock (BT.CPP's sleeps become moves of it)."""
    return TreeContext(clock=FakeClock())
