"""tools/paper/intelligent_figs.py: the trajectory figure, Figs. 8 and 10 and the jammer's denial distance, from the
committed policies and training logs (about 15 s)."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from tools.paper import intelligent as pi
from tools.paper import intelligent_figs as figs
from uavjam_rl.world import REPO_ROOT

NEEDED = [REPO_ROOT / "training/policies" / n / "policy.pt" for n in ("none_d200", "vd2", "vd2_a1")] + \
    [REPO_ROOT / "training/policies/j2/j2.ujpb"] + [c.folder / "progress.csv" for c in figs.FIG10]


@pytest.mark.skipif(not all(p.is_file() for p in NEEDED), reason="needs the committed vd2, vd2_a1, J2 and Fig. 10 logs")
def test_figures_from_the_committed_files(tmp_path: Path) -> None:
    assert figs.main(["--out", str(tmp_path), "--cause-episodes", "8"]) == 0
    rec = json.loads((tmp_path / pi.SUBDIR / figs.FIGURES_JSON).read_text())
    assert [r["algo"] for r in rec["fig10"]["runs"]] == ["dqn", "ddqn", "d3qn"]
    assert [r["assumption"] for r in rec["fig8"]["runs"]] == [1, 2]
    for k in ("fig8", "fig10"):
        assert rec[k]["missing"] == [] and (tmp_path / rec[k]["file"]).stat().st_size > 10_000
        assert all(r["final_training_reward"] is not None and r["env_steps"] == 800_000 for r in rec[k]["runs"])
    chk = rec["fig8"]["check"]
    assert chk["within_10pct"] == (chk["a2"] >= chk["a1"] - 0.1 * abs(chk["a1"]))
    drawn = [t for t in rec["trajectories"] if not t["missing"]]
    assert [t["label"] for t in drawn] == ["pi^V_2, no jammer", "pi^V_2 vs J2", "pi^Vd_2 vs J2"]
    assert drawn[0]["jammer_min_horizontal_distance_m"] is None
    assert all(t["jammer_min_horizontal_distance_m"] >= 0.0 and (tmp_path / t["file"]).is_file() for t in drawn[1:])
    strong, weak = rec["denial"]
    assert strong["power_w"] > weak["power_w"] and strong["denial_distance_m"] > weak["denial_distance_m"] > 0.0
    assert strong["radius_at_0_m"] < 0 and weak["radius_at_25_m"] > 0   # the weak jammer 25 m away leaves a disc
    flown = [c for c in rec["causes"] if not c["missing"]]
    assert {"pi^Vd_2 vs J2", "pi^Vd_4 vs J4"} <= {c["label"] for c in flown}
    assert all(c["episodes"] == 8 and 0.0 <= c["inside_share_mean"] <= 1.0 for c in flown)
    md = figs.figures_markdown(rec)
    assert "Fig. 8:" in md and "Fig. 10:" in md and "no node's link is reliable" in md and "per-episode causes" in md


def test_assumption_check_reads_higher_as_better() -> None:
    runs = lambda a1, a2: {"missing": [], "runs": [{"final_training_reward": a1}, {"final_training_reward": a2}]}  # noqa: E731
    assert figs.assumption_check(runs(-40.0, -15.0))["within_10pct"]          # assumption-2 ended higher
    assert figs.assumption_check(runs(-40.0, -43.0))["within_10pct"]          # 7.5% lower
    assert not figs.assumption_check(runs(-40.0, -45.0))["within_10pct"]      # 12.5% lower
    assert not figs.assumption_check(runs(50.0, 40.0))["within_10pct"]
    assert figs.assumption_check({"missing": ["x"]}) is None
