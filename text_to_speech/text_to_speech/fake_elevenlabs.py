"""A local HTTP server that speaks the ElevenLabs text-to-speech API (127.0.0.1), for tests and for
developing without an account: it checks the key, the voice and the JSON body like the service does, and
answers raw 16-bit PCM made by espeak-ng."""
from __future__ import annotations

import argparse
import json
import re
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Optional
from urllib.parse import parse_qs, urlparse

from dec_common.audio import espeak, resample, to_int16

PATH = re.compile(r"^/v1/text-to-speech/([^/]+)(/stream)?$")


class FakeElevenLabs:
    """``with FakeElevenLabs(api_key, voices) as fake: fake.url`` serves on a free port; ``requests`` holds
    each accepted request body; ``fail_with`` makes every request answer that HTTP status."""

    def __init__(self, api_key: str = "test-key", voices: tuple = ("pepper-voice",), port: int = 0,
                 delay: float = 0.0):
        self.api_key = api_key
        self.voices = set(voices)
        self.delay = delay
        self.fail_with: Optional[int] = None
        self.requests: list[dict] = []
        fake = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args):   # quiet
                pass

            def _error(self, code: int, status: str, message: str) -> None:
                body = json.dumps({"detail": {"status": status, "message": message}}).encode()
                self.send_response(code)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(body)))
                self.end_headers()
                self.wfile.write(body)

            def do_POST(self):
                url = urlparse(self.path)
                match = PATH.match(url.path)
                length = int(self.headers.get("Content-Length") or 0)
                raw = self.rfile.read(length)
                if match is None:
                    return self._error(404, "not_found", f"no route {url.path}")
                if self.headers.get("xi-api-key") != fake.api_key:
                    return self._error(401, "invalid_api_key", "Invalid API key")
                if fake.fail_with:
                    return self._error(fake.fail_with, "server_error", "the fake was told to fail")
                if match.group(1) not in fake.voices:
                    return self._error(404, "voice_not_found", f"A voice with voice_id {match.group(1)} was not found")
                try:
                    body = json.loads(raw)
                    text = body["text"]
                except (ValueError, KeyError):
                    return self._error(422, "invalid_request", "body must be JSON with a 'text' field")
                fmt = parse_qs(url.query).get("output_format", ["mp3_44100_128"])[0]
                if not fmt.startswith("pcm_"):
                    return self._error(422, "unsupported_format", "this fake only answers pcm_* formats")
                rate = int(fmt.split("_")[1])
                fake.requests.append(dict(body, voice_id=match.group(1), output_format=fmt))
                if fake.delay:
                    time.sleep(fake.delay)
                samples, native = espeak(text, voice="en-gb")
                pcm = to_int16(resample(samples, native, rate)).astype("<i2").tobytes()
                self.send_response(200)
                self.send_header("Content-Type", "audio/pcm")
                self.send_header("Content-Length", str(len(pcm)))
                self.end_headers()
                self.wfile.write(pcm)

        self.server = ThreadingHTTPServer(("127.0.0.1", port), Handler)
        self.server.daemon_threads = True
        self._thread: Optional[threading.Thread] = None

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.server.server_address[1]}"

    def start(self) -> "FakeElevenLabs":
        self._thread = threading.Thread(target=self.server.serve_forever, name="fake_elevenlabs", daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        self.server.shutdown()
        self.server.server_close()

    def __enter__(self) -> "FakeElevenLabs":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--port", type=int, default=8765)
    parser.add_argument("--api-key", default="test-key")
    parser.add_argument("--voice", action="append", default=None, help="accepted voice ids")
    args = parser.parse_args()
    fake = FakeElevenLabs(args.api_key, tuple(args.voice or ["pepper-voice"]), args.port)
    print(f"fake ElevenLabs API on {fake.url} (key {args.api_key!r})", flush=True)
    try:
        fake.server.serve_forever()
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    main()
