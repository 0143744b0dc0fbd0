"""Region maps: scenario loader, node layout, reliable masks and the PNGs of main()."""
from __future__ import annotations

import json
from itertools import combinations
from pathlib import Path

import numpy as np
import pytest

from tools.paper import region_map as rm
from uavjam_rl.libuavjam import UavJam

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def scn(scenario_path: Path) -> rm.Scenario:
    return rm.load_scenario(scenario_path)


@pytest.mark.parametrize("seed", range(12))
def test_node_layout_constraints(scn: rm.Scenario, seed: int) -> None:
    nodes = rm.sample_nodes(scn, seed)
    assert scn.node_count_min <= len(nodes) <= scn.node_count_max
    lo, hi = np.array(scn.node_area.lo), np.array(scn.node_area.hi)
    assert np.all(nodes >= lo) and np.all(nodes <= hi)
    for p in nodes:
        assert not any(z.contains(p) for z in scn.no_fly_zones)
    for a, b in combinations(nodes, 2):
        assert np.hypot(*(a - b)) >= scn.node_min_separation_m
    np.testing.assert_array_equal(nodes, rm.sample_nodes(scn, seed))


def test_node_layout_depends_on_seed(scn: rm.Scenario) -> None:
    layouts = [rm.sample_nodes(scn, s) for s in range(6)]
    assert len({a.tobytes() for a in layouts}) == len(layouts)
    assert len({len(a) for a in [rm.sample_nodes(scn, s) for s in range(40)]}) > 1


def test_jammer_shrinks_reliable_area(lib: UavJam, scn: rm.Scenario) -> None:
    nodes = rm.sample_nodes(scn, 0)
    free = rm.reliable_mask(lib, scn, nodes, None, grid_n=81)
    jam = rm.reliable_mask(lib, scn, nodes, rm.Jammer((0.0, 0.0), scn.ground_power_w), grid_n=81)
    assert free.shape == (81, 81) and free.dtype == np.bool_
    assert 0.0 < jam.mean() < free.mean()
    assert not np.any(jam & ~free)  # a jammer only removes reliable points


def test_reliable_mask_single_node_disc(lib: UavJam, scn: rm.Scenario) -> None:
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
    for name in ("fig2_regions.png", "fig4_periodic.png"):
        data = (tmp_path / name).read_bytes()
        assert len(data) > 1000 and data[:8] == PNG_MAGIC
    out = capsys.readouterr().out
    assert "reliable radius of an isolated node 15.3 m" in out
    assert str(tmp_path / "fig2_regions.png") in out


def _without(doc: dict, dotted: str) -> dict:
    d = json.loads(json.dumps(doc))
    cur = d
    *parents, last = dotted.split(".")
    for k in parents:
        cur = cur[k]
    del cur[last]
    return d


@pytest.mark.parametrize("field", ["channel.noise_w", "nodes.min_separation_m", "jammers.periodic",
                                   "typical_uav.goal_area_m", "no_fly_zones_m"])
def test_missing_field_is_named(scenario_path: Path, tmp_path: Path, field: str) -> None:
    doc = json.loads(scenario_path.read_text())
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(_without(doc, field)))
    with pytest.raises(rm.ScenarioError, match=field.replace(".", r"\.")):
        rm.load_scenario(bad)


def test_bad_values_rejected(scenario_path: Path) -> None:
    doc = json.loads(scenario_path.read_text())
    doc["channel"]["noise_w"] = "1e-6"
    with pytest.raises(rm.ScenarioError, match="channel.noise_w"):
        rm.scenario_from_dict(doc)
    doc = json.loads(scenario_path.read_text())
    doc["jammers"]["periodic"][1].pop("power_w")
    with pytest.raises(rm.ScenarioError, match=r"periodic\[1\].*power_w"):
        rm.scenario_from_dict(doc)
