"""tools.paper.intelligent (paper Tables VII, VIII, IX) on a smoke jammer and a smoke defence, 8 episodes a row.

A tiny jammer is trained against none_d100 (uavjam_rl.train_jammer, a (32, 16) net, 3000 env steps) and exported
to a blob (uavjam_rl.export --blob), a tiny pi^Vd is trained against that blob (uavjam_rl.train --defence ijdef),
and both are laid out in a temporary policy dir as the committed folders j1/ and vd1/ beside the committed
none_d100 and none_d200. Checked: each row pairs the right policy with the right jammer in the right world, the
metrics are rates, the records are portable, the rows whose policy or jammer is absent are listed (and the
report says so, one line each), a rerun takes the recorded evaluations, the report prints the paper's numbers
and merges the notes, a blob without its provenance.json or with another target stops the run."""
from __future__ import annotations

import json
import re
import shutil
from pathlib import Path
from typing import Any, Iterator

import pytest

from tools.paper import intelligent as pi
from tools.paper import report as rp
from uavjam_rl import export, train, train_jammer
from uavjam_rl.provenance import sha256_file
from uavjam_rl.world import REPO_ROOT, policy_names

POLICIES = REPO_ROOT / "training" / "policies"
ABSOLUTE = re.compile(r'"/(work|root|home|tmp|usr|opt|var)/')   # as tests/py/test_records.py
JAMMER_SMOKE = ["--total-steps", "3000", "--n-envs", "8", "--batch-size", "64", "--learning-starts", "500",
                "--log-every", "1500", "--eval-every", "0", "--eval-episodes", "8", "--seed", "5",
                "--hidden", "32", "16", "--no-progress"]
DEFENCE_SMOKE = ["--total-steps", "1024", "--n-envs", "16", "--learning-starts", "256", "--batch-size", "32",
                 "--hidden", "32", "32", "--log-every", "512", "--eval-every", "512", "--eval-episodes", "16",
                 "--checkpoint-every", "0", "--seed", "3", "--no-progress"]
EPISODES = ["--episodes", "8"]


@pytest.fixture(autouse=True)
def _keep_policy_dir() -> Iterator[None]:
    """main() sets report.POLICY_DIR (--policy-dir); the other paper tests expect the committed one. (The module
    fixtures run main() before this fixture starts, so it restores the committed folder, not what it found.)"""
    yield
    rp.set_policy_dir(REPO_ROOT / "training" / "policies")


@pytest.fixture(scope="module")
def policy_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """none_d100 and none_d200 (links to the committed folders), j1 (smoke jammer against none_d100: policy.pt,
    j1.ujpb, provenance.json) and vd1 (smoke pi^Vd against that blob); nothing else (about 20 s)."""
    if shutil.which("gcc") is None and shutil.which("cc") is None:
        pytest.skip("needs a C compiler (export --blob)")
    if not (REPO_ROOT / "build" / "release" / "libuavjam.a").is_file():
        pytest.skip("needs build/release/libuavjam.a (make)")
    if not all((POLICIES / n / "policy.pt").is_file() for n in ("none_d100", "none_d200")):
        pytest.skip("needs the committed none_d100 and none_d200")
    work = tmp_path_factory.mktemp("intelligent")
    run = work / "runs" / "j1_s1"
    assert train_jammer.main([*JAMMER_SMOKE, "--out", str(run)]) == 0
    blob = run / "j1.ujpb"
    assert export.main(["--policy", str(run / "policy_best.pt"), "--name", "j1", "--out", str(run / "j1.h"),
                        "--blob", str(blob), "--calib-episodes", "4", "--calib-states", "500"]) == 0
    vd = work / "runs" / "vd1_s1"
    assert train.main([*DEFENCE_SMOKE, "--defence", "ijdef", "--uav-jammer", str(blob), "--out", str(vd)]) == 0
    pol = work / "policies"
    pol.mkdir()
    for name in ("none_d100", "none_d200"):
        (pol / name).symlink_to(POLICIES / name, target_is_directory=True)
    (pol / "j1").mkdir()
    shutil.copy(run / "policy_best.pt", pol / "j1" / "policy.pt")
    shutil.copy(blob, pol / "j1" / "j1.ujpb")
    _commit_provenance(run / "provenance.json", pol / "j1" / "provenance.json", work)
    (pol / "j1" / "README.md").write_text("smoke jammer\n")
    (pol / "vd1").mkdir()
    shutil.copy(vd / "policy_best.pt", pol / "vd1" / "policy.pt")
    _commit_provenance(vd / "provenance.json", pol / "vd1" / "provenance.json", work)
    return pol


