"""The two-aircraft game as a PettingZoo ParallelEnv: agents "uav" (the typical UAV) and "jammer".

    from uavjam_rl.pz_env import UavJamParallelEnv
    env = UavJamParallelEnv()                                   # 1e-3/3 W jammer agent, base layout
    obs, infos = env.reset(seed=1_000_000)
    while env.agents:
        obs, rewards, terms, truncs, infos = env.step({a: env.action_space(a).sample() for a in env.agents})

One episode at a time over a world of one slot (the same batched C world as uavjam_rl.env and
uavjam_rl.jammer_env, `WorldConfig.jammer_agent`): both aircraft act every step, one C call
(`uj_world_step_jammer`). The typical UAV sees libuavjam's onboard features of the config's layout
(base: 149; ijdef: 174, with the jammer's last positions from its own sensing and velocity
filter), the jammer its own layout (164, uavjam_rl.jammer_env); both act in Discrete(37) and get
their own rewards (the typical UAV's as in uavjam_rl.env, with the jammer-distance term when the
config sets jammer_reward). Both agents end together, when the typical UAV arrives (terminated)
or at the horizon (truncated); the jammer is terminated also when it has landed. Seeding: episode
0 of the seed after `reset(seed=s)`, the next one after each `reset()`, episode k after
`reset(options={"episode": k})` (other options are ignored). Passes `pettingzoo.test.parallel_api_test`.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from gymnasium import spaces
from pettingzoo import ParallelEnv

from uavjam_rl.env import OBS_BOUND, _check_seed, outcome_arrays
from uavjam_rl.jammer_env import _checked_config, jammer_outcome_arrays
from uavjam_rl.world import DEFAULT_SCENARIO, World, WorldConfig

UAV, JAMMER = "uav", "jammer"


def _action(a: Any, agent: str, n: int) -> int:
    x = np.asarray(a)
    if x.shape not in ((), (1,)) or x.dtype == np.bool_ or not np.issubdtype(x.dtype, np.integer):
        raise TypeError(f"the action of {agent!r} must be one integer (Discrete({n})), got {a!r}")
    v = int(x.reshape(()))
    if not 0 <= v < n:
        raise ValueError(f"the action of {agent!r} must be in [0, {n}), got {v}")
    return v


class UavJamParallelEnv(ParallelEnv[str, npt.NDArray[np.float32], np.int64]):
    """The typical UAV and the UAV jammer, acting in parallel (one world slot)."""

    metadata: dict[str, Any] = {"name": "uavjam_parallel_v0", "render_modes": [], "is_parallelizable": True}

    def __init__(self, config: WorldConfig | None = None, scenario: str | Path = DEFAULT_SCENARIO,
                 lib: str | Path | None = None, render_mode: str | None = None) -> None:
        if render_mode is not None:
            raise ValueError("UavJamParallelEnv has no render modes")
        self.render_mode = render_mode
        self.world = World(1, _checked_config(config, scenario, lib), scenario, lib)
        self.possible_agents = [UAV, JAMMER]
        self.agents: list[str] = []
        self._obs_spaces = {
            UAV: spaces.Box(-OBS_BOUND, OBS_BOUND, shape=(self.world.obs_size,), dtype=np.float32),
            JAMMER: spaces.Box(-OBS_BOUND, OBS_BOUND, shape=(self.world.jammer_obs_size,), dtype=np.float32),
        }
        self._act_spaces = {UAV: spaces.Discrete(self.world.n_actions),
                            JAMMER: spaces.Discrete(self.world.jammer_n_actions)}
        self._seed: int | None = None
        self._episode = 0
        self._next_episode = 0
        self._rng = np.random.default_rng()

    def observation_space(self, agent: str) -> spaces.Box:
        return self._obs_spaces[agent]

    def action_space(self, agent: str) -> spaces.Discrete:
        return self._act_spaces[agent]

    @property
    def episode(self) -> int:
        return self._episode

    def _observations(self, uav_obs: npt.NDArray[np.float32]) -> dict[str, npt.NDArray[np.float32]]:
        return {UAV: uav_obs[0].copy(), JAMMER: self.world.jammer_obs()[0].copy()}

    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[dict[str, npt.NDArray[np.float32]], dict[str, dict[str, Any]]]:
        episode = (options or {}).get("episode")  # other options are ignored (PettingZoo's API test passes some)
        if seed is not None:
            self._seed = _check_seed(seed)
            self._rng = np.random.default_rng(seed)
            self._next_episode = 0
            for sp in (*self._obs_spaces.values(), *self._act_spaces.values()):
                sp.seed(int(self._rng.integers(0, 2**31)))
        elif self._seed is None:
            self._seed = int(self._rng.integers(0, 2**63))
        self._episode = int(episode) if episode is not None else self._next_episode
        self._next_episode = self._episode + 1
        obs = self.world.reset(self._seed, self._episode)
        self.agents = list(self.possible_agents)
        info = {"seed": self._seed, "episode_index": self._episode}
        return self._observations(obs), {a: dict(info) for a in self.agents}

    def step(self, actions: dict[str, Any]) -> tuple[dict[str, npt.NDArray[np.float32]], dict[str, float],
                                                     dict[str, bool], dict[str, bool], dict[str, dict[str, Any]]]:
        if not self.agents:
            raise RuntimeError("UavJamParallelEnv.step after the episode ended: reset it")
        missing = set(self.agents) - set(actions)
        if missing:
            raise ValueError(f"UavJamParallelEnv.step: no action for {sorted(missing)}")
        a = np.array([_action(actions[UAV], UAV, self.world.n_actions)], np.int32)
        ja = np.array([_action(actions[JAMMER], JAMMER, self.world.jammer_n_actions)], np.int32)
        obs, rew, term, trunc, uinfo, jobs, jrew, jterm, jtrunc, jinfo = self.world.step_jammer(a, ja)
        observations = {UAV: obs[0].copy(), JAMMER: jobs[0].copy()}
        rewards = {UAV: float(rew[0]), JAMMER: float(jrew[0])}
        terminations = {UAV: bool(term[0]), JAMMER: bool(jterm[0])}
        truncations = {UAV: bool(trunc[0]), JAMMER: bool(jtrunc[0])}
        infos: dict[str, dict[str, Any]] = {UAV: {}, JAMMER: {}}
        if uinfo["done"][0]:
            infos[UAV] = {k: v[0].item() for k, v in outcome_arrays(uinfo).items()}
            infos[JAMMER] = {k: v[0].item() for k, v in jammer_outcome_arrays(jinfo).items()}
            self.agents = []
        return observations, rewards, terminations, truncations, infos

    def state(self) -> npt.NDArray[np.float32]:
        """Both observations, concatenated (uav, then jammer)."""
        return np.concatenate([self.world._obs[0], self.world.jammer_obs()[0]]).astype(np.float32)

    def close(self) -> None:
        self.world.close()
