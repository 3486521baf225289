"""Particle-filter localization on a laser scan against a map (Nav2 AMCL's models, no rclpy).

* motion: AMCL's omnidirectional odometry model (alpha1..alpha5), applied when the odometry has moved
  ``update_min_d`` m or turned ``update_min_a`` rad since the last filter update;
* sensor: the likelihood field (distance of each beam's end point to the nearest occupied cell; per beam
  pz = z_hit exp(-d^2 / 2 sigma_hit^2) + z_rand / range_max), ``max_beams`` beams. AMCL combines the beams
  as weight *= 1 + sum pz^3 (``beam_model="amcl"``), which with DEC's motion noise leaves the particle
  cloud about 0.2 m wide and the estimate 5-15 cm off in simulation; the default ``"product"`` multiplies
  the beams' likelihoods, tempered by ``beam_temperature`` for beams that are not independent (2-8 cm);
* resampling every ``resample_interval`` updates with an adaptive particle count (KLD sampling: enough
  particles that the histogram over 0.5 m x 0.5 m x 10 deg bins is within ``pf_err`` with quantile
  ``pf_z``, between ``min_particles`` and ``max_particles``);
* the estimate: weighted mean and covariance of the particles near the heaviest histogram bin.
Defaults are DEC's AMCL values (alpha 0.2, 500-2000 particles, 60 beams, sigma_hit 0.2, 0.25 m / 0.2 rad).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np
from scipy import ndimage

from dec_common.geometry import wrap_angle
from dec_common.occupancy_map import OCCUPIED, OccupancyMap


@dataclass
class FilterParams:
    min_particles: int = 500
    max_particles: int = 2000
    alpha1: float = 0.2     # rotation noise from rotation
    alpha2: float = 0.2     # rotation noise from translation
    alpha3: float = 0.2     # translation noise from translation
    alpha4: float = 0.2     # translation noise from rotation
    alpha5: float = 0.2     # strafe noise from translation
    max_beams: int = 60
    z_hit: float = 0.5
    z_rand: float = 0.5
    sigma_hit: float = 0.2
    likelihood_max_dist: float = 2.0
    update_min_d: float = 0.25
    update_min_a: float = 0.2
    resample_interval: int = 1
    pf_err: float = 0.05
    pf_z: float = 0.99
    bin_xy: float = 0.5
    bin_yaw: float = math.radians(10.0)
    beam_model: str = "product"       # "product": weight *= prod pz ^ (1/T); "amcl": weight *= 1 + sum pz^3
    beam_temperature: float = 1.0
    seed: Optional[int] = None


@dataclass
class Estimate:
    x: float
    y: float
    theta: float
    covariance: np.ndarray       # 3 x 3 over (x, y, theta)


def omni_motion(particles: np.ndarray, old: tuple[float, float, float], new: tuple[float, float, float],
                params: FilterParams, rng: np.random.Generator) -> np.ndarray:
    """Move particles (N x 3) by the odometry change old -> new, with AMCL's omni noise model."""
    dx, dy = new[0] - old[0], new[1] - old[1]
    trans = math.hypot(dx, dy)
    rot = wrap_angle(new[2] - old[2])
    a = params
    trans_sd = math.sqrt(a.alpha3 * trans ** 2 + a.alpha1 * rot ** 2)
    rot_sd = math.sqrt(a.alpha4 * trans ** 2 + a.alpha2 * rot ** 2)
    strafe_sd = math.sqrt(a.alpha1 * rot ** 2 + a.alpha5 * trans ** 2)
    n = len(particles)
    bearing = (math.atan2(dy, dx) - old[2] if trans > 1e-9 else 0.0) + particles[:, 2]
    t_hat = trans + rng.normal(0.0, trans_sd, n) if trans_sd > 0 else np.full(n, trans)
    r_hat = rot + rng.normal(0.0, rot_sd, n) if rot_sd > 0 else np.full(n, rot)
    s_hat = rng.normal(0.0, strafe_sd, n) if strafe_sd > 0 else np.zeros(n)
    c, s = np.cos(bearing), np.sin(bearing)
    out = particles.copy()
    out[:, 0] += t_hat * c + s_hat * s
    out[:, 1] += t_hat * s - s_hat * c
    out[:, 2] = (out[:, 2] + r_hat + math.pi) % (2 * math.pi) - math.pi
    return out


