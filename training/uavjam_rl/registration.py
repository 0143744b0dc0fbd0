"""Gymnasium registration of the environments: `gymnasium.make("uavjam/UavJam-v0")`.

After `pip install -e .` nothing has to be imported by hand: Gymnasium 1.x no longer
loads plugins from the "gymnasium.envs" entry-point group (pyproject.toml still
declares `register_envs` there, for tools that list plugins), so the package installs
`uavjam_rl-gymnasium.pth`, which calls `uavjam_rl._gymnasium_hook.install()` at
interpreter start-up; that hook calls `register_envs()` right after `gymnasium` is
first imported. Without the hook (UAVJAM_GYM_AUTOREGISTER=0, or a copy of the
sources on sys.path), `gymnasium.make("uavjam_rl.env:uavjam/UavJam-v0")`, Gymnasium's
own module:id form, imports `uavjam_rl.env` first, which registers.

Registered (both from `uavjam_rl.env`):
  uavjam/UavJam-v0  entry point UavJamEnv, vector entry point UavJamVectorEnv
                    (`gymnasium.make_vec(ENV_ID, num_envs=n)` is the batched world),
                    max_episode_steps = the default world's horizon (`horizon_steps()`,
                    1.5 x the 100 s deadline at 1 s a step: 150).

The world truncates an episode at its own horizon; `max_episode_steps` only makes the
limit visible to wrappers and learners. With a deadline other than the scenario's, pass
`max_episode_steps=horizon_steps(deadline_s=...)` (or -1) to gymnasium.make.

This module imports only the standard library and gymnasium's registry (no numpy,
no C library), so registering is cheap.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

NAMESPACE = "uavjam"
ENV_NAME = "UavJam-v0"
ENV_ID = f"{NAMESPACE}/{ENV_NAME}"
ENTRY_POINT = "uavjam_rl.env:UavJamEnv"
VECTOR_ENTRY_POINT = "uavjam_rl.env:UavJamVectorEnv"

# the default scenario, beside the sources (editable install); same path as uavjam_rl.world
DEFAULT_SCENARIO = Path(__file__).resolve().parents[2] / "firmware_sim" / "world" / "scenario_default.json"


def steps_to_horizon(horizon_factor: float, deadline_s: float, dt_s: float) -> int:
    """Steps after which the world truncates an episode: the first k with k dt >= factor x deadline.

    (firmware_sim/world/world.cpp truncates once t >= horizon - 1e-4 s.)"""
    return int(math.ceil((float(horizon_factor) * float(deadline_s) - 1e-4) / float(dt_s)))


def horizon_steps(scenario: str | Path = DEFAULT_SCENARIO, deadline_s: float | None = None) -> int:
    """steps_to_horizon from a scenario file's "time" block (read as JSON: no C library needed).

    `deadline_s` replaces the scenario's deadline (WorldConfig.deadline_s)."""
    t = json.loads(Path(scenario).read_text())["time"]
    return steps_to_horizon(t["horizon_factor"], t["deadline_s"] if deadline_s is None else deadline_s, t["dt_s"])


def register_envs() -> None:
    """Register uavjam/UavJam-v0 in gymnasium's registry (idempotent).

    The id is given with its namespace, so the result is the same whether Gymnasium calls
    this inside `gymnasium.envs.registration.namespace("uavjam")` (its plugin loaders of
    0.26-0.29) or it is called directly."""
    from gymnasium.envs.registration import register, registry

    if ENV_ID in registry:
        return
    try:
        max_steps: int | None = horizon_steps()
    except (OSError, KeyError, ValueError):  # scenario not beside the sources: no limit announced
        max_steps = None
    register(ENV_ID, entry_point=ENTRY_POINT, vector_entry_point=VECTOR_ENTRY_POINT,
             max_episode_steps=max_steps)
