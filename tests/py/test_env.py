"""The world binding (uavjam_rl.world), the Gymnasium envs (uavjam_rl.env) and metrics."""
from __future__ import annotations

import json
import math
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode

from uavjam_rl.env import UavJamEnv, UavJamVectorEnv
from uavjam_rl.metrics import mean_ci, summarize, wilson
from uavjam_rl.world import (DEFAULT_SCENARIO, INFO_DTYPE, JammerKind, Layout, World, WorldConfig,
                            WorldError, load_library)
from uavjam_rl.rollout import evaluate, outcome_counts

SEED = 20240


@pytest.fixture(scope="module")
def config() -> WorldConfig:
    return WorldConfig.from_scenario(DEFAULT_SCENARIO)


# ---------------------------------------------------------------- binding

def test_config_defaults_come_from_the_scenario(config: WorldConfig) -> None:
    doc = json.loads(DEFAULT_SCENARIO.read_text())
    assert config.jammer is JammerKind.NONE and config.layout is Layout.BASE
    assert config.sinr_threshold == pytest.approx(doc["channel"]["sinr_threshold"])
    assert config.deadline_s == pytest.approx(doc["time"]["deadline_s"])
    assert config.jammer_power_w == pytest.approx(doc["jammers"]["ground_continuous_power_w"], rel=1e-6)
    assert config.jammer_altitude_m == pytest.approx(doc["jammers"]["uav_jammer_altitude_m"])
    assert config.vj_pos == pytest.approx(tuple(doc["jammers"]["virtual_jammer"]["pos_m"]))
    assert config.vj_power_w == pytest.approx(doc["jammers"]["virtual_jammer"]["power_w"], rel=1e-6)
    assert WorldConfig.from_c(config.to_c()) == config
    c2 = WorldConfig.from_scenario(DEFAULT_SCENARIO, jammer="continuous", jammer_pos=[3, 4])
    assert c2.jammer is JammerKind.CONTINUOUS and c2.jammer_pos == (3.0, 4.0)


def test_info_fields_line_up_with_the_episode(config: WorldConfig) -> None:
    with World(2, config) as w:
        obs = w.reset(SEED, [4, 9])
        assert obs.shape == (2, w.obs_size) and obs.dtype == np.float32
        _, reward, term, trunc, info = w.step(np.zeros(2, np.int32))  # hover
        assert info.dtype == INFO_DTYPE and reward.dtype == np.float32 and term.dtype == np.bool_
        assert info["seed"].tolist() == [SEED, SEED] and info["episode"].tolist() == [4, 9]
        assert info["steps"].tolist() == [1, 1] and np.allclose(info["t_s"], 1.0)
        assert np.allclose(info["ret"], reward)
        for slot in range(2):
            layout = w.nodes(slot)
            assert 5 <= len(layout.xy) <= 10 and np.allclose(layout.remaining, 10.0)
            assert info["total"][slot] == pytest.approx(10.0 * len(layout.xy))
            assert np.all(layout.goal >= 40.0) and np.all(layout.goal <= 50.0)
        pos = w.positions()
        assert pos.uav.shape == (2, 2) and pos.other.shape == (2, w.n_other, 2)
        assert np.all(pos.uav <= -40.0)  # hovering inside the start area


def test_world_refuses_bad_calls_without_half_stepping(config: WorldConfig) -> None:
    with World(3, config) as w:
        with pytest.raises(WorldError, match="reset"):
            w.step(np.zeros(3, np.int32))
        w.reset(SEED, [0, 1, 2])
        with pytest.raises(ValueError):
            w.step(np.array([0, w.n_actions, 0]))
        _, _, _, _, info = w.step(np.zeros(3, np.int32))
        assert info["steps"].tolist() == [1, 1, 1]  # the refused call stepped nothing
    with pytest.raises(WorldError, match="closed"):
        w.pilot_actions()


def test_missing_library_says_how_to_build(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="make world-release"):
        load_library(tmp_path / "libujworld.so")


