"""Every node's package YAML (<pkg>/config/<pkg>_configuration.yaml) holds exactly the node's parameter
table: each key declared by the node, each value equal to the ParamSpec default, no declared key missing.
Nodes are found through the workspace's console scripts, so new packages are checked by themselves."""
import importlib
import inspect
from importlib.metadata import entry_points
from pathlib import Path

import pytest
import yaml

from dec_common.parameters import with_common

ROOT = Path(__file__).resolve().parents[1]
CONFIG_FILES = sorted(ROOT.glob("*/config/*_configuration.yaml"))


def parameter_table(node_name: str):
    """The ParamSpecs of the node whose executable is ``node_name`` (its module's PARAMETERS table)."""
    scripts = {e.name: e for e in entry_points(group="console_scripts")}
    assert node_name in scripts, f"no executable named after node '{node_name}'"
    module = importlib.import_module(scripts[node_name].value.split(":")[0])
    tables = [c.PARAMETERS for _, c in inspect.getmembers(module, inspect.isclass)
              if c.__module__ == module.__name__ and getattr(c, "PARAMETERS", None)]
    tables += [module.PARAMETERS] if hasattr(module, "PARAMETERS") else []
    assert len(tables) == 1, f"{module.__name__}: expected one parameter table, found {len(tables)}"
    return {spec.name: spec for spec in with_common(tables[0])}


def flat(params: dict, prefix: str = "") -> dict:
    """Nested parameter groups (llm: {model: ...}) as ROS names them (llm.model)."""
    out = {}
    for key, value in (params or {}).items():
        if isinstance(value, dict):
            out.update(flat(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


def equal(spec_default, value) -> bool:
    if isinstance(spec_default, (list, tuple)):
        return list(spec_default) == list(value or [])
    if isinstance(spec_default, float) and isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value) == spec_default
    return type(value) is type(spec_default) and value == spec_default


@pytest.mark.parametrize("path", CONFIG_FILES, ids=lambda p: p.parent.parent.name)
def test_package_yaml_matches_the_parameter_table(path):
    data = yaml.safe_load(path.read_text())
    shared = flat((data.get("/**") or {}).get("ros__parameters", {}))
    nodes = [n for n in data if n != "/**"]
    assert nodes, f"{path}: no node section"
    problems = []
    declared_anywhere = set()
    for node in nodes:
        specs = parameter_table(node)
        declared_anywhere |= set(specs)
        own = flat((data[node] or {}).get("ros__parameters", {}))
        values = {**shared, **own}
        problems += [f"{node}: '{k}' is not a parameter of the node" for k in own if k not in specs]
        problems += [f"{node}: '{k}' = {v!r} in the file, {specs[k].default!r} in the table"
                     for k, v in values.items() if k in specs and not equal(specs[k].default, v)]
        problems += [f"{node}: '{k}' is missing from the file" for k in specs if k not in values]
    problems += [f"/**: '{k}' is declared by no node of the file" for k in shared if k not in declared_anywhere]
    assert not problems, f"{path.relative_to(ROOT)}:\n" + "\n".join(problems)
