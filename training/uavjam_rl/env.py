"""Gymnasium environments over the batched world (uavjam_rl.world.World).

    import gymnasium as gym
    env = gym.make("uavjam/UavJam-v0")                      # UavJamEnv, one episode at a time
    venv = gym.make_vec("uavjam/UavJam-v0", num_envs=64)    # UavJamVectorEnv, one C call per step
    env = gym.make("uavjam/UavJam-v0", config=WorldConfig.from_scenario(jammer="continuous",
                   jammer_pos=(0, 0)))                        # a jammed world

The ids are registered by uavjam_rl.registration (automatically after `pip install -e .`).
Stable-Baselines3 and other VecEnv learners: uavjam_rl.sb3.UavJamSB3VecEnv.

The task (firmware_sim/world/scenario_default.json)
---------------------------------------------------
Observation: float32 features of libuavjam's onboard `uavjam_observe`, each in [-4, 4]
(149 in the base layout). Action: Discrete(37), decoded onboard by `uavjam_act` (hover,
or one of 4 speeds x 9 headings); only integers are accepted (a float, even 2.0, is
refused). One step is dt = 1 s. An episode ends by arrival at the goal (terminated) or at
the horizon, 1.5 x the deadline (truncated; 150 steps at the default 100 s deadline, the
registered max_episode_steps; `horizon_steps`).

Reward per step (paper eqs. 9-14, constants in the scenario's "reward" block): +1 per unit
of data collected (5-10 nodes of 10 units each, 50-100 units an episode), -30 for a
collision (tapering over a 3 m buffer), -20 a step inside a no-fly zone or outside the area,
-0.5 x the seconds it is short each step the goal can no longer be reached by the deadline at
full speed, +20 for arriving by the deadline, -0.1 every step (and, with jammer_reward and a
UAV jammer, up to -1 a step within 15 m of it). A no-jammer episode of a good policy returns
about 80-110 (the committed no-defence policy: 81 on average over episodes 0..199 of seed 1000).

Configuring the world: `config=WorldConfig.from_scenario(path, **overrides)`
(uavjam_rl.world: jammer none|continuous|periodic|uav, its position, power and on-time,
the SINR threshold, the virtual jammer, the deadline, the feature layout) and
`scenario=<path to a scenario JSON>`; `lib=` or UAVJAM_WORLD_LIB names libujworld.so
(default build/release/libujworld.so; `make world-release` builds it).

Seeds: world seeds >= 1,000,000 are for training (uavjam_rl.train uses 1,000,000 + run
seed, validation 2,000,000 + run seed); seeds below 1,000,000 are test seeds (the
evaluations and the committed records use seed 1000, episodes 0..N-1). Train on the first
range, report on the second: the two never share an episode (uavjam_rl.provenance).

Seeding and episode numbering
-----------------------------
An episode is a pure function of (seed, episode index, actions). `reset(seed=s)`
selects seed s and restarts the numbering: in `UavJamVectorEnv` slot i plays
episodes i, i + n, i + 2n, ... of seed s (n = num_envs), so episode k is the
same whatever the batch size or the slot it lands in. `reset()` without a seed
keeps the seed and starts each slot's next episode (before any seed was given,
a seed is drawn from `np_random`). `UavJamEnv` plays episode 0 after
`reset(seed=s)`, the next one after each `reset()`, and episode k after
`reset(options={"episode": k})` (with or without a seed).

Autoreset (UavJamVectorEnv): AutoresetMode.SAME_STEP
----------------------------------------------------
uj_world_step steps every slot, so a slot whose episode ended must be reset
before the next step: the vector env resets it in the step where it ends.
For that step:
  * obs[i] is the first observation of slot i's next episode;
  * reward[i], terminated[i] (arrival), truncated[i] (horizon) belong to the
    step that ended the old episode;
  * info["final_obs"] is a float32 (num_envs, obs_size) array holding the true
    next observation of every slot: the final observation where
    info["_final_obs"] is True and the same row as obs elsewhere, so a DQN
    replay buffer can store (obs, action, reward, info["final_obs"], terminated)
    directly;
  * info["final_info"] holds the outcome of the ended episodes (arrays of
    length num_envs, valid where info["_final_info"] is True): arrived, on_time,
    success (on time, no collision), collided, n_collisions, nfz, n_nfz,
    collected, total, return, t_s, steps, seed, episode_index.
info["episode_index"] is always the episode index each slot plays after the call.
(The key "episode" is left to gymnasium's RecordEpisodeStatistics wrappers.)
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
import numpy.typing as npt
from gymnasium import spaces
from gymnasium.envs.registration import EnvSpec
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from uavjam_rl.registration import ENV_ID, register_envs, steps_to_horizon
from uavjam_rl.scenario import load_scenario
from uavjam_rl.world import DEFAULT_SCENARIO, World, WorldConfig

OBS_BOUND = 4.0  # every feature is clipped to [-4, 4] (uavjam/features.h)
OUTCOME_FIELDS = ("arrived", "on_time", "success", "collided", "n_collisions", "nfz", "n_nfz",
                  "collected", "total", "return", "t_s", "steps", "seed", "episode_index")

F32 = npt.NDArray[np.float32]


def outcome_arrays(info: npt.NDArray[Any]) -> dict[str, npt.NDArray[Any]]:
    """Episode outcomes from a structured array of uj_info_t (uavjam_rl.world.INFO_DTYPE)."""
    collided = info["n_collisions"] > 0
    on_time = info["on_time"] != 0
    return {
        "arrived": info["arrived"] != 0,
        "on_time": on_time,
        "success": on_time & ~collided,
        "collided": collided,
        "n_collisions": info["n_collisions"].astype(np.int32),
        "nfz": info["n_nfz"] > 0,
        "n_nfz": info["n_nfz"].astype(np.int32),
        "collected": info["collected"].astype(np.float32),
        "total": info["total"].astype(np.float32),
        "return": info["ret"].astype(np.float32),
        "t_s": info["t_s"].astype(np.float32),
        "steps": info["steps"].astype(np.int32),
        "seed": info["seed"].astype(np.uint64),
        "episode_index": info["episode"].astype(np.uint64),
    }


def _observation_space(obs_size: int) -> spaces.Box:
    return spaces.Box(-OBS_BOUND, OBS_BOUND, shape=(obs_size,), dtype=np.float32)


def _check_actions(actions: Any, shape: tuple[int, ...]) -> npt.NDArray[np.int32]:
    """Integer actions of the given shape as int32; TypeError for anything else (floats, bools, objects)."""
    a = np.asarray(actions)
    if a.dtype == np.bool_ or not np.issubdtype(a.dtype, np.integer):
        raise TypeError(f"actions must be integers (Discrete), got dtype {a.dtype}: {actions!r}"[:200])
    if a.shape != shape:
        raise ValueError(f"actions must have shape {shape}, got {a.shape}")
    return a.astype(np.int32, copy=False)


def _check_max_episode_steps(max_episode_steps: int | None, horizon: int) -> None:
    if max_episode_steps is not None and int(max_episode_steps) != horizon:
        raise ValueError(
            f"max_episode_steps={max_episode_steps}, but this world truncates at its horizon, {horizon} steps "
            f"(1.5 x the deadline): pass max_episode_steps={horizon}, or change the deadline in the config")


def _horizon(scenario: str | Path, config: WorldConfig, lib: str | Path | None) -> int:
    """Steps to the horizon of this world (the scenario's time block as the world loaded it)."""
    t = load_scenario(scenario, lib).time
    return steps_to_horizon(t.horizon_factor, config.deadline_s, t.dt_s)


def _check_seed(seed: int) -> int:
    seed = int(seed)
    if not 0 <= seed < 2**64:
        raise ValueError(f"seed must be in [0, 2**64), got {seed}")
    return seed


class UavJamVectorEnv(VectorEnv):
    """num_envs episodes of the world, batched in one C call (SAME_STEP autoreset)."""

    metadata: dict[str, Any] = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}

    def __init__(self, num_envs: int, config: WorldConfig | None = None,
                 scenario: str | Path = DEFAULT_SCENARIO, lib: str | Path | None = None,
                 max_episode_steps: int | None = None) -> None:
        self.world = World(num_envs, config, scenario, lib)
        self.num_envs = self.world.n_envs
        self.horizon_steps = _horizon(scenario, self.world.config, lib)
        _check_max_episode_steps(max_episode_steps, self.horizon_steps)  # gymnasium.make_vec passes the spec's
        self.single_observation_space = _observation_space(self.world.obs_size)
        self.single_action_space = spaces.Discrete(self.world.n_actions)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._seed: int | None = None
        self._episode = np.zeros(self.num_envs, np.uint64)       # playing now, per slot
        self._next_episode = np.arange(self.num_envs, dtype=np.uint64)

    @property
    def seed_value(self) -> int | None:
        """The world seed of the episodes being played (None before the first reset)."""
        return self._seed

    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[F32, dict[str, Any]]:
        super().reset(seed=seed)
        if options:
            raise ValueError(f"UavJamVectorEnv.reset: unknown options {sorted(options)}")
        if seed is not None or self._seed is None:
            self._seed = _check_seed(seed) if seed is not None else int(self.np_random.integers(0, 2**63))
            self._next_episode = np.arange(self.num_envs, dtype=np.uint64)
        obs = self.world.reset(self._seed, self._next_episode)
        self._episode[:] = self._next_episode
        self._next_episode += np.uint64(self.num_envs)
        return obs.copy(), {"episode_index": self._episode.copy()}

    def step(self, actions: npt.ArrayLike, jammer_vel: npt.ArrayLike | None = None
             ) -> tuple[F32, F32, npt.NDArray[np.bool_], npt.NDArray[np.bool_], dict[str, Any]]:
        """Step all slots; `jammer_vel` (num_envs, 2) flies a UAV jammer (UJ_JAMMER_UAV only)."""
        if self._seed is None:
            raise RuntimeError("UavJamVectorEnv.step before reset")
        obs, reward, term, trunc, winfo = self.world.step(_check_actions(actions, (self.num_envs,)), jammer_vel)
        done = term | trunc
        reward, term, trunc = reward.copy(), term.copy(), trunc.copy()
        infos: dict[str, Any] = {}
        if done.any():
            final = outcome_arrays(winfo)
            infos["final_obs"] = obs.copy()
            infos["_final_obs"] = done.copy()
            infos["final_info"] = {**final, **{f"_{k}": done.copy() for k in final}}
            infos["_final_info"] = done.copy()
            obs = self.world.reset(self._seed, self._next_episode, mask=done)
            self._episode[done] = self._next_episode[done]
            self._next_episode[done] += np.uint64(self.num_envs)
        infos["episode_index"] = self._episode.copy()
        return obs.copy(), reward, term, trunc, infos

    def close_extras(self, **kwargs: Any) -> None:
        self.world.close()


