"""The committed no-defence policy, re-evaluated on 200 fixed episodes, reproduces the committed
per-episode record exactly (evaluation is deterministic). Regenerate with `make policy-record`."""
from __future__ import annotations

import csv
from pathlib import Path

import pytest

from training.evaluate import PER_EPISODE_FIELDS, load_policy, per_episode_rows, run_episodes
from training.world import JammerKind, WorldConfig

ROOT = Path(__file__).resolve().parents[2]
POLICY = ROOT / "training/policies/none_d100/policy.pt"
RECORDS = {
    "none": ROOT / "tests/data/policy_none_d100_seed1000_200.csv",
    "jammer_0_0": ROOT / "tests/data/policy_none_d100_jam00_seed1000_200.csv",
}


def _read(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize("case", sorted(RECORDS))
def test_committed_policy_reproduces_record(case: str) -> None:
    net, meta = load_policy(POLICY)
    assert meta is not None and meta.get("env_steps", 0) > 0, "policy.pt must come with its provenance.json"
    cfg = WorldConfig.from_scenario(deadline_s=100.0)
    if case == "jammer_0_0":
        cfg = WorldConfig.from_scenario(deadline_s=100.0, jammer=JammerKind.CONTINUOUS, jammer_pos=(0.0, 0.0))
    rows = per_episode_rows(run_episodes(net, 200, 1000, cfg))
    want = _read(RECORDS[case])
    assert len(want) == 200 == len(rows)
    for i, (got, exp) in enumerate(zip(rows, want)):
        for k in PER_EPISODE_FIELDS:
            g = int(got[k]) if isinstance(got[k], bool) else got[k]
            assert str(g) == exp[k], f"episode {i} field {k}: got {g}, record {exp[k]}"
