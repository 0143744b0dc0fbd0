"""tools.paper.power on tiny inputs: Table V rows on 20 episodes, radii, Fig. 9 from synthetic logs, report markers."""
from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from tools.paper import ground as pg
from tools.paper import numbers
from tools.paper import power as pp
from tools.paper.report import pick
from tools.paper import report as rp

POLICIES = Path(__file__).resolve().parents[2] / "training" / "policies"

# Paper Table V, node power 10^-1.8 W, as printed in the paper's LaTeX source (lines 634-637), with the
# row and the policy of ours it is printed under: checks the report against the paper, not against our data.
TABLE5_P18 = [
    ("no jammer", "none", r"\multirow{4}{*}{$P^n=10^{-1.8}$}  & No-Jammer    & 99.8 & 100  & 126.09 \\ \cline{2-5}"),
    ("1e-3 W", "none", r"& $P^J= 10^{-3}$    & 91 & 96.8  & 31.8 \\ \cline{2-5}"),
    ("2e-3 W", "none", r"& $P^J= 2*10^{-3}$    & 85.4 & 93.3  & -1.21 \\ \cline{2-5}"),
    ("2e-3 W", "hst", r"& Defense &99  & 99.7  & 110.6 \\ \hline"),
]


def _have_policies(power: str) -> bool:
    return all((POLICIES / f"{d}_{power}_d200" / "policy.pt").is_file() for d in ("none", "hst"))


@pytest.mark.skipif(not _have_policies("p18"), reason="Table V policies not committed yet")
def test_table5_smoke(tmp_path: Path) -> None:
    assert pp.main(["--parts", "table5,radii", "--powers", "p18", "--episodes", "20", "--out", str(tmp_path)]) == 0
    rec = json.loads((tmp_path / "power" / "table5_p18.json").read_text())
    assert rec["episodes"] == 20 and rec["seed"] == 1000
    assert rec["scenario"]["path"] == "firmware_sim/world/scenario_node_power_p18_d200.json"
    assert rec["sources"]["none"]["policy"] == "training/policies/none_p18_d200/policy.pt"
    assert rec["deadline_s"] == pytest.approx(200.0)
    assert rec["sources"]["hst"]["training_world_config"]["sinr_threshold"] == pytest.approx(3.9)
    powers = sorted({r["config"]["jammer_power_w"] for r in rec["results"] if r["config"]["jammer"] == "continuous"})
    assert powers == pytest.approx([1e-3, 2e-3])
    assert all(r["config"]["sinr_threshold"] == pytest.approx(3.5) and not r["config"]["vj_enabled"]
               for r in rec["results"])
    assert len(rec["results"]) == 15 and all(r["metrics"]["episodes"] == 20 for r in rec["results"])
    md = (tmp_path / "power_study.md").read_text()
    assert "Shape of the paper's Table V" in md and "Reliable-transmission radii" in md
    text = md.splitlines()
    head = text.index(next(ln for ln in text if ln.startswith("| node power | jammer at (0, 0) | who |")))
    end = text.index("", head)
    lines = text[head + 2:end]                  # the rows of the Table V table
    cells = [[c.strip() for c in ln.strip("|").split("|")] for ln in lines]
    paper = [(i, c) for i, c in enumerate(cells) if c[2].startswith("paper")]
    assert len(paper) == len(TABLE5_P18) and len(cells) == 15 + len(TABLE5_P18)
    for (i, c), (row, who, tex) in zip(paper, TABLE5_P18):
        above = cells[i - 1]                    # the paper's line sits under our row of the same jammer and policy
        assert c[1] == above[1] == row and above[2] == rec["sources"][who]["label"]
        sr, dr, reward = numbers.tex_cells(tex)
        assert c[3:] == [f"{sr:g}", f"{dr:g}", "-", "-", "-", "-", f"{reward:g}"]  # no DR (all episodes), TR, CR, NR printed
        ours = [float(x.split()[0]) for x in above[3:5]]   # our SR and DR point estimates are in the row above
        assert all(0.0 <= v <= 100.0 for v in ours)


