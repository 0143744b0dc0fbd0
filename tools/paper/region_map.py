"""Reliable-transmission-region maps (paper Figs. 2 and 4) from the C channel model.

Usage: python -m tools.paper.region_map --lib build/release/libuavjam.so --out results/demo
       [--seed 0] [--episode 0] [--scenario firmware_sim/world/scenario_default.json] [--grid 201]

Yellow marks grid points where the best node's SINR at the typical UAV (altitude
uav_altitude_m, nodes and ground jammer on the ground) is >= sinr_threshold.
All channel values come from libuavjam.so through uavjam_rl.libuavjam; the scenario
from the world's loader (uavjam_rl.scenario); the node layout and goal are those of
a world episode (World.nodes after reset(seed, episode)); the jammer positions and
periodic powers are the scenario's test jammers.
"""
from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import numpy.typing as npt

from uavjam_rl.libuavjam import LibraryNotFoundError, UavJam, load
from uavjam_rl.scenario import Scenario, ScenarioError, load_scenario
from uavjam_rl.world import DEFAULT_SCENARIO, NodeLayout, World
from uavjam_rl.world import LibraryNotFoundError as WorldLibraryNotFoundError

FloatArray = npt.NDArray[np.float64]

# Fig. 2's jammer positions and the periodic jammers' position (Fig. 4), as indices into the
# scenario's jammers.ground_positions_test_m: (0, 0) and (-20, -10) in the default scenario.
FIG2_POSITIONS = (0, 3)
PERIODIC_POSITION = 0


@dataclass(frozen=True)
class Jammer:
    """A jammer that is on: horizontal position, power, altitude (0 = ground)."""

    pos: tuple[float, float]
    power_w: float
    altitude_m: float = 0.0


def figure_layout(scenario: str | Path = DEFAULT_SCENARIO, seed: int = 0, episode: int = 0,
                  world_lib: str | Path | None = None) -> NodeLayout:
    """Node positions and goal of episode `episode` of world seed `seed`: the world's own episode
    (uavjam_rl.world.World.nodes after a reset), so a map shows a layout the world flies."""
    with World(1, scenario=scenario, lib=world_lib) as world:
        world.reset(seed, episode)
        return world.nodes(0)


def make_grid(scn: Scenario, n: int) -> tuple[FloatArray, FloatArray]:
    """n x n grid of UAV positions over the area (X, Y, indexed [iy, ix])."""
    xs = np.linspace(scn.area_m.lo[0], scn.area_m.hi[0], n)
    ys = np.linspace(scn.area_m.lo[1], scn.area_m.hi[1], n)
    return np.meshgrid(xs, ys)


def best_node_rx(lib: UavJam, scn: Scenario, nodes: FloatArray,
                 grid: tuple[FloatArray, FloatArray]) -> npt.NDArray[np.float32]:
    """Largest received node power over the grid (C uavjam_rx_power_w per point and node)."""
    gx, gy = grid
    best = np.zeros(gx.shape, dtype=np.float32)
    for x, y in nodes:
        rx = lib.grid("rx_power_w", scn.channel.node_power_w, scn.channel.path_loss_exponent, np.hypot(gx - x, gy - y),
                      scn.channel.uav_altitude_m)
        np.maximum(best, rx, out=best)
    return best


def sinr_map(lib: UavJam, scn: Scenario, best_rx: npt.NDArray[np.float32],
             grid: tuple[FloatArray, FloatArray], jammer: Jammer | None) -> npt.NDArray[np.float32]:
    """Best node's SINR over the grid (C uavjam_jammer_interference_w and uavjam_sinr).

    The denominator is the same for every node at a point, so the best node's SINR is
    the SINR of the largest received power (float division is monotone)."""
    gx, gy = grid
    if jammer is None:
        interf: float | npt.NDArray[np.float32] = 0.0
    else:
        d = np.hypot(gx - jammer.pos[0], gy - jammer.pos[1])
        interf = lib.grid("jammer_interference_w", jammer.power_w, scn.channel.path_loss_exponent, d,
                          scn.channel.uav_altitude_m, jammer.altitude_m)
    return lib.grid("sinr", best_rx, scn.channel.noise_w, interf)


