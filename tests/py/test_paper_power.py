"""tools.paper.power on tiny inputs: Table V rows on 20 episodes, radii, Fig. 9 from synthetic logs, report markers."""
from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from tools.paper import ground as pg
from tools.paper import power as pp
from tools.paper import report as rp

POLICIES = Path(__file__).resolve().parents[2] / "training" / "policies"


def _have_policies(power: str) -> bool:
    return all((POLICIES / f"{d}_{power}_d100" / "policy.pt").is_file() for d in ("none", "hst"))


@pytest.mark.skipif(not _have_policies("p18"), reason="Table V policies not committed yet")
def test_table5_smoke(tmp_path: Path) -> None:
    assert pp.main(["--parts", "table5,radii", "--powers", "p18", "--episodes", "20", "--out", str(tmp_path)]) == 0
    rec = json.loads((tmp_path / "power" / "table5_p18.json").read_text())
    assert rec["episodes"] == 20 and rec["seed"] == 1000
    assert rec["scenario"]["path"] == "firmware_sim/world/scenario_node_power_p18.json"
    assert rec["sources"]["none"]["policy"] == "training/policies/none_p18_d100/policy.pt"
    assert rec["sources"]["hst"]["training_world_config"]["sinr_threshold"] == pytest.approx(3.9)
    powers = sorted({r["config"]["jammer_power_w"] for r in rec["results"] if r["config"]["jammer"] == "continuous"})
    assert powers == pytest.approx([1e-3, 2e-3])
    assert all(r["config"]["sinr_threshold"] == pytest.approx(3.5) and not r["config"]["vj_enabled"]
               for r in rec["results"])
    assert len(rec["results"]) == 9 and all(r["metrics"]["episodes"] == 20 for r in rec["results"])
    md = (tmp_path / "power_study.md").read_text()
    assert "| 10^-1.8 W | 2e-3 W | paper (\"Defense\") | 99 | 99.7 |" in md
    assert "Shape of the paper's Table V" in md and "Reliable-transmission radii" in md


def test_policy_of_another_scenario_is_refused() -> None:
    """The default-scenario policy must not be evaluated as if it had been trained at 10^-1.8 W."""
    p = pp.POWERS[0]
    row = pp.rows_for(p)[0]
    with pytest.raises(RuntimeError, match="trained on scenario"):
        pp.play(rp.Source("x", "x", "none"), row.config, p.scenario, 2, 1000)


def test_radii() -> None:
    f = pp.radii_facts()
    by = {s["key"]: s for s in f["settings"]}
    r0 = {k: pp._case(s, 0.0, None, f["threshold"]) for k, s in by.items()}
    assert r0["default"] == pytest.approx(15.3, abs=0.1)
    assert r0["default"] < r0["p18"] < r0["p16"]
    # the default attack matches itself; a stronger jammer shrinks the disc
    assert by["default"]["equivalent_jammer_w"] == pytest.approx(f["default_jammer_w"], rel=0.01)
    s = by["p18"]
    assert pp._case(s, 2e-3, 0.0, f["threshold"]) < pp._case(s, 1e-3, 0.0, f["threshold"]) < r0["p18"]


def _write(path: Path, rows: list[dict[str, float]]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def _fake_run(root: Path, algo: str, seed: int, reach_at: int | None, finished: bool = True) -> None:
    """Validation every 50k env steps (3125 updates); SR jumps to 0.97 at validation index reach_at."""
    d = root / f"fig9_{algo}_s{seed}"
    prog = [{"env_steps": 10_000 * i, "updates": 625 * i, "mean_return": -100.0 + 2.0 * i + seed, "wall_s": 10.0 * i}
            for i in range(1, 51)]
    val = [{"env_steps": 50_000 * i, "updates": 3125 * i, "wall_s": 50.0 * i,
            "sr": 0.97 if reach_at is not None and i >= reach_at else 0.5, "score": 0.1 * i} for i in range(1, 11)]
    _write(d / "progress.csv", prog)
    _write(d / "validation.csv", val)
    if finished:
        (d / "provenance.json").write_text(json.dumps({"env_steps": 500_000, "updates": 31_250, "wall_s": 500.0,
                                                       "stop_reason": "total_steps"}))


def test_fig9_synthetic(tmp_path: Path) -> None:
    logs, out = tmp_path / "logs", tmp_path / "results"
    reach = {"dqn": (2, 3, 2), "ddqn": (4, 4, None), "d3qn": (5, 6, 7)}
    for algo, r in reach.items():
        for seed, at in zip((1, 2, 3), r):
            _fake_run(logs, algo, seed, at, finished=not (algo == "d3qn" and seed == 3))
    assert pp.main(["--parts", "fig9", "--fig9-dir", str(logs), "--out", str(out)]) == 0
    rec = json.loads((out / "power" / "fig9.json").read_text())
    assert (out / "fig9_convergence.png").stat().st_size > 10_000
    a = rec["algos"]
    assert a["dqn"]["reached"] == 3 and a["dqn"]["mean_updates"] == pytest.approx(3125 * 7 / 3)
    assert a["ddqn"]["reached"] == 2 and a["d3qn"]["mean_updates"] == pytest.approx(3125 * 6)
    assert rec["ranking"]["order"] == ["dqn", "d3qn", "ddqn"] and not rec["ranking"]["d3qn_fastest"]
    assert rec["unfinished"] == ["fig9_d3qn_s3"]
    md = (out / "power_study.md").read_text()
    assert "To SR >= 95%, **D3QN is not the fastest: DQN is**" in md and "unfinished" in md
    # synthetic SR jumps 0.5 -> 0.97, so the lower targets are first reached at the same validation
    assert rec["ranking_secondary"]["0.9"]["order"] == ["dqn", "d3qn", "ddqn"]
    assert a["dqn"]["secondary"]["0.8"]["mean_updates"] == pytest.approx(3125 * 7 / 3)
    assert rec["runs"][0]["mean_validation_sr"] == pytest.approx((0.5 + 9 * 0.97) / 10)


def test_sections_are_kept(tmp_path: Path) -> None:
    (tmp_path / "ground").mkdir()
    (tmp_path / "ground_jamming.md").write_text("# old\n")
    pp.write_reports(tmp_path)
    pp.write_reports(tmp_path)
    text = (tmp_path / "ground_jamming.md").read_text()
    assert text.count(pp.BEGIN) == 1 and text.count(pp.END) == 1 and text.startswith("# old")
    pg.write_report(tmp_path)      # paper_ground rebuilds the file and keeps the power-study section
    text = (tmp_path / "ground_jamming.md").read_text()
    assert text.startswith("# Ground jamming") and text.count(pp.BEGIN) == 1
