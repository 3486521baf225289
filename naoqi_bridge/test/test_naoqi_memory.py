"""The NAOqi backend's base IMU and speech word progress from ALMemory (no robot: stand-in NAOqi services)."""
import pytest

from naoqi_bridge.naoqi_backend import IMU_BASE_KEYS, NaoqiBackend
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


def test_the_base_imu_comes_from_almemory():
    backend = NaoqiBackend.from_params(dict(DEFAULTS, backend="naoqi"), lambda level, text: None)
    assert backend.imu("base") is None                     # not connected: nothing to read
    data = {k: float(i) / 10 for i, k in enumerate(IMU_BASE_KEYS)}
    memory = Memory(data)
    backend._services = {"ALMemory": memory}
    backend._connected.set()
    reading = backend.imu("base")
    assert memory.asked == [list(IMU_BASE_KEYS)]
    assert reading.orientation_rpy == pytest.approx((0.0, 0.1, 0.2))
    assert reading.angular_velocity == pytest.approx((0.3, 0.4, 0.5))
    assert reading.linear_acceleration == pytest.approx((0.6, 0.7, 0.8))
    assert IMU_BASE_KEYS[5] == "Device/SubDeviceList/InertialSensorBase/GyroscopeZ/Sensor/Value"
    assert backend.imu("torso") is None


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
    heard = []
    backend.say(r"Hello \mrk=1\ dear visitor", on_word=lambda word, mark: heard.append((word, mark)))
    assert heard == [("Hello", ""), ("dear", "1"), ("visitor", "1")]
