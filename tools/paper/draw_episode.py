"""Draw one episode of the world: area, no-fly zones, nodes and their reliable discs, paths.

Usage: python -m tools.paper.draw_episode --seed 0 --episode 0 [--jammer continuous --jammer-pos 0 0]
       [--pilot scripted] [--out results/episode.png]

The episode is flown by the world's scripted pilot, or by any
policy(obs, world) -> actions given to `run_episode` from Python. Positions
come from uj_world_positions after every step. A node's reliable-transmission
disc (yellow) is where a UAV at the scenario altitude would see SINR >= the
threshold in force, with noise plus the jammer's interference evaluated over
the node (a periodic jammer drawn as on), from libuavjam's channel model
(uavjam_rl.libuavjam, uavjam_reliable_radius_m); a node without a disc cannot
be served even from overhead.
"""
from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path
from typing import Any, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import numpy.typing as npt  # noqa: E402
from matplotlib.patches import Circle, Rectangle  # noqa: E402

from uavjam_rl.rollout import Policy, add_world_args, config_from_args, scripted_pilot  # noqa: E402
from uavjam_rl.libuavjam import UavJam, load  # noqa: E402
from uavjam_rl.env import outcome_arrays  # noqa: E402
from uavjam_rl.scenario import Rect, Scenario, load_scenario  # noqa: E402
from uavjam_rl.world import DEFAULT_SCENARIO, JammerKind, NodeLayout, World, WorldConfig  # noqa: E402

F32 = npt.NDArray[np.float32]


@dataclasses.dataclass
class Trajectory:
    """One recorded episode: positions at t = 0, 1, ..., T (steps + 1 rows)."""

    uav: F32          # (T + 1, 2)
    other: F32        # (T + 1, n_other, 2)
    jammer: F32       # (T + 1, 2)
    nodes: NodeLayout  # layout at the start (remaining = initial data)
    remaining_end: F32
    outcome: dict[str, Any]


def run_episode(seed: int, episode: int, config: WorldConfig, scenario: str | Path = DEFAULT_SCENARIO,
                lib: str | Path | None = None, policy: Policy = scripted_pilot,
                onboard: str | None = None, jammer: Any = None) -> Trajectory:
    """Fly episode `episode` of `seed` with `policy`, recording positions each step.

    onboard: a committed policy header's name: libuavjam decides (policy = uavjam_rl.rollout.onboard_policy).
    jammer: a uavjam_rl.defence.FrozenJammer flying the world's UAV jammer (config must be a jammer-agent world,
    uavjam_rl.defence.defence_config); it decides by libuavjam's forward pass inside the world."""
    with World(1, config, scenario, lib, onboard=onboard) as world:
        if jammer is not None:
            jammer.install(world)
        obs = world.reset(seed, episode)
        layout = world.nodes(0)
        uav, other, jam = [], [], []

        def record() -> None:
            pos = world.positions()
            uav.append(pos.uav[0].copy())
            other.append(pos.other[0].copy())
            jam.append(pos.jammer[0].copy())

        record()
        while True:
            a = np.asarray(policy(obs, world)).reshape(1)
            if jammer is not None:
                out = world.step_jammer(a.astype(np.int32), jammer.actions(world))
                obs, info = out[0], out[4]
            else:
                obs, _, _, _, info = world.step(a)
            record()
            if info["done"][0]:
                break
        outcome = {k: v[0].item() for k, v in outcome_arrays(info).items()}
        end = world.nodes(0).remaining
    return Trajectory(np.array(uav), np.array(other), np.array(jam), layout, end, outcome)


def reliable_radii(ch: UavJam, scn: Scenario, config: WorldConfig, nodes_xy: F32) -> list[float]:
    """Reliable-transmission radius per node (-1: not even overhead), from libuavjam."""
    c = scn.channel
    radii = []
    for p in nodes_xy:
        in_w = c.noise_w
        if config.jammer not in (JammerKind.NONE, JammerKind.UAV):  # a UAV jammer moves: no fixed disc
            h_jam = config.jammer_altitude_m if config.jammer is JammerKind.UAV else 0.0
            d = float(np.hypot(*(p - np.asarray(config.jammer_pos))))
            in_w += ch.jammer_interference_w(config.jammer_power_w, c.path_loss_exponent, d, c.uav_altitude_m, h_jam)
        if config.vj_enabled and not config.vj_random_pos:
            d = float(np.hypot(*(p - np.asarray(config.vj_pos))))
            in_w += ch.jammer_interference_w(config.vj_power_w, c.path_loss_exponent, d, c.uav_altitude_m, 0.0)
        radii.append(ch.reliable_radius_m(c.node_power_w, c.path_loss_exponent, c.uav_altitude_m,
                                          config.sinr_threshold, in_w))
    return radii


def _rect(r: Rect, **kw: Any) -> Rectangle:
    return Rectangle(r.lo, r.hi[0] - r.lo[0], r.hi[1] - r.lo[1], **kw)


