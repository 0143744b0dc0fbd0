"""Reliable-transmission-region maps (paper Figs. 2 and 4) from the C channel model.

Usage: python -m tools.paper.region_map --lib build/release/libuavjam.so --out results/demo
       [--seed 0] [--scenario firmware_sim/world/scenario_default.json] [--grid 201]

Yellow marks grid points where the best node's SINR at the typical UAV (altitude
uav_altitude_m, nodes and ground jammer on the ground) is >= sinr_threshold.
All channel values come from libuavjam.so through uavjam_rl.libuavjam.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import numpy.typing as npt

from uavjam_rl.libuavjam import REPO_ROOT, LibraryNotFoundError, UavJam, load

DEFAULT_SCENARIO = REPO_ROOT / "firmware_sim" / "world" / "scenario_default.json"
FloatArray = npt.NDArray[np.float64]


class ScenarioError(ValueError):
    """The scenario file is missing a field or has a bad value."""


@dataclass(frozen=True)
class Rect:
    """Axis-aligned rectangle [min, max] in metres."""

    lo: tuple[float, float]
    hi: tuple[float, float]

    def contains(self, p: FloatArray) -> bool:
        return bool(self.lo[0] <= p[0] <= self.hi[0] and self.lo[1] <= p[1] <= self.hi[1])


@dataclass(frozen=True)
class Scenario:
    """The fields of the scenario file that the region maps use."""

    area: Rect
    no_fly_zones: tuple[Rect, ...]
    uav_altitude_m: float
    alpha: float
    noise_w: float
    node_power_w: float
    sinr_threshold: float
    node_count_min: int
    node_count_max: int
    node_area: Rect
    node_min_separation_m: float
    start_area: Rect
    goal_area: Rect
    ground_power_w: float
    ground_positions_m: tuple[tuple[float, float], ...]
    periodic: tuple[tuple[float, float], ...]  # (power_w, on_s_per_min)


@dataclass(frozen=True)
class Jammer:
    """A jammer that is on: horizontal position, power, altitude (0 = ground)."""

    pos: tuple[float, float]
    power_w: float
    altitude_m: float = 0.0


def _field(doc: dict[str, Any], dotted: str, source: str) -> Any:
    cur: Any = doc
    for key in dotted.split("."):
        if not isinstance(cur, dict) or key not in cur:
            raise ScenarioError(f"scenario {source}: missing field '{dotted}'")
        cur = cur[key]
    return cur


def _num(doc: dict[str, Any], dotted: str, source: str) -> float:
    v = _field(doc, dotted, source)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v):
        raise ScenarioError(f"scenario {source}: field '{dotted}' must be a finite number, got {v!r}")
    return float(v)


def _rect(v: Any, dotted: str, source: str) -> Rect:
    try:
        lo = (float(v["min"][0]), float(v["min"][1]))
        hi = (float(v["max"][0]), float(v["max"][1]))
    except (KeyError, IndexError, TypeError, ValueError) as e:
        raise ScenarioError(f"scenario {source}: field '{dotted}' must be {{min: [x, y], max: [x, y]}}") from e
    if not (lo[0] < hi[0] and lo[1] < hi[1]):
        raise ScenarioError(f"scenario {source}: field '{dotted}' has min >= max")
    return Rect(lo, hi)


def scenario_from_dict(doc: dict[str, Any], source: str = "<dict>") -> Scenario:
    """Typed view of a parsed scenario document; ScenarioError names a missing field."""
    def rect(f: str) -> Rect:
        return _rect(_field(doc, f, source), f, source)

    def num(f: str) -> float:
        return _num(doc, f, source)

    nfz = _field(doc, "no_fly_zones_m", source)
    periodic = _field(doc, "jammers.periodic", source)
    positions = _field(doc, "jammers.ground_positions_test_m", source)
    if not isinstance(nfz, list) or not isinstance(periodic, list) or not isinstance(positions, list):
        raise ScenarioError(f"scenario {source}: no_fly_zones_m, jammers.periodic and "
                            "jammers.ground_positions_test_m must be lists")
    periodic_t = tuple(
        (_num(p, "power_w", f"{source} jammers.periodic[{i}]"),
         _num(p, "on_s_per_min", f"{source} jammers.periodic[{i}]"))
        for i, p in enumerate(periodic)
    )
    scn = Scenario(
        area=rect("area_m"),
        no_fly_zones=tuple(_rect(z, f"no_fly_zones_m[{i}]", source) for i, z in enumerate(nfz)),
        uav_altitude_m=num("channel.uav_altitude_m"),
        alpha=num("channel.path_loss_exponent"),
        noise_w=num("channel.noise_w"),
        node_power_w=num("channel.node_power_w"),
        sinr_threshold=num("channel.sinr_threshold"),
        node_count_min=int(num("nodes.count_min")),
        node_count_max=int(num("nodes.count_max")),
        node_area=rect("nodes.area_m"),
        node_min_separation_m=num("nodes.min_separation_m"),
        start_area=rect("typical_uav.start_area_m"),
        goal_area=rect("typical_uav.goal_area_m"),
        ground_power_w=num("jammers.ground_continuous_power_w"),
        ground_positions_m=tuple((float(p[0]), float(p[1])) for p in positions),
        periodic=periodic_t,
    )
    if not 1 <= scn.node_count_min <= scn.node_count_max:
        raise ScenarioError(f"scenario {source}: need 1 <= nodes.count_min <= nodes.count_max")
    return scn


def load_scenario(path: str | Path) -> Scenario:
    """Read and check a scenario JSON file."""
    p = Path(path)
    try:
        doc = json.loads(p.read_text())
    except OSError as e:
        raise ScenarioError(f"scenario {p}: cannot read ({e.strerror})") from e
    except json.JSONDecodeError as e:
        raise ScenarioError(f"scenario {p}: invalid JSON ({e})") from e
    return scenario_from_dict(doc, str(p))


def sample_nodes(scn: Scenario, seed: int, max_tries: int = 100_000) -> FloatArray:
    """Node layout (N, 2): N uniform in [count_min, count_max], positions uniform in the
    node area, outside the no-fly zones, pairwise >= min_separation_m (rejection sampling)."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(scn.node_count_min, scn.node_count_max + 1))
    lo, hi = np.array(scn.node_area.lo), np.array(scn.node_area.hi)
    nodes: list[FloatArray] = []
    for _ in range(max_tries):
        if len(nodes) == n:
            break
        p = rng.uniform(lo, hi)
        if any(z.contains(p) for z in scn.no_fly_zones):
            continue
        if any(np.hypot(*(p - q)) < scn.node_min_separation_m for q in nodes):
            continue
        nodes.append(p)
    if len(nodes) < n:
        raise RuntimeError(f"could not place {n} nodes in {max_tries} draws (seed {seed})")
    return np.array(nodes)