def reliable_mask(lib: UavJam, scn: Scenario, nodes: FloatArray, jammer: Jammer | None,
                  grid_n: int = 201, best_rx: npt.NDArray[np.float32] | None = None
                  ) -> npt.NDArray[np.bool_]:
    """Boolean grid_n x grid_n map (indexed [iy, ix]): best node's SINR >= sinr_threshold."""
    grid = make_grid(scn, grid_n)
    rx = best_node_rx(lib, scn, nodes, grid) if best_rx is None else best_rx
    return sinr_map(lib, scn, rx, grid, jammer) >= np.float32(scn.channel.sinr_threshold)


def reliable_radius(lib: UavJam, scn: Scenario, jammer: Jammer | None) -> float:
    """Reliable radius of a node alone (jammer None) or directly at the jammer; -1 if none."""
    in_w = scn.channel.noise_w
    if jammer is not None:
        in_w += lib.jammer_interference_w(jammer.power_w, scn.channel.path_loss_exponent, 0.0, scn.channel.uav_altitude_m,
                                          jammer.altitude_m)
    return lib.reliable_radius_m(scn.channel.node_power_w, scn.channel.path_loss_exponent, scn.channel.uav_altitude_m,
                                 scn.channel.sinr_threshold, in_w)


def peak_sinr(lib: UavJam, scn: Scenario, jammer: Jammer | None) -> float:
    """SINR directly over a node alone (jammer None) or a node at the jammer."""
    rx = lib.rx_power_w(scn.channel.node_power_w, scn.channel.path_loss_exponent, 0.0, scn.channel.uav_altitude_m)
    i_j = 0.0 if jammer is None else lib.jammer_interference_w(
        jammer.power_w, scn.channel.path_loss_exponent, 0.0, scn.channel.uav_altitude_m, jammer.altitude_m)
    return lib.sinr(rx, scn.channel.noise_w, i_j)


def power_label(p_w: float) -> str:
    """Jammer power as the paper writes it (10^-3/3 W) when that is exact, else 3.3e-04 W."""
    k = 1e-3 / p_w
    if abs(k - round(k, 1)) < 1e-4 * k:
        k_s = f"{round(k, 1):g}"
        return r"$10^{-3}$ W" if k_s == "1" else rf"$10^{{-3}}/{k_s}$ W"
    return f"{p_w:.2e} W"


def radius_text(r: float, at_jammer: bool, peak: float, threshold: float) -> str:
    where = "at the jammer" if at_jammer else "of an isolated node"
    if r >= 0:
        return f"reliable radius {where} {r:.1f} m"
    return f"reliable radius {where}: none (peak SINR {peak:.2f} < {threshold:g})"


@dataclass(frozen=True)
class Panel:
    """One map: its label, title and the jammer that is on (None = no jammer)."""

    label: str
    title: str
    jammer: Jammer | None


