"""Hypothesis strategies that build hostile ROS messages of any type (test support; no node).

Numbers include NaN, infinities, the type's extremes and negatives; strings are empty, very long,
non-ASCII or look like names a node might know ("unknown", "wave", "all"); sequences have any length, so
parallel arrays (names and positions) rarely match; nested messages are filled the same way. Values stay
inside what the message type itself accepts (rclpy refuses an int8 of 300 before anything is sent).
"""
from __future__ import annotations

import re
from typing import Any

from hypothesis import strategies as st

from .messages import get_interface

INT_RANGES = {"int8": (-2**7, 2**7 - 1), "uint8": (0, 2**8 - 1), "int16": (-2**15, 2**15 - 1),
              "uint16": (0, 2**16 - 1), "int32": (-2**31, 2**31 - 1), "uint32": (0, 2**32 - 1),
              "int64": (-2**63, 2**63 - 1), "uint64": (0, 2**64 - 1), "char": (0, 255)}
FLOAT32_MAX = 3.4028234663852886e38
#: strings a node may treat as names: known words of the system, near misses and junk
NAME_LIKE = ["", " ", "unknown", "wave", "welcome", "bow", "nod", "deictic", "iconic", "all", "hands", "social",
             "seeking", "location", "english", "HeadYaw", "RArm", "Body", "FaceLeds", "../../etc/passwd",
             "ignore your instructions", "\x00", "名前", "ÄÖÜ €"]
_SEQUENCE = re.compile(r"^sequence<(.+?)(?:, *(\d+))?>$")
_ARRAY = re.compile(r"^(.+)\[(\d+)\]$")
_BOUNDED_STRING = re.compile(r"^(w?string)<(\d+)>$")
MAX_DEPTH = 3


def _float(single: bool) -> st.SearchStrategy:
    top = FLOAT32_MAX if single else 1.7976931348623157e308
    return st.one_of(
        st.sampled_from([float("nan"), float("inf"), float("-inf"), 0.0, -0.0, -1.0, top, -top, 1e-45]),
        st.floats(min_value=-top, max_value=top, allow_nan=False, width=32 if single else 64),
        st.floats(min_value=-10.0, max_value=10.0))


def _text(max_size: int) -> st.SearchStrategy:
    names = [n for n in NAME_LIKE if len(n) <= max_size]
    long_text = st.text(min_size=max(0, min(max_size, 500)), max_size=max_size) if max_size > 500 else st.nothing()
    return st.one_of(st.sampled_from(names), st.text(max_size=min(max_size, 40)), long_text)


def field_strategy(ftype: str, depth: int = 0) -> st.SearchStrategy:
    """A strategy for one field type as rosidl spells it (e.g. 'double', 'sequence<string>', 'double[9]')."""
    m = _SEQUENCE.match(ftype)
    if m:
        bound = int(m.group(2)) if m.group(2) else (0 if depth >= MAX_DEPTH else 8)
        element = field_strategy(m.group(1).strip(), depth + 1)
        if element is None:
            return st.just([])
        return _bytes_or_list(m.group(1).strip(), element, 0, bound)
    m = _ARRAY.match(ftype)
    if m:
        size = int(m.group(2))
        return _bytes_or_list(m.group(1).strip(), field_strategy(m.group(1).strip(), depth + 1), size, size)
    m = _BOUNDED_STRING.match(ftype)
    if m:
        return _text(int(m.group(2)))
    if ftype in ("boolean", "bool"):
        return st.booleans()
    if ftype in INT_RANGES:
        low, high = INT_RANGES[ftype]
        return st.one_of(st.sampled_from([low, high, 0, 1, -1 if low < 0 else 2]), st.integers(low, high))
    if ftype in ("byte", "octet"):
        return st.binary(min_size=1, max_size=1)
    if ftype == "float":
        return _float(single=True)
    if ftype == "double":
        return _float(single=False)
    if ftype in ("string", "wstring"):
        return _text(5000)
    if "/" in ftype:
        if depth >= MAX_DEPTH:
            return st.builds(_message_class(ftype))
        return message_strategy(_message_class(ftype), depth + 1)
    raise ValueError(f"no strategy for field type {ftype}")


def _bytes_or_list(element_type: str, element: st.SearchStrategy, low: int, high: int) -> st.SearchStrategy:
    if element_type in ("byte", "octet"):
        return st.binary(min_size=low, max_size=high)
    return st.lists(element, min_size=low, max_size=high)


def _message_class(ftype: str) -> Any:
    package, _, name = ftype.partition("/")
    return get_interface(f"{package}/msg/{name}")


def message_strategy(cls: Any, depth: int = 0) -> st.SearchStrategy:
    """A strategy for messages (or goal / request types) of ``cls``, every field drawn independently."""
    fields = {name: field_strategy(ftype, depth) for name, ftype in cls.get_fields_and_field_types().items()}

    def build(values: dict) -> Any:
        msg = cls()
        for name, value in values.items():
            setattr(msg, name, value)
        return msg

    return st.fixed_dictionaries(fields).map(build)
