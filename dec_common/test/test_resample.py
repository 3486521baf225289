"""dec_common.audio.resample: numpy polyphase resampling, the same result as scipy.signal.resample_poly."""
from math import gcd

import numpy as np
import pytest
from scipy.signal import resample_poly as scipy_resample_poly

from dec_common.audio import resample


@pytest.mark.parametrize("rate_in,rate_out", [(22050, 48000), (48000, 16000), (24000, 48000), (16000, 22050),
                                              (48000, 44100), (44100, 16000), (8000, 48000)])
@pytest.mark.parametrize("shape", [(1,), (3,), (2500,), (4000, 2), (1200, 4)])
def test_matches_scipy_resample_poly(rate_in, rate_out, shape):
    x = np.random.default_rng(7).standard_normal(shape).astype(np.float32)
    g = gcd(rate_in, rate_out)
    expected = scipy_resample_poly(x, rate_out // g, rate_in // g, axis=0)
    got = resample(x, rate_in, rate_out)
    assert got.dtype == np.float32 and got.shape == expected.shape
    np.testing.assert_allclose(got, expected, atol=2e-6)


def test_a_tone_keeps_its_frequency_and_level():
    t = np.arange(22050) / 22050.0
    y = resample(np.sin(2 * np.pi * 440.0 * t).astype(np.float32), 22050, 48000)
    assert len(y) == 48000
    spectrum = np.abs(np.fft.rfft(y[4800:-4800] * np.hanning(len(y) - 9600)))
    peak_hz = np.argmax(spectrum) * 48000 / (len(y) - 9600)
    assert abs(peak_hz - 440.0) < 2.0
    assert abs(np.sqrt(np.mean(y[4800:-4800] ** 2)) - np.sqrt(0.5)) < 0.01


def test_same_rate_is_unchanged():
    x = np.ones(10, dtype=np.float32)
    assert resample(x, 16000, 16000) is x
