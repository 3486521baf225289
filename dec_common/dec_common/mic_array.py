"""Pepper's four head microphones: where they are, and how a sound source reaches each of them (no rclpy).

Used by speech_event (sound direction) and by the simulator, which renders a visitor's voice into the four
channels with the delays and levels their position gives.

Microphone positions (metres, in the ``Head`` frame: x forward, y left, z up; the published Pepper
hardware layout, four microphones on top of the head):

=============  =======  =======  ======
microphone       x        y        z
=============  =======  =======  ======
rear left      -0.0267   0.0343  0.2066
rear right     -0.0267  -0.0343  0.2066
front left      0.0313   0.0343  0.2066
front right     0.0313  -0.0343  0.2066
=============  =======  =======  ======

The array is planar (all four at one height), so it resolves azimuth but not the sign of elevation.
Recent heads stream them interleaved as channel_map [3, 5, 0, 2] (naoqi_bridge_msgs/AudioBuffer CHANNEL_*
values: rear left, rear right, front left, front right).
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np

SPEED_OF_SOUND = 343.0  # m/s at about 20 degrees C

# AudioBuffer channel constants (naoqi_bridge_msgs/msg/AudioBuffer)
FRONT_LEFT, FRONT_RIGHT, REAR_LEFT, REAR_RIGHT = 0, 2, 3, 5

#: microphone position (m, Head frame) by AudioBuffer channel constant
PEPPER_MICROPHONES: dict[int, tuple[float, float, float]] = {
    REAR_LEFT: (-0.0267, 0.0343, 0.2066),
    REAR_RIGHT: (-0.0267, -0.0343, 0.2066),
    FRONT_LEFT: (0.0313, 0.0343, 0.2066),
    FRONT_RIGHT: (0.0313, -0.0343, 0.2066),
}

#: the interleaving order of recent Pepper heads
PEPPER_CHANNEL_MAP: tuple[int, ...] = (REAR_LEFT, REAR_RIGHT, FRONT_LEFT, FRONT_RIGHT)

#: the Head frame origin (the HeadYaw/HeadPitch joints) above the floor and behind the base centre (m)
HEAD_HEIGHT = 1.0
HEAD_X_OFFSET = -0.038


def microphone_positions(channel_map: Sequence[int] = PEPPER_CHANNEL_MAP) -> np.ndarray:
    """(channels, 3) positions (m, Head frame) in the order of a channel map; KeyError for a channel that
    is not one of Pepper's head microphones."""
    missing = [c for c in channel_map if c not in PEPPER_MICROPHONES]
    if missing:
        raise KeyError(f"channel(s) {missing} are not Pepper head microphones "
                       f"(known: {sorted(PEPPER_MICROPHONES)})")
    return np.array([PEPPER_MICROPHONES[c] for c in channel_map], dtype=np.float64)


def to_head_frame(point: Sequence[float], robot_x: float, robot_y: float, robot_theta: float,
                  head_yaw: float = 0.0, head_pitch: float = 0.0, head_height: float = HEAD_HEIGHT) -> np.ndarray:
    """A point (x, y, z in m, map/world frame) in Pepper's Head frame, from the base pose and the head joints."""
    p = np.asarray(point, dtype=np.float64)
    dx, dy = p[0] - robot_x, p[1] - robot_y
    c, s = math.cos(robot_theta), math.sin(robot_theta)
    base = np.array([c * dx + s * dy - HEAD_X_OFFSET, -s * dx + c * dy, p[2] - head_height])
    cy, sy = math.cos(head_yaw), math.sin(head_yaw)
    yawed = np.array([cy * base[0] + sy * base[1], -sy * base[0] + cy * base[1], base[2]])
    cp, sp = math.cos(head_pitch), math.sin(head_pitch)
    # HeadPitch turns about y (positive looks down): undo it
    return np.array([cp * yawed[0] - sp * yawed[2], yawed[1], sp * yawed[0] + cp * yawed[2]])


def azimuth_deg(point_head: Sequence[float]) -> float:
    """Azimuth (deg, counter-clockwise from straight ahead, positive to the left) of a Head-frame point."""
    return math.degrees(math.atan2(point_head[1], point_head[0]))


def arrival(source_head: Sequence[float], channel_map: Sequence[int] = PEPPER_CHANNEL_MAP,
            reference_distance: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """(delays in s relative to the nearest microphone, gains = reference_distance / distance) per channel."""
    mics = microphone_positions(channel_map)
    distances = np.linalg.norm(mics - np.asarray(source_head, dtype=np.float64)[None, :], axis=1)
    distances = np.maximum(distances, 0.05)
    delays = (distances - distances.min()) / SPEED_OF_SOUND
    return delays, reference_distance / distances


def fractional_delay(samples: np.ndarray, delay_samples: np.ndarray, extra: int) -> np.ndarray:
    """Mono samples delayed by a (fractional) number of samples per output channel: (n + extra, channels).
    Done as a phase shift in the frequency domain over a zero-padded block (exact for band-limited audio)."""
    n = len(samples) + extra
    size = 1 << int(math.ceil(math.log2(max(n + 64, 2))))
    spectrum = np.fft.rfft(samples.astype(np.float64), size)
    omega = 2.0 * math.pi * np.fft.rfftfreq(size)  # radians per sample
    shifted = spectrum[None, :] * np.exp(-1j * omega[None, :] * np.asarray(delay_samples)[:, None])
    return np.fft.irfft(shifted, size, axis=1)[:, :n].T


def render_source(samples: np.ndarray, rate: int, source_head: Sequence[float],
                  channel_map: Sequence[int] = PEPPER_CHANNEL_MAP, gain: float = 1.0,
                  reference_distance: float = 1.0) -> np.ndarray:
    """A mono sound (float, -1..1) emitted at ``source_head`` (m, Head frame) as the head microphones hear
    it: (frames, channels) float32 in channel-map order, each channel delayed by its extra path length
    (fractional samples) and scaled by ``gain * reference_distance / distance``. The block is longer than
    the input by the largest delay (rounded up), so nothing is cut off."""
    delays, gains = arrival(source_head, channel_map, reference_distance)
    delay_samples = delays * rate
    extra = int(math.ceil(delay_samples.max())) + 1
    out = fractional_delay(np.asarray(samples, dtype=np.float64), delay_samples, extra)
    return (out * (gain * gains)[None, :]).astype(np.float32)


def render_in_room(samples: np.ndarray, rate: int, source_world: Sequence[float], robot_x: float,
                   robot_y: float, robot_theta: float, head_yaw: float = 0.0, head_pitch: float = 0.0,
                   channel_map: Sequence[int] = PEPPER_CHANNEL_MAP, gain: float = 1.0) -> np.ndarray:
    """A mono sound emitted at a world point (e.g. a visitor's mouth) as the robot's head microphones hear
    it, from the base pose and head joints: ``render_source`` of ``to_head_frame``; ``gain`` is the level
    at 1 m."""
    source = to_head_frame(source_world, robot_x, robot_y, robot_theta, head_yaw, head_pitch)
    return render_source(samples, rate, source, channel_map, gain)
