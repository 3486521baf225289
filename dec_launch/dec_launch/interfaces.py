"""Interface definitions from the install prefixes, as ros2 interface list / show print them."""
from __future__ import annotations

from pathlib import Path

from .executables import prefixes

_PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
               "uint32", "int64", "uint64", "string", "wstring", "duration", "time"}


def list_interfaces() -> list[str]:
    """Every pkg/kind/Name with a definition file under <prefix>/share/<pkg>/<kind>/."""
    found = set()
    for prefix in prefixes():
        share = prefix / "share"
        if not share.is_dir():
            continue
        for kind in ("msg", "srv", "action"):
            for path in share.glob(f"*/{kind}/*.{kind}"):
                found.add(f"{path.parent.parent.name}/{kind}/{path.stem}")
    return sorted(found)


def definition_file(name: str) -> Path:
    parts = name.split("/")
    if len(parts) == 2:
        parts = [parts[0], "msg", parts[1]]
    if len(parts) != 3:
        raise FileNotFoundError(f"'{name}' is not an interface name like pkg/msg/Name")
    pkg, kind, cls = parts
    for prefix in prefixes():
        path = prefix / "share" / pkg / kind / f"{cls}.{kind}"
        if path.is_file():
            return path
    raise FileNotFoundError(f"unknown interface '{name}'")


def interface_text(name: str, expand: bool = True, indent: str = "") -> str:
    """The definition text; nested message types are expanded below their field, tab-indented."""
    path = definition_file(name)
    pkg = path.parent.parent.name
    lines = []
    for line in path.read_text().splitlines():
        lines.append(indent + line)
        if not expand:
            continue
        body = line.split("#", 1)[0].strip()
        if not body or "=" in body or body == "---":
            continue
        ftype = body.split()[0]
        base = ftype.split("[")[0].split("<")[0]
        if base in _PRIMITIVES:
            continue
        nested = base if "/" in base else f"{pkg}/{base}"
        if base == "Header":
            nested = "std_msgs/Header"
        try:
            lines.append(interface_text(nested.replace("/", "/msg/", 1), True, indent + "\t"))
        except FileNotFoundError:
            pass
    return "\n".join(lines)
