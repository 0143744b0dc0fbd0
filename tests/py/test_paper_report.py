"""tools.paper.report (the shared table framework) and tools.paper.numbers (the paper's printed numbers as data).

The paper-number checks compare the data file with rows of the paper's LaTeX source quoted verbatim
below (copied from the paper's tables, with their line numbers in its source), parsed by a separate
path (numbers.tex_cells), so a mistyped number in tools/paper/paper_numbers.json fails here.
"""
from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tools.paper import ground as pg
from tools.paper import numbers
from tools.paper import report as rp
from uavjam_rl.world import DEFAULT_SCENARIO, INFO_DTYPE, JammerKind, WorldConfig

# (table, group, row, line in the paper's LaTeX source, the line as printed there)
PAPER_LINES = [
    ("II", None, "(0, 0)", 577, r"			$\pvec^J$=(0,0)     & 84.8   & 98.1 & 85.3 & 0.5 & 18.66   \\ \hline"),
    ("II", None, "no jammer", 576, r"			\begin{tabular}[c]{@{}c@{}}No-\\Jammer\end{tabular} & 99.4   & 100  "
                                   r"& 100  & 0.6 & 81.9  \\ \hline"),
    ("III", None, "(-20, -10)", 600, r"			(-20,-10)                  &98.7 &99.8 &99.1 &0.4 &66.8  \\ \hline"),
    ("IV", None, "(20, 20)", 617, r"			(20,20)                    &98.2 &99.8 &98.5 &0.3 &49.49\\ \hline"),
    ("V", "p18", "2e-3 W", 636, r"			& $P^J= 2*10^{-3}$    & 85.4 & 93.3  & -1.21 \\ \cline{2-5}"),
    ("V", "p16", "defence", 641, r"			& Defense & 98.6 &  99.8 & 106.3\\ \hline \hline"),
    ("VI", "defence", "periodic 1e-3/2.5 W, 50 s/min", 708,
     r"			& $P^J= \frac{10^{-3}}{2.5}$ & 99.1 & 100  & 99.8  & 63.151 \\ \hline \hline"),
    ("VI", "attack", "periodic 1e-3/2 W, 40 s/min", 705,
     r"			\multirow{2}{*}{Attack}  & $P^J= \frac{10^{-3}}{2}$    & 99.1 & 99.3 & 99.5 & 72.355 \\ \cline{2-6}"),
    ("IX", "pid2", "J2", 778,
     r"		& \textbf{J2} &\textbf{94.8} &\textbf{71.5} &\textbf{95.4} &\textbf{0.6}        \\ \cline{2-6}"),
]


# ---------------------------------------------------------------- paper numbers
@pytest.mark.parametrize("table,group,row,line,tex", PAPER_LINES)
def test_paper_numbers_match_the_papers_source(table: str, group: str | None, row: str, line: int, tex: str) -> None:
    nums = numbers.load()
    r = next(x for x in nums.tables[table].rows if x.row == row and x.group == group)
    assert r.line == line
    assert [r.values[c] for c in nums.tables[table].columns if c in r.values] == numbers.tex_cells(tex)


def test_paper_numbers_round_trip(tmp_path: Path) -> None:
    doc = json.loads(numbers.DATA.read_text())
    nums = numbers.from_dict(doc)
    assert set(nums.tables) == {"II", "III", "IV", "V", "VI", "VII", "VIII", "IX"}
    assert sum(len(r.values) for t in nums.tables.values() for r in t.rows) == 198
    # write the loaded numbers back in the file's form: the same document, so nothing is lost or reordered
    back = {"paper": nums.paper, "tables": {k: {"label": t.label, "caption": t.caption, "columns": list(t.columns),
                                                 "rows": [{"row": r.row, "group": r.group, "printed": r.printed,
                                                           "line": r.line, "values": [r.values.get(c) for c in t.columns],
                                                           **({"repeats": r.repeats} if r.repeats else {})}
                                                          for r in t.rows]} for k, t in nums.tables.items()}}
    for k, t in doc["tables"].items():
        assert back["tables"][k]["rows"] == t["rows"] and back["tables"][k]["columns"] == t["columns"]
    p = tmp_path / "n.json"
    p.write_text(json.dumps(back))
    assert numbers.load(p) == numbers.from_dict(back)
    # Table VI prints no CR; its Defense rows are a group of their own
    assert nums.row("VI", "no jammer") == {"sr": 99.4, "dr": 100.0, "tr": 100.0, "reward": 81.904}
    assert nums.value("VI", "periodic 1e-3/2 W, 40 s/min", "reward", "defence") == 74.269
    assert nums.row("VI", "periodic 1e-3/2 W, 40 s/min") is None
    with pytest.raises(KeyError):
        nums.value("VI", "no jammer", "cr")


