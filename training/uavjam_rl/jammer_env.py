"""The intelligent UAV jammer as a learner's environment (paper Sections IV-V).

    from uavjam_rl.jammer_env import UavJammerVectorEnv, jammer_config
    env = UavJammerVectorEnv(64, uav_policy="none_d100")        # J1's world: pi^V_1 frozen, 1e-3/3 W
    obs, info = env.reset(seed=1_000_000)                        # (64, 164) jammer observations
    obs, rew, term, trunc, info = env.step(env.action_space.sample())

The world is the batched C world with `WorldConfig.jammer_agent`: the typical UAV is a frozen
policy run through libuavjam's C path inside the world (`uj_world_set_policy`: a committed policy
header, fixed point; `uav_policy="pilot"` flies the scripted pilot instead), and the jammer's
decisions come from outside, one per slot and step (`uj_world_step_jammer`).

Observation: the jammer layout of libuavjam (`UAVJAM_LAYOUT_JAMMER`, 164 features in [-4, 4]:
own state, no-fly zones, UAVs at its height, the typical UAV's last tau = 5 positions and
velocities, the active nodes nearest to the typical UAV first, time left), built in C by
`uavjam_jammer_features_build`. Action: Discrete(37), the jammer's velocity set (hover, 4 speeds
x 9 headings within 60 deg), decoded in C by libuavjam's action decoder. Reward (paper Section
IV-C, constants in the scenario's `uav_jammer.reward`): alpha1 / S^V of the typical UAV (from its
own RSRP and interference reports, paid above the floor S_b), the closing term
d_JV(t) - d_JV(t+1), collision (UAVs at its height), no-fly zone or the area's border (a wall
for it), time and goal terms. After the jammer lands at its destination it is silent and its
reward is 0 until the slot's episode ends.

Episodes are the typical UAV's: terminated by its arrival (or after the jammer landed), truncated
at the horizon (1.5 x the UAV's deadline). Seeds and numbering as uavjam_rl.env (slot i plays
episodes i, i + n, ... of the seed; SAME_STEP autoreset, info["final_obs"] holds the true last
jammer observations). info["final_info"] has the jammer's outcome (jammer_return, sinr_return,
closing_return, min_dist_m, landed, jammer_collisions, jammer_nfz) and the typical UAV's
(the keys of uavjam_rl.env.OUTCOME_FIELDS), so an attack's SR and DR come with it.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from uavjam_rl.env import OBS_BOUND, _check_actions, _check_seed, _horizon, outcome_arrays
from uavjam_rl.scenario import load_scenario
from uavjam_rl.world import DEFAULT_SCENARIO, JammerKind, World, WorldConfig, WorldError

F32 = npt.NDArray[np.float32]
PILOT = "pilot"  # uav_policy: the scripted pilot (uj_world_pilot_actions) instead of a policy header


def jammer_config(scenario: str | Path = DEFAULT_SCENARIO, lib: str | Path | None = None, *,
                  power_w: float | None = None, **overrides: Any) -> WorldConfig:
    """A world with the UAV jammer as an agent: its altitude and deadline from the scenario,
    power `power_w` (default the scenario's first UAV jammer power, 1e-3/3 W); other WorldConfig
    fields as `overrides` (e.g. deadline_s=200, jammer_deadline_s=300 for the jammers of pi^V_2)."""
    scn = load_scenario(scenario, lib)
    if scn.uav_jammer is None:
        raise ValueError(f"scenario {scenario} has no uav_jammer block (a version 1 file): no jammer agent in it")
    base = WorldConfig.from_scenario(scenario, lib)
    fields: dict[str, Any] = {
        "jammer": JammerKind.UAV, "jammer_agent": True,
        "jammer_power_w": scn.jammers.uav_jammer_powers_w[0] if power_w is None else float(power_w),
        "jammer_altitude_m": scn.jammers.uav_jammer_altitude_m,
        "jammer_deadline_s": scn.uav_jammer.deadline_s,
    }
    fields.update(overrides)
    return dataclasses.replace(base, **fields)


def jammer_outcome_arrays(jinfo: npt.NDArray[Any]) -> dict[str, npt.NDArray[Any]]:
    """The jammer's episode outcome from a structured array of uj_jammer_info_t."""
    return {
        "jammer_return": jinfo["ret"].astype(np.float32),
        "sinr_return": jinfo["sinr_return"].astype(np.float32),
        "closing_return": jinfo["closing_return"].astype(np.float32),
        "min_dist_m": jinfo["min_dist_m"].astype(np.float32),
        "landed": jinfo["landed"] != 0,
        "jammer_collisions": jinfo["n_collisions"].astype(np.int32),
        "jammer_nfz": jinfo["n_nfz"].astype(np.int32),
    }


def _checked_config(config: WorldConfig | None, scenario: str | Path, lib: str | Path | None) -> WorldConfig:
    cfg = jammer_config(scenario, lib) if config is None else config
    if not cfg.jammer_agent or cfg.jammer != JammerKind.UAV:
        raise ValueError("the jammer environments need WorldConfig(jammer='uav', jammer_agent=True): use jammer_config()")
    return cfg


class UavJammerVectorEnv(VectorEnv):
    """num_envs episodes of the jammer against a frozen typical UAV, one C call a step (SAME_STEP autoreset)."""

    metadata: dict[str, Any] = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}

    def __init__(self, num_envs: int, uav_policy: str = "none_d100", config: WorldConfig | None = None,
                 scenario: str | Path = DEFAULT_SCENARIO, lib: str | Path | None = None) -> None:
        cfg = _checked_config(config, scenario, lib)
        self.uav_policy = uav_policy
        self.world = World(num_envs, cfg, scenario, lib, onboard=None if uav_policy == PILOT else uav_policy)
        self.num_envs = self.world.n_envs
        self.horizon_steps = _horizon(scenario, self.world.config, lib)
        self.single_observation_space = spaces.Box(-OBS_BOUND, OBS_BOUND, shape=(self.world.jammer_obs_size,),
                                                   dtype=np.float32)
        self.single_action_space = spaces.Discrete(self.world.jammer_n_actions)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._seed: int | None = None
        self._episode = np.zeros(self.num_envs, np.uint64)
        self._next_episode = np.arange(self.num_envs, dtype=np.uint64)

    @property
    def seed_value(self) -> int | None:
        return self._seed

    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[F32, dict[str, Any]]:
        super().reset(seed=seed)
        if options:
            raise ValueError(f"UavJammerVectorEnv.reset: unknown options {sorted(options)}")
        if seed is not None or self._seed is None:
            self._seed = _check_seed(seed) if seed is not None else int(self.np_random.integers(0, 2**63))
            self._next_episode = np.arange(self.num_envs, dtype=np.uint64)
        self.world.reset(self._seed, self._next_episode)
        self._episode[:] = self._next_episode
        self._next_episode += np.uint64(self.num_envs)
        return self.world.jammer_obs().copy(), {"episode_index": self._episode.copy()}

    def _uav_actions(self) -> npt.NDArray[np.int32] | None:
        return self.world.pilot_actions() if self.uav_policy == PILOT else None  # None: the onboard policy

    def step(self, actions: npt.ArrayLike
             ) -> tuple[F32, F32, npt.NDArray[np.bool_], npt.NDArray[np.bool_], dict[str, Any]]:
        if self._seed is None:
            raise RuntimeError("UavJammerVectorEnv.step before reset")
        ja = _check_actions(actions, (self.num_envs,))
        out = self.world.step_jammer(self._uav_actions(), ja)
        uinfo, jobs, jrew, jterm, jtrunc, jinfo = out[4], out[5], out[6], out[7], out[8], out[9]
        done = jterm | jtrunc
        reward, term, trunc = jrew.copy(), jterm.copy(), jtrunc.copy()
        infos: dict[str, Any] = {"uav_reward": out[1].copy()}
        if done.any():
            final = {**outcome_arrays(uinfo), **jammer_outcome_arrays(jinfo)}
            infos["final_obs"] = jobs.copy()
            infos["_final_obs"] = done.copy()
            infos["final_info"] = {**final, **{f"_{k}": done.copy() for k in final}}
            infos["_final_info"] = done.copy()
            self.world.reset(self._seed, self._next_episode, mask=done)
            self._episode[done] = self._next_episode[done]
            self._next_episode[done] += np.uint64(self.num_envs)
        infos["episode_index"] = self._episode.copy()
        return self.world.jammer_obs().copy(), reward, term, trunc, infos

    def close_extras(self, **kwargs: Any) -> None:
        self.world.close()


__all__ = ["PILOT", "UavJammerVectorEnv", "WorldError", "jammer_config", "jammer_outcome_arrays"]
