"""Limb definitions of the idle animation, loaded from data/limbs.yaml and checked against Pepper's
limits (no rclpy)."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import yaml

from dec_common.pepper import GROUPS, JOINTS

MODES = ("all", "body", "hands", "arms", "rotation", "home", "idle")


class LimbError(ValueError):
    """A limb file that cannot be used; names the limb and the joint."""


@dataclass(frozen=True)
class Limb:
    name: str
    joints: tuple[str, ...]
    home: tuple[float, ...]
    max_range: tuple[float, ...]
    soft_limits: tuple[tuple[float, float], ...]


@dataclass(frozen=True)
class AnimationData:
    limbs: dict[str, Limb]
    modes: dict[str, tuple[tuple[str, ...], bool]]   # mode -> (limb names, base rotation)
    led_layers: tuple[tuple[str, ...], ...]
    breathing: dict[str, float] = field(default_factory=dict)   # mode -> breathing period (s)


def load_limbs(path: str | Path) -> AnimationData:
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except (OSError, yaml.YAMLError) as exc:
        raise LimbError(f"{path}: cannot read limb definitions: {exc}") from exc
    limbs = {}
    for name, spec in (data.get("limbs") or {}).items():
        where = f"{path}: limb '{name}'"
        joints = tuple(spec.get("joints") or ())
        home, rng = tuple(spec.get("home") or ()), tuple(spec.get("max_range") or ())
        if not joints or len(home) != len(joints) or len(rng) != len(joints):
            raise LimbError(f"{where}: joints, home and max_range must have the same non-zero length")
        soft = spec.get("soft_limits") or [[JOINTS[j].lower, JOINTS[j].upper] for j in joints if j in JOINTS]
        if len(soft) != len(joints):
            raise LimbError(f"{where}: soft_limits needs one [min, max] per joint")
        for j, h, (lo, hi) in zip(joints, home, soft):
            if j not in JOINTS or j in GROUPS["Head"]:
                raise LimbError(f"{where}: '{j}' is not an animatable joint (the head belongs to attention)")
            joint = JOINTS[j]
            lo, hi = max(lo, joint.lower), min(hi, joint.upper)
            if not lo <= h <= hi:
                raise LimbError(f"{where}: home {h} of {j} is outside [{lo}, {hi}]")
        limbs[name] = Limb(name, joints, tuple(float(h) for h in home), tuple(float(r) for r in rng),
                           tuple((max(lo, JOINTS[j].lower), min(hi, JOINTS[j].upper))
                                 for j, (lo, hi) in zip(joints, soft)))
    modes, breathing = {}, {}
    for mode, spec in (data.get("modes") or {}).items():
        names = tuple(spec.get("limbs") or ())
        unknown = [n for n in names if n not in limbs]
        if unknown:
            raise LimbError(f"{path}: mode '{mode}' names unknown limbs {unknown}")
        modes[mode] = (names, bool(spec.get("rotation", False)))
        if spec.get("breathing_period") is not None:
            period = float(spec["breathing_period"])
            if not 1.0 <= period <= 30.0:
                raise LimbError(f"{path}: mode '{mode}' breathing_period {period} s must be in 1..30")
            breathing[mode] = period
    missing = [m for m in MODES if m not in modes]
    if missing:
        raise LimbError(f"{path}: modes {missing} are not defined")
    layers = tuple(tuple(layer) for layer in data.get("led_layers") or ())
    return AnimationData(limbs, modes, layers, breathing)
