"""The oracle planner from Python: World.oracle_actions, the 'oracle' / 'oracle-on-time' engines of
evaluate.run_episodes, and the uavjam_rl.oracle CLI (markdown + JSON with provenance)."""
from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from uavjam_rl import oracle as orc
from uavjam_rl.evaluate import run_episodes
from uavjam_rl.metrics import data_ratio
from uavjam_rl.world import JammerKind, World, WorldConfig, WorldError

SEED = 4343  # no table or training run uses it


@pytest.fixture(scope="module")
def cfg() -> WorldConfig:
    return WorldConfig.from_scenario(vj_enabled=False, deadline_s=100.0)  # the tight case, whatever the file says


def test_oracle_actions_checks_its_mode(cfg: WorldConfig) -> None:
    with World(3, cfg) as w:
        w.reset(SEED, np.arange(3))
        a = w.oracle_actions("collect-all").copy()
        assert a.shape == (3,) and ((a >= 0) & (a < w.n_actions)).all()
        assert ((w.oracle_actions("on-time") >= 0)).all()
        with pytest.raises(WorldError, match="mode"):
            w.oracle_actions(5)
        with pytest.raises(KeyError):
            w.oracle_actions("sometimes")


def test_collect_all_collects_everything_and_never_leaves_the_area(cfg: WorldConfig) -> None:
    rows = run_episodes("oracle", 200, SEED, cfg)
    full = data_ratio(rows["collected"], rows["total"]) >= 1.0 - 1e-5
    assert full.mean() >= 0.98, full.mean()
    assert (rows["n_nfz"] == 0).all()


def test_on_time_beats_the_scripted_pilot(cfg: WorldConfig) -> None:
    pilot = run_episodes("pilot", 200, SEED, cfg)
    ot = run_episodes("oracle-on-time", 200, SEED, cfg)
    assert ot["on_time"].sum() >= pilot["on_time"].sum()
    on = lambda r: float(r["collected"][r["on_time"] != 0].sum())  # noqa: E731  data delivered by the deadline
    assert on(ot) > on(pilot)
    assert (ot["n_nfz"] == 0).all() and ot["on_time"].mean() >= 0.98


def test_on_time_leaves_data_when_the_periodic_jammer_forbids_both(cfg: WorldConfig) -> None:
    """Periodic 1e-3/2 W, 40 s/min at (0, 0): on time nearly always, at the price of data; collect-all the reverse."""
    per = replace(cfg, jammer=JammerKind.PERIODIC, jammer_pos=(0.0, 0.0), jammer_power_w=5e-4, jammer_on_s=40.0)
    ot = run_episodes("oracle-on-time", 100, SEED, per)
    ca = run_episodes("oracle", 100, SEED, per)
    assert ot["on_time"].mean() >= 0.95
    assert data_ratio(ca["collected"], ca["total"]).mean() > data_ratio(ot["collected"], ot["total"]).mean()
    assert ca["on_time"].mean() < ot["on_time"].mean()


def test_cli_writes_markdown_and_json(tmp_path: Path) -> None:
    out = tmp_path / "ob"
    assert orc.main(["--episodes", "4", "--deadlines", "100", "--out", str(out), "--no-progress"]) == 0
    rec = json.loads(out.with_suffix(".json").read_text())
    assert rec["seed"] == orc.SEED and rec["episodes"] == 4 and rec["git"]["commit"]
    assert rec["scenario"]["path"].endswith("scenario_default.json")
    settings = {r["setting"] for r in rec["rows"]}
    assert "no jammer" in settings and len([s for s in settings if s.startswith("continuous")]) == 5
    assert len([s for s in settings if s.startswith("periodic")]) == 4
    assert {r["engine"] for r in rec["rows"]} == {"oracle", "oracle-on-time", "pilot"}
    for r in rec["rows"]:
        assert 0.0 <= r["all_on_time"] <= r["TR"] + 1e-9 and 0.0 <= r["DR_all"] <= 100.0 + 1e-3  # float ledger
    md = out.with_suffix(".md").read_text()
    assert "## Deadline 100 s" in md and "DR (all episodes)" in md and "oracle, on time" in md