def make_grid(scn: Scenario, n: int) -> tuple[FloatArray, FloatArray]:
    """n x n grid of UAV positions over the area (X, Y, indexed [iy, ix])."""
    xs = np.linspace(scn.area.lo[0], scn.area.hi[0], n)
    ys = np.linspace(scn.area.lo[1], scn.area.hi[1], n)
    return np.meshgrid(xs, ys)


def best_node_rx(lib: UavJam, scn: Scenario, nodes: FloatArray,
                 grid: tuple[FloatArray, FloatArray]) -> npt.NDArray[np.float32]:
    """Largest received node power over the grid (C uavjam_rx_power_w per point and node)."""
    gx, gy = grid
    best = np.zeros(gx.shape, dtype=np.float32)
    for x, y in nodes:
        rx = lib.grid("rx_power_w", scn.node_power_w, scn.alpha, np.hypot(gx - x, gy - y),
                      scn.uav_altitude_m)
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
        interf = lib.grid("jammer_interference_w", jammer.power_w, scn.alpha, d,
                          scn.uav_altitude_m, jammer.altitude_m)
    return lib.grid("sinr", best_rx, scn.noise_w, interf)


def reliable_mask(lib: UavJam, scn: Scenario, nodes: FloatArray, jammer: Jammer | None,
                  grid_n: int = 201, best_rx: npt.NDArray[np.float32] | None = None
                  ) -> npt.NDArray[np.bool_]:
    """Boolean grid_n x grid_n map (indexed [iy, ix]): best node's SINR >= sinr_threshold."""
    grid = make_grid(scn, grid_n)
    rx = best_node_rx(lib, scn, nodes, grid) if best_rx is None else best_rx
    return sinr_map(lib, scn, rx, grid, jammer) >= np.float32(scn.sinr_threshold)