def draw_panel(ax: Any, scn: Scenario, nodes: FloatArray, goal: FloatArray,
               mask: npt.NDArray[np.bool_], panel: Panel, radius: float, peak: float) -> None:
    """Draw one map like the paper's figures onto a matplotlib Axes."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Rectangle

    (x0, y0), (x1, y1) = scn.area_m.lo, scn.area_m.hi
    n = mask.shape[0]
    hx, hy = 0.5 * (x1 - x0) / (n - 1), 0.5 * (y1 - y0) / (n - 1)
    ax.imshow(mask, origin="lower", extent=(x0 - hx, x1 + hx, y0 - hy, y1 + hy),
              cmap=ListedColormap(["white", "#ffd21f"]), vmin=0, vmax=1,
              interpolation="nearest", zorder=0)
    for r, color, alpha in [(scn.typical_uav.start_area_m, "#3b7dd8", 0.45), (scn.typical_uav.goal_area_m, "#2ca02c", 0.45)]:
        ax.add_patch(Rectangle(r.lo, r.hi[0] - r.lo[0], r.hi[1] - r.lo[1],
                               facecolor=color, alpha=alpha, edgecolor="none", zorder=1))
    for z in scn.no_fly_zones_m:
        ax.add_patch(Rectangle(z.lo, z.hi[0] - z.lo[0], z.hi[1] - z.lo[1],
                               facecolor="#8c8c8c", edgecolor="#5a5a5a", zorder=2))
    ax.plot(nodes[:, 0], nodes[:, 1], "^", color="#1f3fbf", markersize=9,
            markeredgecolor="black", markeredgewidth=0.6, zorder=4)
    ax.plot([goal[0]], [goal[1]], "x", color="black", markersize=9, mew=2, zorder=4, clip_on=False)
    if panel.jammer is not None:
        ax.plot([panel.jammer.pos[0]], [panel.jammer.pos[1]], "^", color="#e3170a",
                markersize=12, markeredgecolor="black", markeredgewidth=0.8, zorder=5)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, color="#d0d0d0", linewidth=0.5, zorder=-1)
    ax.set_axisbelow(True)
    ax.set_title(f"({panel.label}) {panel.title}\n{radius_text(radius, panel.jammer is not None, peak, scn.channel.sinr_threshold)}"
                 f"\nreliable area {100.0 * mask.mean():.1f}% of the map", fontsize=10.5)


def write_figure(path: Path, scn: Scenario, nodes: FloatArray, goal: FloatArray,
                 panels: Sequence[Panel], masks: Sequence[npt.NDArray[np.bool_]],
                 radii: Sequence[float], peaks: Sequence[float], suptitle: str) -> None:
    """Three panels side by side with a shared legend, saved as PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 6.4))
    for ax, panel, mask, r, pk in zip(np.atleast_1d(axes), panels, masks, radii, peaks):
        draw_panel(ax, scn, nodes, goal, mask, panel, r, pk)
    tri = dict(marker="^", linestyle="none", markeredgecolor="black", markersize=9)
    handles = [
        Patch(facecolor="#ffd21f", label=f"SINR $\\geq$ {scn.channel.sinr_threshold:g} (reliable)"),
        Line2D([], [], color="#1f3fbf", label="IoT node", **tri),
        Line2D([], [], color="#e3170a", label="jammer", **tri),
        Patch(facecolor="#8c8c8c", edgecolor="#5a5a5a", label="no-fly zone"),
        Patch(facecolor="#3b7dd8", alpha=0.45, label="start area"),
        Patch(facecolor="#2ca02c", alpha=0.45, label="goal area"),
        Line2D([], [], marker="x", color="black", linestyle="none", mew=2, label="destination"),
    ]
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), frameon=False, fontsize=10)
    fig.suptitle(suptitle, fontsize=12)
    fig.tight_layout(rect=(0.0, 0.05, 1.0, 0.97))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _pos_label(p: tuple[float, float]) -> str:
    return f"({p[0]:g}, {p[1]:g})"


def figure_panels(scn: Scenario) -> dict[str, list[Panel]]:
    """Panels of fig2 (continuous ground jammer at two test positions) and fig4 (the periodic jammers)."""
    pc = scn.jammers.ground_continuous_power_w
    test_pos = scn.jammers.ground_positions_test_m
    fig2 = [Panel("a", "No jammer", None)]
    for lab, k in zip("bc", FIG2_POSITIONS):
        pos = test_pos[k]
        fig2.append(Panel(lab, f"Jammer at {_pos_label(pos)}, $P^J$ = {power_label(pc)}", Jammer(pos, pc)))
    fig4 = [Panel("a", "No jammer", None)]
    at = test_pos[PERIODIC_POSITION]
    for lab, pj in zip("bcdefgh", scn.jammers.periodic):
        fig4.append(Panel(lab, f"Jammer at {_pos_label(at)} on, $P^J$ = {power_label(pj.power_w)} "
                               f"({pj.on_s_per_min:g} s/min)", Jammer(at, pj.power_w)))
    return {"fig2_regions.png": fig2, "fig4_periodic.png": fig4}