def test_bad_scenario_names_the_field(tmp_path: Path, config: WorldConfig) -> None:
    doc = json.loads(DEFAULT_SCENARIO.read_text())
    del doc["channel"]["noise_w"]
    bad = tmp_path / "scenario.json"
    bad.write_text(json.dumps(doc))
    with pytest.raises(RuntimeError, match=r"channel\.noise_w"):
        WorldConfig.from_scenario(bad)
    with pytest.raises(RuntimeError, match=r"channel\.noise_w"):
        World(2, config, scenario=bad)
    with pytest.raises(RuntimeError, match=r"channel\.noise_w"):
        UavJamVectorEnv(2, config, scenario=bad)


# ---------------------------------------------------------------- envs

def test_check_env_passes_without_warnings() -> None:
    env = UavJamEnv()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)
    env.close()


def test_spaces_and_observations(config: WorldConfig) -> None:
    env = UavJamVectorEnv(4, config)
    assert env.metadata["autoreset_mode"] is AutoresetMode.SAME_STEP
    d = env.world.obs_size
    assert env.single_observation_space.shape == (d,) and env.observation_space.shape == (4, d)
    assert env.single_action_space.n == env.world.n_actions > 1
    obs, info = env.reset(seed=SEED)
    assert obs.shape == (4, d) and obs.dtype == np.float32 and obs in env.observation_space
    assert info["episode_index"].tolist() == [0, 1, 2, 3]
    obs, rew, term, trunc, _ = env.step(env.action_space.sample())
    assert obs.shape == (4, d) and obs.dtype == np.float32 and obs in env.observation_space
    assert rew.shape == (4,) and term.dtype == np.bool_ and trunc.dtype == np.bool_
    env.close()


def _random_actions(seed: int, episode: int, n_actions: int, horizon: int = 400) -> np.ndarray:
    """The action table of one episode: a pure function of (seed, episode index), step by step."""
    return np.random.default_rng([seed, episode]).integers(0, n_actions, size=horizon)


def _play(seed: int, n_envs: int, episodes: int, config: WorldConfig) -> dict[int, Any]:
    """Episodes 0..episodes-1 of `seed` in a batch of n_envs: per episode (obs, rewards, final)."""
    env = UavJamVectorEnv(n_envs, config)
    obs, info = env.reset(seed=seed)
    n_act = env.world.n_actions
    cur = info["episode_index"].astype(np.int64)
    t = np.zeros(n_envs, np.int64)
    tables = {}
    log: dict[int, dict[str, list[Any]]] = {}
    out: dict[int, Any] = {}
    while len(out) < episodes:
        acts = np.empty(n_envs, np.int64)
        for i in range(n_envs):
            e = int(cur[i])
            if e not in tables:
                tables[e] = _random_actions(seed, e, n_act)
                log[e] = {"obs": [], "rew": []}
            log[e]["obs"].append(obs[i].copy())
            acts[i] = tables[e][t[i]]
        obs, rew, term, trunc, info = env.step(acts)
        t += 1
        for i in range(n_envs):
            log[int(cur[i])]["rew"].append(float(rew[i]))
        if "_final_obs" in info:
            for i in np.flatnonzero(info["_final_obs"]):
                e = int(cur[i])
                assert info["final_info"]["episode_index"][i] == e
                if e < episodes:
                    out[e] = (np.array(log[e]["obs"]), np.array(log[e]["rew"]), info["final_obs"][i].copy(),
                              float(info["final_info"]["return"][i]))
                t[i] = 0
        cur = info["episode_index"].astype(np.int64)
    env.close()
    return out


def test_same_seed_same_trajectories_whatever_batch_or_slot(config: WorldConfig) -> None:
    runs = {n: _play(SEED, n, 12, config) for n in (1, 3, 8)}
    for e in range(12):
        o1, r1, f1, g1 = runs[1][e]
        for n in (3, 8):
            o, r, f, g = runs[n][e]
            assert np.array_equal(o, o1) and np.array_equal(r, r1) and np.array_equal(f, f1), (e, n)
            assert g == g1
        assert g1 == pytest.approx(r1.sum(), rel=1e-6, abs=1e-3)  # float32 sums over up to 300 steps