def draw(path: Path, traj: Trajectory, scn: Scenario, config: WorldConfig, ch: UavJam,
         title: str = "") -> None:
    fig, ax = plt.subplots(figsize=(7, 7))
    ax.add_patch(_rect(scn.area_m, fill=False, ec="k", lw=1.0))
    for i, z in enumerate(scn.no_fly_zones_m):
        ax.add_patch(_rect(z, fc="0.6", ec="0.4", alpha=0.8, label="no-fly zone" if i == 0 else None))
    ax.add_patch(_rect(scn.typical_uav.start_area_m, fc="tab:blue", alpha=0.2, label="start area"))
    ax.add_patch(_rect(scn.typical_uav.goal_area_m, fc="tab:green", alpha=0.25, label="goal area"))
    xy = traj.nodes.xy
    for i, (p, r) in enumerate(zip(xy, reliable_radii(ch, scn, config, xy))):
        if r > 0:
            ax.add_patch(Circle(tuple(p), r, fc="gold", ec="goldenrod", alpha=0.35, lw=0.8,
                                label=("reliable transmission" + (" without the jammer" if config.jammer is
                                                                  JammerKind.UAV else "")) if i == 0 else None))
        done = traj.nodes.remaining[i] - traj.remaining_end[i]
        ax.annotate(f"{done:.1f}/{traj.nodes.remaining[i]:.0f}", p, xytext=(4, -10),
                    textcoords="offset points", fontsize=7, color="navy")
    ax.plot(xy[:, 0], xy[:, 1], "^", color="tab:blue", ms=8, ls="none", label="node (collected/data)")
    for k in range(traj.other.shape[1]):
        o = traj.other[:, k].astype(np.float64)
        jump = np.flatnonzero(np.hypot(*np.diff(o, axis=0).T) > 2.0 * scn.typical_uav.max_speed_mps)
        o = np.insert(o, jump + 1, np.nan, axis=0)  # a UAV that reached its goal starts again elsewhere: no line
        ax.plot(o[:, 0], o[:, 1], ":", color="tab:red", lw=1.2, label="other UAVs" if k == 0 else None)
        ax.plot(*o[0], "o", color="tab:red", ms=3)
    u = traj.uav
    ax.plot(u[:, 0], u[:, 1], ":", color="k", lw=1.6, label="typical UAV")
    ax.plot(*u[0], "ko", ms=4)
    ax.plot(*u[-1], "kx", ms=7, mew=1.5, label="typical UAV at the end")
    ax.plot(*traj.nodes.goal, "*", color="tab:green", ms=12, mec="k", label="goal")
    if config.jammer is not JammerKind.NONE:
        j = traj.jammer
        if config.jammer is JammerKind.UAV:
            ax.plot(j[:, 0], j[:, 1], "-", color="tab:red", lw=0.8, label="UAV jammer's path")
            ax.plot(*j[0], "o", color="red", ms=4)
        ax.plot(*j[-1], "^", color="red", ms=12, mec="k", label=f"{config.jammer.value} jammer")
    ax.set_xlim(scn.area_m.lo[0] - 2, scn.area_m.hi[0] + 2)
    ax.set_ylim(scn.area_m.lo[1] - 2, scn.area_m.hi[1] + 2)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, fontsize=9)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)


def episode_title(seed: int, episode: int, who: str, config: WorldConfig, traj: Trajectory) -> str:
    o = traj.outcome
    return (f"seed {seed}, episode {episode}, {who}, jammer {config.jammer.value}:\n"
            f"{'arrived' if o['arrived'] else 'did not arrive'} at {o['t_s']:.0f} s "
            f"({'on time' if o['on_time'] else 'late'}), data {o['collected']:.1f}/{o['total']:.0f}, "
            f"{o['n_collisions']} collision steps, {o['n_nfz']} NFZ steps, return {o['return']:.1f}")


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.paper.draw_episode", description=__doc__.splitlines()[0])
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--episode", type=int, default=0)
    p.add_argument("--pilot", choices=["scripted"], default="scripted")
    p.add_argument("--policy", type=Path, default=None, help="a trained policy.pt (greedy); overrides --pilot")
    p.add_argument("--channel-lib", type=Path, default=None, help="libuavjam.so (channel model)")
    p.add_argument("--out", type=Path, default=Path("results/episode.png"))
    add_world_args(p)
    args = p.parse_args(argv)
    config = config_from_args(args)
    scn = load_scenario(args.scenario, args.lib)
    ch = load(args.channel_lib)
    policy: Policy = scripted_pilot
    who = f"{args.pilot} pilot"
    if args.policy is not None:
        from uavjam_rl.evaluate import load_policy, network_policy  # torch only when needed
        policy = network_policy(load_policy(args.policy)[0])
        who = f"policy {args.policy.parent.name}"
    traj = run_episode(args.seed, args.episode, config, args.scenario, args.lib, policy=policy)
    title = episode_title(args.seed, args.episode, who, config, traj)
    draw(args.out, traj, scn, config, ch, title)
    print(title.replace("\n", " "))
    print(args.out.resolve())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
