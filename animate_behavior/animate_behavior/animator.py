"""The idle animation: random targets around the home pose, exponential smoothing, alternating base turns,
and the eye LED cascade timing (no rclpy; time is passed in)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np

from .limbs import AnimationData


@dataclass
class AnimatorSettings:
    update_rate: float = 30.0
    smoothing: float = 0.15
    interval_min: float = 2.5
    interval_max: float = 4.5
    rotation_interval: float = 5.0
    rotation_speed: float = 0.3          # rad/s
    rotation_angle: float = math.radians(45.0)
    base_command_interval: float = 0.2   # s between velocity commands while a turn runs


class Animator:
    """State of one animation goal; ``tick(now)`` returns the joint command and the base velocity."""

    def __init__(self, data: AnimationData, mode: str, selected_range: float, settings: AnimatorSettings,
                 start: float, current: Optional[dict[str, float]] = None, seed: Optional[int] = None):
        self.data = data
        self.mode = mode
        self.range = min(1.0, max(0.0, selected_range))
        self.s = settings
        self.rng = np.random.default_rng(seed)
        limb_names, self.rotation = data.modes[mode]
        self.limbs = [data.limbs[n] for n in limb_names]
        self.joints = [j for limb in self.limbs for j in limb.joints]
        home = {j: h for limb in self.limbs for j, h in zip(limb.joints, limb.home)}
        self.home = home
        self.command = {j: (current or {}).get(j, home[j]) for j in self.joints}
        self.target = dict(home)
        self.gestures = 0
        self.current_limb = ""
        self.breathing = data.breathing.get(mode)
        self.start = start
        self.next_gesture = start if mode != "home" and not self.breathing else math.inf
        self.next_turn = start + settings.rotation_interval
        self.turn_until = 0.0
        self.turn_direction = 1.0
        self._next_base_command = 0.0

    def _new_target(self) -> None:
        limb = self.limbs[int(self.rng.integers(len(self.limbs)))]
        for limb_ in self.limbs:
            for j, h, r, (lo, hi) in zip(limb_.joints, limb_.home, limb_.max_range, limb_.soft_limits):
                self.target[j] = float(np.clip(h + self.range * r * self.rng.uniform(-1.0, 1.0), lo, hi))
        self.current_limb = limb.name
        self.gestures += 1

    def tick(self, now: float) -> tuple[list[str], list[float], Optional[float]]:
        """(joint names, smoothed angles, base angular velocity to send now or None). The base gets a
        command only while a turn runs (every ``base_command_interval``) and one stop (0.0) when it ends,
        so between turns another node's velocity commands are left alone."""
        if self.joints and now >= self.next_gesture:
            self._new_target()
            self.next_gesture = now + self.rng.uniform(self.s.interval_min, self.s.interval_max)
        if self.breathing:
            phase = math.sin(2.0 * math.pi * (now - self.start) / self.breathing)
            for limb in self.limbs:
                for j, h, r in zip(limb.joints, limb.home, limb.max_range):
                    self.target[j] = h + self.range * r * phase
            self.current_limb = "breathing"
        a = self.s.smoothing
        for j in self.joints:
            self.command[j] += a * (self.target[j] - self.command[j])
        base = None
        if self.rotation:
            if now >= self.next_turn:
                self.turn_until = now + self.s.rotation_angle / self.s.rotation_speed
                self.next_turn = now + self.s.rotation_interval + (self.turn_until - now)
                self._next_base_command = now
            if now < self.turn_until:
                if now >= self._next_base_command:
                    base = self.turn_direction * self.s.rotation_speed
                    self._next_base_command = now + self.s.base_command_interval
            elif self.turn_until:
                base = 0.0                    # the one stop at the end of the turn
                self.turn_direction *= -1.0   # the next turn goes back
                self.turn_until = 0.0
        return list(self.joints), [self.command[j] for j in self.joints], base

    @property
    def turning(self) -> bool:
        return bool(self.turn_until)

    def at_home(self, tolerance: float = 0.01) -> bool:
        return all(abs(self.command[j] - self.home[j]) <= tolerance for j in self.joints)


@dataclass
class LedStep:
    at: float          # seconds from the start of the cycle
    leds: tuple[str, ...]
    intensity: float   # 1 = white, 0 = dark
    fade: float        # seconds


def led_cycle(layers, white_step: float, dark_step: float, fade: float, white_hold: float,
              dark_pause: float) -> tuple[list[LedStep], float]:
    """One cascade: each layer fades to white in turn (white_step apart), all hold white, then each layer
    fades dark in turn (dark_step apart), then a dark pause. Returns (steps, cycle length)."""
    steps, t = [], 0.0
    for layer in layers:
        steps.append(LedStep(t, tuple(layer), 1.0, fade))
        t += white_step
    t += white_hold
    for layer in layers:
        steps.append(LedStep(t, tuple(layer), 0.0, fade))
        t += dark_step
    return steps, t + dark_pause
