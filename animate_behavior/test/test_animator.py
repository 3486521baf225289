"""The animation core without ROS: limb data, random targets, smoothing, base turns, LED cascade timing."""
import math
from pathlib import Path

import pytest

from animate_behavior.animator import Animator, AnimatorSettings, led_cycle
from animate_behavior.limbs import LimbError, load_limbs
from dec_common.pepper import GROUPS, JOINTS

DATA = Path(__file__).resolve().parents[1] / "data" / "limbs.yaml"


@pytest.fixture(scope="module")
def data():
    return load_limbs(DATA)


def run(animator, seconds, rate=30.0, start=0.0):
    out = []
    t = start
    while t < start + seconds:
        out.append((t, animator.tick(t)))
        t += 1.0 / rate
    return out


def test_targets_stay_within_range_and_limits_and_never_touch_the_head(data):
    animator = Animator(data, "all", 1.0, AnimatorSettings(), start=0.0, seed=4)
    ticks = run(animator, 30.0)
    assert animator.gestures >= 6
    for _, (names, angles, _) in ticks:
        assert not set(names) & set(GROUPS["Head"])
        for name, angle in zip(names, angles):
            assert JOINTS[name].lower - 1e-9 <= angle <= JOINTS[name].upper + 1e-9
    for name in data.modes["all"][0]:
        limb = data.limbs[name]
        for j, home, rng in zip(limb.joints, limb.home, limb.max_range):
            assert abs(animator.target[j] - home) <= rng + 1e-9


def test_selected_range_scales_the_motion(data):
    small = Animator(data, "arms", 0.1, AnimatorSettings(), start=0.0, seed=1)
    large = Animator(data, "arms", 1.0, AnimatorSettings(), start=0.0, seed=1)
    run(small, 10.0)
    run(large, 10.0)
    spread = lambda a: max(abs(a.target[j] - a.home[j]) for j in a.joints)
    assert spread(small) < 0.2 * spread(large) + 1e-9


def test_modes_touch_only_their_limbs(data):
    assert set(Animator(data, "hands", 0.5, AnimatorSettings(), 0.0).joints) == {"RHand", "LHand"}
    assert set(Animator(data, "arms", 0.5, AnimatorSettings(), 0.0).joints) == set(
        data.limbs["RArm"].joints + data.limbs["LArm"].joints)
    rotation = Animator(data, "rotation", 0.5, AnimatorSettings(), 0.0)
    assert rotation.joints == [] and rotation.rotation


def test_smoothing_converges_exponentially(data):
    animator = Animator(data, "home", 0.5, AnimatorSettings(smoothing=0.15), 0.0,
                        current={"RShoulderPitch": 1.0})
    errors = []
    for i in range(30):
        animator.tick(i / 30.0)
        errors.append(abs(animator.command["RShoulderPitch"] - animator.home["RShoulderPitch"]))
    assert errors[1] == pytest.approx(errors[0] * 0.85, rel=1e-6)
    assert animator.gestures == 0 and errors[-1] < 0.02


def test_base_turns_alternate(data):
    settings = AnimatorSettings(rotation_interval=2.0, rotation_speed=0.3, rotation_angle=math.radians(45))
    animator = Animator(data, "rotation", 0.5, settings, start=0.0)
    ticks = run(animator, 20.0, rate=50.0)
    turning = [(t, wz) for t, (_, _, wz) in ticks if wz]
    signs = []
    for _t, wz in turning:
        if not signs or math.copysign(1, wz) != signs[-1]:
            signs.append(math.copysign(1, wz))
    assert signs[:3] == [1.0, -1.0, 1.0]
    first = [t for t, wz in turning if wz > 0 and t < 6.0]
    assert (first[-1] - first[0]) == pytest.approx(math.radians(45) / 0.3, abs=0.25)