def draw_named_figure(name: str, path: Path, lib: UavJam, scn: Scenario, seed: int = 0,
                      grid_n: int = 201, episode: int = 0, world_lib: str | Path | None = None) -> None:
    """One figure of figure_panels (e.g. "fig4_periodic.png") for the node layout of episode `episode` of
    world seed `seed` (figure_layout), saved at `path`."""
    panels = figure_panels(scn)[name]
    layout = figure_layout(scn.path, seed, episode, world_lib)
    nodes, goal = layout.xy.astype(np.float64), layout.goal.astype(np.float64)
    grid = make_grid(scn, grid_n)
    best_rx = best_node_rx(lib, scn, nodes, grid)
    masks = [sinr_map(lib, scn, best_rx, grid, p.jammer) >= np.float32(scn.channel.sinr_threshold) for p in panels]
    radii = [reliable_radius(lib, scn, p.jammer) for p in panels]
    peaks = [peak_sinr(lib, scn, p.jammer) for p in panels]
    path.parent.mkdir(parents=True, exist_ok=True)
    write_figure(path, scn, nodes, goal, panels, masks, radii, peaks, suptitle(scn, len(nodes), seed, episode))


def suptitle(scn: Scenario, n_nodes: int, seed: int, episode: int) -> str:
    return (f"Reliable transmission regions: UAV at {scn.channel.uav_altitude_m:g} m, node power "
            f"{scn.channel.node_power_w:g} W, noise {scn.channel.noise_w:g} W, threshold "
            f"{scn.channel.sinr_threshold:g}, {n_nodes} nodes (world seed {seed}, episode {episode})")



def _plain(s: str) -> str:
    return s.replace("$P^J$", "P_J").replace("$10^{-3}/", "1e-3/").replace("$10^{-3}$", "1e-3").replace("$", "")


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.paper.region_map", description=__doc__.split("\n")[0])
    ap.add_argument("--lib", default=None, help="libuavjam.so (default: build/release/libuavjam.so)")
    ap.add_argument("--out", default="results/demo", help="output directory for the PNGs")
    ap.add_argument("--seed", type=int, default=0, help="world seed of the node layout (default 0)")
    ap.add_argument("--episode", type=int, default=0, help="episode of that seed whose layout is drawn (default 0)")
    ap.add_argument("--scenario", default=str(DEFAULT_SCENARIO), help="scenario JSON")
    ap.add_argument("--world-lib", default=None,
                    help="libujworld.so (scenario loader and episodes; default as uavjam_rl.world)")
    ap.add_argument("--grid", type=int, default=201, help="grid points per axis (default 201)")
    args = ap.parse_args(argv)
    if args.grid < 2:
        ap.error("--grid must be >= 2")

    t0 = time.perf_counter()
    lib = load(args.lib)
    scn = load_scenario(args.scenario, args.world_lib)
    layout = figure_layout(scn.path, args.seed, args.episode, args.world_lib)
    nodes, goal = layout.xy.astype(np.float64), layout.goal.astype(np.float64)
    grid = make_grid(scn, args.grid)
    best_rx = best_node_rx(lib, scn, nodes, grid)  # shared by every panel
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cache: dict[Jammer | None, npt.NDArray[np.bool_]] = {}
    for name, panels in figure_panels(scn).items():
        masks, radii, peaks = [], [], []
        for panel in panels:
            if panel.jammer not in cache:
                cache[panel.jammer] = sinr_map(lib, scn, best_rx, grid, panel.jammer) >= np.float32(scn.channel.sinr_threshold)
            masks.append(cache[panel.jammer])
            radii.append(reliable_radius(lib, scn, panel.jammer))
            peaks.append(peak_sinr(lib, scn, panel.jammer))
            print(f"{name[:4]} ({panel.label}) {_plain(panel.title)}: "
                  f"{radius_text(radii[-1], panel.jammer is not None, peaks[-1], scn.channel.sinr_threshold)}, "
                  f"reliable area {100.0 * masks[-1].mean():.1f}%")
        path = out / name
        write_figure(path, scn, nodes, goal, panels, masks, radii, peaks,
                     suptitle(scn, len(nodes), args.seed, args.episode))
        print(f"wrote {path}")
    print(f"done in {time.perf_counter() - t0:.2f} s")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except (LibraryNotFoundError, WorldLibraryNotFoundError, ScenarioError) as err:
        print(f"region_map: error: {err}", file=sys.stderr)
        sys.exit(2)
