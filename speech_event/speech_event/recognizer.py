"""The recogniser: faster-whisper with the shipped Whisper tiny.en, or any CTranslate2 Whisper model a
deployment names (no rclpy). Languages are accepted by name or code and refused by name when the model
cannot transcribe them."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

import numpy as np

from dec_common.speech_recognition import WHISPER_RATE, RecognizerError, load_whisper

SHIPPED_MODEL = "tiny.en"

#: language names Whisper knows (and a few it does not, so they are refused by name rather than unknown)
LANGUAGE_NAMES = {
    "english": "en", "french": "fr", "german": "de", "spanish": "es", "portuguese": "pt", "italian": "it",
    "dutch": "nl", "arabic": "ar", "swahili": "sw", "kiswahili": "sw", "yoruba": "yo", "hausa": "ha",
    "amharic": "am", "somali": "so", "afrikaans": "af", "lingala": "ln", "shona": "sn", "chinese": "zh",
    "japanese": "ja", "hindi": "hi", "russian": "ru", "turkish": "tr", "kinyarwanda": "rw", "isizulu": "zu",
    "zulu": "zu", "isixhosa": "xh", "xhosa": "xh", "igbo": "ig", "wolof": "wo", "luganda": "lg",
}
CODE_NAMES = {code: name for name, code in LANGUAGE_NAMES.items()}


def language_code(language: str) -> str:
    """A lower-case language code from a name ("English") or a code ("en", "en-US")."""
    text = language.strip().lower()
    if text in LANGUAGE_NAMES:
        return LANGUAGE_NAMES[text]
    return text.replace("_", "-").split("-")[0]


def language_name(code: str) -> str:
    return CODE_NAMES.get(code, code)


class Recognizer:
    """Transcribes 16 kHz mono utterances. ``model``: "" or "tiny.en" for the shipped model, else a
    CTranslate2 model directory or a faster-whisper model name already in the local cache."""

    def __init__(self, model: str = "", device: str = "cpu", compute_type: str = "int8", threads: int = 2,
                 beam_size: int = 1):
        self.model_name = model or SHIPPED_MODEL
        source = "" if self.model_name == SHIPPED_MODEL else self.model_name
        if source and Path(source).expanduser().is_dir():
            source = str(Path(source).expanduser())
        self._model = load_whisper(source, threads, device, compute_type)
        self.beam_size = beam_size
        self.multilingual = bool(getattr(self._model, "model", None) is not None
                                 and self._model.model.is_multilingual)
        langs = getattr(self._model, "supported_languages", None) or ["en"]
        self.supported = ["en"] if not self.multilingual else list(langs)

    def check_language(self, language: str) -> Optional[str]:
        """None when the model transcribes this language, else the reason it cannot (naming it)."""
        code = language_code(language)
        if not code:
            return "no language given"
        if code in self.supported:
            return None
        shown = ", ".join(language_name(c) for c in self.supported[:12])
        more = f" and {len(self.supported) - 12} more" if len(self.supported) > 12 else ""
        return (f"{language.strip()} is not supported by the recognition model {self.model_name} "
                f"(supported: {shown}{more})")

    def transcribe(self, audio: np.ndarray, language: str = "en") -> tuple[str, float]:
        """(text, confidence 0..1) of 16 kHz mono float audio; segments Whisper marks as no speech are left out."""
        if len(audio) < WHISPER_RATE // 10:
            return "", 0.0
        try:
            segments, _ = self._model.transcribe(
                np.asarray(audio, dtype=np.float32), language=language_code(language), beam_size=self.beam_size,
                temperature=0.0, condition_on_previous_text=False, vad_filter=False, without_timestamps=True)
            texts, probs = [], []
            for seg in segments:
                if seg.no_speech_prob > 0.6 and seg.avg_logprob < -1.0:
                    continue
                if seg.text.strip():
                    texts.append(seg.text.strip())
                    probs.append(math.exp(min(0.0, seg.avg_logprob)))
        except Exception as exc:
            raise RecognizerError(f"transcription failed: {exc}") from exc
        return " ".join(texts).strip(), float(np.mean(probs)) if probs else 0.0
