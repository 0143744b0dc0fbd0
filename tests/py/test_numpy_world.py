"""The numpy baseline of `make bench` (tools/bench/numpy_baseline.py) computes the C world's physics.

Where the comparison is well defined it is made against the C world (uavjam_rl.world)
or libuavjam: the same episodes bit for bit (same counter-based RNG), the channel
functions, and, from the same state, the observation and a step's data amount,
ledger and reward; ORCA against the RVO2 oracle data and the world's other UAVs.
The numpy world uses numpy's transcendental functions where libuavjam has its own
polynomials, so values agree to float tolerance, not bit for bit.
"""
from __future__ import annotations

import csv
import json
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tools.bench.numpy_baseline import OBS_SIZE, NumpyWorld, orca_velocities, rate_eff, rx_power_w
from uavjam_rl.scenario import load_scenario
from uavjam_rl.world import DEFAULT_SCENARIO, World, WorldConfig

SEED = 20240
ORCA_DATA = Path(__file__).resolve().parents[1] / "data" / "orca"


def _no_others_scenario(tmp_path: Path) -> Path:
    doc = json.loads(DEFAULT_SCENARIO.read_text())
    doc["other_uavs"]["count"] = 0
    p = tmp_path / "scenario_no_others.json"
    p.write_text(json.dumps(doc))
    return p


def _config(jammer: str, scenario: Path = DEFAULT_SCENARIO) -> WorldConfig:
    over: dict[str, Any] = {"jammer": jammer}
    if jammer != "none":
        over["jammer_pos"] = (0.0, 0.0)
    if jammer == "periodic":
        over["jammer_on_s"] = 50.0
        over["jammer_power_w"] = 4e-4
    return WorldConfig.from_scenario(scenario, **over)


def _remaining(w: World) -> list[np.ndarray]:
    return [w.nodes(i).remaining for i in range(w.n_envs)]


def _sync_from_c(nw: NumpyWorld, w: World, obs: np.ndarray, t: np.ndarray) -> None:
    """Put the C world's state into the numpy world: the same state for the next step.

    Position from positions(); velocity and heading from the observation's own block
    (frame x towards the goal, obs[5:7]); remaining data from nodes(); time from info.
    """
    pos = w.positions()
    nw.px, nw.py = pos.uav[:, 0].copy(), pos.uav[:, 1].copy()
    ux, uy = obs[:, 5], obs[:, 6]
    fx, fy = obs[:, 1] * np.float32(nw.sc.typical_uav.max_speed_mps), obs[:, 2] * np.float32(nw.sc.typical_uav.max_speed_mps)
    nw.vx, nw.vy = fx * ux - fy * uy, fx * uy + fy * ux
    hx, hy = obs[:, 3] * ux - obs[:, 4] * uy, obs[:, 3] * uy + obs[:, 4] * ux
    nw.hrad = np.arctan2(hy, hx).astype(np.float32)
    nw.hx, nw.hy = np.cos(nw.hrad), np.sin(nw.hrad)
    for i, rem in enumerate(_remaining(w)):
        nw.rem[i, : len(rem)] = rem
    nw.t = t.astype(np.float32)
    nw._observe()


# ---------------------------------------------------------------- episodes and channel

def test_episodes_are_the_c_worlds_bit_for_bit() -> None:
    n = 64
    with World(n) as w:
        w.reset(SEED, np.arange(n))
        nw = NumpyWorld(n)
        nw.reset(SEED, np.arange(n))
        pos = w.positions()
        np.testing.assert_array_equal(pos.uav, np.stack([nw.px, nw.py], 1))
        np.testing.assert_array_equal(pos.other, np.stack([nw.ox, nw.oy], -1))
        for i in range(n):
            lay = w.nodes(i)
            k = len(lay.xy)
            assert nw.nvalid[i].sum() == k and nw.nvalid[i, :k].all()
            np.testing.assert_array_equal(lay.xy, np.stack([nw.nx[i, :k], nw.ny[i, :k]], 1))
            np.testing.assert_array_equal(lay.goal, [nw.gx[i], nw.gy[i]])
            np.testing.assert_array_equal(lay.remaining, nw.rem[i, :k])


@pytest.mark.parametrize("jammer", ["none", "continuous", "periodic"])
def test_first_observation_matches_c(jammer: str) -> None:
    n = 32
    cfg = _config(jammer)
    with World(n, cfg) as w:
        obs = w.reset(SEED, np.arange(100, 100 + n)).copy()
    nw = NumpyWorld.from_config(n, cfg)
    obs_np = nw.reset(SEED, np.arange(100, 100 + n))
    assert obs_np.shape == obs.shape == (n, OBS_SIZE)
    np.testing.assert_allclose(obs_np, obs, rtol=0, atol=2e-6)


