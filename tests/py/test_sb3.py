"""Stable-Baselines3 through uavjam_rl.sb3.UavJamSB3VecEnv: the adapter shows exactly what the vector env
plays, its terminal observations are the single env's final ones, SB3's env checker accepts the single
env, and SB3's DQN learns a few thousand steps through the adapter."""
from __future__ import annotations

import warnings
from collections.abc import Iterator

import numpy as np
import pytest

pytest.importorskip("stable_baselines3", reason="stable-baselines3 is installed by `make deps` (requirements-test.txt)")

from stable_baselines3 import DQN  # noqa: E402
from stable_baselines3.common.env_checker import check_env  # noqa: E402

from uavjam_rl.env import UavJamEnv, UavJamVectorEnv  # noqa: E402
from uavjam_rl.sb3 import UavJamSB3VecEnv  # noqa: E402
from uavjam_rl.scenario import load_scenario  # noqa: E402
from uavjam_rl.world import WorldConfig  # noqa: E402

SEED = 1_000_123  # a training seed
N = 6
HORIZON = int(load_scenario().time.horizon_s)  # steps (1 s each) to the world's truncation


def _actions(step: int) -> np.ndarray:
    return np.random.default_rng([SEED, step]).integers(0, 37, size=N)


def test_adapter_matches_the_vector_env_step_for_step() -> None:
    ref = UavJamVectorEnv(N)
    sb = UavJamSB3VecEnv(N)
    sb.seed(SEED)
    obs_sb = sb.reset()
    obs_ref, info_ref = ref.reset(seed=SEED)
    assert np.array_equal(obs_sb, obs_ref) and [i["episode_index"] for i in sb.reset_infos] == list(range(N))
    ended = 0
    for t in range(400):
        a = _actions(t)
        obs_ref, rew_ref, term, trunc, info_ref = ref.step(a)
        obs_sb, rew_sb, done_sb, infos = sb.step(a)
        assert np.array_equal(obs_sb, obs_ref) and np.array_equal(rew_sb, rew_ref) and rew_sb.dtype == np.float32
        assert np.array_equal(done_sb, term | trunc) and len(infos) == N
        for i in range(N):
            assert infos[i]["episode_index"] == info_ref["episode_index"][i]
            assert infos[i]["TimeLimit.truncated"] == bool(trunc[i] and not term[i])
            if done_sb[i]:
                ended += 1
                assert np.array_equal(infos[i]["terminal_observation"], info_ref["final_obs"][i])
                assert not np.array_equal(infos[i]["terminal_observation"], obs_sb[i])
                fi = info_ref["final_info"]
                assert infos[i]["episode"]["r"] == pytest.approx(float(fi["return"][i]))
                assert infos[i]["episode"]["l"] == int(fi["steps"][i])
                assert infos[i]["is_success"] == bool(fi["success"][i])
            else:
                assert "terminal_observation" not in infos[i] and "episode" not in infos[i]
    assert ended >= N  # random actions: every slot ended at least one episode (horizon 150)
    sb.close()
    ref.close()


def test_terminal_observation_is_the_single_envs_final_observation() -> None:
    """Independent of the vector env: replay each ended episode alone in UavJamEnv with the same actions."""
    sb = UavJamSB3VecEnv(N)
    sb.seed(SEED)
    sb.reset()
    played: dict[int, list[int]] = {i: [] for i in range(N)}  # episode -> actions, per current episode
    current = list(range(N))
    finals: dict[int, tuple[list[int], np.ndarray, float]] = {}
    for t in range(HORIZON + 60):  # past the horizon: every slot ended at least one episode
        a = _actions(t)
        for i in range(N):
            played.setdefault(current[i], []).append(int(a[i]))
        _, _, done, infos = sb.step(a)
        for i in np.flatnonzero(done):
            e = current[i]
            finals[e] = (played.pop(e), infos[i]["terminal_observation"], infos[i]["episode"]["r"])
        current = [inf["episode_index"] for inf in infos]
    sb.close()
    assert len(finals) >= 3
    single = UavJamEnv()
    for e, (acts, final, ret) in sorted(finals.items())[:4]:
        single.reset(seed=SEED, options={"episode": e})
        total = 0.0
        for k, a in enumerate(acts):
            obs, r, term, trunc, _ = single.step(a)
            total += r
            assert (term or trunc) == (k == len(acts) - 1)
        assert np.array_equal(obs, final), e
        assert total == pytest.approx(ret, rel=1e-6, abs=1e-3)  # float32 sums over up to 300 steps
    single.close()


def test_sb3_env_checker_accepts_the_single_env() -> None:
    env = UavJamEnv()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, warn=True)
    env.close()


@pytest.fixture
def one_torch_thread() -> Iterator[None]:
    """SB3's small updates run 15x slower on two contended threads than on one."""
    import torch

    old = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(old)


def test_dqn_learns_through_the_adapter(one_torch_thread: None) -> None:
    n, steps = 16, 4000
    # a 100 s mission (horizon 150 steps), so that 250 steps per slot end episodes
    env = UavJamSB3VecEnv(n, WorldConfig.from_scenario(deadline_s=100.0))
    model = DQN("MlpPolicy", env, learning_starts=1000, train_freq=2, gradient_steps=1, batch_size=64,
                buffer_size=10_000, target_update_interval=500, policy_kwargs={"net_arch": [64, 64]},
                seed=SEED, device="cpu", verbose=0)  # SB3 seeds the env with it: world seed SEED
    before = [p.detach().clone() for p in model.q_net.parameters()]
    model.learn(total_timesteps=steps)
    assert model.num_timesteps == steps  # 250 VecEnv steps of 16 slots
    assert env.venv.seed_value == SEED  # the episodes came from the training seed
    rb = model.replay_buffer
    assert rb.size() == steps // n and rb.n_envs == n
    # (4000 - 1000) / 16 VecEnv steps after learning_starts, one update every 2: about 94
    assert 90 <= model._n_updates <= 95
    assert any(not np.array_equal(b.numpy(), p.detach().numpy()) for b, p in zip(before, model.q_net.parameters()))
    # episodes finished (>= 80 steps each): ep_info_buffer filled from the adapter's "episode" infos
    assert len(model.ep_info_buffer) >= n and all(info["l"] <= 150 for info in model.ep_info_buffer)
    # the buffer's stored transitions: where an episode ended, next_obs is its terminal observation,
    # not the next episode's first observation (which is the next row's obs)
    k = rb.size()
    dones, nxt, obs = rb.dones[:k], rb.next_observations[:k], rb.observations[:k]
    ends = np.argwhere(dones[:-1] > 0)  # arrivals and timeouts (SB3 marks the latter in rb.timeouts too)
    assert len(ends) >= n and rb.timeouts[:k].sum() >= 1
    for row, slot in ends[:20]:
        assert not np.array_equal(nxt[row, slot], obs[row + 1, slot])
    steady = np.argwhere(dones[:-1] == 0)[:50]
    for row, slot in steady:
        assert np.array_equal(nxt[row, slot], obs[row + 1, slot])
    env.close()
