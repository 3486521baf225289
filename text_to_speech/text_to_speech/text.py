"""Text preparation for speech: cleaning characters no engine can say, and splitting into sentences."""
from __future__ import annotations

import re
import unicodedata

# abbreviations whose full stop does not end a sentence (compared lower-case, without the stop)
ABBREVIATIONS = frozenset({
    "mr", "mrs", "ms", "dr", "prof", "sr", "jr", "st", "mt", "no", "vs", "etc", "e.g", "i.e", "approx",
    "dept", "fig", "jan", "feb", "mar", "apr", "jun", "jul", "aug", "sep", "sept", "oct", "nov", "dec",
})
_REPLACEMENTS = {"\u2018": "'", "\u2019": "'", "\u201c": '"', "\u201d": '"', "\u2013": ", ", "\u2014": ", ",
                 "\u2026": "...", "&": " and ", "\u00a0": " "}
_SENTENCE_END = re.compile(r"([.!?]+)([\"')\]]*)\s+")


def clean_text(text: str) -> str:
    """Text an engine can speak: typographic punctuation made plain, control characters, emoji and other
    symbols dropped, whitespace collapsed. Letters of every script are kept."""
    for old, new in _REPLACEMENTS.items():
        text = text.replace(old, new)
    kept = []
    for ch in unicodedata.normalize("NFC", text):
        cat = unicodedata.category(ch)
        if ch in "\t\n\r":
            kept.append(" ")
        elif cat[0] in "LNPZ" or cat == "Mn" or cat == "Mc" or ch in "%$€£+=/°":
            kept.append(ch)
        else:                      # Cc, Cf, Co, Cn, So (emoji), Sk, Sm other than the spoken ones
            kept.append(" ")
    return re.sub(r"\s+", " ", "".join(kept)).strip()


def split_sentences(text: str) -> list[str]:
    """Sentences of ``text`` in order (already cleaned), keeping their punctuation. A full stop after an
    abbreviation, an initial or inside a number does not split."""
    sentences, start = [], 0
    for m in _SENTENCE_END.finditer(text):
        before = text[start:m.start()]
        last_word = before.rsplit(" ", 1)[-1].lower()
        if m.group(1) == "." and (last_word in ABBREVIATIONS or (len(last_word) == 1 and last_word.isalpha())):
            continue
        sentence = text[start:m.end()].strip()
        if sentence:
            sentences.append(sentence)
        start = m.end()
    rest = text[start:].strip()
    if rest:
        sentences.append(rest)
    return [s for s in sentences if any(ch.isalnum() for ch in s)]


def word_count(text: str) -> int:
    return len(re.findall(r"\w+", text))
