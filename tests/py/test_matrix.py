"""The experiment matrix (tools/matrix): plan and content addresses, statistics, and the smoke matrix on Ray.

The smoke matrix (tools/matrix/smoke.toml: two trainings of 2048 env steps, two rows of 16 episodes per
seed) runs once on a local Ray (2 CPUs), then on a 3-node cluster simulated on this machine
(ray.cluster_utils.Cluster) where the first attempt of one training kills its own worker mid-task: Ray
retries it and the policy bytes and the metrics equal the local run's. Resume (a second run has nothing to
do) and a failing evaluation (reported with its log while the other row completes) use the local store.
"""
from __future__ import annotations

import io
import json
import os
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

ray = pytest.importorskip("ray", reason="make deps installs requirements-matrix.txt")

from tools.matrix import recipes, spec, stats  # noqa: E402
from tools.matrix.run import Options, Progress, execute, main, run_matrix, summary_lines  # noqa: E402
from tools.matrix.store import Store  # noqa: E402

REPO = spec.REPO
SMOKE = REPO / "tools/matrix/smoke.toml"
SMOKE_JAMMER = REPO / "tools/matrix/smoke_jammer.toml"
PAPER = REPO / "tools/matrix/matrix.toml"
LIB = Path(os.environ.get("UAVJAM_WORLD_LIB", REPO / "build/release/libujworld.so")).resolve()
CODE = "0123456789abcdef"   # a fixed code version: the tree may change under a long test run


def _opts(**kw) -> Options:
    return Options(lib=LIB, live=False, out=io.StringIO(), check_code=False, **kw)


# ---------------------------------------------------------------- plan, no Ray
def test_addresses_are_content_addresses() -> None:
    a = spec.load(SMOKE, code=CODE)
    b = spec.load(SMOKE, code=CODE)
    assert [(t.key, t.address) for t in a.tasks] == [(t.key, t.address) for t in b.tasks]
    assert len({t.address for t in a.tasks}) == len(a.tasks) == 6
    c = spec.load(SMOKE, code="fedcba9876543210")
    assert not {t.address for t in a.tasks} & {t.address for t in c.tasks}     # new code: everything is new
    more = spec.load(SMOKE, code=CODE, seeds=3)                                 # one more seed: only its tasks
    old = {t.key: t.address for t in a.tasks}
    new = {t.key: t.address for t in more.tasks}
    assert {k for k in new if k not in old} == {"smoke_hst_s3", "smoke_hst_s3@nojam_e16", "smoke_hst_s3@c_0_0_e16"}
    assert all(new[k] == v for k, v in old.items())
    ev = a.task("smoke_hst_s1@c_0_0_e16")
    assert ev.needs == "smoke_hst_s1" and ev.spec["train"] == a.task("smoke_hst_s1").address
    assert ev.argv[:5] == ("--jammer", "continuous", "--jammer-pos", "0.0", "0.0")


def test_code_version_follows_the_sources(tmp_path: Path) -> None:
    repo = tmp_path / "r"
    (repo / "training/uavjam_rl").mkdir(parents=True)
    (repo / "training/uavjam_rl/a.py").write_text("x = 1\n")
    (repo / "training/uavjam_rl/README.md").write_text("doc\n")
    subprocess.run(["git", "init", "-q"], cwd=repo, check=True)
    v1 = spec.code_version(repo)
    (repo / "training/uavjam_rl/README.md").write_text("other doc\n")
    assert spec.code_version(repo) == v1                       # documentation is not code
    (repo / "training/uavjam_rl/export.py").write_text("y = 1\n")
    assert spec.code_version(repo) == v1                       # nor a module training and evaluation never run
    (repo / "training/uavjam_rl/a.py").write_text("x = 2\n")
    assert spec.code_version(repo) != v1                       # an uncommitted edit is


