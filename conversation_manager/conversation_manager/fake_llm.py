"""A local fake OpenAI-compatible chat endpoint for tests and benchmarks: server-sent events at a chosen token
rate, HTTP errors, mid-stream errors, a server that never answers, and a record of every request."""
from __future__ import annotations

import json
import re
import threading
import time
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Optional


def tokens_of(text: str) -> list[str]:
    """Roughly what a tokenizer does to English: words with their leading space, punctuation apart."""
    return re.findall(r"\s*[A-Za-z0-9']+|\s*[^\sA-Za-z0-9']", text)


@dataclass
class Behaviour:
    """What the next requests get. ``reply`` may be a function of the request's messages."""
    reply: object = '{"answer": "Hello there.", "intent": "ASK_EXHIBIT_QUESTION", "confidence": 0.9}'
    tokens_per_s: float = 200.0
    mode: str = "ok"          # ok | http_error | hang | stall | midstream_error | plain_json
    status: int = 500
    stall_after: int = 3      # tokens sent before a stall / mid-stream error
    first_token_delay: float = 0.0


@dataclass
class FakeLLMServer:
    """Run with ``with FakeLLMServer() as srv:``; ``srv.base_url`` is the OpenAI base URL (…/v1)."""
    behaviour: Behaviour = field(default_factory=Behaviour)
    requests: list = field(default_factory=list)
    closed_early: int = 0     # streams whose client went away before the end (cancel, timeout)
    tokens_sent: int = 0      # tokens written so far, over all streams

    def __post_init__(self) -> None:
        owner = self

        class Handler(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"

            def log_message(self, *args) -> None:
                pass

            def do_POST(self) -> None:
                length = int(self.headers.get("Content-Length", "0"))
                body = json.loads(self.rfile.read(length) or b"{}")
                owner.requests.append({"path": self.path, "headers": dict(self.headers), "body": body})
                owner._serve(self, body)

        self.server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.server.daemon_threads = True
        self._stop = threading.Event()
        self.thread = threading.Thread(target=self.server.serve_forever, kwargs={"poll_interval": 0.05},
                                       daemon=True)

    @property
    def base_url(self) -> str:
        return f"http://127.0.0.1:{self.server.server_address[1]}/v1"

    def __enter__(self) -> "FakeLLMServer":
        self.thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self.server.shutdown()
        self.server.server_close()

    def _reply_text(self, body: dict) -> str:
        reply = self.behaviour.reply
        return reply(body.get("messages", [])) if callable(reply) else str(reply)

    def _serve(self, h: BaseHTTPRequestHandler, body: dict) -> None:
        b = self.behaviour
        if b.mode == "hang":
            self._stop.wait(60.0)
            return
        if b.mode == "http_error":
            data = json.dumps({"error": {"message": "the model is overloaded", "type": "server_error"}}).encode()
            h.send_response(b.status)
            h.send_header("Content-Type", "application/json")
            h.send_header("Content-Length", str(len(data)))
            h.end_headers()
            h.wfile.write(data)
            return
        text = self._reply_text(body)
        if b.mode == "plain_json" or not body.get("stream"):
            data = json.dumps({"choices": [{"message": {"role": "assistant", "content": text}}]}).encode()
            h.send_response(200)
            h.send_header("Content-Type", "application/json")
            h.send_header("Content-Length", str(len(data)))
            h.end_headers()
            h.wfile.write(data)
            return
        h.send_response(200)
        h.send_header("Content-Type", "text/event-stream")
        h.send_header("Cache-Control", "no-cache")
        h.send_header("Connection", "close")
        h.end_headers()
        period = 1.0 / b.tokens_per_s if b.tokens_per_s > 0 else 0.0
        try:
            if b.first_token_delay and self._stop.wait(b.first_token_delay):
                return
            for n, tok in enumerate(tokens_of(text)):
                if b.mode in ("stall", "midstream_error") and n == b.stall_after:
                    if b.mode == "stall":
                        self._stop.wait(60.0)
                        return
                    h.wfile.write(b'data: {"error": {"message": "upstream failure"}}\n\n')
                    h.wfile.flush()
                    return
                event = {"choices": [{"index": 0, "delta": {"content": tok}}]}
                h.wfile.write(f"data: {json.dumps(event)}\n\n".encode())
                h.wfile.flush()
                self.tokens_sent += 1
                if period and self._stop.wait(period):
                    return
            h.wfile.write(b"data: [DONE]\n\n")
            h.wfile.flush()
        except (BrokenPipeError, ConnectionResetError):
            self.closed_early += 1


def json_reply(answer: str, intent: str = "ASK_EXHIBIT_QUESTION", confidence: float = 0.9) -> str:
    """The reply the conversation manager asks its model for."""
    return json.dumps({"answer": answer, "intent": intent, "confidence": confidence})


def echo_last_user(messages: list) -> str:
    """A reply naming the last user message (history tests)."""
    last = next((m["content"] for m in reversed(messages) if m.get("role") == "user"), "")
    return json_reply(f"You said {last}")


def main(argv: Optional[list] = None) -> None:   # pragma: no cover - manual use
    import argparse
    parser = argparse.ArgumentParser(description="fake OpenAI-compatible endpoint")
    parser.add_argument("--rate", type=float, default=20.0, help="tokens per second")
    parser.add_argument("--answer", default="The smart farming kiosk shows soil sensors. They text the farmer.")
    args = parser.parse_args(argv)
    with FakeLLMServer(Behaviour(reply=json_reply(args.answer), tokens_per_s=args.rate)) as srv:
        print(srv.base_url, flush=True)
        while True:
            time.sleep(1.0)
