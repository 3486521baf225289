"""A streaming client for any OpenAI-compatible chat completions endpoint (server-sent events), with
connect / first-token / gap timeouts, cancellation, and incremental extraction of the "answer" string of the
JSON reply the model is asked for."""
from __future__ import annotations

import http.client
import json
import queue
import socket
import threading
import time
from typing import Callable, Optional
from urllib.parse import urlparse


class LLMError(RuntimeError):
    """The endpoint failed (the message never contains the API key)."""


class LLMTimeout(LLMError):
    """No answer (or no next token) within the timeout."""


class LLMCancelled(Exception):
    """The caller asked to stop while the answer was streaming."""


class OpenAIChat:
    """POST {base_url}/chat/completions with ``stream: true``; text deltas go to ``on_text`` as they arrive."""

    def __init__(self, base_url: str, model: str, api_key: str = "", timeout: float = 10.0,
                 temperature: float = 0.2, max_tokens: int = 400, max_duration: float = 60.0):
        url = urlparse(base_url.rstrip("/"))
        if url.scheme not in ("http", "https") or not url.hostname:
            raise ValueError(f"llm base_url must be an http(s) URL, got '{base_url}'")
        self.url, self.model, self._key = url, model, api_key
        self.timeout, self.temperature, self.max_tokens, self.max_duration = \
            timeout, temperature, max_tokens, max_duration

    def _connection(self) -> http.client.HTTPConnection:
        cls = http.client.HTTPSConnection if self.url.scheme == "https" else http.client.HTTPConnection
        return cls(self.url.hostname, self.url.port, timeout=self.timeout)

    def redact(self, text: str) -> str:
        return text.replace(self._key, "***") if self._key else text

    def stream(self, messages: list[dict], on_text: Callable[[str], None],
               should_stop: Optional[Callable[[], bool]] = None, json_mode: bool = False) -> str:
        """The whole reply text; raises LLMTimeout, LLMError or LLMCancelled (the connection is closed then,
        which ends generation on the server)."""
        body = {"model": self.model, "messages": messages, "stream": True, "temperature": self.temperature,
                "max_tokens": self.max_tokens}
        if json_mode:
            body["response_format"] = {"type": "json_object"}
        headers = {"Content-Type": "application/json", "Accept": "text/event-stream"}
        if self._key:
            headers["Authorization"] = f"Bearer {self._key}"
        lines: "queue.Queue[tuple[str, object]]" = queue.Queue()
        conn = self._connection()
        path = (self.url.path or "") + "/chat/completions"
        sockets: list = []     # http.client drops conn.sock once the response will close: keep our own

        def reader() -> None:
            try:
                conn.connect()
                sockets.append(conn.sock)
                conn.request("POST", path, body=json.dumps(body).encode(), headers=headers)
                resp = conn.getresponse()
                if resp.status >= 300:
                    detail = resp.read(2000).decode("utf-8", "replace")
                    lines.put(("error", f"HTTP {resp.status} {resp.reason}: {detail.strip()[:300]}"))
                    return
                if "text/event-stream" not in (resp.getheader("Content-Type") or ""):
                    lines.put(("json", resp.read().decode("utf-8", "replace")))
                    return
                while True:
                    raw = resp.readline()
                    if not raw:
                        break
                    lines.put(("line", raw.decode("utf-8", "replace")))
                lines.put(("eof", None))
            except socket.timeout:
                lines.put(("timeout", None))
            except (OSError, http.client.HTTPException) as exc:
                lines.put(("error", f"{type(exc).__name__}: {exc}"))

        thread = threading.Thread(target=reader, name="llm-stream", daemon=True)
        thread.start()
        started = last = time.monotonic()
        text: list[str] = []
        try:
            while True:
                if should_stop is not None and should_stop():
                    raise LLMCancelled("cancelled while the answer was streaming")
                now = time.monotonic()
                if now - last > self.timeout:
                    raise LLMTimeout(f"no {'token' if text else 'answer'} from {self.url.netloc} within "
                                     f"{self.timeout:g} s")
                if now - started > self.max_duration:
                    raise LLMTimeout(f"the answer took longer than {self.max_duration:g} s")
                try:
                    kind, value = lines.get(timeout=0.02)
                except queue.Empty:
                    continue
                last = time.monotonic()
                if kind == "eof":
                    break
                if kind == "timeout":
                    raise LLMTimeout(f"no {'token' if text else 'answer'} from {self.url.netloc} within "
                                     f"{self.timeout:g} s")
                if kind == "error":
                    raise LLMError(self.redact(f"{self.url.netloc}: {value}"))
                if kind == "json":
                    delta = _content(_parse(value))
                    text.append(delta)
                    on_text(delta)
                    break
                line = str(value).strip()
                if not line.startswith("data:"):
                    continue
                payload = line[5:].strip()
                if payload == "[DONE]":
                    break
                delta = _content(_parse(payload))
                if delta:
                    text.append(delta)
                    on_text(delta)
        finally:
            _close(conn, sockets)
        return "".join(text)


