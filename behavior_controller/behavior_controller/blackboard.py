"""BehaviorTree.CPP-style blackboards: one scope per tree instance, SubTree port remapping, _autoremap
(keys beginning with `_` stay private), `@key` for the root blackboard, and typed reads of `{key}`
references and literals (no ROS)."""
from __future__ import annotations

import re
from typing import Any, Optional

REFERENCE = re.compile(r"^\{([^{}]+)\}$")
_MISSING = object()
_ABSENT = object()


class PortError(ValueError):
    """A port value that cannot be read or converted (the message names the port and value)."""


def reference(raw: Any) -> Optional[str]:
    """The blackboard key of a `{key}` port value, else None."""
    if isinstance(raw, str):
        m = REFERENCE.match(raw.strip())
        if m:
            return m.group(1).strip()
    return None


def convert(value: Any, kind: type, what: str, enums: Optional[dict[str, int]] = None) -> Any:
    """Convert a literal or blackboard value to the port's type (BT.CPP's string conversions; a
    registered scripting enum name reads as its number)."""
    if kind is object or value is None:
        return value
    if enums and isinstance(value, str) and kind in (int, float) and value.strip() in enums:
        return kind(enums[value.strip()])
    if kind is bool:
        if isinstance(value, bool):
            return value
        text = str(value).strip().lower()
        if text in ("true", "1", "yes"):
            return True
        if text in ("false", "0", "no"):
            return False
        raise PortError(f"{what}: {value!r} is not a boolean (true/false)")
    if kind in (int, float):
        if isinstance(value, bool):
            raise PortError(f"{what}: {value!r} is not a number")
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise PortError(f"{what}: {value!r} is not a number") from None
        if kind is int:
            if number != int(number):
                raise PortError(f"{what}: {value!r} is not an integer")
            return int(number)
        return number
    if kind is str:
        return value if isinstance(value, str) else str(value)
    if kind is list:
        if isinstance(value, (list, tuple)):
            return list(value)
        if isinstance(value, str):
            return [v.strip() for v in value.split(";") if v.strip()]
        raise PortError(f"{what}: {value!r} is not a list")
    return value


class Blackboard:
    """Entries of one tree scope. A SubTree's scope maps its keys to the parent's through ``remap``
    (internal key -> "{parent_key}") and, with ``autoremap``, shares every other key that does not begin
    with `_`. A key `@name` is `name` on the root blackboard, from any scope."""

    def __init__(self, parent: Optional["Blackboard"] = None, remap: Optional[dict[str, str]] = None,
                 autoremap: bool = False):
        self.parent = parent
        self.remap = dict(remap or {})
        self.autoremap = autoremap
        self._entries: dict[str, Any] = {}
        self.root = parent.root if parent is not None else self

    def get(self, key: str, default: Any = _MISSING) -> Any:
        entries = self._entries
        if key in entries:
            return entries[key]
        if key[:1] == "@":
            return self.root.get(key[1:], default) if self.root is not self else self.get(key[1:], default)
        if self.parent is not None:
            if key in self.remap:
                ref = reference(self.remap[key])
                return self.parent.get(ref, default) if ref is not None else self.remap[key]
            if self.autoremap and key[:1] != "_":
                return self.parent.get(key, default)
        if default is _MISSING:
            raise KeyError(key)
        return default

    def has(self, key: str) -> bool:
        """An entry with a value (a declared entry without one, None, does not count)."""
        value = self.get(key, _ABSENT)
        return value is not _ABSENT and value is not None

    def declare(self, key: str) -> None:
        """Create an empty entry (None) where a port maps ``{key}``, as BT.CPP does when it builds a tree,
        so that a script may assign it with ``=``; an entry that exists is left alone."""
        if self.get(key, _ABSENT) is _ABSENT:
            self.set(key, None)

    def set(self, key: str, value: Any) -> None:
        if key[:1] == "@":
            self.root.set(key[1:], value) if self.root is not self else self.set(key[1:], value)
            return
        if self.parent is not None and key not in self._entries:
            if key in self.remap:
                ref = reference(self.remap[key])
                if ref is not None:
                    self.parent.set(ref, value)
                    return
            elif self.autoremap and key[:1] != "_":
                self.parent.set(key, value)
                return
        self._entries[key] = value

    def items(self) -> dict[str, Any]:
        return dict(self._entries)
