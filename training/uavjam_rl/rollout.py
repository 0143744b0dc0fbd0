"""Evaluate the world's scripted pilot (uj_world_pilot_actions) over N episodes.

Usage: python -m uavjam_rl.rollout --episodes 1000 --jammer none|continuous|periodic
       [--jammer-pos 0 0] [--jammer-power W] [--jammer-on S] [--seed 1000] [--batch 256]
       [--scenario PATH] [--lib PATH] [--json OUT] [--record OUT]

`--record` writes the reproducible part of `--json` (no wall time) with the outcome counts
and the command that made it: tests/data/pilot_seed1000_5000.json (`make policy-record`) is
the scripted pilot's committed figure that tests/py/test_env.py holds it to.

Episodes 0..N-1 of the seed are played in a world of `batch` slots: a slot that
finishes takes the next episode of the list (an episode does not depend on its
slot). Prints SR, DR, TR, CR, NR and the mean return with 95% intervals.
`evaluate(..., policy=f)` runs any policy f(obs, world) -> actions instead.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np
import numpy.typing as npt
from tqdm import tqdm

from uavjam_rl import provenance as prov
from uavjam_rl.env import outcome_arrays
from uavjam_rl.metrics import data_ratio, summarize, wilson
from uavjam_rl.world import DEFAULT_SCENARIO, INFO_DTYPE, JammerKind, World, WorldConfig

Policy = Callable[[npt.NDArray[np.float32], World], npt.ArrayLike]


def onboard_policy(obs: npt.NDArray[np.float32], world: World) -> npt.ArrayLike:
    """The decisions libuavjam made onboard (World(onboard=name)): the flight path."""
    return world.onboard_actions()


def scripted_pilot(obs: npt.NDArray[np.float32], world: World) -> npt.ArrayLike:
    """The world's scripted pilot: nearest active node, collect, then the goal."""
    return world.pilot_actions()


def oracle_collect_all(obs: npt.NDArray[np.float32], world: World) -> npt.ArrayLike:
    """The full-knowledge oracle planner, collecting everything (late if need be)."""
    return world.oracle_actions("collect-all")


def oracle_on_time(obs: npt.NDArray[np.float32], world: World) -> npt.ArrayLike:
    """The full-knowledge oracle planner, skipping or cutting collection to arrive by the deadline."""
    return world.oracle_actions("on-time")


def evaluate(n_episodes: int, seed: int, config: WorldConfig, batch: int = 256,
             scenario: str | Path = DEFAULT_SCENARIO, lib: str | Path | None = None,
             policy: Policy = scripted_pilot, progress: bool = True,
             onboard: str | None = None) -> npt.NDArray[Any]:
    """Play episodes 0..n_episodes-1 of `seed`; returns their uj_info_t rows, in episode order.

    onboard: a committed policy header's name; the world's libuavjam contexts then run
    uavjam_step with it and `policy` may read world.onboard_actions()."""
    if n_episodes <= 0:
        raise ValueError("n_episodes must be > 0")
    results = np.zeros(n_episodes, INFO_DTYPE)
    with World(min(batch, n_episodes), config, scenario, lib, onboard=onboard) as world:
        n = world.n_envs
        slot_ep = np.arange(n, dtype=np.int64)           # episode per slot, -1: filler past the end
        obs = world.reset(seed, slot_ep)
        next_ep, finished = n, 0
        bar = tqdm(total=n_episodes, unit="ep", disable=not progress, file=sys.stderr)
        while finished < n_episodes:
            _, _, _, _, info = world.step(policy(obs, world))
            done = np.flatnonzero(info["done"] != 0)
            if done.size == 0:
                continue
            real = done[slot_ep[done] >= 0]
            results[slot_ep[real]] = info[real]
            finished += real.size
            bar.update(real.size)
            if finished == n_episodes:
                break
            # refill: the next episodes of the list, then fillers (episode 0) that are not counted
            take = min(done.size, n_episodes - next_ep)
            slot_ep[done[:take]] = np.arange(next_ep, next_ep + take)
            slot_ep[done[take:]] = -1
            next_ep += take
            mask = np.zeros(n, np.bool_)
            mask[done] = True
            obs = world.reset(seed, np.maximum(slot_ep, 0), mask)
        bar.close()
    return results


def config_from_args(args: argparse.Namespace) -> WorldConfig:
    over: dict[str, Any] = {"jammer": JammerKind(args.jammer), "jammer_pos": tuple(args.jammer_pos)}
    for name, value in (("jammer_power_w", args.jammer_power), ("jammer_on_s", args.jammer_on),
                        ("deadline_s", args.deadline), ("sinr_threshold", args.threshold)):
        if value is not None:
            over[name] = value
    return WorldConfig.from_scenario(args.scenario, args.lib, **over)


