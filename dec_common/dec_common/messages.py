"""Interface types by name, and messages to and from plain data (YAML), with clear errors.

The same conventions as ros2cli: ``pkg/msg/Name`` (or ``pkg/Name``), YAML mappings filled into the
generated classes, ``now`` for a builtin_interfaces/Time and ``auto`` for a std_msgs/Header.
"""
from __future__ import annotations

import array
import importlib
import re
from typing import Any, Optional

_KINDS = ("msg", "srv", "action")
_INT_TYPES = {"byte", "char", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64",
              "octet"}
_FLOAT_TYPES = {"float", "double", "float32", "float64"}
_SEQ = re.compile(r"^sequence<([^,>]+)(?:,\s*\d+)?>$")
_ARR = re.compile(r"^(.+)\[(\d*)\]$")


class MessageError(ValueError):
    """A field that does not exist or a value of the wrong type, with the field's path."""


def split_type_name(name: str) -> tuple[str, str, str]:
    """'pkg/msg/Name' or 'pkg/Name' -> (pkg, kind, Name); kind defaults to msg."""
    parts = name.strip().split("/")
    if len(parts) == 2:
        parts = [parts[0], "msg", parts[1]]
    if len(parts) != 3 or parts[1] not in _KINDS or not all(parts):
        raise MessageError(f"'{name}' is not an interface name like pkg/msg/Name, pkg/srv/Name or "
                           f"pkg/action/Name")
    return parts[0], parts[1], parts[2]


def get_interface(name: str) -> Any:
    """The generated class for an interface name; MessageError if it cannot be imported."""
    pkg, kind, cls = split_type_name(name)
    try:
        module = importlib.import_module(f"{pkg}.{kind}")
    except ImportError as exc:
        raise MessageError(f"unknown interface package '{pkg}' ({kind}): {exc}") from exc
    try:
        return getattr(module, cls)
    except AttributeError:
        raise MessageError(f"package '{pkg}' has no {kind} named '{cls}'") from None


def type_name(msg_or_class: Any) -> str:
    """'pkg/msg/Name' of a message instance or class."""
    cls = msg_or_class if isinstance(msg_or_class, type) else type(msg_or_class)
    module = cls.__module__.split(".")
    return f"{module[0]}/{module[1]}/{cls.__name__}"


def _element_type(ftype: str) -> Optional[str]:
    m = _SEQ.match(ftype)
    if m:
        return m.group(1).strip()
    m = _ARR.match(ftype)
    if m:
        return m.group(1).strip()
    return None


def _base(ftype: str) -> str:
    return re.sub(r"<\d+>$", "", ftype)  # bounded strings: string<10>


def _convert_scalar(ftype: str, value: Any, path: str) -> Any:
    base = _base(ftype)
    if base == "boolean" or base == "bool":
        if not isinstance(value, bool):
            raise MessageError(f"field '{path}' expects a boolean, got {value!r}")
        return value
    if base in _INT_TYPES:
        if isinstance(value, bool) or not isinstance(value, int):
            if base in ("byte", "octet") and isinstance(value, (bytes, bytearray)) and len(value) == 1:
                return bytes(value)
            raise MessageError(f"field '{path}' expects an integer ({base}), got {value!r}")
        if base in ("byte", "octet"):
            return bytes([value])
        return value
    if base in _FLOAT_TYPES:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            if isinstance(value, str) and value.strip().lower() in ("nan", ".nan", "inf", "-inf"):
                return float(value.strip().lstrip("."))
            raise MessageError(f"field '{path}' expects a number ({base}), got {value!r}")
        return float(value)
    if base in ("string", "wstring"):
        if not isinstance(value, str):
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                return str(value)
            raise MessageError(f"field '{path}' expects a string, got {value!r}")
        return value
    raise MessageError(f"field '{path}': unsupported type {ftype}")


def _is_message_type(ftype: str) -> bool:
    return "/" in ftype


def _nested_class(ftype: str) -> Any:
    pkg, _, name = ftype.partition("/")
    return get_interface(f"{pkg}/msg/{name}")


def fill_message(msg: Any, values: Any, path: str = "") -> Any:
    """Set the fields of ``msg`` from a mapping (nested mappings for nested messages); returns msg."""
    if values is None:
        return msg
    fields = msg.get_fields_and_field_types()
    prefix = f"{path}." if path else ""
    if isinstance(values, str) and type_name(msg) == "std_msgs/msg/Header" and values == "auto":
        from .time_stamps import now_stamp
        msg.stamp = now_stamp()
        return msg
    if isinstance(values, str) and type_name(msg) == "builtin_interfaces/msg/Time" and values == "now":
        from .time_stamps import now_stamp
        stamp = now_stamp()
        msg.sec, msg.nanosec = stamp.sec, stamp.nanosec
        return msg
    if not isinstance(values, dict):
        raise MessageError(f"'{path or type_name(msg)}' expects a mapping of fields, got {values!r}")
    for key, value in values.items():
        if key not in fields:
            raise MessageError(f"unknown field '{prefix}{key}' in {type_name(msg)} "
                               f"(fields: {', '.join(fields) or 'none'})")
        ftype = fields[key]
        fpath = prefix + key
        element = _element_type(ftype)
        if element is not None:
            if isinstance(value, (bytes, bytearray)) and element in ("uint8", "byte", "octet", "char"):
                value = list(value)
            if not isinstance(value, (list, tuple)):
                raise MessageError(f"field '{fpath}' expects a list, got {value!r}")
            if _is_message_type(element):
                cls = _nested_class(element)
                items = [fill_message(cls(), v, f"{fpath}[{i}]") for i, v in enumerate(value)]
            else:
                items = [_convert_scalar(element, v, f"{fpath}[{i}]") for i, v in enumerate(value)]
            try:
                setattr(msg, key, items)
            except (AssertionError, ValueError, TypeError) as exc:
                raise MessageError(f"field '{fpath}': {exc}") from exc
        elif _is_message_type(ftype):
            fill_message(getattr(msg, key), value, fpath)
        else:
            try:
                setattr(msg, key, _convert_scalar(ftype, value, fpath))
            except (AssertionError, ValueError, TypeError) as exc:
                raise MessageError(f"field '{fpath}': {exc}") from exc
    return msg


def message_to_dict(msg: Any) -> Any:
    """Plain Python data (dicts, lists, numbers, strings) for a message, e.g. to print as YAML."""
    if hasattr(msg, "get_fields_and_field_types"):
        return {name: message_to_dict(getattr(msg, name)) for name in msg.get_fields_and_field_types()}
    if isinstance(msg, (list, tuple, array.array)):
        return [message_to_dict(v) for v in msg]
    if hasattr(msg, "tolist"):  # numpy arrays of fixed-size fields
        return msg.tolist()
    if isinstance(msg, bytes):
        return list(msg) if len(msg) != 1 else msg[0]
    return msg


def message_from_yaml(cls: Any, text: str) -> Any:
    """Parse YAML text (e.g. "{data: hello}") into a new message of ``cls``."""
    import yaml
    try:
        values = yaml.safe_load(text) if text and text.strip() else {}
    except yaml.YAMLError as exc:
        raise MessageError(f"values are not valid YAML: {exc}") from exc
    return fill_message(cls(), values)