def test_different_seeds_differ(config: WorldConfig) -> None:
    env = UavJamVectorEnv(4, config)
    a, _ = env.reset(seed=1)
    b, _ = env.reset(seed=2)
    c, _ = env.reset(seed=1)
    assert not np.array_equal(a, b) and np.array_equal(a, c)
    assert not np.array_equal(a[0], a[1])  # episodes 0 and 1 differ too
    env.close()


def test_single_env_episode_option_matches_vector_slot(config: WorldConfig) -> None:
    single = UavJamEnv(config)
    vec = UavJamVectorEnv(3, config)
    vobs, _ = vec.reset(seed=SEED)
    for slot in range(3):
        obs, info = single.reset(seed=SEED, options={"episode": slot})
        assert info["episode_index"] == slot and np.array_equal(obs, vobs[slot])
    obs0, _ = single.reset(seed=SEED)
    obs1, info1 = single.reset()
    assert info1["episode_index"] == 1 and np.array_equal(obs0, vobs[0]) and np.array_equal(obs1, vobs[1])
    single.close()
    vec.close()


def test_autoreset_same_step(config: WorldConfig) -> None:
    n = 4
    env = UavJamVectorEnv(n, config)
    ref = UavJamEnv(config)
    obs, info = env.reset(seed=SEED)
    ended = None
    for _ in range(400):
        acts = env.world.pilot_actions().copy()
        nobs, rew, term, trunc, info = env.step(acts)
        if "_final_obs" in info:
            ended = info
            break
        obs = nobs
    assert ended is not None, "no episode ended within 400 steps"
    done = info["_final_obs"]
    assert np.array_equal(done, term | trunc) and np.array_equal(info["_final_info"], done)
    fi = info["final_info"]
    for i in range(n):
        if done[i]:
            old = int(fi["episode_index"][i])
            assert info["episode_index"][i] == old + n  # slot i plays i, i + n, ...
            first, _ = ref.reset(seed=SEED, options={"episode": old + n})
            assert np.array_equal(nobs[i], first)  # obs is the new episode's first observation
            assert not np.array_equal(info["final_obs"][i], nobs[i])
            assert bool(fi["arrived"][i]) == bool(term[i])
            assert fi["total"][i] > 0 and 0 <= fi["collected"][i] <= fi["total"][i]
            assert fi["steps"][i] == fi["t_s"][i]
        else:
            assert np.array_equal(info["final_obs"][i], nobs[i])  # the true next observation
    env.step(env.world.pilot_actions().copy())  # every slot steppable after the autoreset
    env.close()
    ref.close()


PILOT_RECORD = Path(__file__).resolve().parents[1] / "data" / "pilot_seed1000_5000.json"


def test_scripted_pilot_reproduces_its_recorded_figure(config: WorldConfig) -> None:
    """The pilot's committed figure (`make policy-record`): episodes 0..4999 of seed 1000, no jammer,
    the default scenario (v2, deadline 200 s).

    With 200 s it is on time in (nearly) every episode and arrives in all of them; a re-run must
    reproduce the record exactly (the world is deterministic), so any change of the pilot or the world
    shows here."""
    rec = json.loads(PILOT_RECORD.read_text())
    assert rec["episodes"] == 5000 and rec["seed"] == 1000 and rec["config"]["jammer"] == "none"
    assert rec["config"]["deadline_s"] == config.deadline_s == 200.0
    tr, arrived = rec["metrics"]["tr"], rec["arrived"]
    assert tr["lo"] > 0.99
    assert arrived["lo"] > 0.999 and rec["metrics"]["dr"]["value"] > 0.999
    rows = evaluate(5000, 1000, config, batch=500, progress=False)
    assert rows["episode"].tolist() == list(range(5000))
    assert outcome_counts(rows) == rec["counts"]
    assert json.loads(json.dumps(summarize(rows).as_dict())) == rec["metrics"]