def reliable_radius(lib: UavJam, scn: Scenario, jammer: Jammer | None) -> float:
    """Reliable radius of a node alone (jammer None) or directly at the jammer; -1 if none."""
    in_w = scn.noise_w
    if jammer is not None:
        in_w += lib.jammer_interference_w(jammer.power_w, scn.alpha, 0.0, scn.uav_altitude_m,
                                          jammer.altitude_m)
    return lib.reliable_radius_m(scn.node_power_w, scn.alpha, scn.uav_altitude_m,
                                 scn.sinr_threshold, in_w)


def peak_sinr(lib: UavJam, scn: Scenario, jammer: Jammer | None) -> float:
    """SINR directly over a node alone (jammer None) or a node at the jammer."""
    rx = lib.rx_power_w(scn.node_power_w, scn.alpha, 0.0, scn.uav_altitude_m)
    i_j = 0.0 if jammer is None else lib.jammer_interference_w(
        jammer.power_w, scn.alpha, 0.0, scn.uav_altitude_m, jammer.altitude_m)
    return lib.sinr(rx, scn.noise_w, i_j)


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

    (x0, y0), (x1, y1) = scn.area.lo, scn.area.hi
    n = mask.shape[0]
    hx, hy = 0.5 * (x1 - x0) / (n - 1), 0.5 * (y1 - y0) / (n - 1)
    ax.imshow(mask, origin="lower", extent=(x0 - hx, x1 + hx, y0 - hy, y1 + hy),
              cmap=ListedColormap(["white", "#ffd21f"]), vmin=0, vmax=1,
              interpolation="nearest", zorder=0)
    for r, color, alpha in [(scn.start_area, "#3b7dd8", 0.45), (scn.goal_area, "#2ca02c", 0.45)]:
        ax.add_patch(Rectangle(r.lo, r.hi[0] - r.lo[0], r.hi[1] - r.lo[1],
                               facecolor=color, alpha=alpha, edgecolor="none", zorder=1))
    for z in scn.no_fly_zones:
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
    ax.set_title(f"({panel.label}) {panel.title}\n{radius_text(radius, panel.jammer is not None, peak, scn.sinr_threshold)}"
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
        Patch(facecolor="#ffd21f", label=f"SINR $\\geq$ {scn.sinr_threshold:g} (reliable)"),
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
    """Panels of fig2 (continuous ground jammer at two positions) and fig4 (periodic powers)."""
    pc = scn.ground_power_w
    fig2 = [Panel("a", "No jammer", None)]
    for lab, pos in zip("bc", [(0.0, 0.0), (-20.0, -10.0)]):
        fig2.append(Panel(lab, f"Jammer at {_pos_label(pos)}, $P^J$ = {power_label(pc)}", Jammer(pos, pc)))
    fig4 = [Panel("a", "No jammer", None)]
    for lab, (pw, on_s) in zip("bcdefgh", scn.periodic):
        fig4.append(Panel(lab, f"Jammer at (0, 0) on, $P^J$ = {power_label(pw)} ({on_s:g} s/min)",
                          Jammer((0.0, 0.0), pw)))
    return {"fig2_regions.png": fig2, "fig4_periodic.png": fig4}


def draw_named_figure(name: str, path: Path, lib: UavJam, scn: Scenario, seed: int = 0,
                      grid_n: int = 201) -> None:
    """One figure of figure_panels (e.g. "fig4_periodic.png") for the node layout of `seed`, saved at `path`."""
    panels = figure_panels(scn)[name]
    nodes = sample_nodes(scn, seed)
    goal = np.random.default_rng([seed, 1]).uniform(scn.goal_area.lo, scn.goal_area.hi)
    grid = make_grid(scn, grid_n)
    best_rx = best_node_rx(lib, scn, nodes, grid)
    masks = [sinr_map(lib, scn, best_rx, grid, p.jammer) >= np.float32(scn.sinr_threshold) for p in panels]
    radii = [reliable_radius(lib, scn, p.jammer) for p in panels]
    peaks = [peak_sinr(lib, scn, p.jammer) for p in panels]
    sup = (f"Reliable transmission regions: UAV at {scn.uav_altitude_m:g} m, node power "
           f"{scn.node_power_w:g} W, noise {scn.noise_w:g} W, threshold {scn.sinr_threshold:g}, "
           f"{len(nodes)} nodes (seed {seed})")
    path.parent.mkdir(parents=True, exist_ok=True)
    write_figure(path, scn, nodes, goal, panels, masks, radii, peaks, sup)


def _plain(s: str) -> str:
    return s.replace("$P^J$", "P_J").replace("$10^{-3}/", "1e-3/").replace("$10^{-3}$", "1e-3").replace("$", "")


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.paper.region_map", description=__doc__.split("\n")[0])
    ap.add_argument("--lib", default=None, help="libuavjam.so (default: build/release/libuavjam.so)")
    ap.add_argument("--out", default="results/demo", help="output directory for the PNGs")
    ap.add_argument("--seed", type=int, default=0, help="seed of the node layout")
    ap.add_argument("--scenario", default=str(DEFAULT_SCENARIO), help="scenario JSON")
    ap.add_argument("--grid", type=int, default=201, help="grid points per axis (default 201)")
    args = ap.parse_args(argv)
    if args.grid < 2:
        ap.error("--grid must be >= 2")

    t0 = time.perf_counter()
    lib = load(args.lib)
    scn = load_scenario(args.scenario)
    nodes = sample_nodes(scn, args.seed)
    goal = np.random.default_rng([args.seed, 1]).uniform(scn.goal_area.lo, scn.goal_area.hi)
    grid = make_grid(scn, args.grid)
    best_rx = best_node_rx(lib, scn, nodes, grid)  # shared by every panel
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cache: dict[Jammer | None, npt.NDArray[np.bool_]] = {}
    for name, panels in figure_panels(scn).items():
        masks, radii, peaks = [], [], []
        for panel in panels:
            if panel.jammer not in cache:
                cache[panel.jammer] = sinr_map(lib, scn, best_rx, grid, panel.jammer) >= np.float32(scn.sinr_threshold)
            masks.append(cache[panel.jammer])
            radii.append(reliable_radius(lib, scn, panel.jammer))
            peaks.append(peak_sinr(lib, scn, panel.jammer))
            print(f"{name[:4]} ({panel.label}) {_plain(panel.title)}: "
                  f"{radius_text(radii[-1], panel.jammer is not None, peaks[-1], scn.sinr_threshold)}, "
                  f"reliable area {100.0 * masks[-1].mean():.1f}%")
        path = out / name
        sup = (f"Reliable transmission regions: UAV at {scn.uav_altitude_m:g} m, node power "
               f"{scn.node_power_w:g} W, noise {scn.noise_w:g} W, threshold {scn.sinr_threshold:g}, "
               f"{len(nodes)} nodes (seed {args.seed})")
        write_figure(path, scn, nodes, goal, panels, masks, radii, peaks, sup)
        print(f"wrote {path}")
    print(f"done in {time.perf_counter() - t0:.2f} s")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except (LibraryNotFoundError, ScenarioError) as err:
        print(f"region_map: error: {err}", file=sys.stderr)
        sys.exit(2)
