"""Sentence splitting of streamed text: a sentence is released as soon as it is known to be complete."""
from __future__ import annotations

import re
from typing import Iterable

#: words whose full stop does not end a sentence (lower case, without the stop)
ABBREVIATIONS = frozenset("""
mr mrs ms dr prof st sr jr mt ft vs etc approx dept est fig inc ltd co corp no nos vol ca cf al e.g i.e
a.m p.m u.s u.k u.n jan feb mar apr jun jul aug sep sept oct nov dec mon tue wed thu fri sat sun
""".split())
_END = ".!?…"
_CLOSERS = "\"'”’)]}»"


def _word_before(text: str, i: int) -> str:
    """The word that ends at text[i] (the stop), without the stop."""
    j = i
    while j > 0 and not text[j - 1].isspace() and text[j - 1] not in "\"'“‘([{«":
        j -= 1
    return text[j:i]


def _is_boundary(text: str, i: int) -> bool:
    """Whether the terminal punctuation at text[i] ends a sentence (the caller knows whitespace follows)."""
    if text[i] != ".":
        return True
    if i > 0 and text[i - 1] == ".":    # an ellipsis
        return True
    word = _word_before(text, i)
    low = word.lower()
    if low in ABBREVIATIONS or low.rstrip(".") in ABBREVIATIONS:
        return False
    if len(word) == 1 and word.isalpha() and word.isupper():    # an initial: "J. K. Rowling"
        return False
    if re.fullmatch(r"(?:[a-zA-Z]\.)+[a-zA-Z]", word):         # "U.S", "e.g" written without the last stop
        return False
    return True


class SentenceSplitter:
    """Feed text chunks; get back the sentences completed so far. ``flush`` returns what remains.

    A sentence ends at . ! ? or … (with any closing quotes or brackets) followed by whitespace, except after
    abbreviations, initials and the stop inside a number (3.5 has no whitespace after the stop, so it never
    splits; "3." at the end of a chunk waits for the next character). A blank line always ends a sentence.
    """

    def __init__(self, min_chars: int = 2):
        self.buffer = ""
        self.min_chars = min_chars

    def feed(self, chunk: str) -> list[str]:
        self.buffer += chunk
        out: list[str] = []
        start, i, text = 0, 0, self.buffer
        while i < len(text):
            ch = text[i]
            if ch == "\n" and i + 1 < len(text) and text[i + 1] == "\n":
                piece = text[start:i].strip()
                if piece:
                    out.append(piece)
                start = i + 2
                i += 2
                continue
            if ch in _END:
                j = i + 1
                while j < len(text) and (text[j] in _END or text[j] in _CLOSERS):
                    j += 1
                if j >= len(text):
                    break   # undecided until we see what follows
                k = j - 1
                while text[k] in _CLOSERS:
                    k -= 1
                if text[k] in ".…" and (k > 0 and text[k - 1] == "." or text[k] == "…") and text[j].isspace():
                    nxt = text[j:].lstrip()
                    if not nxt:
                        break   # an ellipsis ends a sentence only before a capital letter
                    if not (nxt[0].isupper() or nxt[0] in "\"“'"):
                        i = j
                        continue
                if text[j].isspace() and _is_boundary(text, k):
                    piece = text[start:j].strip()
                    if len(piece) >= self.min_chars:
                        out.append(piece)
                        start = j
                i = j
                continue
            i += 1
        self.buffer = text[start:]
        return out

    def flush(self) -> list[str]:
        piece = self.buffer.strip()
        self.buffer = ""
        return [piece] if piece else []


def split_sentences(text: str) -> list[str]:
    """All sentences of a finished text."""
    s = SentenceSplitter(min_chars=1)
    return s.feed(text) + s.flush()


def join_sentences(sentences: Iterable[str]) -> str:
    return " ".join(s.strip() for s in sentences if s.strip())
