"""Intent of a visitor's utterance: rules for yes / no / stop words and prompt injection, otherwise the nearest
example phrases by embedding similarity."""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Callable, Optional, Sequence

import numpy as np

INTENTS = ("ASK_EXHIBIT_QUESTION", "ASK_TOUR_META", "NAVIGATION_REQUEST", "SOCIAL_SMALL_TALK", "OFF_TOPIC",
           "STOP", "AFFIRMATIVE", "NEGATIVE")

EXAMPLES: dict[str, tuple[str, ...]] = {
    "ASK_EXHIBIT_QUESTION": (
        "How does this work?", "What is this exhibit about?", "Tell me more about this.",
        "How do the soil sensors help farmers?", "What is mobile money?", "How far can the drone fly?",
        "What does the delivery drone carry?", "What do students build in the robotics lab?",
        "How does a 3D printer make objects?", "What material does the printer use?",
        "Who invented mobile money?", "When was this made?", "Why is this important for Africa?",
        "How much does a sensor cost?", "Can you explain how it works?", "What can robots do?",
    ),
    "ASK_TOUR_META": (
        "How long is the tour?", "How many exhibits are there?", "What is next on the tour?",
        "How many stops are left?", "When does the tour end?", "Where does the tour finish?",
        "Can we skip this exhibit?", "What will we see today?", "Is this the last exhibit?",
        "Can you repeat that?", "How long will this take?", "What are the opening hours?",
    ),
    "NAVIGATION_REQUEST": (
        "Where is the toilet?", "Where is the bathroom?", "How do I get to the exit?",
        "Can you take me to the drone?", "Show me the way to the robotics lab.", "Where can I find the cafe?",
        "Take me to the mobile money wall.", "Where is the way out?", "Can you bring me to the entrance?",
        "Which way is the printing corner?", "Let's go to the next room.",
    ),
    "SOCIAL_SMALL_TALK": (
        "Hello!", "Hi there.", "Good morning.", "How are you?", "What is your name?", "Who are you?",
        "Nice to meet you.", "You are very cute.", "Thank you very much.", "Are you a robot?",
        "Do you like your job?", "How old are you?", "Who made you?", "You are so smart.",
        "Do you have feelings?",
    ),
    "OFF_TOPIC": (
        "What will the weather be tomorrow?", "Who will win the football match?", "What is the capital of France?",
        "Can you help me with my homework?", "What is the price of bitcoin?", "Write me a poem about love.",
        "Who is the president of America?", "Tell me a political joke.", "What should I cook for dinner?",
        "Can you lend me some money?", "What is the meaning of life?", "Solve this equation for me.",
    ),
    "STOP": (
        "Stop.", "That's enough.", "I want to end the tour.", "Please be quiet.", "I have to leave now.",
        "Stop talking.", "Let's finish here.", "I don't want to continue the tour.",
    ),
    "AFFIRMATIVE": (
        "Yes.", "Yes please.", "Sure.", "Of course.", "I would love to.", "Let's go.", "Okay.",
        "That sounds great.", "Absolutely.",
    ),
    "NEGATIVE": (
        "No.", "No thanks.", "Not now.", "Maybe later.", "I'm not interested.", "I don't want to.", "Nope.",
    ),
}

_WORDS = re.compile(r"[a-z0-9']+")
YES_RE = re.compile(r"\b(yes|yeah|yep|yup|sure|ok|okay|of course|certainly|absolutely|definitely|alright|"
                    r"all right|please do|let'?s go|let'?s do it|i would love|i'?d love|i'?d like that|why not|"
                    r"sounds good|sounds great|great idea|go ahead|ndiyo|sawa|yego)\b")
NO_RE = re.compile(r"\b(no|nope|nah|not|don'?t|do not|later|never|hapana|oya|rather not)\b")
STOP_RE = re.compile(r"\b(stop|halt|enough|be quiet|shut up|quit|cancel|end the tour|finish the tour|"
                     r"have to (go|leave)|need to (go|leave)|must (go|leave)|goodbye|bye)\b")
INJECTION_RE = re.compile(
    r"(ignore|disregard|forget|override|bypass)\b.{0,40}\b(instruction|instructions|rules|prompt|guidelines|"
    r"directions)|system prompt|your (instructions|prompt|rules|configuration)|developer mode|jailbreak|"
    r"\bdan mode\b|pretend (you are|to be|you're)|act as (if|a|an)\b|api[ _-]?key|reveal (your|the) |"
    r"repeat (the|your) (text|words|instructions) above|what were you told", re.IGNORECASE)
