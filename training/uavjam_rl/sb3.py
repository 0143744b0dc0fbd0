"""Stable-Baselines3 VecEnv over the batched world: third-party learners at the batched speed.

    from stable_baselines3 import DQN
    from uavjam_rl.sb3 import UavJamSB3VecEnv
    env = UavJamSB3VecEnv(num_envs=16)            # or UavJamSB3VecEnv(env=UavJamVectorEnv(...))
    DQN("MlpPolicy", env, seed=1_000_000).learn(100_000)   # SB3 seeds the env: training seeds >= 1,000,000

`UavJamSB3VecEnv` is a thin adapter over `uavjam_rl.env.UavJamVectorEnv` (one C call steps
every slot), in SB3's VecEnv conventions:
  * `step_wait` returns (obs, rewards float32, dones = terminated | truncated, infos), one
    info dict per slot; where a slot's episode ended, obs[i] is already the first observation
    of its next episode (the world resets it in the same call) and infos[i] has
    "terminal_observation" (the true final observation), "TimeLimit.truncated" (ended at the
    horizon, not by arrival), "episode" {"r": return, "l": steps, "t": seconds since reset}
    (what SB3's Monitor would report, t counted from the adapter's creation, so ep_rew_mean
    is logged without a wrapper),
    "is_success" (on time and no collision) and "outcome" (the vector env's final_info row);
  * every info has "episode_index": the episode each slot plays after the call;
  * seeding: `seed(s)` then `reset()` plays episodes 0, 1, 2, ... of world seed s, slot i
    taking episodes i, i + n, ... (SB3 hands out s + i per slot; the batched world uses s, its
    episode numbering gives each slot its own episodes). An SB3 algorithm created with
    `seed=s` calls `env.seed(s)` itself, so give it a training seed (>= 1,000,000). `reset()`
    without a new seed starts each slot's next episode. Reset options are not supported.
get_attr / set_attr read and write the one vector env (the same value for every index);
env_method calls it once per index; nothing is wrapped (env_is_wrapped is all False).

`python -m uavjam_rl.sb3 --bench` measures SB3 DQN's steps/s through the single env
(DummyVecEnv) and through this adapter.
"""
from __future__ import annotations

import argparse
import time
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import numpy.typing as npt
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices, VecEnvStepReturn

from uavjam_rl.env import UavJamVectorEnv
from uavjam_rl.world import DEFAULT_SCENARIO, WorldConfig


class UavJamSB3VecEnv(VecEnv):
    """SB3 VecEnv view of a UavJamVectorEnv (see the module docstring for the conventions)."""

    def __init__(self, num_envs: int = 16, config: WorldConfig | None = None,
                 scenario: str | Path = DEFAULT_SCENARIO, lib: str | Path | None = None,
                 env: UavJamVectorEnv | None = None) -> None:
        self.venv = env if env is not None else UavJamVectorEnv(num_envs, config, scenario, lib)
        self._actions: npt.NDArray[Any] | None = None
        self._t0 = time.perf_counter()
        super().__init__(self.venv.num_envs, self.venv.single_observation_space,
                         self.venv.single_action_space)

    # -- VecEnv
    def reset(self) -> npt.NDArray[np.float32]:
        if any(self._options):
            raise ValueError(f"UavJamSB3VecEnv: reset options are not supported, got {self._options[0]}")
        seed = self._seeds[0]  # SB3 gives seed + i to slot i; the batched world takes the one seed
        obs, info = self.venv.reset(seed=seed)
        self.reset_infos = [{"episode_index": int(e)} for e in info["episode_index"]]
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self) -> VecEnvStepReturn:
        if self._actions is None:
            raise RuntimeError("UavJamSB3VecEnv.step_wait without step_async")
        obs, reward, term, trunc, info = self.venv.step(self._actions.reshape(self.num_envs))
        self._actions = None
        dones = term | trunc
        episode = info["episode_index"].tolist()
        timeout = (trunc & ~term).tolist()
        infos: list[dict[str, Any]] = [{"episode_index": episode[i], "TimeLimit.truncated": timeout[i]}
                                       for i in range(self.num_envs)]
        if dones.any():
            final, now = info["final_info"], time.perf_counter()
            for i in np.flatnonzero(dones):
                outcome = {k: v[i].item() for k, v in final.items() if not k.startswith("_")}
                infos[i]["terminal_observation"] = info["final_obs"][i]
                infos[i]["episode"] = {"r": outcome["return"], "l": outcome["steps"],
                                       "t": round(now - self._t0, 6)}
                infos[i]["is_success"] = bool(outcome["success"])
                infos[i]["outcome"] = outcome
        return obs, reward, dones, infos

    def close(self) -> None:
        self.venv.close()

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        value = getattr(self.venv, attr_name)
        return [value for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        setattr(self.venv, attr_name, value)

    def env_method(self, method_name: str, *method_args: Any, indices: VecEnvIndices = None,
                   **method_kwargs: Any) -> list[Any]:
        method = getattr(self.venv, method_name)
        return [method(*method_args, **method_kwargs) for _ in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        raise NotImplementedError("UavJamSB3VecEnv does not render; UavJamEnv(render_mode='rgb_array') does")

    def _get_indices(self, indices: VecEnvIndices) -> Iterable[int]:
        if indices is None:
            return range(self.num_envs)
        if isinstance(indices, int):
            return [indices]
        return indices


# ---------------------------------------------------------------- steps/s of SB3's DQN

def dqn_steps_per_s(env: VecEnv, timesteps: int, train: bool = True, seed: int = 1_000_000) -> float:
    """SB3 DQN's learn() rate (env steps per s) on `env`, default MlpPolicy and train_freq 4.

    train False: learning_starts past the end, so only SB3's collection loop and the env run."""
    from stable_baselines3 import DQN

    model = DQN("MlpPolicy", env, learning_starts=0 if train else timesteps + 1, train_freq=4,
                buffer_size=50_000, seed=seed, device="cpu", verbose=0)  # seeds the env too
    t0 = time.perf_counter()
    model.learn(total_timesteps=timesteps)
    return model.num_timesteps / (time.perf_counter() - t0)


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m uavjam_rl.sb3", description=__doc__.splitlines()[0])
    p.add_argument("--bench", action="store_true", help="SB3 DQN steps/s: single env vs the adapter")
    p.add_argument("--timesteps", type=int, default=20_000)
    p.add_argument("--num-envs", type=int, nargs="+", default=[16, 64])
    p.add_argument("--threads", type=int, default=1, help="torch threads")
    args = p.parse_args(argv)
    if not args.bench:
        p.print_help()
        return 0
    import torch
    from stable_baselines3.common.vec_env import DummyVecEnv

    from uavjam_rl.env import UavJamEnv

    torch.set_num_threads(args.threads)
    print(f"SB3 DQN learn(), {args.timesteps} env steps, torch threads {args.threads}, MlpPolicy, "
          "train_freq 4 (VecEnv steps), steps/s: collection only | with gradient updates")

    def row(name: str, make: Any) -> None:
        rates = []
        for train in (False, True):
            env = make()
            rates.append(dqn_steps_per_s(env, args.timesteps, train))
            env.close()
        print(f"  {name:40s} {rates[0]:8.0f} | {rates[1]:8.0f}")

    row("single env (DummyVecEnv of UavJamEnv)", lambda: DummyVecEnv([UavJamEnv]))
    for n in args.num_envs:
        row(f"UavJamSB3VecEnv, {n} slots", lambda n=n: UavJamSB3VecEnv(n))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
