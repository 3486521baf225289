"""Parameter specs: types, ranges, choices and the messages a wrong value produces (no ROS)."""
import math

import pytest

from dec_common.parameters import ParameterError, ParamSpec, validate_all, with_common


def test_float_range_and_int_promotion():
    spec = ParamSpec("speed", 0.5, "Speed.", minimum=0.0, maximum=1.0)
    assert spec.validate(1) == 1.0 and isinstance(spec.validate(1), float)
    with pytest.raises(ParameterError, match=r"parameter 'speed': above the maximum .*in \[0.0, 1.0\]"):
        spec.validate(1.5)
    with pytest.raises(ParameterError, match="NaN"):
        spec.validate(math.nan)
    with pytest.raises(ParameterError, match="wrong type"):
        spec.validate("fast")


def test_choices_and_case_insensitivity():
    spec = ParamSpec("engine", "espeak_local", "Engine.", choices=("espeak_local", "naoqi_ros"),
                     case_insensitive=True)
    assert spec.validate("NAOQI_ROS") == "naoqi_ros"
    with pytest.raises(ParameterError, match=r"one of 'espeak_local', 'naoqi_ros'"):
        spec.validate("kokoro")
    empty_ok = ParamSpec("voice", "", "Voice.", choices=("a", "b"), allow_empty=True)
    assert empty_ok.validate("") == ""


def test_int_bool_and_lists():
    assert ParamSpec("n", 3, "N.", minimum=1).validate(5) == 5
    with pytest.raises(ParameterError, match="below the minimum"):
        ParamSpec("n", 3, "N.", minimum=1).validate(0)
    with pytest.raises(ParameterError, match="wrong type"):
        ParamSpec("n", 3, "N.").validate(True)
    with pytest.raises(ParameterError, match="wrong type"):
        ParamSpec("flag", False, "Flag.").validate(1)
    lst = ParamSpec("limits", [0.1, 0.2], "Limits.", list_of=float, minimum=0.0)
    assert lst.validate([1, 2.5]) == [1.0, 2.5]
    with pytest.raises(ParameterError, match="element 'x'"):
        lst.validate([1.0, "x"])
    with pytest.raises(ParameterError, match="below the minimum"):
        lst.validate([-1.0])


def test_validate_all_reports_every_bad_key():
    specs = with_common([ParamSpec("a", 1.0, "A.", maximum=2.0), ParamSpec("b", "x", "B.", choices=("x",))])
    assert [s.name for s in specs] == ["a", "b", "verbose_mode", "interfaces_file", "interface_overrides"]
    with pytest.raises(ParameterError) as info:
        validate_all(specs, {"a": 3.0, "b": "y", "verbose_mode": False, "interfaces_file": "",
                             "interface_overrides": []})
    assert "'a'" in str(info.value) and "'b'" in str(info.value)


def test_duplicate_names_are_a_programming_error():
    with pytest.raises(ValueError, match="more than once"):
        with_common([ParamSpec("a", 1, "A."), ParamSpec("a", 2, "A again.")])
