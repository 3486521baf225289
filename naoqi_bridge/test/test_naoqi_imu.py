"""The NAOqi backend's base IMU: the InertialSensorBase keys read from ALMemory in one call (no robot: a
stand-in ALMemory service)."""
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
