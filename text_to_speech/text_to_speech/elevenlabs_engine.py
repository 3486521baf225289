"""The ElevenLabs text-to-speech HTTP API as a speech engine (stdlib HTTP; raw 16-bit PCM responses)."""
from __future__ import annotations

import json
import re
import urllib.error
import urllib.parse
import urllib.request
from typing import Optional

import numpy as np

from dec_common.secrets import SecretError, read_secret, where_to_put

from .engine import EngineError, SpeechEngine, language_key

DEFAULT_BASE_URL = "https://api.elevenlabs.io"
OUTPUT_FORMATS = ("pcm_16000", "pcm_22050", "pcm_24000", "pcm_44100")


class ElevenLabsEngine(SpeechEngine):
    name = "elevenlabs"

    def __init__(self, voice_id: str, model: str = "eleven_turbo_v2_5", stability: float = 0.83,
                 similarity_boost: float = 0.75, style: float = 0.3, speed: float = 1.05, api_key: str = "",
                 api_key_env: str = "ELEVENLABS_API_KEY", base_url: str = DEFAULT_BASE_URL,
                 output_format: str = "pcm_24000", timeout: float = 15.0, api_key_file: str = ""):
        if output_format not in OUTPUT_FORMATS:
            raise EngineError(f"elevenlabs_output_format must be one of {', '.join(OUTPUT_FORMATS)}")
        self.voice_id = voice_id
        self.model = model
        self.settings = {"stability": stability, "similarity_boost": similarity_boost, "style": style,
                         "speed": speed, "use_speaker_boost": True}
        self._api_key = api_key
        self.api_key_env = api_key_env
        self.api_key_file = api_key_file
        self.base_url = base_url.rstrip("/")
        self.output_format = output_format
        self.sample_rate = int(output_format.split("_")[1])
        self.timeout = timeout

    def __repr__(self) -> str:           # never show the key
        return f"ElevenLabsEngine(voice_id={self.voice_id!r}, model={self.model!r}, base_url={self.base_url!r})"

    def _key(self) -> str:
        """The API key (given, else from the environment or the key file); an error says where to put it."""
        if not self._api_key:
            try:
                self._api_key = read_secret("ElevenLabs API key", self.api_key_env, self.api_key_file)
            except SecretError as exc:
                raise EngineError(str(exc)) from None
        if not self._api_key:
            raise EngineError(where_to_put("ElevenLabs API key", self.api_key_env, "elevenlabs_api_key_file"))
        return self._api_key

    def load(self) -> None:
        self._key()
        if not self.voice_id:
            raise EngineError("elevenlabs_voice_id is empty: set it to a voice id of your ElevenLabs account")
        scheme = urllib.parse.urlparse(self.base_url).scheme
        if scheme not in ("http", "https"):
            raise EngineError(f"elevenlabs_base_url {self.base_url!r} must be an http(s) URL")

    def voice_for(self, language: str) -> Optional[str]:
        return self.voice_id        # the multilingual models speak the goal's language with the same voice

    def synthesize(self, text: str, language: str = "") -> np.ndarray:
        url = (f"{self.base_url}/v1/text-to-speech/{urllib.parse.quote(self.voice_id)}"
               f"?output_format={self.output_format}")
        body = {"text": text, "model_id": self.model, "voice_settings": self.settings}
        code = language_key(language).split("-")[0]
        if code:
            body["language_code"] = code
        request = urllib.request.Request(url, data=json.dumps(body).encode(), method="POST", headers={
            "xi-api-key": self._key(), "Content-Type": "application/json", "Accept": "audio/pcm"})
        try:
            with urllib.request.urlopen(request, timeout=self.timeout) as response:
                data = response.read()
        except urllib.error.HTTPError as exc:
            raise EngineError(f"ElevenLabs answered HTTP {exc.code}: {_detail(exc)}") from exc
        except (urllib.error.URLError, OSError) as exc:
            reason = getattr(exc, "reason", exc)
            raise EngineError(f"cannot reach ElevenLabs at {self.base_url}: {reason}") from exc
        if len(data) % 2:
            data = data[:-1]
        if not data:
            raise EngineError("ElevenLabs returned no audio")
        return (np.frombuffer(data, dtype="<i2").astype(np.float32) / 32768.0)


def _detail(exc: urllib.error.HTTPError) -> str:
    """The API's error message (JSON ``detail``), without echoing anything secret."""
    try:
        payload = json.loads(exc.read().decode("utf-8", errors="replace") or "{}")
        detail = payload.get("detail", payload)
        if isinstance(detail, dict):
            detail = detail.get("message") or detail.get("status") or json.dumps(detail)
        text = str(detail)
    except (ValueError, OSError):
        text = exc.reason if isinstance(exc.reason, str) else "no details"
    return re.sub(r"[A-Za-z0-9_\-]{24,}", "<redacted>", text)[:300]
