"""tools/paper/intelligent_causes.py: the per-episode causes of the data the defences leave behind (about 10 s)."""
from __future__ import annotations

import numpy as np
import pytest

from tools.paper import intelligent as pi
from tools.paper import intelligent_causes as causes
from uavjam_rl.world import REPO_ROOT

NEEDED = [REPO_ROOT / "training/policies/vd2/policy.pt", REPO_ROOT / "training/policies/j2/j2.ujpb"]


def _ep(steps: int, inside: int, opp: int, flowed: int, dr: float, ok: bool = True) -> dict:
    return {"episode": 0, "success": ok, "dr": dr, "steps": steps, "inside": inside, "opportunities": opp,
            "flowed": flowed}


def test_summarise_bins_and_shares() -> None:
    eps = [_ep(100, 10, 40, 30, 0.9), _ep(100, 30, 20, 10, 0.6), _ep(100, 80, 10, 1, 0.1),
           _ep(100, 90, 10, 0, 0.0, ok=False)]
    s = causes.summarise(eps)
    assert s["episodes"] == 4 and s["sr"] == 0.75
    assert s["inside_share_mean"] == pytest.approx((0.1 + 0.3 + 0.8 + 0.9) / 4)
    assert s["denied_share"] == pytest.approx(1 - 41 / 80)
    assert s["dr_success"] == pytest.approx((0.9 + 0.6 + 0.1) / 3)
    got = [(b["episodes"], b["successes"], b["dr_success"]) for b in s["bins"]]
    assert got == [(1, 1, 0.9), (1, 1, 0.6), (0, 0, None), (2, 1, 0.1)]
    assert s["corr_inside_dr"] < -0.9              # the longer the jammer is inside, the less data
    md = causes.markdown([{"label": "x vs y", "episodes_flown": 4, "missing": [], **s},
                          {"label": "z vs J9", "missing": ["no policy z"]}])
    assert "| x vs y | 75.0 | 53.3 |" in md and "not flown: no policy z" in md


@pytest.mark.skipif(not all(p.is_file() for p in NEEDED), reason="needs the committed vd2 and J2")
def test_flight_is_the_tables_flight() -> None:
    """The recorded flight of pi^Vd_2 against J2 gives, episode for episode, the outcomes the tables' evaluation
    gives (same world, policy and jammer), and its counts are consistent."""
    from uavjam_rl.defence import evaluate_vs_jammer
    from uavjam_rl.env import outcome_arrays
    from uavjam_rl.evaluate import load_policy, network_policy
    from tools.paper import report as rp

    jammers = pi.committed_jammers([pi.tables()["9"]])
    got = pi.resolve(pi.Pair("pid2", "J2", bold=True), "torch", jammers)
    assert not isinstance(got, list)
    n = 12
    eps = causes.fly(got, 1000, n, r0_m=15.3, denial_m=29.9)
    net, _ = load_policy(rp.policy_path("vd2"))
    rows, _ = evaluate_vs_jammer(n, 1000, got.config, got.jammer, network_policy(net), 64, got.scenario)
    o = outcome_arrays(rows)
    assert [e["episode"] for e in eps] == list(range(n))
    assert [e["success"] for e in eps] == o["success"].tolist()
    assert np.allclose([e["dr"] for e in eps], o["collected"] / o["total"])
    assert [e["steps"] for e in eps] == o["steps"].tolist()
    for e in eps:
        assert 0 <= e["flowed"] <= e["opportunities"] < e["steps"] and 0 <= e["inside"] <= e["steps"]
    assert sum(e["dr"] for e in eps) > 0 and sum(e["flowed"] for e in eps) > 0
    assert sum(e["inside"] for e in eps) > 0      # J2 comes within its denial distance of pi^Vd_2