def test_paper_numbers_are_checked(tmp_path: Path) -> None:
    doc = json.loads(numbers.DATA.read_text())
    doc["tables"]["II"]["rows"][1]["values"].pop()
    with pytest.raises(numbers.PaperNumbersError, match="4 values for 5 columns"):
        numbers.from_dict(doc)


def test_check_tex_finds_a_changed_number() -> None:
    """check_tex against a small LaTeX source holding Table II: all agree, then one value changed, one row moved."""
    two = numbers.PaperNumbers("p", {"II": numbers.load().tables["II"]})
    rows = [t for tab, _g, _r, _l, t in PAPER_LINES if tab == "II"]
    src = ["x"] * 580
    src[570] = r"\label{Table:fixed_jammer_attack}"
    src[575], src[576] = rows[1], rows[0]                        # lines 576 and 577
    src[577:581] = [r"(20,20) & 95.1 & 98.7 & 96 & 0.9 & 41.89 \\", r"(-20,30) & 97.2 & 99.2 & 97.7 & 0.5 & 53.44 \\",
                    r"(-20,-10) & 90.8 & 99.8 & 91.2 & 0.4 & 7.61 \\", r"(10,-10) & 87.2 & 96.1 & 87.8 & 0.6 & 24.83 \\"]
    src.append(r"\end{tabular}")
    assert numbers.check_tex(two, "\n".join(src)) == []
    src[576] = src[576].replace("85.3", "85.4")
    bad = numbers.check_tex(two, "\n".join(src))
    assert len(bad) == 1 and "(0, 0)" in bad[0] and "85.4" in bad[0]
    src.insert(0, "moved")
    assert len(numbers.check_tex(two, "\n".join(src))) == 6


# ---------------------------------------------------------------- markdown
def _m(value: float, lo: float, hi: float, n: int = 10) -> dict[str, float]:
    return {"value": value, "lo": lo, "hi": hi, "n": n}


def _metrics(sr: float) -> dict[str, Any]:
    return {"sr": _m(sr, sr - 0.05, sr + 0.05), "dr": _m(0.99, 0.98, 1.0), "dr_all": _m(0.97, 0.96, 0.98),
            "tr": _m(sr, sr - 0.05, sr + 0.05),
            "cr": _m(0.0, 0.0, 0.03), "nr": _m(math.nan, math.nan, math.nan, 0), "reward": _m(50.25, 40.0, 60.5)}


def _record() -> dict[str, Any]:
    res = [{"row": r, "source": s, "metrics": _metrics(sr)}
           for (r, s, sr) in (("no jammer", "a", 0.9), ("no jammer", "b", 0.8), ("(0, 0)", "a", 0.7), ("(0, 0)", "b", 0.6))]
    return {"table": "t", "rows": ["no jammer", "(0, 0)"], "results": res,
            "sources": {"a": {"key": "a", "label": "policy A"}, "b": {"key": "b", "label": "policy B"}}}


def test_markdown_table_exact() -> None:
    def paper(row: str, key: str) -> tuple[str, dict[str, float]] | None:
        return ("paper", {"sr": 84.8, "dr": 100.0, "reward": -1.21}) if (row, key) == ("(0, 0)", "a") else None

    want = """\
| jammer | who | SR % | DR % | reward |
| --- | --- | --- | --- | --- |
| no jammer | policy A | 90.0 [85.0, 95.0] | 99.0 [98.0, 100.0] | 50.2 [40.0, 60.5] |
| no jammer | policy B | 80.0 [75.0, 85.0] | 99.0 [98.0, 100.0] | 50.2 [40.0, 60.5] |
| (0, 0) | policy A | 70.0 [65.0, 75.0] | 99.0 [98.0, 100.0] | 50.2 [40.0, 60.5] |
| (0, 0) | paper | 84.8 | 100 | -1.21 |
| (0, 0) | policy B | 60.0 [55.0, 65.0] | 99.0 [98.0, 100.0] | 50.2 [40.0, 60.5] |
"""
    cols = [c for c in rp.COLUMNS if c.key in ("sr", "dr", "reward")]
    assert rp.markdown_table(_record(), paper, cols) == want
    # a metric with no episodes (n = 0) and a missing paper value both print '-'
    nr = [c for c in rp.COLUMNS if c.key in ("nr", "tr")]
    assert rp.markdown_table(_record(), paper, nr).splitlines()[5] == "| (0, 0) | paper | - | - |"


