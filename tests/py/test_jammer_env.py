"""The UAV jammer agent from Python: uavjam_rl.jammer_env (Gymnasium VectorEnv, the typical UAV frozen
in the C path) and uavjam_rl.pz_env (PettingZoo ParallelEnv, both aircraft as agents), over the world's
uj_world_step_jammer. Features, reward and action decoding are the C world's (tests/world/test_jammer_agent.cpp,
tests/c/test_features_jammer.c); these tests check the Python layer: spaces, the API contracts,
autoreset, determinism, and that the two envs and the world agree."""
from __future__ import annotations

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

from uavjam_rl.jammer_env import PILOT, UavJammerVectorEnv, jammer_config
from uavjam_rl.pz_env import JAMMER, UAV, UavJamParallelEnv
from uavjam_rl.scenario import load_scenario
from uavjam_rl.world import World, WorldConfig, WorldError


def test_parallel_api_test_passes() -> None:
    env = UavJamParallelEnv()
    parallel_api_test(env, num_cycles=300)
    env.close()


def test_parallel_env_spaces_and_a_whole_episode() -> None:
    env = UavJamParallelEnv()
    assert env.possible_agents == [UAV, JAMMER]
    assert env.observation_space(UAV).shape == (149,) and env.observation_space(JAMMER).shape == (164,)
    assert env.action_space(UAV).n == 37 and env.action_space(JAMMER).n == 37
    obs, infos = env.reset(seed=3)
    assert infos[UAV]["episode_index"] == 0 and set(obs) == {UAV, JAMMER}
    steps = 0
    while env.agents:
        obs, rew, term, trunc, infos = env.step({a: env.action_space(a).sample() for a in env.agents})
        steps += 1
        for a in (UAV, JAMMER):
            assert env.observation_space(a).contains(obs[a]) and np.isfinite(rew[a])
    assert term[UAV] or trunc[UAV]
    assert term[JAMMER] or trunc[JAMMER]
    assert "jammer_return" in infos[JAMMER] and "success" in infos[UAV]
    assert steps <= int(load_scenario().time.horizon_s)  # 1.5 x the scenario's deadline
    with pytest.raises(RuntimeError):
        env.step({UAV: 0, JAMMER: 0})
    env.reset()
    assert env.episode == 1
    env.reset(options={"episode": 7})
    assert env.episode == 7
    with pytest.raises(TypeError):
        env.step({UAV: 1.0, JAMMER: 0})
    with pytest.raises(ValueError):
        env.step({UAV: 0, JAMMER: 37})
    env.close()


def _run_vector(seed: int, steps: int, **kw: object) -> list[np.ndarray]:
    env = UavJammerVectorEnv(3, **kw)  # type: ignore[arg-type]
    rng = np.random.default_rng(seed)
    out = [env.reset(seed=seed)[0]]
    for _ in range(steps):
        o, r, te, tr, _ = env.step(rng.integers(0, 37, size=3))
        out += [o, r, te, tr]
    env.close()
    return out


def test_vector_env_contract_and_autoreset() -> None:
    env = UavJammerVectorEnv(4)
    assert env.single_observation_space.shape == (164,) and env.single_action_space.n == 37
    obs, info = env.reset(seed=11)
    assert obs.shape == (4, 164) and obs.dtype == np.float32
    assert info["episode_index"].tolist() == [0, 1, 2, 3]
    ended = 0
    for _ in range(320):
        obs, rew, term, trunc, info = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs) and np.isfinite(rew).all()
        assert "uav_reward" in info
        if "final_info" in info:
            done = info["_final_info"]
            assert np.array_equal(done, term | trunc)
            fi = info["final_info"]
            for k in ("jammer_return", "min_dist_m", "success", "collected"):
                assert k in fi
            assert (info["episode_index"][done] >= 4).all()
            assert env.single_observation_space.contains(info["final_obs"][np.flatnonzero(done)[0]])
            ended += int(done.sum())
    assert ended >= 4  # 320 steps > two horizons of 150
    with pytest.raises(TypeError):
        env.step(np.zeros(4, np.float32))
    env.close()


def test_vector_env_is_deterministic_for_a_seed() -> None:
    a, b = _run_vector(5, 60), _run_vector(5, 60)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    c = _run_vector(6, 60)
    assert not all(np.array_equal(x, y) for x, y in zip(a, c))