def _commit_provenance(src: Path, dst: Path, work: Path) -> None:
    """A run's provenance.json as committed: its paths relative (prov.portable does it for runs inside the
    repository; these ran in a tmp dir), as tests/py/test_records.py requires of committed records."""
    dst.write_text(src.read_text().replace(str(work) + "/", ""))


@pytest.fixture(scope="module")
def out(policy_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Tables 7, 8 and 9 on 8 episodes a row."""
    o = tmp_path_factory.mktemp("intelligent_out")
    assert pi.main([*EPISODES, "--out", str(o), "--policy-dir", str(policy_dir)]) == 0
    return o


def _rec(out: Path, key: str) -> dict[str, Any]:
    return json.loads((out / "intelligent" / f"table{key}.json").read_text())


def _pairs(rec: dict[str, Any], part: str) -> list[tuple[str, str | None]]:
    return [(r["source"], r["jammer"]) for r in rec[part]]


def _check_metrics(r: dict[str, Any]) -> None:
    m = r["metrics"]
    assert m["episodes"] == 8 and r["episodes"] == 8
    for k in ("sr", "tr", "cr", "nr", "dr_all"):
        assert 0.0 <= m[k]["value"] <= 1.0 and m[k]["lo"] <= m[k]["value"] <= m[k]["hi"], (k, m[k])
    assert m["dr"]["n"] == round(8 * m["sr"]["value"])      # DR over the successful episodes
    assert m["dr"]["n"] == 0 or 0.0 <= m["dr"]["value"] <= 1.0


def test_rows_pair_each_policy_with_its_jammer_in_its_world(out: Path, policy_dir: Path) -> None:
    t7, t8, t9 = (_rec(out, k) for k in "789")
    assert _pairs(t7, "results") == [("pi1", None), ("pi2", None)] and t7["missing"] == []
    w1, w2 = (r["world"] for r in t7["results"])
    assert (w1["scenario"]["path"], w1["uav_deadline_s"]) == ("firmware_sim/world/scenario_v1_d100.json", 100.0)
    assert (w2["scenario"]["path"], w2["uav_deadline_s"]) == ("firmware_sim/world/scenario_default.json", 200.0)
    assert all(r["config"]["jammer"] == "none" and not r["config"]["vj_enabled"] for r in t7["results"])

    assert _pairs(t8, "results") == [("pi1", "J1")]
    assert _pairs(t8, "missing") == [("pi1", "J3"), ("pi2", "J2"), ("pi2", "J4")]
    jm = json.loads((policy_dir / "j1" / "provenance.json").read_text())
    r = t8["results"][0]
    assert r["config"]["jammer"] == "uav" and r["config"]["jammer_agent"]
    assert r["world"]["scenario"]["path"] == "firmware_sim/world/scenario_default.json"  # v1 policy, default file
    w = r["world"]
    assert (w["uav_deadline_s"], w["jammer_deadline_s"], w["layout"]) == (100.0, 150.0, "base")
    assert r["world"]["jammer_power_w"] == pytest.approx(jm["world_config"]["jammer_power_w"], rel=1e-6)
    assert (r["world"]["assumption"], r["world"]["jammer_reward"]) == (2, False)
    j1 = t8["jammers"]["J1"]
    assert j1["sha256"] == sha256_file(policy_dir / "j1" / "j1.ujpb") == r["key"]["jammer_sha256"]
    assert j1["trained"]["target"] == "none_d100" and j1["blob"] == "<policy-dir>/j1/j1.ujpb"
    assert j1["provenance_sha256"] == sha256_file(policy_dir / "j1" / "provenance.json")
    assert r["jammer_metrics"]["min_dist_m"]["value"] >= 0.0 and r["jammer_metrics"]["min_dist_m"]["n"] == 8

    assert _pairs(t9, "results") == [("pid1", "J1")] and t9["results"][0]["bold"]
    r9 = t9["results"][0]
    w9 = r9["world"]
    assert (w9["layout"], w9["uav_deadline_s"], w9["jammer_reward"]) == ("ijdef", 150.0, True)
    assert t9["sources"]["pid1"]["frozen_jammer"]["sha256"] == j1["sha256"] and r9["notes"] == []
    assert len(t9["missing"]) == 9 + 4  # the other nine paper rows and the four assumption-1 rows
    for r in [*t7["results"], *t8["results"], *t9["results"]]:
        _check_metrics(r)
    src = t8["sources"]["pi1"]
    assert src["policy_sha256"] == sha256_file(POLICIES / "none_d100" / "policy.pt")
    assert t8["results"][0]["key"]["policy_sha256"] == src["policy_sha256"]
    for rec in (t7, t8, t9):
        assert rec["seed"] == 1000 and rec["episodes"] == 8 and rec["episode_indices"] == [0, 7]
        assert rec["world_lib"]["sha256"] and "commit" in rec["git"]


def test_records_are_portable(out: Path, policy_dir: Path) -> None:
    for key in "789":
        text = (out / "intelligent" / f"table{key}.json").read_text()
        assert not ABSOLUTE.search(text), key
        assert str(REPO_ROOT) not in text and str(policy_dir) not in text and str(out) not in text


def test_missing_rows_are_reported(out: Path) -> None:
    md = (out / "intelligent_jammer.md").read_text()
    for line in ("pi^V_1 vs J3: not trained yet (<policy-dir>/j3 missing)",
                 "pi^Vd_2 vs J1: not trained yet (<policy-dir>/vd2 missing)",
                 "pi^Vd_2 vs J2: not trained yet (<policy-dir>/vd2, <policy-dir>/j2 missing)",
                 "pi^Vd_3 vs J3: not trained yet (<policy-dir>/vd3, <policy-dir>/j3 missing)"):
        assert f"- {line}\n" in md, line
    assert "pi^V_1 vs J1: not" not in md and "pi^Vd_1 vs J1: not" not in md


def test_report_prints_the_papers_numbers(out: Path) -> None:
    md = (out / "intelligent_jammer.md").read_text()
    sec = {k: md.split(f"## Table {k}:")[1].split("\n## ")[0] for k in ("VII", "VIII", "IX")}
    assert "| paper | no jammer | 98.9 | 99.9 | - | 99.4 | 0.4 | - |" in sec["VII"]   # no jammer column in VII
    assert "| paper | no jammer | 99.4 | 100 | - | 100 | 0.6 | - |" in sec["VII"]
    assert "| paper | J1 | 0.7 | 13.8 | - | 1.3 | 0.7 | - | - |" in sec["VIII"]    # under our pi^V_1 vs J1 row
    assert "| paper (pi^V_2: not evaluated, see below) | J4 | 33.7 | 77.8 | - | 34.4 | 0.7 | - | - |" in sec["VIII"]
    assert "| paper | **J1** | 94.7 | 87.7 | - | 95.6 | 0.9 | - | - |" in sec["IX"]
    assert "| paper (pi^Vd_4: not evaluated, see below) | J3 | 87.2 | 84.1 | - | 88.2 | 0.9 | - | - |" in sec["IX"]
    rows = [ln for ln in sec["VIII"].splitlines() if ln.startswith("| pi^V_1 | J1 |")]
    assert len(rows) == 1 and len(rows[0].strip("|").split("|")) == 2 + 7


def test_rerun_reuses_recorded_evaluations(out: Path, policy_dir: Path, tmp_path: Path) -> None:
    again = tmp_path / "again"
    shutil.copytree(out, again)
    assert pi.main([*EPISODES, "--tables", "8,9", "--out", str(again), "--policy-dir", str(policy_dir)]) == 0
    for key in "89":
        first, second = _rec(out, key), _rec(again, key)
        assert second["results"] and len(second["results"]) == len(first["results"])
        for a, b in zip(first["results"], second["results"]):
            assert b["metrics"] == a["metrics"] and b["key"] == a["key"]
            assert b["reused_from"]["file"] == f"<out>/intelligent/table{key}.json"
            assert b["reused_from"]["git"] == first["git"]["commit"]
    assert pi.main([*EPISODES, "--tables", "8", "--no-reuse", "--out", str(again),
                    "--policy-dir", str(policy_dir)]) == 0
    fresh = _rec(again, "8")["results"][0]
    assert "reused_from" not in fresh and fresh["metrics"] == _rec(out, "8")["results"][0]["metrics"]  # deterministic


def _has_header(name: str) -> bool:
    try:
        return name in policy_names()
    except Exception:  # no world library: the fixtures fail with its message
        return False


@pytest.mark.skipif(not _has_header("none_d100"), reason="none_d100.h is not compiled into the world")
def test_engine_c_flies_the_policies_with_a_header(out: Path, policy_dir: Path, tmp_path: Path) -> None:
    assert pi.main([*EPISODES, "--tables", "8,9", "--engine", "c", "--out", str(tmp_path),
                    "--policy-dir", str(policy_dir)]) == 0
    # the C rows go beside the PyTorch ones (table<k>_c.json), never over them
    assert not (tmp_path / "intelligent" / "table8.json").exists()
    t8, t9 = _rec(tmp_path, "8_c"), _rec(tmp_path, "9_c")
    assert t8["sources"]["pi1"]["engine"] == "c" and t8["results"][0]["key"]["engine"] == "c"
    assert t8["sources"]["pi1"]["header"] == "libuavjam/policies/none_d100.h"
    _check_metrics(t8["results"][0])
    r9 = t9["results"][0]  # pi^Vd_1 has no header: PyTorch, and the row says so
    assert r9["key"]["engine"] == "torch" and any("flown by PyTorch" in n for n in r9["notes"])
    assert r9["metrics"] == _rec(out, "9")["results"][0]["metrics"]
    # beside the PyTorch record, the report compares the rows libuavjam flew
    shutil.copy(out / "intelligent" / "table8.json", tmp_path / "intelligent" / "table8.json")
    md = pi.write_report(tmp_path).read_text()
    assert "Table VIII through the C fixed-point path" in md and "Largest difference on a bold row" in md
    sec = md.split("through the C fixed-point path", 1)[1].split("\n## ", 1)[0]
    assert any(line.startswith("| pi^V_1 | J1 |") for line in sec.splitlines()), sec


def _copy_dir(src: Path, dst: Path) -> Path:
    dst.mkdir()
    for p in src.iterdir():
        if p.is_symlink():
            (dst / p.name).symlink_to(p.resolve(), target_is_directory=True)
        else:
            shutil.copytree(p, dst / p.name)
    return dst


def test_blob_without_provenance_or_of_another_target_stops_the_run(policy_dir: Path, tmp_path: Path,
                                                                     capsys: pytest.CaptureFixture[str]) -> None:
    bad = _copy_dir(policy_dir, tmp_path / "no_prov")
    (bad / "j1" / "provenance.json").unlink()
    assert pi.main([*EPISODES, "--tables", "8", "--out", str(tmp_path / "o1"), "--policy-dir", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "J1: <policy-dir>/j1/j1.ujpb has no provenance.json beside it" in err
    other = _copy_dir(policy_dir, tmp_path / "other")
    meta = json.loads((other / "j1" / "provenance.json").read_text())
    meta["frozen_uav"]["name"] = "none_d200"
    (other / "j1" / "provenance.json").write_text(json.dumps(meta))
    assert pi.main([*EPISODES, "--tables", "9", "--out", str(tmp_path / "o2"), "--policy-dir", str(other)]) == 2
    assert "trained against 'none_d200', but J1 attacks none_d100" in capsys.readouterr().err


def test_empty_policy_dir_lists_every_row_and_notes_merge(tmp_path: Path) -> None:
    empty = tmp_path / "none"
    empty.mkdir()
    o = tmp_path / "out"
    o.mkdir()
    (o / pi.NOTES_NAME).write_text("")           # an empty notes file is no notes
    assert pi.main([*EPISODES, "--out", str(o), "--policy-dir", str(empty)]) == 0
    md = (o / "intelligent_jammer.md").read_text()
    assert "- pi^V_1, no jammer: not trained yet (<policy-dir>/none_d100 missing)\n" in md
    assert "- pi^Vd_4 vs J2: not trained yet (<policy-dir>/vd4, <policy-dir>/j2 missing)\n" in md
    assert sum(len(_rec(o, k)["missing"]) for k in "789") == 2 + 4 + 14
    assert all(_rec(o, k)["results"] == [] for k in "789")
    (o / pi.NOTES_NAME).write_text("After seven.\n<!-- notes: 9 -->\nAfter nine.\n")
    assert pi.main(["--report-only", "--out", str(o)]) == 0
    md = (o / "intelligent_jammer.md").read_text()
    assert md.index("## Table VII") < md.index("After seven.") < md.index("## Table VIII")
    assert md.index("## Table IX") < md.index("After nine.") < md.index("## The jammers")


def test_table_u_flies_the_scripted_pursuer_the_whole_mission(out: Path) -> None:
    """Beyond the paper: the committed policies against the world's scripted pursuer at both powers (no file, no
    training); the pursuer's own deadline is the typical UAV's, so it attacks the whole mission long."""
    tu = _rec(out, "u")
    assert _pairs(tu, "results") == [("pi1", "P1"), ("pi2", "P1"), ("pid1", "P1"), ("pid1", "P3")]
    for r in tu["results"]:
        w = r["world"]
        assert r["config"]["jammer"] == "uav" and w["jammer_deadline_s"] == w["uav_deadline_s"]
        assert r["key"]["jammer_sha256"] is None and r["jammer_metrics"]["min_dist_m"]["n"] == 8
        _check_metrics(r)
    p1, p3 = (r["world"]["jammer_power_w"] for r in tu["results"][2:])
    assert p1 == pytest.approx(1e-3 / 3, rel=1e-6) and p3 == pytest.approx(1e-4, rel=1e-6)
    assert tu["jammers"]["P1"]["pursuer"] and tu["jammers"]["P1"]["kind"] == "pursuer"
    md = (out / "intelligent_jammer.md").read_text()
    assert "Beyond the paper: jammers that no table names" in md and "the scripted pursuer" in md


def test_matrix_section_puts_the_matrix_beside_the_committed_row(tmp_path: Path) -> None:
    """A store with one row of the matrix's own jammer J2 against the committed pi^V_2: the report's matrix
    section prints that seed's SR / DR beside the committed Table VIII row of the same label."""
    from tools.matrix import spec as mspec
    from tools.matrix import stats as mstats
    from tools.matrix.store import Store
    m = mspec.load(mstats.DEFAULT_MATRIX)
    t = m.task("pi_v2_j1@vs_j2_e5000")
    Store(tmp_path).write_json(Store(tmp_path).eval_json(t), {"task": mspec.as_dict(t), "record": {
        "metrics": {"sr": {"value": 0.25}, "dr": {"value": 0.125}}}})
    recs = {"8": {"results": [{"label": "pi^V_2 vs J2", "metrics": {"sr": {"value": 0.227}, "dr": {"value": 0.177}}}]}}
    md = pi.matrix_markdown(recs, store=tmp_path)
    assert "| pi^V_2 vs J2 | 1 | 25.0 / 12.5 | 22.7 / 17.7 |" in md
    assert md.count("\n| pi") == 1                                   # only what the store holds
    assert pi.matrix_markdown(recs, store=tmp_path / "none") == ""
