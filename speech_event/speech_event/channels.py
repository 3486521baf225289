"""Microphone buffers: de-interleaving by the message's channel map, channel selection, streaming polyphase
resampling (no rclpy)."""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from dec_common.mic_array import FRONT_LEFT, FRONT_RIGHT

FRONT_CENTER = 1
CHANNEL_MODES = ("front_pair", "front_left", "front_right", "mix")


class AudioFormatError(ValueError):
    """A microphone buffer that cannot be read (says why)."""


def deinterleave(data: Sequence[int] | np.ndarray, channel_map: Sequence[int]) -> np.ndarray:
    """(frames, channels) float32 in -1..1 from interleaved int16 samples; an empty channel map is mono."""
    channels = max(1, len(channel_map))
    pcm = np.asarray(data, dtype=np.int16) if not isinstance(data, np.ndarray) else data.astype(np.int16, copy=False)
    if pcm.size % channels:
        raise AudioFormatError(f"{pcm.size} samples do not divide into {channels} channels "
                               f"(channel_map {list(channel_map)})")
    return pcm.reshape(-1, channels).astype(np.float32) / 32768.0


def select_channel(block: np.ndarray, channel_map: Sequence[int], mode: str) -> np.ndarray:
    """Mono samples for recognition from a (frames, channels) block.

    front_pair: the mean of front left and front right (the visitor stands in front); front_left /
    front_right: one microphone (DEC used front left); mix: the mean of all channels. A map without the
    wanted microphones falls back to the front centre channel, then to the mix of all channels."""
    if mode not in CHANNEL_MODES:
        raise AudioFormatError(f"channel mode {mode!r} is not one of {', '.join(CHANNEL_MODES)}")
    cmap = list(channel_map)
    if block.shape[1] == 1 or mode == "mix":
        return block.mean(axis=1)
    wanted = {"front_pair": [FRONT_LEFT, FRONT_RIGHT], "front_left": [FRONT_LEFT],
              "front_right": [FRONT_RIGHT]}[mode]
    index = [cmap.index(c) for c in wanted if c in cmap]
    if not index and FRONT_CENTER in cmap:
        index = [cmap.index(FRONT_CENTER)]
    if not index:
        return block.mean(axis=1)
    return block[:, index].mean(axis=1)


class StreamResampler:
    """Polyphase resampling of a stream in chunks of any size, with the same Kaiser-windowed filter as
    scipy.signal.resample_poly; consecutive chunks join without edge artefacts."""

    def __init__(self, rate_in: int, rate_out: int):
        from scipy.signal import firwin
        if rate_in <= 0 or rate_out <= 0:
            raise AudioFormatError(f"sample rates must be positive (got {rate_in} -> {rate_out} Hz)")
        g = math.gcd(int(rate_in), int(rate_out))
        self.rate_in, self.rate_out = int(rate_in), int(rate_out)
        self.up, self.down = rate_out // g, rate_in // g
        if self.up == 1 and self.down == 1:
            self._bank = None
            return
        big = max(self.up, self.down)
        half = 10 * big
        taps = firwin(2 * half + 1, 1.0 / big, window=("kaiser", 5.0)) * self.up
        # polyphase bank: phase p holds taps p, p + up, p + 2 up, ... (padded to one length)
        self.k = int(math.ceil(len(taps) / self.up))
        padded = np.zeros(self.k * self.up)
        padded[:len(taps)] = taps
        self._bank = padded.reshape(self.k, self.up).T.astype(np.float32)  # (up, k)
        self._history = np.zeros(self.k - 1, dtype=np.float32)
        self._consumed = 0      # input samples seen so far
        # output n sits at upsampled index n*down + half (centred filter: no net delay)
        self._next_out = 0
        self._delay = half

    def process(self, samples: np.ndarray) -> np.ndarray:
        """Resampled output for the next chunk of mono float samples (may be empty for tiny chunks)."""
        x = np.asarray(samples, dtype=np.float32)
        if self._bank is None:
            return x
        buf = np.concatenate([self._history, x])
        start = self._consumed - len(self._history)      # global index of buf[0]
        self._consumed += len(x)
        last_in = self._consumed - 1
        # output n needs input index floor((n*down + delay) / up) <= last_in
        n_max = (last_in * self.up + self.up - 1 - self._delay) // self.down
        n = np.arange(self._next_out, n_max + 1)
        if n.size == 0:
            self._history = buf[-(self.k - 1):] if self.k > 1 else buf[:0]
            return np.zeros(0, dtype=np.float32)
        t = n * self.down + self._delay
        base = t // self.up - start
        phase = t % self.up
        idx = base[:, None] - np.arange(self.k)[None, :]
        valid = idx >= 0                                  # before the stream began: zeros
        window = np.where(valid, buf[np.clip(idx, 0, None)], 0.0)
        out = np.einsum("nk,nk->n", window, self._bank[phase]).astype(np.float32)
        self._next_out = int(n[-1]) + 1
        self._history = buf[-(self.k - 1):] if self.k > 1 else buf[:0]
        return out