def test_frozen_uav_is_the_c_path() -> None:
    """The env's typical UAV (actions None: its onboard policy in C) flies exactly what
    uj_world_onboard_actions decides in a world stepped with those actions given explicitly."""
    cfg = jammer_config()
    env = UavJammerVectorEnv(2, uav_policy="none_d100", config=cfg)
    ref = World(2, cfg, onboard="none_d100")
    env.reset(seed=21)
    ref.reset(21, np.arange(2))
    rng = np.random.default_rng(0)
    for _ in range(40):
        ja = rng.integers(0, 37, size=2)
        ua = ref.onboard_actions().copy()
        env.step(ja)
        out = ref.step_jammer(ua, ja)
        assert np.array_equal(env.world._obs, out[0]) and np.array_equal(env.world.jammer_obs(), out[5])
    env.close()
    ref.close()


def test_parallel_env_and_vector_env_share_the_world() -> None:
    """An episode of the ParallelEnv with the scripted pilot's UAV actions is the vector env's with uav_policy='pilot'."""
    pz = UavJamParallelEnv()
    vec = UavJammerVectorEnv(1, uav_policy=PILOT)
    o_pz, _ = pz.reset(seed=9)
    o_vec, _ = vec.reset(seed=9)
    assert np.array_equal(o_pz[JAMMER], o_vec[0])
    rng = np.random.default_rng(1)
    for _ in range(50):
        ja = int(rng.integers(0, 37))
        o_pz, r_pz, *_ = pz.step({UAV: int(pz.world.pilot_actions()[0]), JAMMER: ja})
        o_vec, r_vec, *_ = vec.step(np.array([ja]))
        assert np.array_equal(o_pz[JAMMER], o_vec[0]) and np.float32(r_pz[JAMMER]) == r_vec[0]
    pz.close()
    vec.close()


def test_config_checks_and_powers() -> None:
    scn = load_scenario()
    assert jammer_config().jammer_power_w == pytest.approx(scn.jammers.uav_jammer_powers_w[0])
    cfg = jammer_config(power_w=1e-4, deadline_s=200.0, jammer_deadline_s=300.0)
    assert cfg.jammer_power_w == 1e-4 and cfg.deadline_s == 200.0 and cfg.jammer_deadline_s == 300.0
    assert WorldConfig.from_scenario().jammer_deadline_s == scn.uav_jammer.deadline_s
    with pytest.raises(ValueError, match="jammer_agent"):
        UavJammerVectorEnv(1, config=WorldConfig.from_scenario(jammer="uav"))
    w = World(1, cfg)
    w.reset(0, 0)
    with pytest.raises(WorldError, match="uj_world_step_jammer"):
        w.step(np.zeros(1, np.int32))
    w.reset(0, 0)
    with pytest.raises(WorldError, match="onboard policy"):
        w.step_jammer(None, np.zeros(1, np.int32))
    plain = World(1)
    with pytest.raises(WorldError, match="no jammer agent"):
        plain.jammer_obs()
    w.close()
    plain.close()


def test_pursuer_baseline_hurts_the_undefended_policy() -> None:
    """The scripted pursuer (World.jammer_pursuer_actions) against the committed no-defence policy flown in C:
    a sanity check of the jammer's world and reward, 16 episodes of seed 1000."""
    n = 16
    w = World(n, jammer_config(deadline_s=100.0), onboard="none_d100")  # none_d100 is the 100 s policy (pi^V_1)
    w.reset(1000, np.arange(n))
    ret = np.zeros(n, np.float32)
    done_once = np.zeros(n, bool)
    success = np.zeros(n, bool)
    while not done_once.all():
        ja = w.jammer_pursuer_actions()
        assert ja.shape == (n,) and ja.min() >= 0 and ja.max() < w.jammer_n_actions
        *_, info, _, _, _, _, jinfo = w.step_jammer(None, ja)
        done = info["done"] != 0
        new = done & ~done_once
        ret[new] = jinfo["ret"][new]
        success[new] = (info["on_time"][new] != 0) & (info["n_collisions"][new] == 0)
        done_once |= done
        if done.any():
            w.reset(1000, np.arange(n) + 1000, mask=done)
    w.close()
    assert ret.mean() > 100.0          # following the UAV pays (a hovering jammer earns about 130 less)
    assert success.mean() < 0.6        # and it hurts (about 17% SR over 200 episodes; 97.5% with the jammer hovering far away)


def test_parallel_env_with_the_ijdef_defence_layout() -> None:
    """The defence's world: the typical UAV sees the jammer block (ijdef, 174) and pays the jammer-distance term."""
    for always in (False, True):
        env = UavJamParallelEnv(config=jammer_config(layout="ijdef", jammer_reward=True, jammer_always_sensed=always))
        assert env.observation_space(UAV).shape == (174,)
        parallel_api_test(env, num_cycles=100)
        env.close()