def test_paper_matrix_has_every_table_and_seeds() -> None:
    m = spec.load(PAPER, code=CODE)
    for name in ("none_d200", "vj_d200", "hst_d200"):
        assert m.policies[name].n_seeds >= 3
    assert {p.group for p in m.policies.values()} >= {"Table II", "Table III", "Table IV", "Table V", "Fig. 9"}
    assert {m.policies[f"fig9_{a}"].recipe for a in ("dqn", "ddqn", "d3qn")} == {
        "fig9_d200_dqn", "fig9_d200_ddqn", "fig9_d200_d3qn"}                      # scenario v2, as the tables
    assert all(recipes.scenario_of(recipes.trainer_args(m.policies[f"{d}_{p}_d200"].recipe, 1)).endswith(
        f"scenario_node_power_{p}_d200.json") for d in ("none", "hst") for p in ("p18", "p16"))
    positions = {tuple(r.settings.get("pos", ())) for r in m.rows.values() if r.settings["jammer"] == "continuous"}
    assert {(0, 0), (20, 20), (-20, 30), (-20, -10), (10, -10)} <= positions
    # d200 and v3 (3 x 3 each), none_v3_long (3), v4 (2 x 3), Table V, Fig. 9, J1-J4, vd1-vd4, vd2_a1 + Fig. 10's two
    assert sum(t.kind == "train" for t in m.tasks) == 3 * 3 + 3 * 3 + 3 + 2 * 3 + 4 + 3 * 3 + 4 + 4 + 3
    assert sum(t.kind == "train" for t in spec.load(PAPER, code=CODE, seeds=5).tasks) == 27 * 5
    for d in ("none", "vj", "hst"):                      # the committed ground policies: scenario v3, 3 seeds
        assert m.policies[f"{d}_v3"].n_seeds == 3
        assert recipes.scenario_of(recipes.trainer_args(m.policies[f"{d}_v3"].recipe, 1)).endswith("scenario_v3.json")
    for d in ("vj", "hst"):                              # the committed defences: scenario v4, 3 seeds, flown in v3
        assert m.policies[f"{d}_v4"].n_seeds == 3
        assert recipes.scenario_of(recipes.trainer_args(m.policies[f"{d}_v4"].recipe, 1)).endswith("scenario_v4.json")
        assert m.task(f"{d}_v4_s1@c_0_0_e5000").spec["scenario"].endswith("scenario_v3.json")
    assert m.policies["none_v3_long"].n_seeds == 3                 # the committed no-defence policy: 1.6M env steps
    assert "1600000" in recipes.trainer_args(m.policies["none_v3_long"].recipe, 1)
    # the intelligent jammer: J1-J4 against the committed pi^V_1 / pi^V_2 headers, pi^Vd_k against J_k's blob
    assert {p.group for p in m.policies.values()} >= {"Table VII", "Table VIII", "Table IX", "Fig. 8", "Fig. 10"}
    assert m.task("fig10_dqn_s1").argv[m.task("fig10_dqn_s1").argv.index("--algo") + 1] == "dqn"
    assert "--jammer-always-sensed" in m.task("vd2_a1_s1").argv and m.task("vd2_a1_s1").jammer_needs == "j2_s1"
    for k, attacked in ((1, "none_d100"), (2, "none_d200"), (3, "none_d100"), (4, "none_d200")):
        j, vd = m.task(f"j{k}_s1"), m.task(f"vd{k}_s1")
        assert j.spec["trainer"] == "jammer" and j.spec["code"] == m.code_jammer != m.code
        assert list(j.spec["inputs"]) == [f"libuavjam/policies/{attacked}.h"]
        assert vd.jammer_needs == j.key and vd.spec["jammer"] == j.address
        assert list(vd.spec["inputs"]) == [f"training/policies/{attacked}/teacher.pt"]
        assert m.task(f"vd{k}_s1@vs_j{k}_e5000").jammer_needs == j.key
    assert [t.key for t in m.tasks if t.policy == "pi_v2"] == ["pi_v2@own_nojam_e5000", "pi_v2_j1@vs_j2_e5000",
                                                               "pi_v2_j1@vs_j4_e5000"]
    assert "train" not in m.task("pi_v2_j1@vs_j2_e5000").spec and not m.task("pi_v2_j1@vs_j2_e5000").needs
    three = spec.load(PAPER, code=CODE, seeds=3)       # a defence seed meets the jammer of its own seed
    assert three.task("vd2_s3").jammer_needs == "j2_s3"
    assert {t.key for t in three.tasks if t.policy == "pi_v2" and "vs_j2" in t.key} == {
        f"pi_v2_j{s}@vs_j2_e5000" for s in (1, 2, 3)}
    assert spec.expected_seeds(three, "pi_v2", "vs_j2") == [1, 2, 3] and spec.pair_seed(5, 3) == 2
    # every matrix recipe names a recipe the trainer has
    from uavjam_rl import train, train_jammer
    for name, (flags, _) in recipes.RECIPES.items():
        if "--recipe" in flags:
            known = train_jammer.RECIPES if name in recipes.JAMMER_RECIPES else train.RECIPES
            assert flags[flags.index("--recipe") + 1] in known, name


