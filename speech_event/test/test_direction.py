"""Sound direction (SRP-PHAT) on speech rendered into Pepper's four head microphones."""
import math

import numpy as np
import pytest

from dec_common.audio import resample
from dec_common.mic_array import PEPPER_CHANNEL_MAP, render_source
from speech_event.direction import DirectionEstimator, angle_error_deg

RATE = 48000


def heard_from(speech16k, azimuth_deg, distance=1.5, height=0.4, noise=0.003, seed=0):
    speech = resample(speech16k, 16000, RATE)
    a = math.radians(azimuth_deg)
    block = render_source(speech, RATE, (distance * math.cos(a), distance * math.sin(a), height),
                          PEPPER_CHANNEL_MAP, gain=0.6)
    return block + np.random.default_rng(seed).normal(0, noise, block.shape).astype(np.float32)


@pytest.mark.parametrize("azimuth", [0, 35, 90, 150, 180, -120, -60, -20])
def test_the_direction_of_a_speaker(azimuth, say):
    block = heard_from(say("Excuse me, can you show me the way to the exit?"), azimuth)
    est = DirectionEstimator(RATE, PEPPER_CHANNEL_MAP)
    for at in range(0, len(block), 4096):               # as the microphone buffers arrive
        est.add(block[at:at + 4096])
    d = est.estimate()
    assert angle_error_deg(d.azimuth_deg, azimuth) < 10.0, d
    assert d.confidence > 0.3


def test_diffuse_noise_has_a_low_confidence():
    est = DirectionEstimator(RATE, PEPPER_CHANNEL_MAP)
    est.add(np.random.default_rng(1).normal(0, 0.05, (RATE, 4)).astype(np.float32))
    assert est.estimate().confidence < 0.15


def test_nothing_before_a_full_frame_and_unknown_microphones_are_refused():
    est = DirectionEstimator(RATE, PEPPER_CHANNEL_MAP)
    est.add(np.zeros((100, 4), np.float32))
    assert est.estimate() is None
    with pytest.raises(KeyError):
        DirectionEstimator(RATE, [0, 1])
    with pytest.raises(KeyError, match="3 or more"):
        DirectionEstimator(RATE, [0, 2])            # one pair cannot tell front from back


def test_angle_error_wraps():
    assert angle_error_deg(179.0, -179.0) == pytest.approx(2.0)
    assert angle_error_deg(-90.0, 90.0) == pytest.approx(180.0)
