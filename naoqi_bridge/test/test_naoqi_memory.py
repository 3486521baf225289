"""The NAOqi backend's speech word progress from ALMemory (no robot: stand-in NAOqi services; the IMUs are
tested against the fake NAOqi in test_bridge_naoqi.py)."""
import time

from naoqi_bridge.naoqi_backend import NaoqiBackend
from naoqi_bridge.parameters import PARAMETERS

DEFAULTS = {spec.name: spec.default for spec in PARAMETERS}


class Done:
    def __init__(self, value):
        self._value = value

    def value(self, timeout_ms):
        return self._value


class Memory:
    def __init__(self, data):
        self.data, self.asked = data, []

    def getListData(self, keys, _async=False):  # noqa: N802 (NAOqi's name)
        self.asked.append(list(keys))
        return Done([self.data[k] for k in keys])


class Speech:
    """ALTextToSpeech stand-in: say() finishes after the words have been 'spoken' through Memory."""

    def __init__(self, memory, words):
        self.memory, self.words = memory, list(words)

    def say(self, text, _async=False):
        memory, words = self.memory, self.words

        class Future:
            polls = 0

            def isFinished(self):  # noqa: N802 (libqi's name)
                Future.polls += 1
                if words:
                    memory.data["ALTextToSpeech/CurrentWord"], memory.data["ALTextToSpeech/CurrentBookMark"] = \
                        words.pop(0)
                return not words and Future.polls > 10

            def hasError(self):  # noqa: N802
                return False
        return Future()


class WordMemory(Memory):
    def getData(self, key, _async=False):  # noqa: N802 (NAOqi's name)
        return Done(self.data.get(key))


def test_word_progress_comes_from_the_tts_memory_events():
    backend = NaoqiBackend.from_params(dict(DEFAULTS, backend="naoqi"), lambda level, text: None)
    memory = WordMemory({"ALTextToSpeech/CurrentWord": "previous", "ALTextToSpeech/CurrentBookMark": -1})
    backend._services = {"ALMemory": memory,
                         "ALTextToSpeech": Speech(memory, [("Hello", -1), ("dear", 1), ("visitor", 1)])}
    backend._connected.set()
    backend._last_reply = time.monotonic()   # as a connection leaves it
    heard = []
    backend.say(r"Hello \mrk=1\ dear visitor", on_word=lambda word, mark: heard.append((word, mark)))
    assert heard == [("Hello", ""), ("dear", "1"), ("visitor", "1")]