def add_world_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--jammer", choices=["none", "continuous", "periodic"], default="none")
    p.add_argument("--jammer-pos", type=float, nargs=2, default=[0.0, 0.0], metavar=("X", "Y"))
    p.add_argument("--jammer-power", type=float, default=None,
                   help="W (default: the scenario's ground_continuous_power_w)")
    p.add_argument("--jammer-on", type=float, default=None, help="periodic: on-time per 60 s")
    p.add_argument("--deadline", type=float, default=None, help="s (default: the scenario's)")
    p.add_argument("--threshold", type=float, default=None, help="SINR threshold in force")
    p.add_argument("--scenario", type=Path, default=DEFAULT_SCENARIO)
    p.add_argument("--lib", type=Path, default=None, help="libujworld.so")


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m uavjam_rl.rollout", description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=int, default=1000)
    p.add_argument("--seed", type=int, default=1000)
    p.add_argument("--batch", type=int, default=256)
    p.add_argument("--json", type=Path, default=None, help="write the metrics and settings here")
    p.add_argument("--record", type=Path, default=None,
                   help="write the reproducible record (metrics, counts, command; no wall time) here")
    p.add_argument("--no-progress", action="store_true")
    add_world_args(p)
    args = p.parse_args(argv)
    config = config_from_args(args)

    t0 = time.perf_counter()
    rows = evaluate(args.episodes, args.seed, config, args.batch, args.scenario, args.lib,
                    progress=not args.no_progress)
    wall = time.perf_counter() - t0
    m = summarize(rows)
    out = outcome_arrays(rows)
    steps = int(out["steps"].sum())

    jam = config.jammer.value
    if config.jammer is not JammerKind.NONE:
        jam += f" at ({config.jammer_pos[0]:g}, {config.jammer_pos[1]:g}), {config.jammer_power_w:.4g} W"
        if config.jammer is JammerKind.PERIODIC:
            jam += f", on {config.jammer_on_s:g} s/min"
    print(f"scripted pilot: {args.episodes} episodes of seed {args.seed}, jammer {jam}, "
          f"deadline {config.deadline_s:g} s, threshold {config.sinr_threshold:g}")
    for line in m.lines():
        print("  " + line)
    arrived = wilson(int(out["arrived"].sum()), args.episodes)
    print(f"  (arrived at any time {arrived.fmt(True)}; data ratio over all episodes "
          f"{100 * float(data_ratio(out['collected'], out['total']).mean()):.2f}%; "
          f"mean episode {float(out['t_s'].mean()):.1f} s)")
    print(f"  wall {wall:.2f} s, {steps} slot-steps ({steps / wall:,.0f} per s), batch {min(args.batch, args.episodes)}")
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        rec = {"episodes": args.episodes, "seed": args.seed, "config": {
            k: (v.value if hasattr(v, "value") else v) for k, v in vars(config).items()},
            "scenario": str(args.scenario), "metrics": m.as_dict(), "wall_s": wall}
        args.json.write_text(json.dumps(prov.portable(rec), indent=2))
        print(f"  wrote {args.json}")
    if args.record is not None:
        args.record.parent.mkdir(parents=True, exist_ok=True)
        args.record.write_text(json.dumps(prov.portable(pilot_record(rows, args, config, argv)), indent=2) + "\n")
        print(f"  wrote {args.record}")
    return 0


COUNTED = ("arrived", "on_time", "success", "collided", "nfz")


def outcome_counts(rows: npt.NDArray[Any]) -> dict[str, int]:
    """Episodes with each outcome (arrived, on_time, success, collided, nfz), and the steps of all."""
    out = outcome_arrays(rows)
    counts = {k: int(out[k].sum()) for k in COUNTED}
    counts["steps"] = int(out["steps"].sum())
    return counts


def pilot_record(rows: npt.NDArray[Any], args: argparse.Namespace, config: WorldConfig,
                 argv: Sequence[str] | None) -> dict[str, Any]:
    """The reproducible record of a rollout: settings, metrics with 95% intervals, counts, generator."""
    out = outcome_arrays(rows)
    return {
        "generated_by": prov.command("uavjam_rl.rollout", list(sys.argv[1:] if argv is None else argv)),
        "what": "scripted pilot", "episodes": args.episodes, "seed": args.seed,
        "episode_indices": [0, args.episodes - 1],
        "config": {k: (v.value if hasattr(v, "value") else v) for k, v in vars(config).items()},
        "scenario": prov.scenario_record(args.scenario),
        "metrics": summarize(rows).as_dict(),
        "arrived": dataclasses.asdict(wilson(int(out["arrived"].sum()), args.episodes)),
        "counts": outcome_counts(rows),
    }


if __name__ == "__main__":
    raise SystemExit(main())
