"""Word progress of an utterance without word events from the synthesiser: NAOqi bookmarks (\\mrk=N\\) are
taken out of the text, and each word's start is estimated from the audio's duration in proportion to its
letters (no rclpy)."""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Callable, Optional

_TOKEN = re.compile(r"\\mrk=(\d+)\\|(\S+)")


@dataclass(frozen=True)
class Word:
    start: float      # fraction of the utterance (0..1) where the word begins
    text: str
    bookmark: str     # the last bookmark before (or at) this word, "" when none


def spoken_text(text: str) -> str:
    """The text with NAOqi bookmarks removed (what a synthesiser without bookmarks should say)."""
    return " ".join(word for _, word in tokens(text) if word)


def tokens(text: str) -> list[tuple[str, str]]:
    """(bookmark, "") and ("", word) in order."""
    return [(m.group(1) or "", m.group(2) or "") for m in _TOKEN.finditer(text)]


def word_schedule(text: str) -> list[Word]:
    """Each word of ``text`` with the fraction of the utterance at which it starts (letters plus one for
    the gap after it) and the bookmark in force there."""
    words, bookmark = [], ""
    for mark, word in tokens(text):
        if mark:
            bookmark = mark
        else:
            words.append((word, bookmark))
    total = sum(len(w) + 1 for w, _ in words) or 1
    out, at = [], 0
    for word, mark in words:
        out.append(Word(at / total, word, mark))
        at += len(word) + 1
    return out


class WordProgress:
    """Calls ``on_word(word, bookmark)`` once per word as playback passes its estimated start."""

    def __init__(self, text: str, duration: float, on_word: Optional[Callable[[str, str], None]]):
        self.schedule = word_schedule(text)
        self.duration = max(duration, 1e-6)
        self.on_word = on_word
        self._next = 0

    def update(self, elapsed: float) -> None:
        """Report every word whose start has been reached by ``elapsed`` seconds of playback."""
        if self.on_word is None:
            return
        while self._next < len(self.schedule) and self.schedule[self._next].start * self.duration <= elapsed:
            word = self.schedule[self._next]
            self._next += 1
            self.on_word(word.text, word.bookmark)