def test_ground_table_puts_the_papers_row_under_each_policy() -> None:
    """Table VI: the attack row under the no-defence policy, the "Defense" row under VJ and HST, none under the pilot."""
    row = "periodic 1e-3/2.5 W, 50 s/min"
    rec = {"table": "6", "rows": [row], "sources": {k: {"label": k} for k in ("none", "vj", "hst", "pilot")},
           "results": [{"row": row, "source": k, "metrics": _metrics(0.5)} for k in ("none", "vj", "hst", "pilot")]}
    lines = pg.markdown_table(rec).splitlines()[2:]
    assert [ln.split(" | ")[1] for ln in lines] == ["none", "paper", "vj", "paper (\"Defense\", which one unstated)",
                                                   "hst", "paper (\"Defense\", which one unstated)", "pilot"]
    defence = numbers.tex_cells(PAPER_LINES[6][4])   # SR, DR, TR, reward of the paper's Defense row
    cells = [c.strip() for c in lines[3].strip("|").split("|")][2:]
    # SR, DR, DR (all episodes: the paper prints none), TR, CR, NR, reward
    assert cells == [f"{defence[0]:g}", f"{defence[1]:g}", "-", f"{defence[2]:g}", "-", "-", f"{defence[3]:g}"]


def test_causes_table_exact() -> None:
    c = {"success": 0.5, "collision": 0.125, "late_arrival": 0.25, "no_arrival": 0.125, "success_full_data": 0.375,
         "success_incomplete_data": 0.125, "mean_arrival_s": 88.04}
    rec = {"table": "2", "rows": ["no jammer"], "sources": {"a": {"label": "A"}},
           "results": [{"row": "no jammer", "source": "a", "causes": c}]}
    assert rp.causes_table([rec]).splitlines()[2] == "| 2 | A | no jammer | 50.0 | 12.5 | 25.0 | 12.5 | 37.5 | 12.5 | 88.0 |"


def test_marked_sections() -> None:
    b, e = "<!-- s:begin -->", "<!-- s:end -->"
    sec = f"{b}\nnew\n{e}\n"
    assert rp.replace_section("# head\n", b, e, sec) == f"# head\n\n{sec}"
    text = f"# head\n\n{b}\nold\n{e}\ntail\n"
    assert rp.replace_section(text, b, e, sec) == f"# head\n\n{sec}tail\n"
    assert rp.kept_section(text, b, e) == f"{b}\nold\n{e}\n" and rp.kept_section("# head\n", b, e) is None


def test_read_notes(tmp_path: Path) -> None:
    p = tmp_path / "notes.md"
    p.write_text("first part\n<!-- notes: 3 -->\nthird\n<!-- notes: empty -->\n\n")
    assert rp.read_notes(p) == {"2": "first part", "3": "third"}
    assert rp.read_notes(tmp_path / "none.md") == {}


# ---------------------------------------------------------------- evaluation
def _episodes(n: int, ok: int, collided: int) -> np.ndarray:
    info = np.zeros(n, INFO_DTYPE)
    info["arrived"] = 1
    info["on_time"][:ok + collided] = 1
    info["n_collisions"][ok:ok + collided] = 1
    info["total"], info["collected"], info["ret"], info["t_s"] = 10.0, 10.0, 5.0, 90.0
    return info


