"""Region maps: the world's node layout, the scenario's test jammers, reliable masks and the PNGs of main()."""
from __future__ import annotations

import json
import re
from itertools import combinations
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest

from tools.paper import region_map as rm
from uavjam_rl.libuavjam import UavJam
from uavjam_rl.scenario import Scenario, ScenarioError, load_scenario
from uavjam_rl.world import World

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def scn(scenario_path: Path) -> Scenario:
    return load_scenario(scenario_path)


@pytest.mark.parametrize("seed,episode", [(0, 0), (0, 1), (7, 0), (1000, 3)])
def test_layout_is_the_worlds_episode(scn: Scenario, seed: int, episode: int) -> None:
    """The map's nodes and goal are those the world flies in that episode (no second node sampler)."""
    lay = rm.figure_layout(scn.path, seed, episode)
    with World(3, scenario=scn.path) as w:
        w.reset(seed, [episode, episode + 1, episode])
        ref = w.nodes(2)
    np.testing.assert_array_equal(lay.xy, ref.xy)
    np.testing.assert_array_equal(lay.goal, ref.goal)
    assert scn.nodes.count_min <= len(lay.xy) <= scn.nodes.count_max
    assert scn.typical_uav.goal_area_m.contains(lay.goal)
    for p in lay.xy:
        assert scn.nodes.area_m.contains(p) and not any(z.contains(p) for z in scn.no_fly_zones_m)
    for a, b in combinations(lay.xy, 2):
        assert np.hypot(*(a - b)) >= np.float32(scn.nodes.min_separation_m)


def test_layout_depends_on_seed_and_episode(scn: Scenario) -> None:
    layouts = [rm.figure_layout(scn.path, s, e).xy for s, e in [(0, 0), (0, 1), (1, 0), (2, 5)]]
    assert len({a.tobytes() for a in layouts}) == len(layouts)


def test_panels_take_the_scenarios_test_jammers(scn: Scenario) -> None:
    panels = rm.figure_panels(scn)
    fig2 = [p.jammer for p in panels["fig2_regions.png"]]
    assert fig2[0] is None
    assert [j.pos for j in fig2[1:]] == [scn.jammers.ground_positions_test_m[k] for k in rm.FIG2_POSITIONS]
    assert {j.power_w for j in fig2[1:]} == {scn.jammers.ground_continuous_power_w}
    fig4 = [p.jammer for p in panels["fig4_periodic.png"]]
    assert [j.power_w for j in fig4[1:]] == [pj.power_w for pj in scn.jammers.periodic]
    assert fig2[1].pos == (0.0, 0.0) and fig2[2].pos == (-20.0, -10.0)  # the paper's Fig. 2 positions


def test_jammer_shrinks_reliable_area(lib: UavJam, scn: Scenario) -> None:
    nodes = rm.figure_layout(scn.path, 0, 0).xy.astype(np.float64)
    free = rm.reliable_mask(lib, scn, nodes, None, grid_n=81)
    jam = rm.reliable_mask(lib, scn, nodes, rm.Jammer((0.0, 0.0), scn.jammers.ground_continuous_power_w), grid_n=81)
    assert free.shape == (81, 81) and free.dtype == np.bool_
    assert 0.0 < jam.mean() < free.mean()
    assert not np.any(jam & ~free)  # a jammer only removes reliable points


def test_reliable_mask_single_node_disc(lib: UavJam, scn: Scenario) -> None:
    """One node at (0, 0): the yellow disc has the reliable radius (about 15.3 m)."""
    n = 201
    mask = rm.reliable_mask(lib, scn, np.array([[0.0, 0.0]]), None, grid_n=n)
    gx, gy = rm.make_grid(scn, n)
    r = rm.reliable_radius(lib, scn, None)
    dist = np.hypot(gx, gy)
    assert np.all(mask[dist < r - 0.01]) and not np.any(mask[dist > r + 0.01])


def test_main_writes_pngs(lib_path: Path, scenario_path: Path, tmp_path: Path,
                          capsys: pytest.CaptureFixture[str]) -> None:
    rc = rm.main(["--lib", str(lib_path), "--out", str(tmp_path), "--seed", "3",
                  "--scenario", str(scenario_path), "--grid", "101"])
    assert rc == 0
    printed = capsys.readouterr().out
    areas = {f: [float(a) for a in re.findall(rf"^{f} \([abc]\) .*reliable area ([0-9.]+)%", printed, re.M)]
             for f in ("fig2", "fig4")}
    for name in ("fig2_regions.png", "fig4_periodic.png"):
        data = (tmp_path / name).read_bytes()
        assert data[:8] == PNG_MAGIC
        img = mpimg.imread(tmp_path / name)[..., :3]      # (rows, cols, rgb) in [0, 1]
        assert img.shape[0] == round(6.4 * 110) and img.shape[1] == round(3 * 5.2 * 110)  # 3 panels, dpi 110
        # the reliable region is drawn in #ffd21f: its share of each panel must follow the computed areas,
        # largest without a jammer (36.6% of the area) and smaller under each attack (15.5-21.3%, 2.7-8.3%)
        yellow = (np.abs(img - np.array([1.0, 0xd2 / 255, 0x1f / 255])) < 0.06).all(axis=2)
        share = [float(part.mean()) for part in np.array_split(yellow, 3, axis=1)]
        assert share[0] > 0.05, (name, share)
        assert share[0] > 1.3 * share[1] and share[0] > 1.3 * share[2], (name, share)
        area = areas[name[:4]]
        assert len(area) == 3
        for k in (1, 2):  # each panel's yellow share relative to panel (a) follows the printed reliable areas
            assert share[k] / share[0] == pytest.approx(area[k] / area[0], rel=0.25), (name, share, area)
    assert "reliable radius of an isolated node 15.3 m" in printed
    assert str(tmp_path / "fig2_regions.png") in printed


def test_broken_scenario_is_named(lib_path: Path, scenario_path: Path, tmp_path: Path) -> None:
    """main() passes the world loader's refusal on, naming the field."""
    doc = json.loads(scenario_path.read_text())
    del doc["jammers"]["periodic"]
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(doc))
    with pytest.raises(ScenarioError, match=r"missing field 'jammers\.periodic'"):
        rm.main(["--lib", str(lib_path), "--out", str(tmp_path), "--scenario", str(bad), "--grid", "11"])