def test_jammer_addresses_chain(tmp_path: Path) -> None:
    """A jammer's code (its trainer, the blob export) or its recipe moves the jammer, its defences and their rows,
    and nothing else; a committed policy's file is in its rows' addresses."""
    a = spec.load(SMOKE_JAMMER, code=CODE)
    assert [t.key for t in a.tasks] == ["smoke_j_s1", "smoke_vd_s1", "smoke_vd_s1@vs_j_e8", "none_d200_j1@vs_j_e8"]
    b = spec.load(SMOKE_JAMMER, code=CODE)
    b.code_jammer = "fedcba9876543210"
    b.tasks = spec.expand(b)
    moved = {t.key for t, u in zip(a.tasks, b.tasks) if t.address != u.address}
    assert moved == {t.key for t in a.tasks}                  # every task here flies or trains against the jammer
    plain = spec.load(SMOKE, code=CODE)
    plain.code_jammer = "fedcba9876543210"
    assert [t.address for t in spec.expand(plain)] == [t.address for t in spec.load(SMOKE, code=CODE).tasks]
    ev = a.task("none_d200_j1@vs_j_e8")
    assert ev.spec["committed"]["policy.pt"] == spec.sha256_file(REPO / "training/policies/none_d200/policy.pt")
    bad = tmp_path / "bad.toml"
    bad.write_text(SMOKE_JAMMER.read_text().replace('jammer = "smoke_j"', 'jammer = "none_d200"'))
    with pytest.raises(ValueError, match="not a policy with trainer 'jammer'"):
        spec.load(bad, code=CODE)


def test_code_version_of_a_jammer_counts_its_trainer(tmp_path: Path) -> None:
    repo = tmp_path / "r"
    (repo / "training/uavjam_rl").mkdir(parents=True)
    (repo / "training/uavjam_rl/a.py").write_text("x = 1\n")
    subprocess.run(["git", "init", "-q"], cwd=repo, check=True)
    base, jam = spec.code_version(repo), spec.code_version(repo, extra=spec.JAMMER_CODE)
    (repo / "training/uavjam_rl/train_jammer.py").write_text("y = 1\n")
    assert spec.code_version(repo) == base                                  # not what a plain training runs
    assert spec.code_version(repo, extra=spec.JAMMER_CODE) != jam           # what a jammer training runs
    (repo / "tools/matrix").mkdir(parents=True)
    (repo / "tools/matrix/recipes.py").write_text("R = {}\n")
    assert spec.code_version(repo) == base                                  # recipes: their flags are addressed
    assert spec.code_version(repo, paths=(*spec.CODE_PATHS, "tools/matrix/recipes.py")) != base
    (repo / "firmware_sim/world").mkdir(parents=True)
    (repo / "firmware_sim/world/scenario_x.json").write_text("{}\n")
    assert spec.code_version(repo) == base                                  # scenarios: their sha256 is addressed
    assert spec.code_version(repo, paths=(*spec.CODE_PATHS, "firmware_sim/world/scenario_x.json")) != base
    (repo / "firmware_sim/world/world.cpp").write_text("int x;\n")
    assert spec.code_version(repo) != base                                  # the world's code is code