def test_evaluate_rows_reuses_by_key() -> None:
    base = WorldConfig.from_scenario(DEFAULT_SCENARIO, deadline_s=100.0, vj_enabled=False)
    rows = [rp.Row("no jammer", base), rp.Row("(0, 0)", replace(base, jammer=JammerKind.CONTINUOUS))]
    srcs = [rp.Source("p", "pilot", None, "pilot")]
    calls: list[str] = []

    def play(src: rp.Source, row: rp.Row, n: int) -> np.ndarray:
        calls.append(row.label)
        return _episodes(n, ok=2, collided=1) if row.label == "(0, 0)" else _episodes(n, ok=4, collided=0)

    cache: dict[rp.CacheKey, dict[str, Any]] = {}
    first = rp.evaluate_rows(srcs, rows, 4, play, cache)
    assert calls == ["no jammer", "(0, 0)"] and len(cache) == 2
    assert [r["metrics"]["sr"]["value"] for r in first] == [1.0, 0.5]
    assert first[1]["causes"]["collision"] == 0.25 and first[1]["config"]["jammer"] == "continuous"
    again = rp.evaluate_rows(srcs, rows, 4, play, cache)
    assert calls == ["no jammer", "(0, 0)"] and again == first          # reused, not played again
    rp.evaluate_rows(srcs, rows, 5, play, cache)                        # other episodes: another key
    assert calls[2:] == ["no jammer", "(0, 0)"]


def test_earlier_results_need_the_same_policy_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(rp, "POLICY_DIR", tmp_path / "policies")
    pol = tmp_path / "policies" / "x" / "policy.pt"
    pol.parent.mkdir(parents=True)
    pol.write_bytes(b"weights 1")
    src = rp.Source("x", "policy X", "x")
    cfg = rp.config_record(WorldConfig.from_scenario(DEFAULT_SCENARIO))
    rec = {"seed": 1000, "episodes": 8, "git": {"commit": "abc"}, "sources": {"x": rp.source_record(src)},
           "world_lib": rp.world_lib_record(),
           "results": [{"row": "r", "source": "x", "config": cfg, "metrics": {"sr": 1, "dr_all": 1}, "causes": {},
                       "wall_s": 2.0}]}
    f = tmp_path / "table9.json"
    f.write_text(json.dumps(rec))
    got = rp.earlier_results([f], 1000, [src])
    assert list(got) == [rp.cache_key(src, cfg, 8)] and got[rp.cache_key(src, cfg, 8)]["reused_from"]["git"] == "abc"
    assert rp.earlier_results([f], 1001, [src]) == {}                  # another seed
    old = tmp_path / "table7.json"                                     # recorded before the DR (all episodes) column
    old.write_text(json.dumps({**rec, "results": [{**rec["results"][0], "metrics": {"sr": 1}}]}))
    assert rp.earlier_results([old], 1000, [src]) == {}
    other = tmp_path / "table8.json"                                   # recorded with another world library build
    other.write_text(json.dumps({**rec, "world_lib": {"path": "x.so", "sha256": "0" * 64}}))
    assert rp.earlier_results([other], 1000, [src]) == {}
    pol.write_bytes(b"weights 2")                                      # the policy changed: its sha256 differs
    assert rp.earlier_results([f], 1000, [src]) == {}


# ---------------------------------------------------------------- scenario facts
def test_scenario_facts_come_from_the_file(tmp_path: Path) -> None:
    doc = json.loads(Path(DEFAULT_SCENARIO).read_text())
    f = rp.scenario_facts(DEFAULT_SCENARIO)
    assert f.test_positions_m == tuple(tuple(p) for p in doc["jammers"]["ground_positions_test_m"])
    assert f.sinr_threshold_train_hst == doc["channel"]["sinr_threshold_train_hst"]
    doc["jammers"]["ground_positions_test_m"] = [[1.0, 2.0], [-3.0, 4.5]]
    doc["channel"]["sinr_threshold_train_hst"] = 4.2
    p = tmp_path / "scn.json"
    p.write_text(json.dumps(doc))
    g = rp.scenario_facts(p)
    assert g.test_positions_m == ((1.0, 2.0), (-3.0, 4.5)) and g.sinr_threshold_train_hst == 4.2
    rows = pg.continuous_rows(WorldConfig.from_scenario(p), g.test_positions_m)
    assert [r.label for r in rows] == ["no jammer", "(1, 2)", "(-3, 4.5)"]
    assert rows[2].config.jammer_pos == (-3.0, 4.5)
