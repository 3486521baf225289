"""Shared fixtures of the speech_event tests: espeak-ng utterances at 16 kHz, cached per session."""
import numpy as np
import pytest

from dec_common.audio import espeak, espeak_available, resample


@pytest.fixture(scope="session")
def say():
    if not espeak_available():
        pytest.fail("espeak-ng is not installed (Debian package espeak-ng; make setup installs it)")
    cache = {}

    def synth(text: str, voice: str = "en-us", rate: int = 16000) -> np.ndarray:
        key = (text, voice, rate)
        if key not in cache:
            samples, r = espeak(text, voice=voice)
            cache[key] = resample(samples, r, rate).astype(np.float32)
        return cache[key]

    return synth
