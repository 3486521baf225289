"""Particle filter: motion model, KLD bound, tracking a drifting robot, recovering from a bad start."""
import math

import numpy as np
import pytest

from dec_common.occupancy_map import load_map
from dec_common.paths import config_dir
from pepper_navmap.navigation import Navigation
from pepper_navmap.particle_filter import FilterParams, ParticleFilter, kld_limit, omni_motion
from pepper_navmap.toy_sim import ToyRobot, cast_rays

ANGLES = np.linspace(-2.0944, 2.0944, 121)


@pytest.fixture(scope="module")
def room():
    return load_map(config_dir() / "maps" / "dec_exhibition.yaml")


def test_omni_motion_model_moves_in_the_particle_frame():
    rng = np.random.default_rng(0)
    particles = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, math.pi / 2]])
    exact = FilterParams(alpha1=0, alpha2=0, alpha3=0, alpha4=0, alpha5=0)
    moved = omni_motion(particles, (5.0, 5.0, 0.0), (5.5, 5.0, 0.1), exact, rng)
    assert moved[0] == pytest.approx([0.5, 0.0, 0.1])
    assert moved[1] == pytest.approx([1.0, 1.5, math.pi / 2 + 0.1])
    noisy = omni_motion(np.zeros((4000, 3)), (0, 0, 0), (1.0, 0.0, 0.0), FilterParams(), rng)
    assert noisy[:, 0].mean() == pytest.approx(1.0, abs=0.03)
    assert noisy[:, 0].std() == pytest.approx(math.sqrt(0.2), rel=0.1)     # alpha3 * trans^2


def test_kld_bound_grows_with_bins():
    assert kld_limit(1, 0.05, 2.326) == 0
    small, large = kld_limit(10, 0.05, 2.326), kld_limit(100, 0.05, 2.326)
    assert 100 < small < large < 2000


def drive_and_localise(room, robot, pf, goals, seconds_each=80.0):
    nav = Navigation(room)
    errors = []
    counts = []
    t = 0.0
    for goal in goals:
        nav.start(goal, robot.pose, t)
        for _ in range(int(seconds_each / 0.05)):
            t += 0.05
            odom = tuple(robot.odom)
            if pf.odometry(odom):
                ranges = cast_rays(room, robot.x, robot.y, robot.theta, ANGLES, 5.0)
                pf.scan(ranges, ANGLES, 0.1, 5.0)
                counts.append(pf.particle_count)
            # the estimate now: the filter's pose moved on by the odometry since its last update
            est = pf.estimate
            last = pf.odom_at_last_update()
            dx, dy = odom[0] - last[0], odom[1] - last[1]
            c, s = math.cos(est.theta - last[2]), math.sin(est.theta - last[2])
            ex, ey = est.x + c * dx - s * dy, est.y + s * dx + c * dy
            eth = est.theta + odom[2] - last[2]
            errors.append((math.hypot(ex - robot.x, ey - robot.y),
                           abs(math.remainder(eth - robot.theta, 2 * math.pi))))
            step = nav.update(t, (ex, ey, eth))
            if step.status != "running":
                break
            robot.step(step.vx, step.wz, 0.05)
        assert step.status == "succeeded", step.message
    return np.array(errors), counts


def test_tracks_a_robot_with_drifting_odometry(room):
    robot = ToyRobot(room, 1.0, 1.0, 0.3, odom_scale_error=0.03, odom_yaw_drift=0.02, odom_noise=0.01, seed=3)
    pf = ParticleFilter(room, FilterParams(seed=1))
    pf.initialise(1.0, 1.0, 0.3, sd_xy=0.1, sd_theta=0.05, odom=tuple(robot.odom))
    errors, counts = drive_and_localise(room, robot, pf, [(10.0, 7.0, 0.0), (2.0, 7.5, 3.0)])
    assert errors[:, 0].max() < 0.10, errors[:, 0].max()
    assert np.degrees(errors[:, 1].max()) < 3.0, np.degrees(errors[:, 1].max())
    assert min(counts) >= 500 and max(counts) <= 2000


def test_converges_from_a_wrong_initial_pose(room):
    robot = ToyRobot(room, 3.0, 2.0, 0.0, seed=4)
    pf = ParticleFilter(room, FilterParams(seed=2))
    pf.initialise(3.4, 1.7, 0.25, sd_xy=0.5, sd_theta=0.3, odom=tuple(robot.odom))
    ranges = cast_rays(room, robot.x, robot.y, robot.theta, ANGLES, 5.0)
    assert pf.scan(ranges, ANGLES, 0.1, 5.0)      # the first scan updates without motion
    for _ in range(30):                           # turning on the spot gives fresh views
        robot.odom[2] += 0.21
        robot.theta += 0.21
        pf.odometry(tuple(robot.odom))
        pf.scan(cast_rays(room, robot.x, robot.y, robot.theta, ANGLES, 5.0), ANGLES, 0.1, 5.0)
    est = pf.estimate
    assert math.hypot(est.x - robot.x, est.y - robot.y) < 0.1
    assert abs(math.remainder(est.theta - robot.theta, 2 * math.pi)) < math.radians(3)
    assert pf.particle_count < 2000                # adaptive: fewer particles once it is sure
    assert est.covariance[0, 0] < 0.05 and est.covariance.shape == (3, 3)