class LikelihoodField:
    """Distance (m) from any point to the nearest wall surface, capped at ``max_dist``.

    Cell-centre distances (as AMCL keeps them) give a point 1 mm in front of a wall the distance of the
    whole cell (5 cm) and one anywhere inside the wall 0, which pulls the estimate toward the walls the
    laser sees (about 3 cm in simulation). Here distances are to the cells' edges, also inside walls
    (so an end point past the surface costs as much as one short of it), and interpolated bilinearly.
    """

    def __init__(self, occupancy: OccupancyMap, max_dist: float):
        occupied = occupancy.grid >= OCCUPIED
        res = occupancy.resolution
        self.resolution = res
        self.origin = occupancy.origin
        self.max_dist = max_dist
        if occupied.any() and not occupied.all():
            outside = ndimage.distance_transform_edt(~occupied) * res - res / 2
            inside = ndimage.distance_transform_edt(occupied) * res - res / 2
            dist = np.where(occupied, inside, outside)
        else:
            dist = np.full(occupied.shape, max_dist)
        self.distance = np.minimum(dist, max_dist).astype(np.float32)
        # one cell of padding at max_dist, so the interpolation never indexes outside
        self._padded = np.pad(self.distance, 1, constant_values=max_dist)

    def lookup(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        u = (x - self.origin[0]) / self.resolution - 0.5 + 1.0     # column, in padded cell centres
        v = (y - self.origin[1]) / self.resolution - 0.5 + 1.0
        h, w = self._padded.shape
        inside = (u >= 0) & (u < w - 1) & (v >= 0) & (v < h - 1)
        out = np.full(np.shape(x), self.max_dist, dtype=np.float32)
        u, v = u[inside], v[inside]
        c0, r0 = np.floor(u).astype(np.int64), np.floor(v).astype(np.int64)
        fu, fv = (u - c0).astype(np.float32), (v - r0).astype(np.float32)
        d = self._padded
        top = d[r0, c0] * (1 - fu) + d[r0, c0 + 1] * fu
        bottom = d[r0 + 1, c0] * (1 - fu) + d[r0 + 1, c0 + 1] * fu
        out[inside] = top * (1 - fv) + bottom * fv
        return out


def kld_limit(k: np.ndarray | int, err: float, z: float) -> np.ndarray:
    """Particles needed for k occupied bins (Fox's KLD bound, as AMCL computes it)."""
    k = np.asarray(k, dtype=float)
    km1 = np.maximum(k - 1.0, 1.0)
    b = 2.0 / (9.0 * km1)
    x = 1.0 - b + np.sqrt(b) * z
    return np.where(k <= 1, 0.0, np.ceil(km1 / (2.0 * err) * x ** 3))


# the standard normal quantile of pf_z, for the few values one uses (AMCL passes the quantile itself)
def _normal_quantile(p: float) -> float:
    from scipy.stats import norm
    return float(norm.ppf(p))


class ParticleFilter:
    """AMCL-style particle filter; feed ``odometry`` every odometry message and ``scan`` every scan."""

    def __init__(self, occupancy: OccupancyMap, params: Optional[FilterParams] = None):
        self.params = params or FilterParams()
        self.rng = np.random.default_rng(self.params.seed)
        self.field = LikelihoodField(occupancy, self.params.likelihood_max_dist)
        self.particles = np.zeros((0, 3))
        self.weights = np.zeros(0)
        self._z = _normal_quantile(self.params.pf_z)
        self._last_odom: Optional[tuple[float, float, float]] = None
        self._pending_motion = False
        self._updates = 0
        self.initialised = False
        self.estimate: Optional[Estimate] = None

    # ------------------------------------------------------------------ initialisation
    def initialise(self, x: float, y: float, theta: float, sd_xy: float = 0.25, sd_theta: float = 0.2,
                   odom: Optional[tuple[float, float, float]] = None) -> None:
        """Particles around a pose (Gaussian); ``odom`` is the odometry reading at that moment."""
        n = self.params.max_particles
        self.particles = np.column_stack([self.rng.normal(x, sd_xy, n), self.rng.normal(y, sd_xy, n),
                                          self.rng.normal(theta, sd_theta, n)])
        self.particles[:, 2] = (self.particles[:, 2] + math.pi) % (2 * math.pi) - math.pi
        self.weights = np.full(n, 1.0 / n)
        self._last_odom = odom
        self._pending_motion = True     # the first scan updates without waiting for motion
        self.initialised = True
        cov = np.diag([sd_xy ** 2, sd_xy ** 2, sd_theta ** 2])
        self.estimate = Estimate(x, y, wrap_angle(theta), cov)

    # ------------------------------------------------------------------ motion
    def odometry(self, odom: tuple[float, float, float]) -> bool:
        """Apply the odometry change since the last update once it passes the motion thresholds; True
        when the particles moved (a scan should then update them)."""
        if not self.initialised:
            return False
        if self._last_odom is None:
            self._last_odom = odom
            return False
        old = self._last_odom
        moved = math.hypot(odom[0] - old[0], odom[1] - old[1])
        turned = abs(wrap_angle(odom[2] - old[2]))
        if moved < self.params.update_min_d and turned < self.params.update_min_a:
            return False
        self.particles = omni_motion(self.particles, old, odom, self.params, self.rng)
        self._last_odom = odom
        self._pending_motion = True
        return True

    @property
    def wants_scan(self) -> bool:
        return self.initialised and self._pending_motion

    def odom_at_last_update(self) -> Optional[tuple[float, float, float]]:
        return self._last_odom

    # ------------------------------------------------------------------ sensor
    def scan(self, ranges: np.ndarray, angles: np.ndarray, range_min: float, range_max: float,
             sensor_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> bool:
        """Weight the particles by the scan (if they moved since the last one) and resample; True when
        an update happened."""
        if not self.wants_scan:
            return False
        ranges = np.asarray(ranges, dtype=float)
        angles = np.asarray(angles, dtype=float)
        ok = np.isfinite(ranges) & (ranges < range_max) & (ranges > range_min)
        n_beams = len(ranges)
        step = max(1, int(math.floor((n_beams - 1) / max(1, self.params.max_beams - 1)))) if n_beams > 1 else 1
        idx = np.arange(0, n_beams, step)
        idx = idx[ok[idx]]
        self._pending_motion = False
        if len(idx) == 0:
            return False
        r, a = ranges[idx], angles[idx]
        p = self.particles
        sx, sy, sth = sensor_offset
        c, s = np.cos(p[:, 2]), np.sin(p[:, 2])
        lx = p[:, 0] + c * sx - s * sy
        ly = p[:, 1] + s * sx + c * sy
        world = p[:, 2:3] + sth + a[None, :]
        hx = lx[:, None] + r[None, :] * np.cos(world)
        hy = ly[:, None] + r[None, :] * np.sin(world)
        d = self.field.lookup(hx, hy)
        prm = self.params
        pz = prm.z_hit * np.exp(-(d * d) / (2.0 * prm.sigma_hit ** 2)) + prm.z_rand / range_max
        if prm.beam_model == "amcl":
            w = self.weights * (1.0 + (pz ** 3).sum(axis=1))
        else:
            # the product of the beams' likelihoods, tempered for beams that are not independent
            log_l = np.log(pz).sum(axis=1) / prm.beam_temperature
            w = self.weights * np.exp(log_l - log_l.max())
        total = w.sum()
        if not np.isfinite(total) or total <= 0:
            w = np.full(len(p), 1.0 / len(p))
        else:
            w = w / total
        self.weights = w
        self._updates += 1
        self.estimate = self._estimate()
        if self._updates % max(1, prm.resample_interval) == 0:
            self._resample()
        return True

    # ------------------------------------------------------------------ resampling and estimate
    def _bins(self, p: np.ndarray) -> np.ndarray:
        bx = np.floor(p[:, 0] / self.params.bin_xy).astype(np.int64)
        by = np.floor(p[:, 1] / self.params.bin_xy).astype(np.int64)
        bt = np.floor(p[:, 2] / self.params.bin_yaw).astype(np.int64)
        return (bx + 10000) * 10_000_000_000 + (by + 10000) * 100_000 + (bt + 1000)

    def _resample(self) -> None:
        prm = self.params
        cum = np.cumsum(self.weights)
        cum[-1] = 1.0
        draws = np.searchsorted(cum, self.rng.random(prm.max_particles))
        candidates = self.particles[draws]
        keys = self._bins(candidates)
        _, first = np.unique(keys, return_index=True)
        new_bin = np.zeros(len(keys), dtype=np.int64)
        new_bin[first] = 1
        k = np.cumsum(new_bin)
        n = np.arange(1, len(keys) + 1)
        enough = n >= np.maximum(kld_limit(k, prm.pf_err, self._z), prm.min_particles)
        count = int(np.argmax(enough)) + 1 if enough.any() else prm.max_particles
        count = max(prm.min_particles, min(prm.max_particles, count))
        self.particles = candidates[:count].copy()
        self.weights = np.full(count, 1.0 / count)

    def _estimate(self) -> Estimate:
        p, w = self.particles, self.weights
        keys = self._bins(p)
        uniq, inverse = np.unique(keys, return_inverse=True)
        sums = np.bincount(inverse, weights=w)
        best = uniq[int(np.argmax(sums))]
        # particles within one bin of the heaviest bin in every dimension
        bx, by, bt = best // 10_000_000_000, (best // 100_000) % 100_000, best % 100_000
        px = keys // 10_000_000_000
        py = (keys // 100_000) % 100_000
        pt = keys % 100_000
        yaw_bins = int(round(2 * math.pi / self.params.bin_yaw))
        dt = np.abs(pt - bt)
        dt = np.minimum(dt, yaw_bins - dt)
        near = (np.abs(px - bx) <= 1) & (np.abs(py - by) <= 1) & (dt <= 1)
        wn = w[near]
        total = wn.sum()
        if total <= 0:
            near = np.ones(len(p), dtype=bool)
            wn, total = w, w.sum()
        wn = wn / total
        q = p[near]
        mx, my = float(wn @ q[:, 0]), float(wn @ q[:, 1])
        mt = math.atan2(float(wn @ np.sin(q[:, 2])), float(wn @ np.cos(q[:, 2])))
        dev = np.column_stack([q[:, 0] - mx, q[:, 1] - my, (q[:, 2] - mt + math.pi) % (2 * math.pi) - math.pi])
        cov = (dev * wn[:, None]).T @ dev
        return Estimate(mx, my, mt, cov)

    @property
    def particle_count(self) -> int:
        return len(self.particles)
