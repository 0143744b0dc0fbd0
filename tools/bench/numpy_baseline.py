"""The numpy speed baseline of the world benchmark (`make bench`, tools/bench/env.py).

The world's step in numpy, vectorised over the batch: what a Python user
would write instead of the C++ world (firmware_sim/world/world.cpp), the same
physics, float32 throughout, with every array shaped (batch, ...) and Python
loops only over the small fixed dimensions (ORCA lines, line pairs, no-fly
zones, axes). It is a baseline for speed only, not a second source of truth:
training, evaluation and the figures use the C world, and the scenario comes
from the world's own loader (uavjam_rl.scenario), as everywhere in Python.

What it includes, step for step as world.cpp does it:
  * episodes: the counter-based RNG of rng.hpp (splitmix64 chain) in uint64
    numpy, so episode k of seed s has the same nodes, start, goal, other UAVs'
    starts and goals and periodic phase as in the C world (bit for bit);
  * the typical UAV: the action decode of libuavjam (hover + n_speeds x
    n_headings headings within the turn limit, rotation of the heading unit
    vector, renormalised), and the world's re-check of the speed and turn limits;
  * the other UAVs: RVO2's ORCA (agents only, as orca.cpp): neighbour search
    (within the neighbour distance, nearest max_neighbors, index order on ties),
    the cut-off / leg / collision half-planes, linearProgram2 and
    linearProgram3, with the typical UAV as an uncontrolled neighbour with its
    true velocity; goals replaced when reached (RNG stream 5);
  * data over the sub-steps with the scheduled node: rx power, ground jammer
    (none / continuous / periodic, its on/off edges in double as world.cpp)
    and virtual jammer interference, SINR, rate log2(1 + SINR) above the
    threshold in force, clipped to the data left; the ledger;
  * continuous minimum distance to the other UAVs during the step; the
    no-fly-zone segment test (Liang-Barsky) and, if the scenario says so
    (area_outside_is_no_fly), an end point outside the area counted as an entry;
  * the reward terms (data, collision below r + r_j - collision_tolerance_m and
    the buffer ramp above r + r_j, no-fly, time, goal, step),
    arrival, deadline, horizon, per-episode info;
  * the radio report (RSRP per node, interference plus noise), the schedule
    (largest RSRP among active nodes) and the `base` observation of
    libuavjam/include/uavjam/features.h (own block, no-fly-zone slots,
    neighbour slots, nearest active node slots sorted by distance, time block).

What it leaves out or does differently (none of it changes the amount of
work of the default configuration that the bench runs):
  * the UAV jammer (UJ_JAMMER_UAV, its sensing and the jammer reward term) and
    the `ijdef` layout with its velocity filter: not implemented (refused);
  * transcendental functions come from numpy (np.log2, np.arctan2, np.sin,
    np.cos) instead of libuavjam's polynomials, so numbers agree to float
    tolerance, not bit for bit; sums over sub-steps use numpy's summation
    order;
  * input validation of uavjam_observe (NaN, ranges, time going backwards) is
    not repeated: the numpy world only ever feeds itself its own state.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from uavjam_rl.scenario import Rect, Scenario, load_scenario
from uavjam_rl.world import DEFAULT_SCENARIO

F32 = np.float32
INF = F32(np.inf)
RVO_EPSILON = F32(0.00001)

# features.h constants (layout `base`)
POS_NORM, AREA_NORM, SENSE_NORM, RADIUS_NORM, SPEED_NORM = 100.0, 50.0, 25.0, 5.0, 5.0
DATA_NORM, RSRP_REF_W, RSRP_LOG2_NORM = 10.0, 1e-6, 8.0
FEAT_OWN, FEAT_NFZ, FEAT_NFZ_W, FEAT_NB, FEAT_NB_W, FEAT_NODES, FEAT_NODE_W, FEAT_TIME = 11, 4, 5, 4, 9, 10, 8, 2
OFF_NFZ = FEAT_OWN
OFF_NB = OFF_NFZ + FEAT_NFZ * FEAT_NFZ_W
OFF_NODES = OFF_NB + FEAT_NB * FEAT_NB_W
OFF_TIME = OFF_NODES + FEAT_NODES * FEAT_NODE_W
OBS_SIZE = OFF_TIME + FEAT_TIME


# ---------------------------------------------------------------- counter-based RNG (rng.hpp)

_U = np.uint64
_GOLDEN, _M1, _M2 = _U(0x9E3779B97F4A7C15), _U(0xBF58476D1CE4E5B9), _U(0x94D049BB133111EB)
_STREAM_MUL = 0xD1B54A32D192ED03
_S30, _S27, _S31, _S40 = _U(30), _U(27), _U(31), _U(40)
STREAM_NODES, STREAM_START_GOAL, STREAM_OTHERS, STREAM_JAMMER, STREAM_OTHER_GOALS = 1, 2, 3, 4, 5


def mix64(z: np.ndarray) -> np.ndarray:
    """splitmix64 finaliser on uint64 arrays (wrapping arithmetic)."""
    z = z + _GOLDEN
    z = (z ^ (z >> _S30)) * _M1
    z = (z ^ (z >> _S27)) * _M2
    return z ^ (z >> _S31)


def rng_key(seed: np.ndarray, episode: np.ndarray, stream: int) -> np.ndarray:
    seed = np.asarray(seed, dtype=np.uint64)
    episode = np.asarray(episode, dtype=np.uint64)
    return mix64(mix64(mix64(seed) ^ episode) ^ _U((stream * _STREAM_MUL) % (1 << 64)))


class Streams:
    """One counter-based stream per element: draw() returns value ctr of each and advances it."""

    def __init__(self, seed: np.ndarray, episode: np.ndarray, stream: int,
                 ctr: np.ndarray | None = None) -> None:
        self.key = rng_key(seed, episode, stream)
        self.ctr = np.zeros(self.key.shape, np.uint64) if ctr is None else np.asarray(ctr, np.uint64).copy()

    def u64(self, sel: np.ndarray | None = None) -> np.ndarray:
        if sel is None:
            v = mix64(self.key ^ mix64(self.ctr))
            self.ctr += _U(1)
            return v
        v = mix64(self.key[sel] ^ mix64(self.ctr[sel]))
        self.ctr[sel] += _U(1)
        return v

    def uniform(self, lo: float, hi: float, sel: np.ndarray | None = None) -> np.ndarray:
        u = (self.u64(sel) >> _S40).astype(F32) * F32(1.0 / 16777216.0)
        return F32(lo) + (F32(hi) - F32(lo)) * u

    def integer(self, lo: int, hi: int, sel: np.ndarray | None = None) -> np.ndarray:
        return lo + (self.u64(sel) % _U(hi - lo + 1)).astype(np.int64)


# ---------------------------------------------------------------- channel (libuavjam channel.c)

def clip(x, lo: float, hi: float):
    """np.clip for float32 arrays (np.minimum / np.maximum: a fraction of np.clip's call overhead)."""
    return np.minimum(np.maximum(x, F32(lo)), F32(hi))


def rx_power_w(p_w: float, alpha: float, d_m: np.ndarray, h_m: float) -> np.ndarray:
    """Received power at horizontal distance d and height difference h (uavjam_rx_power_w)."""
    r2 = d_m * d_m + F32(h_m * h_m)
    if alpha == 2.0:
        return F32(p_w * h_m) / (r2 * np.sqrt(r2))
    return F32(p_w * h_m) * r2 ** F32(-0.5 * (alpha + 1.0))


def rate_eff(sinr: np.ndarray, threshold: float) -> np.ndarray:
    """log2(1 + SINR) where SINR >= threshold, else 0 (uavjam_rate_eff)."""
    return np.where(sinr >= F32(threshold), np.log2(F32(1.0) + sinr), F32(0.0))


# ---------------------------------------------------------------- ORCA (RVO2 2.0.3, agents only)

def _det(ax, ay, bx, by):
    return ax * by - ay * bx


def _lp1(lpx, lpy, ldx, ldy, valid, i, radius, optx, opty, direction_opt):
    """linearProgram1 on line i, bounded by the valid lines j < i and the speed circle."""
    px, py, dx, dy = lpx[..., i], lpy[..., i], ldx[..., i], ldy[..., i]
    dot = px * dx + py * dy
    disc = dot * dot + radius * radius - (px * px + py * py)
    ok = disc >= 0.0
    sd = np.sqrt(np.maximum(disc, F32(0.0)))
    t_left = -dot - sd
    t_right = -dot + sd
    for j in range(i):
        vj = valid[..., j]
        den = _det(dx, dy, ldx[..., j], ldy[..., j])
        num = _det(ldx[..., j], ldy[..., j], px - lpx[..., j], py - lpy[..., j])
        par = np.abs(den) <= RVO_EPSILON
        ok &= ~(vj & par & (num < 0.0))
        nonpar = vj & ~par
        t = num / np.where(par, F32(1.0), den)
        t_right = np.where(nonpar & (den >= 0.0) & (t < t_right), t, t_right)
        t_left = np.where(nonpar & (den < 0.0) & (t_left < t), t, t_left)
    ok &= ~(t_left > t_right)  # t_left only grows and t_right only shrinks: checking once is enough
    if direction_opt:
        t = np.where(optx * dx + opty * dy > 0.0, t_right, t_left)
    else:
        t = dx * (optx - px) + dy * (opty - py)
        t = np.where(t < t_left, t_left, np.where(t > t_right, t_right, t))
    return ok, px + t * dx, py + t * dy


def _lp2(lpx, lpy, ldx, ldy, valid, radius, optx, opty, direction_opt):
    """linearProgram2: returns (x, y, fail), fail = index of the failing line or M on success."""
    if direction_opt:
        rx, ry = optx * radius, opty * radius
    else:
        sq = optx * optx + opty * opty
        big = sq > radius * radius
        inv = F32(1.0) / np.sqrt(np.where(big, sq, F32(1.0)))
        rx = np.where(big, optx * inv * radius, optx)
        ry = np.where(big, opty * inv * radius, opty)
    m = lpx.shape[-1]
    fail = np.full(rx.shape, m, np.int64)
    for i in range(m):
        viol = valid[..., i] & (fail == m) & (_det(ldx[..., i], ldy[..., i], lpx[..., i] - rx, lpy[..., i] - ry) > 0.0)
        if not viol.any():
            continue
        ok, nx, ny = _lp1(lpx, lpy, ldx, ldy, valid, i, radius, optx, opty, direction_opt)
        upd = viol & ok
        rx = np.where(upd, nx, rx)
        ry = np.where(upd, ny, ry)
        fail = np.where(viol & ~ok, i, fail)
    return rx, ry, fail


def _lp3(lpx, lpy, ldx, ldy, valid, begin, radius, rx, ry):
    """linearProgram3 (no obstacle lines): minimises the largest violation from line `begin` on."""
    distance = np.zeros(rx.shape, F32)
    m = lpx.shape[-1]
    for i in range(m):
        pix, piy, dix, diy = lpx[..., i], lpy[..., i], ldx[..., i], ldy[..., i]
        cond = (i >= begin) & valid[..., i] & (_det(dix, diy, pix - rx, piy - ry) > distance)
        if not cond.any():
            continue
        qpx, qpy, qdx, qdy, qv = [], [], [], [], []
        for j in range(i):
            pjx, pjy, djx, djy = lpx[..., j], lpy[..., j], ldx[..., j], ldy[..., j]
            detm = _det(dix, diy, djx, djy)
            par = np.abs(detm) <= RVO_EPSILON
            same = par & (dix * djx + diy * djy > 0.0)
            s = _det(djx, djy, pix - pjx, piy - pjy) / np.where(par, F32(1.0), detm)
            qpx.append(np.where(par, F32(0.5) * (pix + pjx), pix + s * dix))
            qpy.append(np.where(par, F32(0.5) * (piy + pjy), piy + s * diy))
            ex, ey = djx - dix, djy - diy
            inv = F32(1.0) / np.sqrt(ex * ex + ey * ey)
            qdx.append(ex * inv)
            qdy.append(ey * inv)
            qv.append(valid[..., j] & ~same)
        shape = rx.shape + (i,)
        stack = (lambda a: np.stack(a, axis=-1) if a else np.zeros(shape, F32))
        qvalid = np.stack(qv, axis=-1) if qv else np.zeros(shape, bool)
        nx, ny, fail = _lp2(stack(qpx), stack(qpy), stack(qdx), stack(qdy), qvalid, radius, -diy, dix, True)
        upd = cond & (fail >= i)
        rx = np.where(upd, nx, rx)
        ry = np.where(upd, ny, ry)
        distance = np.where(cond, _det(dix, diy, pix - rx, piy - ry), distance)
    return rx, ry


def orca_velocities(px, py, vx, vy, pvx, pvy, radius, max_speed, time_horizon, neighbor_dist,
                    max_neighbors: Any, dt: float, selves: np.ndarray):
    """New velocities (RVO2's computeNewVelocity) of agents `selves` in each of B scenes.

    px..pvy: (B, A) float32 positions, velocities, preferred velocities;
    radius, max_speed, time_horizon, neighbor_dist: float32 arrays broadcastable
    to (B, A); max_neighbors: an int, or ints per agent (A,) or (B, A);
    selves: (S,) agent indices.
    Returns (nvx, nvy), each (B, S). Every agent is a neighbour candidate.
    """
    with np.errstate(all="ignore"):  # branches not taken compute inf / nan, discarded by np.where
        return _orca(px, py, vx, vy, pvx, pvy, radius, max_speed, time_horizon, neighbor_dist, max_neighbors, dt,
                     selves)


def _orca(px, py, vx, vy, pvx, pvy, radius, max_speed, time_horizon, neighbor_dist, max_neighbors, dt, selves):
    b, a = px.shape
    selves = np.asarray(selves, np.int64)
    s_n = selves.size

    def own(x):  # parameter of each self: scalar, (A,) or (B, A) -> broadcastable to (B, S)
        x = np.asarray(x, F32)
        return x if x.ndim == 0 else x[..., selves]

    max_speed, time_horizon, neighbor_dist = own(max_speed), own(time_horizon), own(neighbor_dist)
    mpx, mpy, mvx, mvy = px[:, selves], py[:, selves], vx[:, selves], vy[:, selves]
    radius = np.asarray(radius, F32)
    mr = own(radius)
    # neighbours: other agents strictly within the neighbour distance, nearest max_neighbors
    ex = mpx[:, :, None] - px[:, None, :]
    ey = mpy[:, :, None] - py[:, None, :]
    dsq = ex * ex + ey * ey
    cand = dsq < np.asarray(neighbor_dist * neighbor_dist)[..., None]
    cand[:, np.arange(s_n), selves] = False
    key = np.where(cand, dsq, INF)
    max_nb = np.asarray(max_neighbors, np.int64)
    max_nb = max_nb if max_nb.ndim == 0 else max_nb[..., selves]
    m = min(int(max_nb.max()), a - 1)
    order = np.argsort(key, axis=-1, kind="stable")[..., :m]
    bi = np.arange(b)[:, None, None]
    si = np.arange(s_n)[None, :, None]
    valid = key[bi, si, order] < INF
    if max_nb.ndim:
        valid &= np.arange(m) < np.asarray(max_nb)[..., None]
    take = (lambda arr: arr[bi, order])
    o_r = radius[order] if radius.ndim == 1 else (radius if radius.ndim == 2 else np.full((b, a), radius))[bi, order]
    # ORCA half-planes, (B, S, M)
    rpx, rpy = take(px) - mpx[..., None], take(py) - mpy[..., None]
    rvx, rvy = mvx[..., None] - take(vx), mvy[..., None] - take(vy)
    dist_sq = rpx * rpx + rpy * rpy
    cr = np.asarray(mr)[..., None] + o_r
    cr_sq = cr * cr
    inv_th = np.asarray(F32(1.0) / time_horizon)[..., None]
    # no collision: cut-off circle or legs
    wx, wy = rvx - inv_th * rpx, rvy - inv_th * rpy
    wl_sq = wx * wx + wy * wy
    wdot = wx * rpx + wy * rpy
    cutoff = (wdot < 0.0) & (wdot * wdot > cr_sq * wl_sq)
    wl = np.sqrt(wl_sq)
    inv_wl = F32(1.0) / wl
    uwx, uwy = wx * inv_wl, wy * inv_wl
    c_dx, c_dy = uwy, -uwx
    c_s = cr * inv_th - wl
    c_ux, c_uy = c_s * uwx, c_s * uwy
    leg = np.sqrt(dist_sq - cr_sq)
    left = _det(rpx, rpy, wx, wy) > 0.0
    inv_d = F32(1.0) / dist_sq
    l_dx = np.where(left, (rpx * leg - rpy * cr) * inv_d, -((rpx * leg + rpy * cr) * inv_d))
    l_dy = np.where(left, (rpx * cr + rpy * leg) * inv_d, -((-rpx * cr + rpy * leg) * inv_d))
    l_s = rvx * l_dx + rvy * l_dy
    l_ux, l_uy = l_s * l_dx - rvx, l_s * l_dy - rvy
    # collision: cut-off circle of time dt (RVO2 divides by zero where w = 0: push apart instead)
    inv_ts = F32(1.0 / dt)
    kx, ky = rvx - inv_ts * rpx, rvy - inv_ts * rpy
    kl = np.sqrt(kx * kx + ky * ky)
    inv_kl = F32(1.0) / kl
    ukx, uky = kx * inv_kl, ky * inv_kl
    zero_w = ~(kl > 0.0)
    if zero_w.any():
        inv_r = F32(1.0) / np.sqrt(dist_sq)
        apart = dist_sq > 0.0
        sign = np.where(selves[None, :, None] < order, F32(1.0), F32(-1.0))
        ukx = np.where(zero_w, np.where(apart, -rpx * inv_r, sign), ukx)
        uky = np.where(zero_w, np.where(apart, -rpy * inv_r, F32(0.0)), uky)
    k_s = cr * inv_ts - kl
    k_dx, k_dy, k_ux, k_uy = uky, -ukx, k_s * ukx, k_s * uky
    free = dist_sq > cr_sq
    sel_cut = free & cutoff
    sel_leg = free & ~cutoff
    ldx = np.where(sel_cut, c_dx, np.where(sel_leg, l_dx, k_dx))
    ldy = np.where(sel_cut, c_dy, np.where(sel_leg, l_dy, k_dy))
    ux = np.where(sel_cut, c_ux, np.where(sel_leg, l_ux, k_ux))
    uy = np.where(sel_cut, c_uy, np.where(sel_leg, l_uy, k_uy))
    lpx = mvx[..., None] + F32(0.5) * ux
    lpy = mvy[..., None] + F32(0.5) * uy
    # the linear programs
    max_speed = np.broadcast_to(max_speed, mpx.shape)
    rx, ry, fail = _lp2(lpx, lpy, ldx, ldy, valid, max_speed, pvx[:, selves], pvy[:, selves], False)
    if (fail < m).any():
        rx3, ry3 = _lp3(lpx, lpy, ldx, ldy, valid, fail, max_speed, rx, ry)
        rx = np.where(fail < m, rx3, rx)
        ry = np.where(fail < m, ry3, ry)
    return rx, ry


# ---------------------------------------------------------------- the world

class NumpyWorld:
    """A batch of episodes of the world, stepped with numpy.

    Same contract as uavjam_rl.world.World: reset(seeds, episodes, mask) starts
    episodes in the masked slots and returns the observation buffer; step(actions)
    steps every slot and returns (obs, reward, terminated, truncated, info), info a
    dict of per-slot arrays (ret, t_s, collected, total, arrived, on_time,
    n_collisions, n_nfz, steps, done). Slots whose episode ended must be reset.
    """

    def __init__(self, n_envs: int, scenario: str | Path | Scenario = DEFAULT_SCENARIO, *,
                 jammer: str = "none", jammer_pos: tuple[float, float] = (0.0, 0.0),
                 jammer_power_w: float | None = None, jammer_on_s: float = 60.0,
                 sinr_threshold: float | None = None, vj_enabled: bool = False, vj_random_pos: bool = False,
                 vj_pos: tuple[float, float] | None = None, vj_power_w: float | None = None,
                 deadline_s: float | None = None) -> None:
        sc = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
        if jammer not in ("none", "continuous", "periodic"):
            raise ValueError(f"numpy world: jammer {jammer!r} not implemented (none, continuous, periodic)")
        self.sc = sc
        self.n = n = int(n_envs)
        self.jammer = jammer
        self.jammer_pos = (F32(jammer_pos[0]), F32(jammer_pos[1]))
        self.jammer_power_w = float(sc.jammers.ground_continuous_power_w if jammer_power_w is None else jammer_power_w)
        self.jammer_on_s = F32(jammer_on_s)
        self.threshold = float(sc.channel.sinr_threshold if sinr_threshold is None else sinr_threshold)
        self.vj_enabled, self.vj_random_pos = bool(vj_enabled), bool(vj_random_pos)
        self.vj_pos = tuple(F32(v) for v in (sc.jammers.virtual_jammer.pos_m if vj_pos is None else vj_pos))
        self.vj_power_w = float(sc.jammers.virtual_jammer.power_w if vj_power_w is None else vj_power_w)
        self.deadline = float(sc.time.deadline_s if deadline_s is None else deadline_s)
        self.horizon = F32(F32(self.deadline) * F32(sc.time.horizon_factor))
        self.obs_size = OBS_SIZE
        self.n_actions = 1 + sc.typical_uav.n_speeds * sc.typical_uav.n_headings
        self.n_other = k = sc.other_uavs.count
        # action set (actions.c)
        self.max_turn = F32(sc.typical_uav.max_turn_deg * (math.pi / 180.0))
        self.speeds = np.array([F32(sc.typical_uav.max_speed_mps) * (F32(s + 1) / F32(sc.typical_uav.n_speeds)) for s in range(sc.typical_uav.n_speeds)], F32)
        nh = sc.typical_uav.n_headings
        off = np.array([self.max_turn * (F32(2 * h) - F32(nh - 1)) / F32(nh - 1) if nh > 1 else 0.0
                        for h in range(nh)], F32)
        self.off_cos, self.off_sin = np.cos(off).astype(F32), np.sin(off).astype(F32)
        # action tables: speed and rotation per action index (hover: speed 0, no rotation)
        self.a_speed = np.concatenate([[F32(0.0)], np.repeat(self.speeds, nh)]).astype(F32)
        self.a_cos = np.concatenate([[F32(1.0)], np.tile(self.off_cos, sc.typical_uav.n_speeds)]).astype(F32)
        self.a_sin = np.concatenate([[F32(0.0)], np.tile(self.off_sin, sc.typical_uav.n_speeds)]).astype(F32)
        self.nfz_min = np.array([r.lo for r in sc.no_fly_zones_m], F32).reshape(-1, 2)
        self.nfz_max = np.array([r.hi for r in sc.no_fly_zones_m], F32).reshape(-1, 2)
        self.tau = ((np.arange(sc.time.channel_substeps, dtype=F32) + F32(0.5)) * F32(sc.time.dt_s / sc.time.channel_substeps)).astype(F32)
        # ORCA agent parameters: the others, then the typical UAV (uncontrolled)
        self.orca_radius = np.array([sc.other_uavs.radius_m] * k + [sc.typical_uav.radius_m], F32)
        self.orca_speed = np.array([sc.other_uavs.max_speed_mps] * k + [sc.typical_uav.max_speed_mps], F32)
        self.orca_selves = np.arange(k)
        nm = sc.nodes.count_max
        z = (lambda *s, dt=F32: np.zeros((n,) + s, dt))
        self.px, self.py, self.vx, self.vy, self.hx, self.hy, self.hrad = (z() for _ in range(7))
        self.cux, self.cuy = z(), z()  # the onboard heading unit (sincos of the sensed heading)
        self.ox, self.oy, self.ovx, self.ovy, self.ogx, self.ogy = (z(k) for _ in range(6))
        self.ogoal_ctr = z(dt=np.uint64)
        self.nx, self.ny, self.rem = z(nm), z(nm), z(nm)
        self.nvalid = z(nm, dt=bool)
        self.gx, self.gy, self.t, self.phase, self.vjx, self.vjy, self.total = (z() for _ in range(7))
        self.seed, self.episode = z(dt=np.uint64), z(dt=np.uint64)
        self.sched = z(dt=np.int64) - 1
        self.rsrp = z(nm)
        self.in_w = z()
        self.amount = z()
        self.obs = z(OBS_SIZE)
        self.live = z(dt=bool)
        self.info = {name: z() for name in ("ret", "t_s", "collected", "total")}
        self.info.update({name: z(dt=np.int32) for name in ("arrived", "on_time", "n_collisions", "n_nfz",
                                                             "steps", "done")})
        self._rows = np.arange(n)

    @classmethod
    def from_config(cls, n_envs: int, config: Any, scenario: str | Path = DEFAULT_SCENARIO) -> NumpyWorld:
        """From a uavjam_rl.world.WorldConfig (ground jammers and the virtual jammer only)."""
        kind = getattr(config.jammer, "value", config.jammer)
        if kind == "uav" or getattr(config.layout, "value", config.layout) != "base" or config.jammer_reward:
            raise ValueError("numpy world: only ground jammers and the base layout")
        return cls(n_envs, scenario, jammer=kind, jammer_pos=config.jammer_pos, jammer_power_w=config.jammer_power_w,
                   jammer_on_s=config.jammer_on_s, sinr_threshold=config.sinr_threshold,
                   vj_enabled=config.vj_enabled, vj_random_pos=config.vj_random_pos, vj_pos=config.vj_pos,
                   vj_power_w=config.vj_power_w, deadline_s=config.deadline_s)

    # -- episodes (world.cpp make_episode, with the same counter-based streams)
    @staticmethod
    def _border(st: Streams, a: Rect, sel: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        x0, y0, x1, y1 = F32(a.lo[0]), F32(a.lo[1]), F32(a.hi[0]), F32(a.hi[1])
        w, h = x1 - x0, y1 - y0
        u = st.uniform(0.0, float(F32(2.0) * (w + h)), sel)
        u2 = u - w
        u3 = u2 - h
        u4 = u3 - w
        x = np.where(u < w, x0 + u, np.where(u2 < h, x1, np.where(u3 < w, x1 - u3, x0)))
        y = np.where(u < w, y0, np.where(u2 < h, y0 + u2, np.where(u3 < w, y1, y1 - u4)))
        return x.astype(F32), y.astype(F32)

    @staticmethod
    def _norm(dx: np.ndarray, dy: np.ndarray) -> np.ndarray:
        return np.sqrt(dx * dx + dy * dy)

    def _make_episodes(self, idx: np.ndarray) -> None:
        sc, m = self.sc, idx.size
        seed, ep = self.seed[idx], self.episode[idx]
        gn = Streams(seed, ep, STREAM_NODES)
        n_nodes = gn.integer(sc.nodes.count_min, sc.nodes.count_max)
        nm = sc.nodes.count_max
        nx, ny = np.zeros((m, nm), F32), np.zeros((m, nm), F32)
        for j in range(nm):
            pend = np.flatnonzero(n_nodes > j)
            tries = 0
            while pend.size:
                if tries > 100000:
                    raise RuntimeError("scenario: cannot place nodes (separation too large?)")
                x = gn.uniform(sc.nodes.area_m.lo[0], sc.nodes.area_m.hi[0], pend)
                y = gn.uniform(sc.nodes.area_m.lo[1], sc.nodes.area_m.hi[1], pend)
                ok = np.ones(pend.size, bool)
                for r in sc.no_fly_zones_m:
                    ok &= ~((x >= F32(r.lo[0])) & (x <= F32(r.hi[0])) & (y >= F32(r.lo[1])) & (y <= F32(r.hi[1])))
                if j:
                    ok &= (self._norm(x[:, None] - nx[pend, :j], y[:, None] - ny[pend, :j]) >= F32(sc.nodes.min_separation_m)).all(1)
                nx[pend[ok], j], ny[pend[ok], j] = x[ok], y[ok]
                pend = pend[~ok]
                tries += 1
        valid = np.arange(nm)[None, :] < n_nodes[:, None]
        gs = Streams(seed, ep, STREAM_START_GOAL)
        sx = gs.uniform(sc.typical_uav.start_area_m.lo[0], sc.typical_uav.start_area_m.hi[0])
        sy = gs.uniform(sc.typical_uav.start_area_m.lo[1], sc.typical_uav.start_area_m.hi[1])
        gx = gs.uniform(sc.typical_uav.goal_area_m.lo[0], sc.typical_uav.goal_area_m.hi[0])
        gy = gs.uniform(sc.typical_uav.goal_area_m.lo[1], sc.typical_uav.goal_area_m.hi[1])
        go = Streams(seed, ep, STREAM_OTHERS)
        k = sc.other_uavs.count
        oax, oay, obx, oby = (np.zeros((m, k), F32) for _ in range(4))
        for o in range(k):
            pend = np.arange(m)
            tries = 0
            while pend.size:
                ax, ay = self._border(go, sc.area_m, pend)
                bx, by = self._border(go, sc.area_m, pend)
                ok = (self._norm(ax - sx[pend], ay - sy[pend]) >= F32(10.0)) & (self._norm(bx - ax, by - ay) >= F32(50.0))
                if o:
                    ok &= (self._norm(ax[:, None] - oax[pend, :o], ay[:, None] - oay[pend, :o]) >= F32(5.0)).all(1)
                ok |= tries > 10000
                sel = pend[ok]
                oax[sel, o], oay[sel, o], obx[sel, o], oby[sel, o] = ax[ok], ay[ok], bx[ok], by[ok]
                pend = pend[~ok]
                tries += 1
        gj = Streams(seed, ep, STREAM_JAMMER)
        self.phase[idx] = gj.uniform(0.0, 60.0)
        if self.vj_random_pos:
            self.vjx[idx] = gj.uniform(sc.area_m.lo[0], sc.area_m.hi[0])
            self.vjy[idx] = gj.uniform(sc.area_m.lo[1], sc.area_m.hi[1])
        else:
            self.vjx[idx], self.vjy[idx] = self.vj_pos
        self.nx[idx], self.ny[idx], self.nvalid[idx] = nx, ny, valid
        self.rem[idx] = np.where(valid, F32(sc.nodes.data_per_node), F32(0.0))
        self.total[idx] = F32(sc.nodes.data_per_node) * n_nodes.astype(F32)
        self.px[idx], self.py[idx], self.gx[idx], self.gy[idx] = sx, sy, gx, gy
        self.ox[idx], self.oy[idx], self.ogx[idx], self.ogy[idx] = oax, oay, obx, oby

    def reset(self, seeds: Any, episodes: Any, mask: Any = None) -> np.ndarray:
        """Start episode episodes[i] of seeds[i] in every slot with mask[i] (None: all)."""
        sel = np.ones(self.n, bool) if mask is None else np.asarray(mask, bool)
        idx = np.flatnonzero(sel)
        if idx.size == 0:
            return self.obs
        self.seed[idx] = np.broadcast_to(np.asarray(seeds, np.uint64), (self.n,))[idx]
        self.episode[idx] = np.broadcast_to(np.asarray(episodes, np.uint64), (self.n,))[idx]
        self._make_episodes(idx)
        self.vx[idx] = self.vy[idx] = 0.0
        h = np.arctan2(self.gy[idx] - self.py[idx], self.gx[idx] - self.px[idx]).astype(F32)
        self.hrad[idx] = h
        self.hx[idx], self.hy[idx] = np.cos(h), np.sin(h)
        self.ovx[idx] = self.ovy[idx] = 0.0
        self.ogoal_ctr[idx] = 0
        self.t[idx] = 0.0
        for v in self.info.values():
            v[idx] = 0
        self.info["total"][idx] = self.total[idx]
        self.live[idx] = True
        if idx.size == self.n:
            self._observe()
        else:  # observe the reset slots only (the others keep their state and observation)
            self._observe(idx)
        return self.obs

    # -- physics helpers
    def _interference(self, x, y, t, vjx, vjy, phase):
        """Jammer (+ virtual jammer) power at (x, y) and time t; arrays broadcast together."""
        sc = self.sc
        i_w = np.zeros(np.broadcast_shapes(np.shape(x), np.shape(t)), F32)
        if self.jammer != "none":
            d = self._norm(x - self.jammer_pos[0], y - self.jammer_pos[1])
            p = rx_power_w(self.jammer_power_w, sc.channel.path_loss_exponent, d, sc.channel.uav_altitude_m)
            if self.jammer == "periodic":  # on/off edges in double, as world.cpp jammer_on
                u = np.fmod(np.asarray(t, np.float64) - np.asarray(phase, np.float64), 60.0)
                u = np.where(u < 0.0, u + 60.0, u)
                p = np.where(u < float(self.jammer_on_s), p, F32(0.0))
            i_w = i_w + p
        if self.vj_enabled:
            d = self._norm(x - vjx, y - vjy)
            i_w = i_w + rx_power_w(self.vj_power_w, sc.channel.path_loss_exponent, d, sc.channel.uav_altitude_m)
        return i_w

    def _observe(self, idx: np.ndarray | None = None) -> None:
        """Radio report, schedule and the `base` observation (all slots, or slots idx)."""
        g = (lambda a: a) if idx is None else (lambda a: a[idx])
        sc = self.sc
        px, py, t = g(self.px), g(self.py), g(self.t)
        nx, ny, rem = g(self.nx), g(self.ny), g(self.rem)
        bsz = px.shape[0]
        # radio report
        ndx, ndy = nx - px[:, None], ny - py[:, None]
        nd = self._norm(ndx, ndy)
        rsrp = rx_power_w(sc.channel.node_power_w, sc.channel.path_loss_exponent, nd, sc.channel.uav_altitude_m)
        in_w = F32(sc.channel.noise_w) + self._interference(px, py, t, g(self.vjx), g(self.vjy), g(self.phase))
        active = rem > 0.0
        sched = np.argmax(np.where(active, rsrp, F32(-1.0)), axis=1)
        sched = np.where(active.any(1), sched, -1)
        # onboard heading unit from the sensed heading angle
        cux, cuy = np.cos(g(self.hrad)), np.sin(g(self.hrad))
        # frame: x towards the destination
        gdx, gdy = g(self.gx) - px, g(self.gy) - py
        dg = self._norm(gdx, gdy)
        far = dg > F32(1e-3)
        inv = F32(1.0) / np.where(far, dg, F32(1.0))
        fux = np.where(far, gdx * inv, F32(1.0))
        fuy = np.where(far, gdy * inv, F32(0.0))
        obs = np.zeros((bsz, OBS_SIZE), F32)
        vmax = F32(sc.typical_uav.max_speed_mps)
        vx, vy = g(self.vx), g(self.vy)
        obs[:, 0] = clip(dg / F32(POS_NORM), 0.0, 4.0)
        obs[:, 1] = clip((vx * fux + vy * fuy) / vmax, -2.0, 2.0)
        obs[:, 2] = clip((-vx * fuy + vy * fux) / vmax, -2.0, 2.0)
        obs[:, 3] = clip(cux * fux + cuy * fuy, -1.0, 1.0)
        obs[:, 4] = clip(-cux * fuy + cuy * fux, -1.0, 1.0)
        obs[:, 5], obs[:, 6] = fux, fuy
        obs[:, 7] = clip(px / F32(AREA_NORM), -4.0, 4.0)
        obs[:, 8] = clip(py / F32(AREA_NORM), -4.0, 4.0)
        obs[:, 9] = min(max(sc.typical_uav.radius_m / RADIUS_NORM, 0.0), 4.0)
        obs[:, 10] = min(max(sc.typical_uav.max_speed_mps / SPEED_NORM, 0.0), 4.0)
        fux_, fuy_ = fux[:, None], fuy[:, None]

        def rel(dx, dy):  # relative vector in frame, its length and bearing unit (features.c rel)
            fx = dx * fux_ + dy * fuy_
            fy = -dx * fuy_ + dy * fux_
            d = self._norm(fx, fy)
            ok = d > F32(1e-6)
            inv_d = F32(1.0) / np.where(ok, d, F32(1.0))
            return fx, fy, d, np.where(ok, fx * inv_d, F32(0.0)), np.where(ok, fy * inv_d, F32(0.0))

        rows = self._rows[:, None] if idx is None else np.arange(bsz)[:, None]

        def sort_slots(key, n_slots):  # nearest first, index order on ties, absent (inf) last
            order = np.argsort(key, axis=1, kind="stable")[:, :n_slots]
            return order, key[rows, order] < INF

        # no-fly zones: nearest point of each rectangle
        r = self.nfz_min.shape[0]
        if r:
            cx = clip(px[:, None], self.nfz_min[:, 0], self.nfz_max[:, 0])
            cy = clip(py[:, None], self.nfz_min[:, 1], self.nfz_max[:, 1])
            zx, zy = cx - px[:, None], cy - py[:, None]
            inside = ((px[:, None] >= self.nfz_min[:, 0]) & (px[:, None] <= self.nfz_max[:, 0]) &
                      (py[:, None] >= self.nfz_min[:, 1]) & (py[:, None] <= self.nfz_max[:, 1]))
            order, _ = sort_slots(zx * zx + zy * zy, FEAT_NFZ)
            s = order.shape[1]
            fx, fy, d, _, _ = rel(zx[rows, order], zy[rows, order])
            blk = obs[:, OFF_NFZ:OFF_NFZ + s * FEAT_NFZ_W].reshape(bsz, s, FEAT_NFZ_W)
            blk[..., 0] = 1.0
            blk[..., 1] = clip(fx / F32(SENSE_NORM), -4.0, 4.0)
            blk[..., 2] = clip(fy / F32(SENSE_NORM), -4.0, 4.0)
            blk[..., 3] = clip(d / F32(SENSE_NORM), 0.0, 4.0)
            blk[..., 4] = inside[rows, order]
        # neighbours: the other UAVs within the sensing radius
        k = self.n_other
        if k:
            ox, oy = g(self.ox), g(self.oy)
            odx, ody = ox - px[:, None], oy - py[:, None]
            dsq = odx * odx + ody * ody
            sensed = dsq <= F32(sc.typical_uav.sensing_radius_m * sc.typical_uav.sensing_radius_m)
            order, present = sort_slots(np.where(sensed, dsq, INF), FEAT_NB)
            s = order.shape[1]
            tk = (lambda a: a[rows, order])
            fx, fy, d, bx, by = rel(tk(odx), tk(ody))
            ovx, ovy = tk(g(self.ovx)), tk(g(self.ovy))
            pm = present.astype(F32)
            blk = obs[:, OFF_NB:OFF_NB + s * FEAT_NB_W].reshape(bsz, s, FEAT_NB_W)
            blk[..., 0] = pm
            blk[..., 1] = pm * clip(fx / F32(SENSE_NORM), -4.0, 4.0)
            blk[..., 2] = pm * clip(fy / F32(SENSE_NORM), -4.0, 4.0)
            blk[..., 3] = pm * clip((ovx * fux_ + ovy * fuy_) / vmax, -4.0, 4.0)
            blk[..., 4] = pm * clip((-ovx * fuy_ + ovy * fux_) / vmax, -4.0, 4.0)
            blk[..., 5] = pm * clip(d / F32(SENSE_NORM), 0.0, 4.0)
            blk[..., 6] = pm * bx
            blk[..., 7] = pm * by
            blk[..., 8] = pm * F32(min(max(sc.other_uavs.radius_m / RADIUS_NORM, 0.0), 4.0))
        # active nodes, nearest first
        order, present = sort_slots(np.where(active, ndx * ndx + ndy * ndy, INF), FEAT_NODES)
        s = order.shape[1]
        tk = (lambda a: a[rows, order])
        fx, fy, d, bx, by = rel(tk(ndx), tk(ndy))
        pm = present.astype(F32)
        blk = obs[:, OFF_NODES:OFF_NODES + s * FEAT_NODE_W].reshape(bsz, s, FEAT_NODE_W)
        blk[..., 0] = pm
        blk[..., 1] = pm * clip(fx / F32(POS_NORM), -2.0, 2.0)
        blk[..., 2] = pm * clip(fy / F32(POS_NORM), -2.0, 2.0)
        blk[..., 3] = pm * clip(d / F32(POS_NORM), 0.0, 2.0)
        blk[..., 4] = pm * bx
        blk[..., 5] = pm * by
        blk[..., 6] = pm * clip(tk(rem) / F32(DATA_NORM), 0.0, 4.0)
        blk[..., 7] = pm * clip(np.log2(tk(rsrp) / F32(RSRP_REF_W)) / F32(RSRP_LOG2_NORM), -4.0, 4.0)
        # time
        dl = F32(self.deadline)
        left = dl - t
        obs[:, OFF_TIME] = clip(left / dl, -1.0, 1.0)
        obs[:, OFF_TIME + 1] = clip((left - dg / vmax) / dl, -1.0, 1.0)
        if idx is None:
            self.rsrp, self.in_w, self.sched, self.cux, self.cuy, self.obs[:] = rsrp, in_w, sched, cux, cuy, obs
        else:
            self.rsrp[idx], self.in_w[idx], self.sched[idx], self.obs[idx] = rsrp, in_w, sched, obs
            self.cux[idx], self.cuy[idx] = cux, cuy

    def _new_other_goals(self, reached: np.ndarray) -> None:
        """world.cpp new_other_goal for each (slot, k) in `reached` (B, K), in k order per slot."""
        sc = self.sc
        for o in range(self.n_other):
            idx = np.flatnonzero(reached[:, o])
            if not idx.size:
                continue
            st = Streams(self.seed[idx], self.episode[idx], STREAM_OTHER_GOALS, self.ogoal_ctr[idx])
            pend = np.arange(idx.size)
            bx, by = np.zeros(idx.size, F32), np.zeros(idx.size, F32)
            for _ in range(1000):
                x, y = self._border(st, sc.area_m, pend)
                bx[pend], by[pend] = x, y
                ok = self._norm(x - self.ox[idx[pend], o], y - self.oy[idx[pend], o]) >= F32(50.0)
                pend = pend[~ok]
                if not pend.size:
                    break
            self.ogx[idx, o], self.ogy[idx, o] = bx, by
            self.ogoal_ctr[idx] = st.ctr

    # -- the step
    def step(self, actions: Any):
        """Step every slot with its action; returns (obs, reward, terminated, truncated, info)."""
        if not self.live.all():
            raise RuntimeError("step on slots whose episode ended or never started: reset them first")
        a = np.asarray(actions, np.int64)
        sc = self.sc
        dt = F32(sc.time.dt_s)
        vmax = F32(sc.typical_uav.max_speed_mps)
        with np.errstate(all="ignore"):
            # 1. action decode (actions.c): rotate the (renormalised) onboard heading unit
            n2 = self.cux * self.cux + self.cuy * self.cuy
            inv = np.where(n2 != 1.0, F32(1.0) / np.sqrt(n2), F32(1.0))
            hx0, hy0 = self.cux * inv, self.cuy * inv
            cs, sn, sp = self.a_cos[a], self.a_sin[a], self.a_speed[a]
            chx, chy = hx0 * cs - hy0 * sn, hx0 * sn + hy0 * cs
            vx, vy = sp * chx, sp * chy
            # the world re-enforces the speed and turn limits (never trusts the command)
            spd = self._norm(vx, vy)
            over = spd > vmax
            scl = np.where(over, vmax / spd, F32(1.0))
            vx, vy = vx * scl, vy * scl
            moving = vx * vx + vy * vy > 0.0
            cross = self.hx * chy - self.hy * chx
            ang = np.arctan2(cross, self.hx * chx + self.hy * chy)
            bad = moving & (np.abs(ang) > self.max_turn + F32(1e-4))
            if bad.any():
                lim = np.where(ang > 0.0, self.max_turn, -self.max_turn)
                c, s = np.cos(lim), np.sin(lim)
                nhx, nhy = self.hx * c - self.hy * s, self.hx * s + self.hy * c
                chx, chy = np.where(bad, nhx, chx), np.where(bad, nhy, chy)
                sp2 = self._norm(vx, vy)
                vx, vy = np.where(bad, chx * sp2, vx), np.where(bad, chy * sp2, vy)
            cn = F32(1.0) / self._norm(chx, chy)
            new_hx = np.where(moving, chx * cn, self.hx)
            new_hy = np.where(moving, chy * cn, self.hy)

            # 2. the other UAVs: ORCA with the typical UAV as an uncontrolled neighbour
            k = self.n_other
            if k:
                pdx, pdy = self.ogx - self.ox, self.ogy - self.oy
                d = self._norm(pdx, pdy)
                far = d > F32(sc.other_uavs.max_speed_mps) * dt
                f = np.where(far, F32(sc.other_uavs.max_speed_mps) / d, F32(1.0) / dt)
                pvx, pvy = pdx * f, pdy * f
                cat = (lambda o, u: np.concatenate([o, u[:, None]], axis=1))
                onx, ony = orca_velocities(
                    cat(self.ox, self.px), cat(self.oy, self.py), cat(self.ovx, self.vx), cat(self.ovy, self.vy),
                    cat(pvx, self.vx), cat(pvy, self.vy), self.orca_radius, self.orca_speed,
                    F32(sc.other_uavs.orca_time_horizon_s), F32(sc.other_uavs.orca_neighbour_dist_m), 10, sc.time.dt_s, self.orca_selves)

            # 4. data over the sub-steps with the scheduled node, at the true SINR
            rows = self._rows
            si = np.maximum(self.sched, 0)
            left_data = self.rem[rows, si]
            act = (self.sched >= 0) & (left_data > 0.0)
            tau = self.tau
            qx = self.px[:, None] + vx[:, None] * tau
            qy = self.py[:, None] + vy[:, None] * tau
            d = self._norm(qx - self.nx[rows, si][:, None], qy - self.ny[rows, si][:, None])
            rx = rx_power_w(sc.channel.node_power_w, sc.channel.path_loss_exponent, d, sc.channel.uav_altitude_m)
            in_w = F32(sc.channel.noise_w) + self._interference(qx, qy, self.t[:, None] + tau, self.vjx[:, None],
                                                         self.vjy[:, None], self.phase[:, None])
            amount = (rate_eff(rx / in_w, self.threshold) * F32(sc.time.dt_s / sc.time.channel_substeps)).sum(1)
            amount = np.where(act, np.minimum(amount, left_data), F32(0.0))
            self.amount = amount  # data received this step, per slot
            self.rem[rows, si] = np.where(self.sched >= 0, np.maximum(left_data - amount, F32(0.0)), left_data)

            # 5. continuous minimum distance to the other UAVs, no-fly zones on the segment
            if k:
                r0x, r0y = self.ox - self.px[:, None], self.oy - self.py[:, None]
                wx, wy = onx - vx[:, None], ony - vy[:, None]
                vv = wx * wx + wy * wy
                tt = np.where(vv > 0.0, clip(-(r0x * wx + r0y * wy) / vv, F32(0.0), dt), F32(0.0))
                dmin = self._norm(r0x + wx * tt, r0y + wy * tt).min(1)
            else:
                dmin = np.full(self.n, INF, F32)
            p1x, p1y = self.px + vx * dt, self.py + vy * dt
            nfz = self._segment_hits(self.px, self.py, p1x, p1y)
            if sc.area_outside_is_no_fly:  # leaving the area counts as a no-fly entry (end point outside)
                a0, a1 = sc.area_m.lo, sc.area_m.hi
                nfz |= ~((p1x >= F32(a0[0])) & (p1x <= F32(a1[0])) & (p1y >= F32(a0[1])) & (p1y <= F32(a1[1])))

            # 6. advance
            self.px, self.py, self.vx, self.vy = p1x, p1y, vx, vy
            self.hx, self.hy = new_hx, new_hy
            self.hrad = np.arctan2(new_hy, new_hx)
            if k:
                self.ox, self.oy = self.ox + onx * dt, self.oy + ony * dt
                self.ovx, self.ovy = onx, ony
                reached = self._norm(self.ogx - self.ox, self.ogy - self.oy) <= F32(sc.other_uavs.goal_reached_m)
                if reached.any():
                    self._new_other_goals(reached)
            self.t = self.t + dt

            # 7. reward
            rsum = F32(sc.typical_uav.radius_m) + F32(sc.other_uavs.radius_m)
            coll = dmin < rsum - F32(sc.collision_tolerance_m)  # a collision: closer than r + r_j - tolerance
            near = dmin <= rsum + F32(sc.reward.collision_buffer_m)
            ramp = F32(sc.reward.alpha2_collision) * (F32(1.0) - np.maximum(dmin - rsum, F32(0.0)) / F32(sc.reward.collision_buffer_m))
            r = F32(sc.reward.alpha1_data) * amount
            r = r - np.where(coll, F32(sc.reward.alpha2_collision), np.where(near, ramp, F32(0.0)))
            r = r - np.where(nfz, F32(sc.reward.alpha3_nfz), F32(0.0))
            dgoal = self._norm(self.gx - self.px, self.gy - self.py)
            left_s, tmin = F32(self.deadline) - self.t, dgoal / vmax
            r = r + np.where(left_s < tmin, F32(sc.reward.alpha4_time) * (left_s - tmin), F32(0.0))
            arrived = dgoal <= F32(sc.typical_uav.arrival_radius_m)
            paid = arrived & (self.t <= F32(self.deadline) + F32(1e-4)) if sc.reward.goal_on_time_only else arrived
            r = r + np.where(paid, F32(sc.reward.alpha5_goal), F32(0.0)) - F32(sc.reward.alpha6_step)

        info = self.info
        info["ret"] += r
        info["t_s"][:] = self.t
        info["collected"] += amount
        info["n_collisions"] += coll
        info["n_nfz"] += nfz
        info["steps"] += 1
        trunc = ~arrived & (self.t >= self.horizon - F32(1e-4))
        info["arrived"] |= arrived
        info["on_time"] = np.where(arrived, self.t <= F32(self.deadline) + F32(1e-4), info["on_time"]).astype(np.int32)
        done = arrived | trunc
        info["done"][:] = done
        self.live &= ~done
        # 8. the radio report and the next observation
        self._observe()
        return self.obs, r, arrived, trunc, info

    def _segment_hits(self, x0, y0, x1, y1) -> np.ndarray:
        """Does the segment (x0, y0) -> (x1, y1) touch any no-fly zone? (Liang-Barsky, all zones at once.)"""
        if not self.nfz_min.shape[0]:
            return np.zeros(x0.shape, bool)
        hit = np.ones((x0.shape[0], self.nfz_min.shape[0]), bool)
        t0 = np.zeros(hit.shape, F32)
        t1 = np.ones(hit.shape, F32)
        for ax, p0, p1 in ((0, x0, x1), (1, y0, y1)):
            lo = self.nfz_min[:, ax] - p0[:, None]
            hi = self.nfz_max[:, ax] - p0[:, None]
            d = (p1 - p0)[:, None]
            flat = d == 0.0
            hit &= ~(flat & ((lo > 0.0) | (hi < 0.0)))
            sd = np.where(flat, F32(1.0), d)
            a, b = lo / sd, hi / sd
            t0 = np.where(flat, t0, np.maximum(t0, np.minimum(a, b)))
            t1 = np.where(flat, t1, np.minimum(t1, np.maximum(a, b)))
        return (hit & ~(t0 > t1)).any(1)