def test_scripted_pilot_is_on_time_in_about_95_percent_at_100_s() -> None:
    """Scenario v1's calibration (the tight 100 s case the v1 policies were trained in): the scripted pilot
    is on time in about 95% of no-jammer episodes."""
    v1 = DEFAULT_SCENARIO.parent / "scenario_v1_d100.json"
    cfg = WorldConfig.from_scenario(v1)
    assert cfg.deadline_s == 100.0
    rows = evaluate(1000, 1000, cfg, batch=500, scenario=v1, progress=False)
    tr = summarize(rows).tr
    assert 0.92 <= tr.value <= 0.975


def test_pilot_eval_does_not_depend_on_the_batch() -> None:
    cfg = WorldConfig.from_scenario(DEFAULT_SCENARIO, jammer="continuous", jammer_pos=(0.0, 0.0))
    a = evaluate(40, 7, cfg, batch=7, progress=False)
    b = evaluate(40, 7, cfg, batch=64, progress=False)
    assert np.array_equal(a, b) and a["episode"].tolist() == list(range(40))


# ---------------------------------------------------------------- metrics

def test_metrics_on_hand_made_outcomes() -> None:
    eps = [
        dict(on_time=1, n_collisions=0, n_nfz=0, collected=8.0, total=10.0, ret=50.0),   # success
        dict(on_time=1, n_collisions=2, n_nfz=0, collected=10.0, total=10.0, ret=40.0),  # collided
        dict(on_time=0, n_collisions=0, n_nfz=3, collected=5.0, total=10.0, ret=-10.0),  # late, NFZ
        dict(on_time=1, n_collisions=0, n_nfz=0, collected=6.0, total=6.0, ret=80.0),    # success
    ]
    m = summarize(eps)
    assert m.episodes == 4
    assert (m.sr.value, m.tr.value, m.cr.value, m.nr.value) == (0.5, 0.75, 0.25, 0.25)
    assert m.dr.value == pytest.approx(0.9) and m.dr.n == 2  # mean of 0.8 and 1.0, successes only
    assert m.reward.value == pytest.approx(40.0)
    # DR: s = 0.1414, se = 0.1 -> 0.9 -+ 0.196, clipped to 1
    assert m.dr.lo == pytest.approx(0.9 - 1.959964 * 0.1, abs=1e-6) and m.dr.hi == 1.0
    # reward: s = sqrt(((10)^2 + 0 + 50^2 + 40^2) / 3) = sqrt(1400), se = sqrt(1400) / 2
    assert m.reward.hi - 40.0 == pytest.approx(1.959964 * math.sqrt(1400.0) / 2, rel=1e-6)
    # same numbers from a dict of arrays with the env's names, and from a structured array
    cols = {"on_time": [1, 1, 0, 1], "collided": [0, 1, 0, 0], "nfz": [0, 0, 1, 0],
            "collected": [8, 10, 5, 6], "total": [10, 10, 10, 6], "return": [50, 40, -10, 80]}
    assert summarize(cols) == m
    arr = np.zeros(4, INFO_DTYPE)
    for k in ("on_time", "n_collisions", "n_nfz", "collected", "total", "ret"):
        arr[k] = [e[k] for e in eps]
    assert summarize(arr) == m


def test_wilson_and_mean_ci_by_hand() -> None:
    z2 = 1.959963984540054 ** 2
    w0 = wilson(0, 10)
    assert w0.value == 0.0 and w0.lo == 0.0 and w0.hi == pytest.approx(z2 / (10 + z2))  # 0.2775
    w10 = wilson(10, 10)
    assert w10.lo == pytest.approx(10 / (10 + z2)) and w10.hi == pytest.approx(1.0)
    w = wilson(2, 4)
    assert (w.lo, w.hi) == pytest.approx((0.1500, 0.8500), abs=1e-4)
    assert math.isnan(wilson(0, 0).value)
    assert math.isnan(mean_ci([]).value) and mean_ci([3.0]).value == 3.0