def test_the_base_is_commanded_only_while_turning_with_one_stop_at_the_end(data):
    settings = AnimatorSettings(rotation_interval=2.0, rotation_speed=0.3, rotation_angle=math.radians(45),
                                base_command_interval=0.2)
    animator = Animator(data, "rotation", 0.5, settings, start=0.0)
    ticks = run(animator, 20.0, rate=30.0)
    sent = [(t, wz) for t, (_, _, wz) in ticks if wz is not None]
    turn = math.radians(45) / 0.3                           # 2.6 s per turn, 2 s apart
    turns = int(20.0 // (turn + 2.0)) + 1
    stops = [t for t, wz in sent if wz == 0.0]
    assert len(stops) in (turns - 1, turns)                 # one stop per finished turn, no zeros between
    moving = [t for t, wz in sent if wz != 0.0]
    gaps = [b - a for a, b in zip(moving, moving[1:]) if b - a < 1.0]
    assert min(gaps) >= 0.2 - 1e-9 and max(gaps) < 0.25    # at the configured interval, not every tick
    assert len(sent) < 0.3 * len(ticks)


@pytest.mark.parametrize("mode", ["body", "hands", "arms", "home"])
def test_modes_without_rotation_never_command_the_base(data, mode):
    animator = Animator(data, mode, 1.0, AnimatorSettings(rotation_interval=0.5), start=0.0)
    assert all(wz is None for _, (_, _, wz) in run(animator, 10.0))


def test_led_cycle_timing(data):
    steps, length = led_cycle(data.led_layers, 0.06, 0.04, 0.10, 2.0, 0.2)
    assert [s.intensity for s in steps] == [1.0] * 5 + [0.0] * 5
    assert steps[1].at == pytest.approx(0.06) and steps[5].at == pytest.approx(0.30 + 2.0)
    assert steps[0].leds == ("FaceLedRight1", "FaceLedLeft1")
    assert length == pytest.approx(0.30 + 2.0 + 0.20 + 0.2)


def test_bad_limb_file(tmp_path):
    bad = tmp_path / "limbs.yaml"
    bad.write_text("limbs:\n  Head:\n    joints: [HeadYaw]\n    home: [0.0]\n    max_range: [0.1]\nmodes: {}\n")
    with pytest.raises(LimbError, match="'HeadYaw' is not an animatable joint"):
        load_limbs(bad)


def test_idle_breathes_slowly_with_a_small_motion_and_leaves_the_head_alone(data):
    animator = Animator(data, "idle", 1.0, AnimatorSettings(), start=0.0, seed=1)
    assert set(animator.joints) == {"RShoulderPitch", "LShoulderPitch", "HipPitch"}
    assert not animator.rotation
    ticks = run(animator, 8.0)
    hip = [angles[names.index("HipPitch")] for _, (names, angles, _) in ticks]
    home = animator.home["HipPitch"]
    assert max(abs(a - home) for a in hip) < 0.025                 # subtle
    assert max(hip) - min(hip) > 0.02                              # but it moves
    crossings = sum(1 for a, b in zip(hip, hip[1:]) if (a - home) * (b - home) < 0)
    assert 3 <= crossings <= 5                                      # two breaths of 4 s in 8 s
    assert animator.gestures == 0 and all(wz is None for _, (_, _, wz) in ticks)


def test_an_empty_behavior_type_means_all_and_idle_is_accepted():
    from types import SimpleNamespace

    from animate_behavior.animate_behavior_node import AnimateBehaviorNode
    goal = SimpleNamespace(behavior_type="", selected_range=0.5, duration_seconds=0.0)
    assert AnimateBehaviorNode._validate(goal) is None
    assert AnimateBehaviorNode._validate(SimpleNamespace(behavior_type="Idle", selected_range=0.5,
                                                         duration_seconds=0.0)) is None
    assert "is not one of" in AnimateBehaviorNode._validate(SimpleNamespace(behavior_type="dance", selected_range=0.5,
                                                                           duration_seconds=0.0))