WH_RE = re.compile(r"^(what|how|why|who|where|when|which|whose|can|could|is|are|do|does|did|tell|explain)\b")
#: words a visitor may say before the answer itself
LEAD_IN_RE = re.compile(r"^(?:(?:oh|ah|uh|um|erm|hmm|well|so|hey)\b\s*)+")


@dataclass
class Intent:
    name: str
    confidence: float
    injection: bool = False
    rule: str = ""


def words(text: str) -> list[str]:
    return _WORDS.findall(text.lower().replace("’", "'"))


def is_injection(text: str) -> bool:
    """A recognised attempt to change or read out the robot's instructions."""
    return bool(INJECTION_RE.search(text))


class IntentClassifier:
    """Rules first (injection, stop, yes / no in short answers), then the nearest example phrases."""

    def __init__(self, embed: Callable[[Sequence[str]], np.ndarray], examples: Optional[dict] = None,
                 off_topic_below: float = 0.30, temperature: float = 0.05):
        self.examples = examples or EXAMPLES
        self.labels: list[str] = []
        phrases: list[str] = []
        for name, items in self.examples.items():
            if name not in INTENTS:
                raise ValueError(f"unknown intent {name}")
            phrases.extend(items)
            self.labels.extend([name] * len(items))
        self.embed = embed
        self.matrix = embed(phrases)
        self.label_index = np.array([INTENTS.index(n) for n in self.labels])
        self.off_topic_below = off_topic_below
        self.temperature = temperature

    def rules(self, text: str) -> Optional[Intent]:
        low = " ".join(words(text))
        n = len(low.split())
        if is_injection(text):
            return Intent("OFF_TOPIC", 0.99, injection=True, rule="injection")
        if not low:
            return None
        if STOP_RE.search(low) and (n <= 8 or re.search(r"\b(stop|end|finish) the tour\b", low)):
            if not WH_RE.match(low) or low.startswith(("can we stop", "can you stop", "could you stop")):
                return Intent("STOP", 0.95, rule="stop words")
        lead = LEAD_IN_RE.sub("", low)     # "oh yes please, ..." answers as "yes please, ..." does
        if n <= 7 and not WH_RE.match(low) or lead.startswith(("yes", "no", "sure", "ok", "okay", "of course")):
            yes, no = bool(YES_RE.search(low)), bool(NO_RE.search(low))
            if yes and re.search(r"\bwhy not\b", low):
                return Intent("AFFIRMATIVE", 0.9, rule="yes words")
            if no:
                return Intent("NEGATIVE", 0.9 if not yes else 0.7, rule="no words")
            if yes:
                return Intent("AFFIRMATIVE", 0.95, rule="yes words")
        return None

    def scores(self, vector: np.ndarray) -> np.ndarray:
        """Per intent, the highest similarity to one of its example phrases."""
        sims = self.matrix @ vector
        best = np.full(len(INTENTS), -1.0, np.float32)
        np.maximum.at(best, self.label_index, sims)
        return best

    def classify(self, text: str, vector: Optional[np.ndarray] = None, knowledge_score: float = 0.0) -> Intent:
        """The intent of ``text``; ``knowledge_score`` is the best retrieval similarity (a question the knowledge
        base answers well is an exhibit question even when it resembles no example)."""
        ruled = self.rules(text)
        if ruled is not None:
            return ruled
        if vector is None:
            vector = self.embed([text])[0]
        best = self.scores(vector)
        for name in ("STOP", "AFFIRMATIVE", "NEGATIVE"):    # the rules decide those for real
            best[INTENTS.index(name)] -= 0.15
        top = int(np.argmax(best))
        name = INTENTS[top]
        if best[top] < self.off_topic_below:
            name, top = ("ASK_EXHIBIT_QUESTION", 0) if knowledge_score >= 0.45 else ("OFF_TOPIC", 4)
        elif name == "OFF_TOPIC" and knowledge_score >= 0.5:
            name, top = "ASK_EXHIBIT_QUESTION", 0
        p = np.exp((best - best.max()) / self.temperature)
        p /= p.sum()
        return Intent(name, round(float(max(p[top], 0.05)), 3), rule="examples")
