"""What a synthesis engine offers the pipeline: text in, mono float32 PCM out (ROS-free)."""
from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Optional

import numpy as np


class EngineError(RuntimeError):
    """An engine that cannot be set up (fails configure) or an utterance it cannot synthesise (fails that
    utterance only). The message says what to do about it."""


class SpeechEngine(ABC):
    """A PCM synthesiser. ``load`` acquires the model or connection; ``synthesize`` is called from the
    pipeline's synthesis thread, one sentence at a time."""

    name = "abstract"
    sample_rate = 22050

    def load(self) -> None:
        """Acquire what synthesis needs (models, files, sessions); raise EngineError saying what is missing."""

    def close(self) -> None:
        """Release what ``load`` acquired."""

    @abstractmethod
    def synthesize(self, text: str, language: str = "") -> np.ndarray:
        """Mono float32 samples in -1..1 at ``sample_rate`` for one sentence."""

    def voice_for(self, language: str) -> Optional[str]:
        """The voice this engine uses for a language code ("" = the default voice); None when it has none."""
        return None


def language_key(language: str) -> str:
    """Normalised language code: lower case, '_' as '-' ("en_US" -> "en-us")."""
    return language.strip().lower().replace("_", "-")


def pick_voice(voices: dict[str, str], language: str, default: str) -> Optional[str]:
    """The voice for ``language`` from a language -> voice table: exact code, then its primary subtag
    ("en-gb" -> "en"); the default voice for an empty language; None when the language has no voice."""
    key = language_key(language)
    if not key:
        return default
    if key in voices:
        return voices[key]
    primary = key.split("-")[0]
    return voices.get(primary)
