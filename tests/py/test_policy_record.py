"""Each committed ground policy (none, vj, hst of v1 at 100 s and of v2 at 200 s), re-evaluated on 200 fixed episodes (episodes 0..199 of seed 1000)
with no jammer and with a continuous 1e-3/3 W jammer at (0, 0), reproduces its committed per-episode record
exactly (evaluation is deterministic). Regenerate the records with `make policy-record`.

The world is the test world of every table in the scenario each policy was trained in (found by the sha256 its
provenance records: scenario_v1_d100.json for the v1 policies) at its training deadline, the scenario's threshold
3.5 (the HST policy was trained at 3.9) and no virtual jammer (the VJ policy's is present in training only)."""
from __future__ import annotations

import csv
import functools
from pathlib import Path
from typing import Any

import pytest

from uavjam_rl.evaluate import PER_EPISODE_FIELDS, load_policy, per_episode_rows, run_episodes
from uavjam_rl.scenario import policy_scenario
from uavjam_rl.world import JammerKind, WorldConfig

ROOT = Path(__file__).resolve().parents[2]
POLICIES = ("none_d100", "vj_d100", "hst_d100", "none_d200", "vj_d200", "hst_d200", "none_v3_long", "vj_v4",
            "hst_v4")
CASES = {"none": "seed1000_200", "jammer_0_0": "jam00_seed1000_200"}
EPISODES, SEED = 200, 1000


def policy_path(name: str) -> Path:
    return ROOT / f"training/policies/{name}/policy.pt"


def record_path(name: str, case: str) -> Path:
    return ROOT / f"tests/data/policy_{name}_{CASES[case]}.csv"


def _read(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@functools.lru_cache(maxsize=None)
def _policy(name: str) -> tuple[Any, dict[str, Any] | None]:
    return load_policy(policy_path(name))


def _world(name: str) -> tuple[Path, float]:
    """(the committed scenario the policy was trained in, its training deadline)."""
    _, meta = _policy(name)
    assert meta is not None
    return policy_scenario(meta), float(meta["world_config"]["deadline_s"])


def _config(case: str, name: str = "none_d200") -> WorldConfig:
    scn, deadline = _world(name)
    if case == "jammer_0_0":
        return WorldConfig.from_scenario(scn, deadline_s=deadline, jammer=JammerKind.CONTINUOUS, jammer_pos=(0.0, 0.0))
    return WorldConfig.from_scenario(scn, deadline_s=deadline)


@pytest.mark.parametrize("name", POLICIES)
def test_committed_policy_has_provenance(name: str) -> None:
    _, meta = _policy(name)
    assert meta is not None and meta.get("env_steps", 0) > 0, "policy.pt must come with its provenance.json"
    assert meta["args"]["defence"] == name.split("_")[0]
    assert meta["feature_layout"]["name"] == "base"


def test_test_world_has_no_defence_in_it() -> None:
    for case in CASES:
        cfg = _config(case)
        assert not cfg.vj_enabled
        assert cfg.sinr_threshold == pytest.approx(3.5)


@pytest.mark.parametrize("case", sorted(CASES))
@pytest.mark.parametrize("name", POLICIES)
def test_committed_policy_reproduces_record(name: str, case: str) -> None:
    net, _ = _policy(name)
    rows = per_episode_rows(run_episodes(net, EPISODES, SEED, _config(case, name), scenario=_world(name)[0]))
    want = _read(record_path(name, case))
    assert len(want) == EPISODES == len(rows)
    for i, (got, exp) in enumerate(zip(rows, want)):
        for k in PER_EPISODE_FIELDS:
            g = int(got[k]) if isinstance(got[k], bool) else got[k]
            assert str(g) == exp[k], f"{name} episode {i} field {k}: got {g}, record {exp[k]}"


def test_paper_ground_smoke(tmp_path: Path) -> None:
    """tools.paper.ground on a few episodes of two tables (CI never runs the 5000-episode tables)."""
    import json

    from tools.paper import ground as paper_ground

    assert paper_ground.main(["--tables", "3,6,on", "--episodes", "12", "--no-figures", "--out", str(tmp_path)]) == 0
    rec = json.loads((tmp_path / "ground" / "table3.json").read_text())
    assert rec["episodes"] == 12 and rec["sources"]["vj"]["policy"] == "training/policies/vj_v4/policy.pt"
    assert all(r["config"]["vj_enabled"] is False and r["config"]["sinr_threshold"] == pytest.approx(3.5)
               for r in rec["results"])
    md = (tmp_path / "ground_jamming.md").read_text()
    assert "Table III" in md and "Table VI" in md and "quality bar needs tables 2, 4" in md
    on = json.loads((tmp_path / "ground" / "tableon.json").read_text())
    powers = sorted(r["config"]["jammer_power_w"] for r in on["results"] if r["source"] == "oracle")
    assert [r["config"]["jammer"] for r in on["results"]] == ["continuous"] * len(on["results"])
    assert powers == pytest.approx([1e-3 / 3, 1e-3 / 2.5, 1e-3 / 2], rel=1e-6)   # the periodic powers, held on
    assert "on-phase, held on" in md


JAMMER_RECORDS = {  # (typical UAV policy, intelligent jammer): its committed per-episode record (make policy-record)
    ("none_d200", "j2"): "tests/data/policy_none_d200_vs_j2_seed1000_50.csv",
    ("vd2", "j2"): "tests/data/policy_vd2_vs_j2_seed1000_50.csv",
}


@pytest.mark.parametrize("uav,jammer", sorted(JAMMER_RECORDS))
def test_policy_against_the_intelligent_jammer_reproduces_its_record(uav: str, jammer: str, tmp_path: Path) -> None:
    """The undefended pi^V_2 and the defence pi^Vd_2 against the committed jammer J2 (its blob flown by libuavjam's
    forward pass in the world, at its training power and deadline): episodes 0..49 of seed 1000, per episode
    exactly as committed, so a change of the jammer's features, reward, exported blob or the world shows here."""
    import subprocess
    import sys

    got = tmp_path / "got.csv"
    cmd = [sys.executable, "-m", "uavjam_rl.evaluate", "--policy", str(policy_path(uav)), "--uav-jammer",
           str(ROOT / f"training/policies/{jammer}/{jammer}.ujpb"), "--episodes", "50", "--seed", str(SEED),
           "--no-progress", "--per-episode", str(got)]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    want = _read(ROOT / JAMMER_RECORDS[(uav, jammer)])
    assert len(want) == 50 and _read(got) == want