def test_eval_group_scenario_reaches_rows_that_name_none(tmp_path: Path) -> None:
    m = spec.load(REPO / "tools/matrix/matrix.toml", code=CODE)
    v3 = "firmware_sim/world/scenario_v3.json"
    ev = m.task("vj_v3_s1@c_0_0_e5000")
    assert ev.spec["scenario"] == v3 and ev.spec["row"]["scenario"] == v3
    assert ev.argv[ev.argv.index("--scenario") + 1] == v3
    assert ev.spec["scenario_sha256"] == spec.sha256_file(REPO / v3)
    old = m.task("vj_d200_s1@c_0_0_e5000")                                # a group without one: the default
    assert "scenario" not in old.spec["row"] and "--scenario" not in old.argv
    assert old.spec["scenario"] == "firmware_sim/world/scenario_default.json"
    bad = tmp_path / "bad.toml"
    bad.write_text((REPO / "tools/matrix/matrix.toml").read_text().replace(v3, "firmware_sim/world/nope.json"))
    with pytest.raises(ValueError, match="nope.json is not in"):
        spec.load(bad, code=CODE)


def test_readdress_moves_only_entries_of_these_files(tmp_path: Path) -> None:
    from tools.matrix import readdress
    old_paths = (*spec.CODE_PATHS, "tools/matrix/recipes.py")
    old_code = spec.code_version(paths=old_paths)
    old = spec.load(SMOKE, code=old_code)
    new = spec.load(SMOKE)
    stale = spec.load(SMOKE, code="0000000000000000")
    st = Store(tmp_path)
    rec = {"finished_utc": "2026-12-22T10:00:00+00:00"}
    for t in old.tasks:
        if t.kind == "train":
            st.put_train(t, {"policy_best.pt": b"p"}, {**rec, "task": spec.as_dict(t)}, b"log")
        else:
            st.put_eval(t, {**rec, "task": spec.as_dict(t), "record": {"metrics": {}}}, b"log")
    st.put_train(stale.task("smoke_hst_s1"), {"policy_best.pt": b"q"}, {**rec, "task": {}}, b"log")
    moved = readdress.readdress(SMOKE, st, old_paths)
    assert sorted(k for k, _, _ in moved) == sorted(t.key for t in new.tasks)
    for t_new, t_old in zip(new.tasks, old.tasks):
        assert st.done(t_new) and not st.done(t_old)
        r = json.loads((st.train_dir(t_new) / "task.json").read_text()) if t_new.kind == "train" else st.read_eval(t_new)
        assert r["task"]["address"] == t_new.address and r["readdressed"] == {"from": t_old.address, "old_code": old_code}
        if t_new.kind == "eval":
            assert r["task"]["spec"]["train"] == new.task(t_new.needs).address
            assert st.eval_json(t_new).with_suffix(".log").read_bytes() == b"log"
    assert st.done(stale.task("smoke_hst_s1"))                           # another code version stays put
    assert readdress.readdress(SMOKE, st, old_paths) == []               # nothing left to move


def test_plan_waits_for_the_jammer() -> None:
    from tools.matrix.run import estimate_wall_s
    j = spec.Task("train", "j_s1", "a" * 16, {}, (), "j", 1, expect_s=100.0)
    d = spec.Task("train", "d_s1", "b" * 16, {}, (), "d", 1, expect_s=50.0, jammer_needs="j_s1")
    e = spec.Task("eval", "d_s1@r", "c" * 16, {}, (), "d", 1, "r", 10, needs="d_s1", jammer_needs="j_s1")
    t = spec.Task("train", "t_s1", "d" * 16, {}, (), "t", 1, expect_s=120.0)
    e2 = spec.Task("eval", "t_s1@r", "e" * 16, {}, (), "t", 1, "r", 10, needs="t_s1")
    assert estimate_wall_s([j, d, e, t, e2], 2, eval_s=10.0) == pytest.approx(160.0)   # j, d, e after one another
    assert estimate_wall_s([j, d, e, t, e2], 1, eval_s=10.0) == pytest.approx(290.0)
    assert estimate_wall_s([j, d, e, t, e2], 8, eval_s=10.0) == pytest.approx(160.0)   # the chain limits it


def test_ray_stays_in_tools_matrix() -> None:
    files = subprocess.run(["git", "ls-files", "*.py"], cwd=REPO, check=True, capture_output=True, text=True)
    names = set(files.stdout.split()) | {str(p.relative_to(REPO)) for p in (REPO / "training").rglob("*.py")}
    bad = [n for n in sorted(names) if not n.startswith("tools/matrix/") and n != "tests/py/test_matrix.py"
           and (REPO / n).is_file()
           and re.search(r"^\s*(import ray|from ray\b)", (REPO / n).read_text(errors="replace"), re.M)]
    assert bad == []