def _parse(payload: str) -> dict:
    try:
        data = json.loads(payload)
    except json.JSONDecodeError as exc:
        raise LLMError(f"malformed event from the endpoint: {payload[:120]!r}") from exc
    if isinstance(data, dict) and data.get("error"):
        err = data["error"]
        raise LLMError(f"the endpoint reported an error: {err.get('message', err) if isinstance(err, dict) else err}")
    return data if isinstance(data, dict) else {}


def _content(data: dict) -> str:
    choices = data.get("choices") or [{}]
    choice = choices[0] if isinstance(choices[0], dict) else {}
    for holder in (choice.get("delta"), choice.get("message")):
        if isinstance(holder, dict) and isinstance(holder.get("content"), str):
            return holder["content"]
    return choice.get("text", "") if isinstance(choice.get("text"), str) else ""


def _close(conn: http.client.HTTPConnection, sockets: list) -> None:
    """Shut the connection down (also while the reader thread is blocked on it): the server sees the client
    go away and stops generating."""
    for sock in sockets:
        try:
            sock.shutdown(socket.SHUT_RDWR)
        except OSError:
            pass
    conn.close()


class AnswerFieldStream:
    """Feeds the characters of the reply's "answer" JSON string out as they stream in.

    The model is asked for {"intent": ..., "confidence": ..., "answer": "..."}; a reply that is not JSON
    (it does not start with ``{`` or a code fence) is streamed whole as plain text."""

    def __init__(self, emit: Callable[[str], None]):
        self.emit = emit
        self.raw = ""
        self.mode = "start"    # start | seek | inside | done | plain
        self.pos = 0

    def feed(self, chunk: str) -> None:
        self.raw += chunk
        if self.mode == "start":
            head = self.raw.lstrip()
            if not head:
                return
            if head.startswith(("{", "`")):
                self.mode = "seek"
            else:
                self.mode = "plain"
                self.emit(head)
                return
        if self.mode == "plain":
            self.emit(chunk)
            return
        if self.mode == "seek":
            import re
            m = re.search(r'"answer"\s*:\s*"', self.raw)
            if not m:
                return
            self.mode, self.pos = "inside", m.end()
        if self.mode == "inside":
            self._decode()

    def _decode(self) -> None:
        out, i, raw = [], self.pos, self.raw
        while i < len(raw):
            ch = raw[i]
            if ch == '"':
                self.mode = "done"
                i += 1
                break
            if ch == "\\":
                if i + 1 >= len(raw):
                    break
                esc = raw[i + 1]
                if esc == "u":
                    if i + 6 > len(raw):
                        break
                    try:
                        out.append(chr(int(raw[i + 2:i + 6], 16)))
                    except ValueError:
                        pass
                    i += 6
                    continue
                out.append({"n": "\n", "t": " ", "r": "", "b": "", "f": ""}.get(esc, esc))
                i += 2
                continue
            out.append(ch)
            i += 1
        self.pos = i
        if out:
            self.emit("".join(out))

    def result(self) -> dict:
        """The parsed reply: {"intent", "confidence", "answer"} where present."""
        text = self.raw.strip()
        if self.mode == "plain":
            return {"answer": text}
        if text.startswith("`"):
            text = text.strip("`")
            text = text[4:] if text.lower().startswith("json") else text
        start, end = text.find("{"), text.rfind("}")
        try:
            data = json.loads(text[start:end + 1]) if start >= 0 and end > start else {}
        except json.JSONDecodeError:
            data = {}
        return data if isinstance(data, dict) else {}