class UavJamEnv(gym.Env[np.ndarray, np.int64]):
    """One episode at a time (a world of one slot); see the module docstring for the task.

    render_mode "rgb_array": `render()` returns a (480, 480, 3) uint8 frame of the episode so
    far (uavjam_rl.render: area, no-fly zones, nodes and the data left, the paths); "human":
    the same frame in a matplotlib window after every reset and step (render_fps frames a
    second). Positions are recorded only when a render mode is set.
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array", "human"], "render_fps": 8}

    def __init__(self, config: WorldConfig | None = None, scenario: str | Path = DEFAULT_SCENARIO,
                 lib: str | Path | None = None, render_mode: str | None = None) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        self.render_mode = render_mode
        self._lib = lib
        self.world = World(1, config, scenario, lib)
        self.observation_space = _observation_space(self.world.obs_size)
        self.action_space = spaces.Discrete(self.world.n_actions)
        self.horizon_steps = _horizon(scenario, self.world.config, lib)
        self._seed: int | None = None
        self._episode = -1
        self._trace: Any = None  # uavjam_rl.render.EpisodeTrace while rendering
        self._geometry: Any = None
        self._window: Any = None  # uavjam_rl.render.Window in human mode
        if self.spec is None:  # constructed directly: a spec that rebuilds it (gym.make sets its own)
            self.spec = EnvSpec(ENV_ID, entry_point="uavjam_rl.env:UavJamEnv",
                                max_episode_steps=self.horizon_steps,
                                kwargs={"config": config, "scenario": scenario, "lib": lib,
                                        "render_mode": render_mode})

    @property
    def episode(self) -> int:
        """Index of the episode being played (-1 before the first reset)."""
        return self._episode

    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        options = dict(options or {})
        episode = options.pop("episode", None)
        if options:
            raise ValueError(f"UavJamEnv.reset: unknown options {sorted(options)}")
        if seed is not None or self._seed is None:
            self._seed = _check_seed(seed) if seed is not None else int(self.np_random.integers(0, 2**63))
            self._episode = -1
        self._episode = int(episode) if episode is not None else self._episode + 1
        if self._episode < 0:
            raise ValueError(f"episode must be >= 0, got {self._episode}")
        obs = self.world.reset(self._seed, self._episode)
        if self.render_mode is not None:
            self._start_trace()
            if self.render_mode == "human":
                self.render()
        return obs[0].copy(), {"seed": self._seed, "episode_index": self._episode}

    def step(self, action: Any) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        a = _check_actions(action, ())
        obs, reward, term, trunc, winfo = self.world.step(a.reshape(1))
        info: dict[str, Any] = {}
        if winfo["done"][0]:
            info = {k: v[0].item() for k, v in outcome_arrays(winfo).items()}
        if self._trace is not None:
            self._record(float(winfo["t_s"][0]), float(winfo["ret"][0]))
            if self.render_mode == "human":
                self.render()
        return obs[0].copy(), float(reward[0]), bool(term[0]), bool(trunc[0]), info

    # -- rendering
    def _start_trace(self) -> None:
        from uavjam_rl.render import EpisodeTrace, Geometry

        if self._geometry is None:
            self._geometry = Geometry.from_scenario(self.world.scenario, self._lib)
        layout = self.world.nodes(0)
        self._trace = EpisodeTrace(layout.xy, layout.remaining.copy(), layout.goal)
        self._record(0.0, 0.0)

    def _record(self, t_s: float, ret: float) -> None:
        pos = self.world.positions()
        tr = self._trace
        tr.uav.append(pos.uav[0].copy())
        tr.other.append(pos.other[0].copy())
        tr.jammer.append(pos.jammer[0].copy())
        tr.data_now = self.world.nodes(0).remaining
        tr.title = (f"seed {self._seed}, episode {self._episode}: t {t_s:.0f} s, return {ret:.1f}, "
                    f"data {float((tr.data_start - tr.data_now).sum()):.1f}/{float(tr.data_start.sum()):.0f}")

    def render(self) -> npt.NDArray[np.uint8] | None:  # type: ignore[override]
        """The frame of the episode so far (render_mode "rgb_array"); shown, and None, in "human" mode."""
        if self.render_mode is None:
            gym.logger.warn("UavJamEnv.render without a render_mode: gymnasium.make(..., render_mode='rgb_array')")
            return None
        if self._trace is None:
            raise RuntimeError("UavJamEnv.render before reset")
        from uavjam_rl.render import Window, draw_frame

        frame = draw_frame(self._geometry, self._trace, self.world.config.jammer.value)
        if self.render_mode == "rgb_array":
            return frame
        if self._window is None:
            self._window = Window(self.metadata["render_fps"])
        self._window.show(frame)
        return None

    def pilot_action(self) -> int:
        """The world's scripted pilot's action for the current state."""
        return int(self.world.pilot_actions()[0])

    def close(self) -> None:
        if self._window is not None:
            self._window.close()
            self._window = None
        self.world.close()


register_envs()  # importing the env registers its id too (uavjam_rl.registration)