def test_worker_refuses_another_code_version(tmp_path: Path) -> None:
    t = spec.load(SMOKE, code=CODE).task("smoke_hst_s1")
    res = execute(spec.as_dict(t), None, {"lib": str(LIB), "check_code": True})
    assert not res["ok"] and b"the matrix's is " + CODE.encode() in res["log"]
    m = spec.load(PAPER)                                    # this tree's code: the check passes, the input does not
    j = spec.as_dict(m.task("j2_s1"))
    j["spec"] = {**j["spec"], "inputs": {"libuavjam/policies/none_d200.h": "0" * 64}}
    res = execute(j, None, {"lib": str(LIB), "check_code": True})
    assert not res["ok"] and b"libuavjam/policies/none_d200.h here" in res["log"] and b"the matrix's is 0000" in res["log"]


# ---------------------------------------------------------------- statistics, known answers
def test_iqm_known_answer() -> None:
    assert stats.iqm(np.arange(1, 9)) == pytest.approx(4.5)
    assert stats.iqm([0.0, 0.0, 0.4, 0.5, 0.6, 0.7, 1.0, 1.0]) == pytest.approx(0.55)   # mean would be 0.525


def test_seed_stats_known_answers() -> None:
    s = stats.seed_stats([0.90, 0.95, 0.97], reps=500)
    assert (s.n, s.min, s.max) == (3, 0.90, 0.97)
    assert s.mean == pytest.approx(0.94) and s.std == pytest.approx(np.std([0.90, 0.95, 0.97], ddof=1))
    assert s.iqm == pytest.approx(s.mean)                 # 3 seeds: a 25% trim removes none
    assert 0.90 - 1e-9 <= s.ci_lo < s.iqm < s.ci_hi <= 0.97 + 1e-9   # within the seeds, up to rounding
    assert stats.seed_stats([0.90, 0.95, 0.97], reps=500) == s          # seeded bootstrap
    flat = stats.seed_stats(np.tile([0.8, 0.6], (4, 1)), reps=500)       # seeds agree: a point interval
    assert flat.iqm == pytest.approx(0.7) and flat.ci_lo == pytest.approx(0.7) and flat.ci_hi == pytest.approx(0.7)
    eight = stats.seed_stats([0.0, 0.0, 0.4, 0.5, 0.6, 0.7, 1.0, 1.0], reps=500)
    assert eight.iqm == pytest.approx(0.55) and eight.mean == pytest.approx(0.525)
    assert eight.ci_lo < 0.55 < eight.ci_hi
    one = stats.seed_stats([0.5])
    assert (one.std, one.ci_lo, one.ci_hi) == (0.0, 0.5, 0.5)
    assert np.isnan(stats.seed_stats([0.5, np.nan]).iqm)
    md = stats.markdown_table([{"policy": "p", "rows": ["r"], "seeds": [1, 2, 3], "missing_seeds": [],
                                "sr": s.as_dict(), "dr": s.as_dict()}])
    assert "| p | r | 3 | 94.0 ± 3.6 [90.0, 97.0] | 94.0 [" in md


# ---------------------------------------------------------------- the smoke matrix on Ray
@pytest.fixture(scope="module")
def local(tmp_path_factory: pytest.TempPathFactory):
    if not LIB.is_file():
        pytest.fail(f"no {LIB}: make world-release")
    ray.shutdown()
    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False)   # not another's Ray
    m = spec.load(SMOKE, code=CODE)
    store = Store(tmp_path_factory.mktemp("matrix") / "local")
    out = run_matrix(m, store, m.tasks, _opts())
    yield m, store, out
    ray.shutdown()


