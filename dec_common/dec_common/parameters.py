"""Typed parameter tables: one declaration per parameter, validated in one place (no rclpy)."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping, Optional, Sequence


class ParameterError(ValueError):
    """A parameter value that is out of range, of the wrong type or not among the allowed choices."""


_TYPE_NAMES = {bool: "bool", int: "integer", float: "double", str: "string"}


@dataclass(frozen=True)
class ParamSpec:
    """One parameter: name, default, description and what values are allowed.

    The type is the type of ``default`` (lists: ``list_of`` gives the element type).
    ``minimum`` / ``maximum`` bound numbers (inclusive); ``choices`` restricts strings or numbers;
    ``allow_empty`` lets a string with choices also be empty.
    """

    name: str
    default: Any
    description: str
    minimum: Optional[float] = None
    maximum: Optional[float] = None
    choices: Optional[Sequence[Any]] = None
    list_of: Optional[type] = None
    allow_empty: bool = False
    read_only: bool = False
    case_insensitive: bool = False
    extra: Mapping[str, Any] = field(default_factory=dict)

    @property
    def value_type(self) -> type:
        if isinstance(self.default, bool):
            return bool
        if isinstance(self.default, (list, tuple)):
            return list
        return type(self.default)

    def allowed_text(self) -> str:
        """Human-readable statement of the allowed values, for error messages and descriptions."""
        parts = []
        if self.value_type is list:
            parts.append(f"a list of {_TYPE_NAMES.get(self.list_of or str, 'values')}")
        else:
            parts.append(_TYPE_NAMES.get(self.value_type, self.value_type.__name__))
        if self.choices is not None:
            parts.append("one of " + ", ".join(repr(c) for c in self.choices))
        if self.minimum is not None and self.maximum is not None:
            parts.append(f"in [{self.minimum}, {self.maximum}]")
        elif self.minimum is not None:
            parts.append(f">= {self.minimum}")
        elif self.maximum is not None:
            parts.append(f"<= {self.maximum}")
        return " ".join(parts)

    def validate(self, value: Any) -> Any:
        """Return ``value`` converted to this parameter's type, or raise ParameterError naming the key."""
        wanted = self.value_type

        def fail(reason: str) -> ParameterError:
            return ParameterError(
                f"parameter '{self.name}': {reason} (got {value!r}; allowed: {self.allowed_text()})")

        if wanted is bool:
            if not isinstance(value, bool):
                raise fail("wrong type")
            return value
        if wanted is int:
            if isinstance(value, bool) or not isinstance(value, int):
                raise fail("wrong type")
            self._check_range(value, fail)
            self._check_choices(value, fail)
            return value
        if wanted is float:
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise fail("wrong type")
            value = float(value)
            if math.isnan(value):
                raise fail("NaN is not allowed")
            self._check_range(value, fail)
            self._check_choices(value, fail)
            return value
        if wanted is str:
            if not isinstance(value, str):
                raise fail("wrong type")
            if self.case_insensitive:
                value = value.lower()
            if not (self.allow_empty and value == ""):
                self._check_choices(value, fail)
            return value
        if wanted is list:
            if not isinstance(value, (list, tuple)):
                raise fail("wrong type")
            element = self.list_of or str
            out = []
            for item in value:
                if element is float and isinstance(item, int) and not isinstance(item, bool):
                    item = float(item)
                if not isinstance(item, element) or (element is int and isinstance(item, bool)):
                    raise fail(f"element {item!r} is not a {_TYPE_NAMES.get(element, element.__name__)}")
                if element in (int, float):
                    self._check_range(item, fail)
                out.append(item)
            return out
        raise fail(f"unsupported parameter type {wanted.__name__}")

    def _check_range(self, value: float, fail) -> None:
        if self.minimum is not None and value < self.minimum:
            raise fail("below the minimum")
        if self.maximum is not None and value > self.maximum:
            raise fail("above the maximum")

    def _check_choices(self, value: Any, fail) -> None:
        if self.choices is not None and value not in self.choices:
            raise fail("not an allowed value")


VERBOSE_MODE = ParamSpec("verbose_mode", False, "Log every step at info level and publish diagnostic output.")
INTERFACES_FILE = ParamSpec("interfaces_file", "", "Interface registry YAML with the ROS names of every "
                            "cross-node topic, service and action (empty: config/interfaces.yaml).")
INTERFACE_OVERRIDES = ParamSpec("interface_overrides", [], "Registry entries to rename for this node, as "
                                "logical_name=ros/name (relative names follow the node's namespace).",
                                list_of=str)
#: the parameters every pepper-tour node has
COMMON_PARAMETERS = (VERBOSE_MODE, INTERFACES_FILE, INTERFACE_OVERRIDES)


def with_common(specs: Iterable[ParamSpec]) -> list[ParamSpec]:
    """The node's own specs plus the parameters every pepper-tour node has (COMMON_PARAMETERS)."""
    specs = list(specs)
    names = [s.name for s in specs]
    duplicates = {n for n in names if names.count(n) > 1}
    if duplicates:
        raise ValueError(f"parameter table declares {sorted(duplicates)} more than once")
    specs.extend(spec for spec in COMMON_PARAMETERS if spec.name not in names)
    return specs


def validate_all(specs: Iterable[ParamSpec], values: Mapping[str, Any]) -> dict[str, Any]:
    """Validate every value against its spec; one ParameterError listing every bad key."""
    errors, out = [], {}
    for spec in specs:
        try:
            out[spec.name] = spec.validate(values[spec.name])
        except ParameterError as exc:
            errors.append(str(exc))
    if errors:
        raise ParameterError("; ".join(errors))
    return out
