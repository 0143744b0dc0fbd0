"""Frames of one episode for `UavJamEnv(render_mode="rgb_array")`: the layout of the episode drawing.

The same picture as the episode figures of the reports (area, no-fly zones, start and goal
areas, nodes with the data collected so far, the typical UAV's path, the other UAVs and the
jammer), drawn with matplotlib's Agg canvas into an RGB array (no window, no pyplot state).
Geometry comes from the scenario (uavjam_rl.scenario); positions from uj_world_positions after every step.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

F32 = npt.NDArray[np.float32]
Box = tuple[tuple[float, float], tuple[float, float]]
OTHER_TRAIL = 15  # steps of the other UAVs' paths drawn


@dataclasses.dataclass(frozen=True)
class Geometry:
    """The fixed drawing of a scenario: area, no-fly zones, start and goal areas (min, max corners in m)."""

    area: Box
    no_fly_zones: tuple[Box, ...]
    start_area: Box
    goal_area: Box

    @classmethod
    def from_scenario(cls, path: str | Path, lib: str | Path | None = None) -> Geometry:
        """From the typed scenario view (uavjam_rl.scenario: the file as the world validated it)."""
        from uavjam_rl.scenario import load_scenario

        scn = load_scenario(path, lib)

        def box(r: Any) -> Box:
            return (float(r.lo[0]), float(r.lo[1])), (float(r.hi[0]), float(r.hi[1]))

        u = scn.typical_uav
        return cls(box(scn.area_m), tuple(box(z) for z in scn.no_fly_zones_m),
                   box(u.start_area_m), box(u.goal_area_m))


@dataclasses.dataclass
class EpisodeTrace:
    """What a frame shows: positions at t = 0, 1, ..., and the nodes' data at the start and now."""

    nodes_xy: F32
    data_start: F32
    goal: F32
    uav: list[F32] = dataclasses.field(default_factory=list)
    other: list[F32] = dataclasses.field(default_factory=list)
    jammer: list[F32] = dataclasses.field(default_factory=list)
    data_now: F32 | None = None
    title: str = ""


def draw_frame(geom: Geometry, trace: EpisodeTrace, jammer: str = "none", size_px: int = 480) -> npt.NDArray[np.uint8]:
    """RGB frame (size_px, size_px, 3) of the episode so far."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

    dpi = 100
    fig = Figure(figsize=(size_px / dpi, size_px / dpi), dpi=dpi)
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_axes((0.08, 0.07, 0.9, 0.86))

    def rect(b: Box, **kw: Any) -> Rectangle:
        (x0, y0), (x1, y1) = b
        return Rectangle((x0, y0), x1 - x0, y1 - y0, **kw)

    ax.add_patch(rect(geom.area, fill=False, ec="k", lw=1.0))
    for z in geom.no_fly_zones:
        ax.add_patch(rect(z, fc="0.6", ec="0.4", alpha=0.8))
    ax.add_patch(rect(geom.start_area, fc="tab:blue", alpha=0.2))
    ax.add_patch(rect(geom.goal_area, fc="tab:green", alpha=0.25))
    xy = trace.nodes_xy
    now = trace.data_start if trace.data_now is None else trace.data_now
    left = np.where(trace.data_start > 0, now / np.maximum(trace.data_start, 1e-9), 0.0)
    ax.scatter(xy[:, 0], xy[:, 1], marker="^", s=60, c=left, cmap="Blues", vmin=0.0, vmax=1.0,
               edgecolors="tab:blue")  # filled: data left to collect
    if trace.other:
        o = np.asarray(trace.other[-OTHER_TRAIL:])  # other UAVs restart at a new start when they arrive
        for k in range(o.shape[1]):
            ax.plot(o[:, k, 0], o[:, k, 1], ":", color="tab:red", lw=1.2)
            ax.plot(o[-1, k, 0], o[-1, k, 1], "o", color="tab:red", ms=4)
    if trace.uav:
        u = np.asarray(trace.uav)
        ax.plot(u[:, 0], u[:, 1], ":", color="k", lw=1.6)
        ax.plot(u[-1, 0], u[-1, 1], "ko", ms=5)
    ax.plot(trace.goal[0], trace.goal[1], "*", color="tab:green", ms=12, mec="k")
    if jammer != "none" and trace.jammer:
        j = np.asarray(trace.jammer)
        if jammer == "uav":
            ax.plot(j[:, 0], j[:, 1], "-", color="tab:red", lw=0.8)
        ax.plot(j[-1, 0], j[-1, 1], "^", color="red", ms=11, mec="k")
    (x0, y0), (x1, y1) = geom.area
    ax.set_xlim(x0 - 2, x1 + 2)
    ax.set_ylim(y0 - 2, y1 + 2)
    ax.set_aspect("equal")
    ax.tick_params(labelsize=7)
    ax.set_title(trace.title, fontsize=8)
    canvas.draw()
    frame = np.asarray(canvas.buffer_rgba())[..., :3].copy()
    return frame


class Window:
    """render_mode "human": the frames shown in a matplotlib window (pyplot, imported on first use).

    On a non-interactive backend (Agg, as on a headless machine) nothing appears; the frame is
    still kept in `image` so that the mode can be tested."""

    def __init__(self, fps: float) -> None:
        import matplotlib.pyplot as plt

        self._plt = plt
        self.fig, ax = plt.subplots(figsize=(5, 5))
        ax.set_axis_off()
        self.fig.subplots_adjust(0, 0, 1, 1)
        self.ax = ax
        self.image: Any = None
        self.pause_s = 1.0 / fps

    def show(self, frame: npt.NDArray[np.uint8]) -> None:
        if self.image is None:
            self.image = self.ax.imshow(frame)
        else:
            self.image.set_data(frame)
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # "non-interactive backend" on Agg
            self._plt.pause(self.pause_s)

    def close(self) -> None:
        self._plt.close(self.fig)