def test_channel_functions_match_libuavjam(lib: Any) -> None:
    sc = load_scenario()
    rng = np.random.default_rng(1)
    d = rng.uniform(0.0, 120.0, 500).astype(np.float32)
    rx = rx_power_w(sc.channel.node_power_w, sc.channel.path_loss_exponent, d, sc.channel.uav_altitude_m)
    np.testing.assert_allclose(rx, lib.grid("rx_power_w", sc.channel.node_power_w, sc.channel.path_loss_exponent, d, sc.channel.uav_altitude_m),
                               rtol=2e-6)
    jam = rx_power_w(3.3333333e-4, sc.channel.path_loss_exponent, d, sc.channel.uav_altitude_m)
    np.testing.assert_allclose(jam, lib.grid("jammer_interference_w", 3.3333333e-4, sc.channel.path_loss_exponent, d,
                                             sc.channel.uav_altitude_m, 0.0), rtol=2e-6)
    sinr = (rx / (np.float32(sc.channel.noise_w) + jam)).astype(np.float32)
    np.testing.assert_allclose(sinr, lib.grid("sinr", rx, sc.channel.noise_w, jam), rtol=2e-6)
    sinr = np.concatenate([sinr, rng.uniform(3.0, 4.5, 500).astype(np.float32)])
    np.testing.assert_allclose(rate_eff(sinr, 3.5), lib.grid("rate_eff", sinr, 3.5), rtol=1e-6, atol=1e-7)


# ---------------------------------------------------------------- a step from the same state

@pytest.mark.parametrize("jammer", ["none", "continuous", "periodic"])
def test_step_from_the_same_state_agrees_without_other_uavs(tmp_path: Path, jammer: str) -> None:
    """Scripted pilot (it collects data), every step started from the C world's state."""
    scen = _no_others_scenario(tmp_path)
    cfg = _config(jammer, scen)
    n, steps = 24, 160
    nw = NumpyWorld.from_config(n, cfg, scen)
    episodes = np.arange(n, dtype=np.uint64)
    next_ep = n
    moved = 0.0
    with World(n, cfg, scen) as w:
        obs = w.reset(SEED, episodes).copy()
        nw.reset(SEED, episodes)
        t = np.zeros(n, np.float32)
        collected = np.zeros(n, np.float32)
        for _ in range(steps):
            _sync_from_c(nw, w, obs, t)
            np.testing.assert_allclose(nw.obs, obs, rtol=0, atol=2e-5)
            a = w.pilot_actions().copy()
            rem_before = _remaining(w)
            obs_c, r_c, term_c, trunc_c, info = w.step(a)
            obs = obs_c.copy()
            rem_after = _remaining(w)
            amount_c = np.array([np.sum(b - e) for b, e in zip(rem_before, rem_after)], np.float32)
            np.testing.assert_allclose(info["collected"] - collected, amount_c, rtol=0, atol=1e-5)
            obs_n, r_n, term_n, trunc_n, _ = nw.step(a)
            np.testing.assert_allclose(nw.amount, amount_c, rtol=1e-5, atol=3e-6)
            np.testing.assert_allclose(r_n, r_c, rtol=0, atol=1e-4)
            np.testing.assert_allclose(obs_n, obs, rtol=0, atol=2e-5)
            np.testing.assert_array_equal(term_n, term_c)
            np.testing.assert_array_equal(trunc_n, trunc_c)
            for i, rem in enumerate(rem_after):
                np.testing.assert_allclose(nw.rem[i, : len(rem)], rem, rtol=0, atol=3e-6)
            moved += float(amount_c.sum())
            collected = info["collected"].copy()
            t = info["t_s"].copy()
            done = term_c | trunc_c
            if done.any():
                k = int(done.sum())
                episodes[done] = np.arange(next_ep, next_ep + k)
                next_ep += k
                obs = w.reset(SEED, episodes, mask=done).copy()
                nw.reset(SEED, episodes, mask=done)
                t[done] = 0.0
                collected[done] = 0.0
    assert moved > 50.0  # the comparison did exercise data transfer


def test_trajectories_with_other_uavs_follow_the_c_world() -> None:
    """No re-synchronisation: ORCA, collisions and no-fly entries along random-action episodes."""
    n, steps = 32, int(load_scenario().time.horizon_s)  # 1 s steps up to the horizon
    rng = np.random.default_rng(5)
    with World(n) as w:
        w.reset(SEED, np.arange(n))
        nw = NumpyWorld(n)
        nw.reset(SEED, np.arange(n))
        for _ in range(steps):
            a = rng.integers(0, w.n_actions, n).astype(np.int32)
            obs_c, r_c, term_c, trunc_c, info_c = w.step(a)
            obs_n, r_n, term_n, trunc_n, info_n = nw.step(a)
            pos = w.positions()
            np.testing.assert_allclose(np.stack([nw.px, nw.py], 1), pos.uav, rtol=0, atol=2e-3)
            np.testing.assert_allclose(np.stack([nw.ox, nw.oy], -1), pos.other, rtol=0, atol=2e-3)
            np.testing.assert_allclose(r_n, r_c, rtol=0, atol=2e-3)
            np.testing.assert_allclose(obs_n, obs_c, rtol=0, atol=2e-4)
        assert (trunc_c & trunc_n).all()  # random flight: every episode runs to the horizon
        for f in ("n_collisions", "n_nfz", "steps"):
            np.testing.assert_array_equal(info_n[f], info_c[f], err_msg=f)
        np.testing.assert_allclose(info_n["ret"], info_c["ret"], rtol=0, atol=1e-2)
        assert info_c["n_nfz"].sum() > 0 and info_c["n_collisions"].sum() > 0  # both were exercised