def test_table5_c_path_beside_pytorch(tmp_path: Path) -> None:
    """PARTS=table5c flies both policies of a node power through libuavjam's uavjam_step (their committed
    headers) on the same episodes; the report compares every SR and DR with PyTorch's."""
    assert pp.main(["--parts", "table5,table5c", "--powers", "p16", "--episodes", "40", "--out", str(tmp_path)]) == 0
    c = json.loads((tmp_path / "power" / "table5_p16_c.json").read_text())
    t = json.loads((tmp_path / "power" / "table5_p16.json").read_text())
    assert c["engine"] == "c" and c["table"] == "5_p16_c" and set(c["sources"]) == {"none", "hst"}
    assert len(c["results"]) == 6
    for k in ("none", "hst"):
        src = c["sources"][k]
        assert src["engine"] == "c" and src["header"] == f"libuavjam/policies/{k}_p16_d200.h" and src["header_sha256"]
    md = (tmp_path / "power_study.md").read_text()
    assert "Table V through the C fixed-point path" in md
    worst = max(abs(100 * (pick(c, row, k)["metrics"][m]["value"] - pick(t, row, k)["metrics"][m]["value"]))
                for row in t["rows"] for k in ("none", "hst") for m in ("sr", "dr")
                if pick(t, row, k)["metrics"][m]["value"] is not None)
    assert f"Largest difference: {worst:.1f} points" in md
    for r in c["results"]:                      # the pairing with PyTorch accounts for the SR difference
        pr, t_sr = r["paired_with_torch"], pick(t, r["row"], r["source"])["metrics"]["sr"]["value"]
        assert pr["episodes"] == 40 and 0 <= pr["same_trajectory"] <= 40
        assert (pr["c_only_success"] - pr["torch_only_success"]) / 40 == pytest.approx(r["metrics"]["sr"]["value"] - t_sr)


def test_c_path_markdown_known_answer() -> None:
    def rec(sr: float, dr: float | None) -> dict:
        m = {"sr": {"value": sr}, "dr": {"value": dr}}
        return {"power": "p18", "label": "10^-1.8 W", "episodes": 10, "seed": 1000, "rows": ["no jammer"],
                "results": [{"source": k, "row": "no jammer", "metrics": m} for k in ("none", "hst")]}
    md, worst = pp.c_path_markdown([rec(0.990, 1.0)], {"p18": rec(0.984, 0.999)})
    assert worst == pytest.approx(0.6) and "it misses the bar" in md and "| -0.6 |" in md
    md, worst = pp.c_path_markdown([rec(0.99, None)], {"p18": rec(0.99, None)})
    assert worst == pytest.approx(0.0) and "it meets the bar" in md
    assert pp.c_path_markdown([rec(0.99, 1.0)], {}) == ("", None)


def test_policy_of_another_scenario_is_refused() -> None:
    """The default-scenario policy must not be evaluated as if it had been trained at 10^-1.8 W."""
    p = pp.POWERS[0]
    row = pp.rows_for(p)[0]
    with pytest.raises(RuntimeError, match="trained on scenario"):
        pp.play(rp.Source("x", "x", "none_d200"), row.config, p.scenario, 2, 1000)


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


def _fake_run(root: Path, algo: str, seed: int, reach_at: int | None, finished: bool = True, suffix: str = "") -> None:
    """Validation every 50k env steps (3125 updates); SR jumps to 0.97 at validation index reach_at.
    Training returns rise linearly, 40 apart per algorithm (so the curves do not hide each other).
    suffix: "-<address>" lays the run out as the matrix store does."""
    d = root / f"fig9_{algo}_s{seed}{suffix}"
    up = 40.0 * ("dqn", "ddqn", "d3qn").index(algo)
    prog = [{"env_steps": 10_000 * i, "updates": 625 * i, "mean_return": -100.0 + 2.0 * i + seed + up,
             "wall_s": 10.0 * i} for i in range(1, 51)]
    val = [{"env_steps": 50_000 * i, "updates": 3125 * i, "wall_s": 50.0 * i,
            "sr": 0.97 if reach_at is not None and i >= reach_at else 0.5, "score": 0.1 * i} for i in range(1, 11)]
    _write(d / "progress.csv", prog)
    _write(d / "validation.csv", val)
    if finished:
        (d / "provenance.json").write_text(json.dumps({"env_steps": 500_000, "updates": 31_250, "wall_s": 500.0,
                                                       "stop_reason": "total_steps"}))


