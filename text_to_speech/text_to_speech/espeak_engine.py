"""espeak-ng as a speech engine: the offline default (the Debian package, run as a program)."""
from __future__ import annotations

from typing import Optional

import numpy as np

from dec_common.audio import AudioError, espeak, espeak_available

from .engine import EngineError, SpeechEngine, pick_voice

# language code -> espeak-ng voice
ESPEAK_VOICES = {"en": "en-us", "en-us": "en-us", "en-gb": "en-gb", "fr": "fr", "sw": "sw", "de": "de",
                 "es": "es", "pt": "pt", "ar": "ar", "am": "am", "rw": "sw"}


class EspeakEngine(SpeechEngine):
    name = "espeak"

    def __init__(self, voice: str = "en-us+m3", words_per_minute: int = 160, pitch: int = 50,
                 voices: Optional[dict[str, str]] = None):
        self.voice = voice
        self.words_per_minute = words_per_minute
        self.pitch = pitch
        self.voices = dict(ESPEAK_VOICES, **(voices or {}))
        self.sample_rate = 22050

    def load(self) -> None:
        if not espeak_available():
            raise EngineError("espeak-ng is not installed: install the Debian package espeak-ng (make setup does)")
        probe = self.synthesize("test")          # also checks the voice exists
        if probe.size == 0:
            raise EngineError(f"espeak-ng produced no audio with voice {self.voice!r}")

    def voice_for(self, language: str) -> Optional[str]:
        return pick_voice(self.voices, language, self.voice)

    def synthesize(self, text: str, language: str = "") -> np.ndarray:
        voice = self.voice_for(language) or self.voice
        try:
            samples, rate = espeak(text, voice=voice, words_per_minute=self.words_per_minute, pitch=self.pitch)
        except AudioError as exc:
            raise EngineError(str(exc)) from exc
        self.sample_rate = rate
        return samples.astype(np.float32)
