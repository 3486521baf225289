"""Pepper's head microphones: geometry, arrival delays and levels, multi-microphone rendering."""
import math

import numpy as np
import pytest

from dec_common.mic_array import (
    FRONT_LEFT,
    FRONT_RIGHT,
    PEPPER_CHANNEL_MAP,
    SPEED_OF_SOUND,
    arrival,
    azimuth_deg,
    microphone_positions,
    render_source,
    to_head_frame,
)


def test_positions_follow_the_channel_map():
    mics = microphone_positions(PEPPER_CHANNEL_MAP)
    assert mics.shape == (4, 3)
    assert mics[2][0] > 0 and mics[2][1] > 0          # front left: forward and to the left
    assert np.allclose(mics[:, 2], mics[0, 2])          # one plane
    with pytest.raises(KeyError, match="not Pepper head microphones"):
        microphone_positions([0, 1])


def test_a_source_in_front_reaches_the_front_microphones_first_and_louder():
    delays, gains = arrival((1.5, 0.0, 0.2), PEPPER_CHANNEL_MAP)
    rear, front = delays[:2], delays[2:]
    assert np.all(front < rear) and np.allclose(front, 0.0)
    assert rear[0] == pytest.approx(0.058 / SPEED_OF_SOUND, rel=0.05)     # 5.8 cm further back
    assert np.all(gains[2:] > gains[:2])
    delays, _ = arrival((0.0, 2.0, 0.2), [FRONT_LEFT, FRONT_RIGHT])         # to the left
    assert delays[0] == 0.0 and delays[1] == pytest.approx(0.0686 / SPEED_OF_SOUND, rel=0.05)


def test_rendering_delays_each_channel_by_its_fractional_path_difference():
    rate = 48000
    rng = np.random.default_rng(0)
    noise = rng.standard_normal(rate // 2) * 0.1
    source = (0.3, -1.2, 0.25)                          # to the right, slightly ahead
    out = render_source(noise, rate, source, PEPPER_CHANNEL_MAP, gain=0.5)
    delays, gains = arrival(source, PEPPER_CHANNEL_MAP)
    assert out.shape[1] == 4 and out.shape[0] >= len(noise) + int(delays.max() * rate)
    spectrum = np.fft.rfft(out.astype(np.float64), axis=0)
    ref = np.fft.rfft(noise, out.shape[0])
    freqs = np.fft.rfftfreq(out.shape[0], 1 / rate)
    band = (freqs > 200) & (freqs < 4000)
    for c in range(4):
        phase = np.unwrap(np.angle(spectrum[band, c] / ref[band]))
        slope = np.polyfit(2 * np.pi * freqs[band], phase, 1)[0]
        assert -slope == pytest.approx(delays[c], abs=2e-6)                  # within 0.1 sample
        level = np.sqrt(np.mean(out[:len(noise), c] ** 2)) / np.sqrt(np.mean(noise ** 2))
        assert level == pytest.approx(0.5 * gains[c], rel=0.02)


def test_world_points_in_the_head_frame():
    # robot at (1, 0) facing +y; a visitor 2 m further along +y at mouth height 1.6 m
    p = to_head_frame((1.0, 2.0, 1.6), 1.0, 0.0, math.pi / 2)
    assert azimuth_deg(p) == pytest.approx(0.0, abs=2.0) and p[2] == pytest.approx(0.6)
    # the head turned 30 deg to the left: the visitor appears 30 deg to the right
    p = to_head_frame((1.0, 2.0, 1.6), 1.0, 0.0, math.pi / 2, head_yaw=math.radians(30))
    assert azimuth_deg(p) == pytest.approx(-30.0, abs=2.0)
    # a visitor to the robot's left
    assert azimuth_deg(to_head_frame((-1.0, 0.0, 1.0), 1.0, 0.0, math.pi / 2)) == pytest.approx(90.0, abs=2.0)


def test_rendering_in_the_room_follows_the_robot_pose():
    from dec_common.mic_array import render_in_room
    rate = 48000
    burst = np.random.default_rng(2).standard_normal(4800) * 0.1
    # a visitor to the robot's left (the robot faces +x): the left microphones hear it first and louder
    out = render_in_room(burst, rate, (1.0, 2.0, 1.5), 1.0, 0.0, 0.0, gain=0.6)
    level = np.sqrt(np.mean(out ** 2, axis=0))
    rl, rr, fl, fr = level
    assert rl > rr and fl > fr
    assert level.mean() == pytest.approx(0.6 * 0.1 / 2.06, rel=0.1)       # about 2.06 m away