FIG9_COLOURS = {"dqn": (0x1F, 0x77, 0xB4), "ddqn": (0xFF, 0x7F, 0x0E), "d3qn": (0x2C, 0xA0, 0x2C)}  # C0, C1, C2


def _png(path: Path) -> np.ndarray:
    from PIL import Image
    with Image.open(path) as im:
        assert im.format == "PNG" and im.size == (1440, 432)       # figsize 16 x 4.8 in at 90 dpi
        return np.asarray(im.convert("RGB"), dtype=np.int16)


def _colour_pixels(img: np.ndarray, rgb: tuple[int, int, int]) -> int:
    return int((np.abs(img - np.array(rgb)).sum(axis=2) < 40).sum())


def test_fig9_synthetic(tmp_path: Path) -> None:
    logs, out = tmp_path / "logs", tmp_path / "results"
    reach = {"dqn": (2, 3, 2), "ddqn": (4, 4, None), "d3qn": (5, 6, 7)}
    for algo, r in reach.items():
        for seed, at in zip((1, 2, 3), r):
            _fake_run(logs, algo, seed, at, finished=not (algo == "d3qn" and seed == 3),
                      suffix="-0123456789abcdef" if seed == 2 else "")   # seed 2 as a matrix store entry
    assert pp.main(["--parts", "fig9", "--fig9-dir", str(logs), "--out", str(out)]) == 0
    rec = json.loads((out / "power" / "fig9.json").read_text())
    img = _png(out / "fig9_convergence.png")
    for algo, rgb in FIG9_COLOURS.items():      # every algorithm drawn in each of the three panels
        got = [_colour_pixels(img[:, k * 480:(k + 1) * 480], rgb) for k in range(3)]
        assert got[0] > 300 and got[1] > 300 and got[2] > 60, (algo, got)   # a legend entry alone is ~40
    a = rec["algos"]
    assert a["dqn"]["reached"] == 3 and a["dqn"]["mean_updates"] == pytest.approx(3125 * 7 / 3)
    assert a["ddqn"]["reached"] == 2 and a["d3qn"]["mean_updates"] == pytest.approx(3125 * 6)
    assert rec["ranking"]["order"] == ["dqn", "d3qn", "ddqn"] and not rec["ranking"]["d3qn_fastest"]
    assert rec["unfinished"] == ["fig9_d3qn_s3"]
    assert rec["folders"]["fig9_dqn_s2"] == "fig9_dqn_s2-0123456789abcdef" and rec["folders"]["fig9_dqn_s1"] == "fig9_dqn_s1"
    md = (out / "power_study.md").read_text()
    assert "To SR >= 95%, **D3QN is not the fastest: DQN is**" in md and "unfinished" in md
    # synthetic SR jumps 0.5 -> 0.97, so the lower targets are first reached at the same validation
    assert rec["ranking_secondary"]["0.9"]["order"] == ["dqn", "d3qn", "ddqn"]
    assert a["dqn"]["secondary"]["0.8"]["mean_updates"] == pytest.approx(3125 * 7 / 3)
    assert rec["runs"][0]["mean_validation_sr"] == pytest.approx((0.5 + 9 * 0.97) / 10)
    # statistics over seeds: DQN's three runs' mean validation SR, mean and IQM (3 seeds: equal)
    mv = [100 * r["mean_validation_sr"] for r in rec["runs"] if r["algo"] == "dqn"]
    row = next(line for line in md.splitlines() if line.startswith("| DQN | 3 |") and "±" in line)
    assert f"{np.mean(mv):.1f} ± {np.std(mv, ddof=1):.1f} [{min(mv):.1f}, {max(mv):.1f}] | {np.mean(mv):.1f} [" in row
    # other logs draw another figure: DDQN's runs removed, its colour is gone and the rest moves
    for seed in (1, 2, 3):
        for f in next(logs.glob(f"fig9_ddqn_s{seed}*")).iterdir():
            f.unlink()
    assert pp.main(["--parts", "fig9", "--fig9-dir", str(logs), "--out", str(out)]) == 0
    img2 = _png(out / "fig9_convergence.png")
    assert _colour_pixels(img2, FIG9_COLOURS["ddqn"]) < 50 <= _colour_pixels(img2, FIG9_COLOURS["d3qn"])
    assert np.abs(img2 - img).sum(axis=2).astype(bool).mean() > 0.01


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