def test_local_smoke_matrix(local) -> None:
    m, store, out = local
    assert {k: e.state for k, e in out.entries.items()} == {t.key: "done" for t in m.tasks}
    for t in m.tasks:
        assert store.done(t)
        if t.kind == "train":
            d = store.train_dir(t)
            assert (d / "policy_best.pt").stat().st_size > 0 and (d / "provenance.json").is_file()
            assert not (d / "checkpoint.pt").exists()
            assert json.loads((d / "task.json").read_text())["task"]["address"] == t.address
        else:
            rec = store.read_eval(t)
            assert rec["record"]["episodes"] == 16 and rec["task"]["spec"]["train"] == m.task(t.needs).address
            assert 0.0 <= rec["record"]["metrics"]["sr"]["value"] <= 1.0
    assert not any((store.root / "tmp").iterdir())
    lines = summary_lines(out)
    assert lines[0].startswith("summary: 6 tasks: 6 done")
    run = json.loads(out.summary_path.read_text())
    assert [t["state"] for t in run["tasks"]] == ["done"] * 6 and all(t["wall_s"] > 0 for t in run["tasks"])
    table = Progress(out.entries).lines()
    assert "done 6" in table[0] and any("smoke_hst_s1 " in r and " done " in r for r in table)


def test_stats_of_the_smoke_store(local) -> None:
    m, store, _ = local
    cell = stats.policy_row_statistics("smoke_hst", "nojam", store=store.root, m=m, reps=500)
    assert cell["seeds"] == [1, 2] and cell["missing_seeds"] == []
    srs = [store.read_eval(m.task(f"smoke_hst_s{s}@nojam_e16"))["record"]["metrics"]["sr"]["value"] for s in (1, 2)]
    assert [cell["per_seed"][s]["sr"] for s in (1, 2)] == srs
    assert cell["sr"]["mean"] == pytest.approx(np.mean(srs)) and cell["sr"]["min"] == min(srs)
    both = stats.table_statistics("smoke_hst", ["nojam", "c_0_0"], store=store.root, m=m, reps=500)
    assert both["seeds"] == [1, 2] and both["sr"]["n"] == 2
    assert "smoke_hst | nojam | 2 |" in stats.markdown_table(stats.all_cells(m, store.root, reps=200))


def test_resume_does_nothing(local, capsys: pytest.CaptureFixture[str]) -> None:
    m, store, _ = local
    (store.root / "tmp" / "smoke_hst_s9-0000000000000000.deadbeef").mkdir()    # what a killed run leaves
    again = spec.load(SMOKE, code=CODE)
    assert [t for t in again.tasks if not store.done(t)] == []
    assert main(["--matrix", str(SMOKE), "--store", str(store.root), "--lib", str(LIB), "--code-version", CODE]) == 0
    text = capsys.readouterr().out
    assert "removed 1 half-written" in text and "nothing to do" in text
    assert not any((store.root / "tmp").iterdir())


def test_failing_task_is_reported_and_the_rest_goes_on(local, tmp_path: Path) -> None:
    m0, store, _ = local
    bad = tmp_path / "bad.toml"
    bad.write_text(SMOKE.read_text().replace("seeds = 2", "seeds = 1")
                   + '\n[row.bogus]\njammer = "bogus"\n\n[[eval]]\npolicies = ["smoke_hst"]\n'
                     'rows = ["bogus", "nojam"]\nepisodes = 8\n')
    m = spec.load(bad, code=CODE)
    todo = [t for t in m.tasks if not store.done(t)]
    assert sorted(t.key for t in todo) == ["smoke_hst_s1@bogus_e8", "smoke_hst_s1@nojam_e8"]  # training reused
    out = run_matrix(m, store, todo, _opts())
    assert out.entries["smoke_hst_s1@nojam_e8"].state == "done"
    e = out.entries["smoke_hst_s1@bogus_e8"]
    assert e.state == "failed"
    log = store.failed_log(e.task)
    assert str(log) in e.note and b"invalid choice: 'bogus'" in log.read_bytes()
    assert any(line.startswith("  FAILED smoke_hst_s1@bogus_e8") for line in summary_lines(out))


