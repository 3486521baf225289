"""Channel maps, channel selection and the streaming polyphase resampler."""
import numpy as np
import pytest
from scipy.signal import resample_poly

from speech_event.channels import AudioFormatError, StreamResampler, deinterleave, select_channel

PEPPER_MAP = [3, 5, 0, 2]   # rear left, rear right, front left, front right


def interleaved(columns):
    return (np.stack(columns, axis=1) * 32767).astype(np.int16).reshape(-1)


def test_deinterleave_follows_the_channel_map():
    n = 10
    cols = [np.full(n, v) for v in (0.1, 0.2, 0.3, 0.4)]
    block = deinterleave(interleaved(cols), PEPPER_MAP)
    assert block.shape == (n, 4)
    assert np.allclose(block[0], [0.1, 0.2, 0.3, 0.4], atol=1e-4)
    assert deinterleave(list(interleaved(cols)), PEPPER_MAP).shape == (n, 4)    # rclpy gives sequences


def test_a_buffer_that_does_not_divide_into_channels_is_refused():
    with pytest.raises(AudioFormatError, match="do not divide into 4 channels"):
        deinterleave(np.zeros(10, np.int16), PEPPER_MAP)


def test_channel_modes():
    block = np.array([[0.1, 0.2, 0.3, 0.5]] * 4, dtype=np.float32)     # RL RR FL FR
    assert np.allclose(select_channel(block, PEPPER_MAP, "front_pair"), 0.4)
    assert np.allclose(select_channel(block, PEPPER_MAP, "front_left"), 0.3)
    assert np.allclose(select_channel(block, PEPPER_MAP, "front_right"), 0.5)
    assert np.allclose(select_channel(block, PEPPER_MAP, "mix"), 0.275)
    # other maps: a stereo pair, mono (empty map), a map without front microphones
    assert np.allclose(select_channel(block[:, 2:], [0, 2], "front_pair"), 0.4)
    assert np.allclose(select_channel(block[:, :1], [], "front_pair"), 0.1)
    assert np.allclose(select_channel(block[:, :2], [3, 5], "front_left"), 0.15)
    assert np.allclose(select_channel(block[:, :3], [3, 1, 5], "front_pair"), 0.2)    # front centre
    with pytest.raises(AudioFormatError, match="not one of"):
        select_channel(block, PEPPER_MAP, "left")


@pytest.mark.parametrize("rate_in,rate_out", [(48000, 16000), (44100, 16000), (8000, 16000), (16000, 16000),
                                              (32000, 16000)])
def test_chunked_resampling_matches_whole_signal_polyphase(rate_in, rate_out):
    rng = np.random.default_rng(1)
    t = np.arange(int(rate_in * 0.5)) / rate_in
    x = (0.5 * np.sin(2 * np.pi * 440 * t) + 0.05 * rng.standard_normal(t.size)).astype(np.float32)
    resampler = StreamResampler(rate_in, rate_out)
    parts, at = [], 0
    while at < x.size:
        n = int(rng.integers(1, 3000))
        parts.append(resampler.process(x[at:at + n]))
        at += n
    streamed = np.concatenate(parts)
    whole = resample_poly(x, rate_out // np.gcd(rate_in, rate_out), rate_in // np.gcd(rate_in, rate_out))
    # the stream stops where the filter would need samples not yet received; everything before matches
    assert abs(streamed.size - whole.size) <= 40
    n = min(streamed.size, whole.size) - 40
    assert np.max(np.abs(streamed[:n] - whole[:n])) < 1e-4


def test_resampling_keeps_speech_band_and_removes_what_would_alias():
    rate = 48000
    t = np.arange(rate) / rate
    keep = StreamResampler(rate, 16000).process(np.sin(2 * np.pi * 1000 * t).astype(np.float32))
    alias = StreamResampler(rate, 16000).process(np.sin(2 * np.pi * 12000 * t).astype(np.float32))
    assert 0.69 < np.sqrt(np.mean(keep[200:-200] ** 2)) < 0.72
    assert np.sqrt(np.mean(alias[200:-200] ** 2)) < 0.01


def test_bad_rates_are_refused():
    with pytest.raises(AudioFormatError, match="positive"):
        StreamResampler(0, 16000)