# ---------------------------------------------------------------- ORCA against RVO2

def _oracle_snapshots(name: str) -> list[dict[str, np.ndarray]]:
    rows: dict[tuple[str, str], list[list[str]]] = defaultdict(list)
    with open(ORCA_DATA / name, newline="") as f:
        lines = (ln for ln in f if not ln.startswith("#"))
        reader = csv.reader(lines)
        header = next(reader)
        for r in reader:
            rows[(r[0], r[1])].append(r)
    col = {h: i for i, h in enumerate(header)}
    snaps = []
    for rs in rows.values():
        rs.sort(key=lambda r: int(r[col["agent"]]))
        g = (lambda c, dt=np.float32: np.array([[float(r[col[c]]) for r in rs]], dt))
        snaps.append({c: g(c) for c in ("px", "py", "vx", "vy", "pvx", "pvy", "radius", "max_speed", "time_horizon",
                                        "neighbor_dist", "nvx", "nvy")}
                     | {"max_neighbors": g("max_neighbors", np.int64), "controlled": g("controlled", np.int64)[0],
                        "dt": float(rs[0][col["dt"]])})
    return snaps


@pytest.mark.parametrize("name", ["random.csv", "circle100.csv", "circle250.csv"])
def test_orca_matches_the_rvo2_oracle(name: str) -> None:
    errs = []
    for s in _oracle_snapshots(name):
        selves = np.flatnonzero(s["controlled"])
        nvx, nvy = orca_velocities(s["px"], s["py"], s["vx"], s["vy"], s["pvx"], s["pvy"], s["radius"],
                                   s["max_speed"], s["time_horizon"], s["neighbor_dist"], s["max_neighbors"],
                                   s["dt"], selves)
        errs.append(np.hypot(nvx - s["nvx"][:, selves], nvy - s["nvy"][:, selves]).ravel())
    err = np.concatenate(errs)
    assert err.size > 100
    assert err.max() < 1e-3, f"max |dv| {err.max():.3g} m/s"  # the world's criterion against RVO2
    # RVO2's float32 arithmetic in RVO2's order: bit for bit (all of the oracle data when written)
    assert (err == 0.0).mean() > 0.99 and err.max() < 1e-5


# ---------------------------------------------------------------- the numpy world on its own

def test_batched_equals_one_by_one() -> None:
    n, steps = 6, 60
    rng = np.random.default_rng(3)
    acts = rng.integers(0, 37, (steps, n))
    big = NumpyWorld(n)
    big.reset(SEED, np.arange(n))
    outs = [big.step(a)[0].copy() for a in acts]
    for i in range(n):
        one = NumpyWorld(1)
        one.reset(SEED, i)
        for k in range(steps):
            np.testing.assert_allclose(one.step(acts[k, i:i + 1])[0][0], outs[k][i], rtol=0, atol=1e-6)


def test_reset_under_a_mask_touches_only_those_slots() -> None:
    nw = NumpyWorld(4)
    nw.reset(SEED, np.arange(4))
    for _ in range(3):
        nw.step(np.full(4, 5))
    before = nw.obs.copy()
    mask = np.array([False, True, False, True])
    nw.reset(SEED, [0, 10, 0, 11], mask=mask)
    np.testing.assert_array_equal(nw.obs[~mask], before[~mask])
    fresh = NumpyWorld(2)
    np.testing.assert_array_equal(nw.obs[mask], fresh.reset(SEED, [10, 11]))
    assert nw.info["steps"].tolist() == [3, 0, 3, 0] and nw.live.all()
    with pytest.raises(RuntimeError, match="reset"):
        dead = NumpyWorld(1)
        dead.step([0])


def test_segment_test_against_dense_sampling() -> None:
    nw = NumpyWorld(1)
    rng = np.random.default_rng(11)
    p0 = rng.uniform(-50, 50, (4000, 2)).astype(np.float32)
    p1 = (p0 + rng.uniform(-12, 12, (4000, 2))).astype(np.float32)
    hit = nw._segment_hits(p0[:, 0], p0[:, 1], p1[:, 0], p1[:, 1])
    s = np.linspace(0.0, 1.0, 2001)[None, :, None]
    pts = p0[:, None, :] + s * (p1 - p0)[:, None, :]
    lo, hi = nw.nfz_min[:, None, None, :], nw.nfz_max[:, None, None, :]
    sampled = ((pts[None] >= lo) & (pts[None] <= hi)).all(-1).any(-1).any(0)
    assert hit.sum() > 100
    assert (hit | ~sampled).all()  # every sampled entry is found
    assert (hit & ~sampled).sum() <= 2  # and at most grazing segments that the sampling misses