def test_cluster_worker_killed_and_retried_to_the_same_result(local, tmp_path: Path) -> None:
    from ray.cluster_utils import Cluster
    m, store_local, _ = local
    ray.shutdown()
    cluster = Cluster(initialize_head=True, head_node_args={"num_cpus": 0})
    try:
        for _ in range(2):
            cluster.add_node(num_cpus=1)
        ray.init(address=cluster.address, log_to_driver=False)
        store = Store(tmp_path / "cluster")
        tasks = [t for t in m.tasks if t.kind == "train" or t.row == "nojam"]       # 2 trainings, 2 evaluations
        out = run_matrix(m, store, tasks, _opts(crash_once="smoke_hst_s1", crash_marker_dir=tmp_path / "marks"))
        assert {k: e.state for k, e in out.entries.items()} == {t.key: "done" for t in tasks}
        assert (tmp_path / "marks" / "smoke_hst_s1.crashed").is_file()
        assert out.entries["smoke_hst_s1"].attempts == 2 and out.entries["smoke_hst_s2"].attempts == 1
        assert len({e.host for e in out.entries.values()}) >= 2          # tasks ran on both worker nodes
        for t in tasks:
            if t.kind == "train":
                for f in ("policy_best.pt", "policy.pt"):
                    assert (store.train_dir(t) / f).read_bytes() == (store_local.train_dir(t) / f).read_bytes()
            else:
                assert store.read_eval(t)["record"]["metrics"] == store_local.read_eval(t)["record"]["metrics"]
    finally:
        ray.shutdown()
        cluster.shutdown()


def test_jammer_then_defence_on_a_local_ray(local, tmp_path: Path) -> None:
    """smoke_jammer.toml: a jammer training and its blob, a defence trained against it, rows flying it."""
    m = spec.load(SMOKE_JAMMER, code=CODE)
    store = Store(tmp_path / "jam")
    out = run_matrix(m, store, m.tasks, _opts())       # the module's local Ray (the fixture started it)
    assert {k: e.state for k, e in out.entries.items()} == {t.key: "done" for t in m.tasks}
    jd = store.train_dir(m.task("smoke_j_s1"))
    assert (jd / "jammer.ujpb").read_bytes()[:4] and b"/tmp/uavjam-matrix-" not in (jd / "jammer.h").read_bytes()
    jprov = spec.sha256_file(jd / "provenance.json")
    log = (store.train_dir(m.task("smoke_vd_s1")) / "train.log").read_text()
    assert "uavjam_rl.train --recipe ijdef" in log and "--uav-jammer " in log and "jammer/jammer.ujpb" in log
    prov = json.loads((store.train_dir(m.task("smoke_vd_s1")) / "provenance.json").read_text())
    assert prov["world_config"]["layout"] == "ijdef"
    for key in ("smoke_vd_s1@vs_j_e8", "none_d200_j1@vs_j_e8"):
        rec = store.read_eval(m.task(key))["record"]
        assert rec["episodes"] == 8 and rec["uav_jammer"]["frozen_jammer"]["provenance_sha256"] == jprov
    cell = stats.policy_row_statistics("none_d200", "vs_j", store=store.root, m=m, reps=200)
    assert cell["seeds"] == [1] and cell["missing_seeds"] == []


def test_newest_entry_is_by_recorded_finish_not_file_time(tmp_path: Path) -> None:
    """A clone's checkout gives every file the same mtime: the store orders a key's entries by the finish time
    their records hold (promote --matrix and the Fig. 9 reader take the first)."""
    from tools.matrix.store import Store

    st = Store(tmp_path)
    for addr, when in (("aaaaaaaaaaaaaaaa", "2026-12-22T11:00:00+00:00"), ("bbbbbbbbbbbbbbbb", "2026-12-22T09:00:00+00:00")):
        d = tmp_path / "train" / f"x_s1-{addr}"
        d.mkdir(parents=True)
        (d / "task.json").write_text(json.dumps({"finished_utc": when}))
        (tmp_path / "eval").mkdir(exist_ok=True)
        (tmp_path / "eval" / f"x_s1@r_e10-{addr}.json").write_text(json.dumps({"finished_utc": when}))
    (tmp_path / "train" / "x_s1-cccc").mkdir()                              # not an address: ignored
    os.utime(tmp_path / "train" / "x_s1-aaaaaaaaaaaaaaaa", (0, 0))          # older on disk, newer in its record
    os.utime(tmp_path / "eval" / "x_s1@r_e10-aaaaaaaaaaaaaaaa.json", (0, 0))
    assert [p.name for p in st.find_trains("x_s1")] == ["x_s1-aaaaaaaaaaaaaaaa", "x_s1-bbbbbbbbbbbbbbbb"]
    assert [p.name for p in st.find_evals("x_s1@r_e10")][0] == "x_s1@r_e10-aaaaaaaaaaaaaaaa.json"
    assert st.find_trains("y_s1") == []
