"""tools.matrix.carry: the store moves across a code change only after a rerun here gives the same results."""
from __future__ import annotations

import io
import json
import os
import subprocess
from pathlib import Path

import pytest

pytest.importorskip("ray", reason="make deps installs requirements-matrix.txt")

from tools.matrix import carry, spec  # noqa: E402
from tools.matrix.readdress import move  # noqa: E402
from tools.matrix.run import execute  # noqa: E402
from tools.matrix.store import Store  # noqa: E402

SMOKE = spec.REPO / "tools/matrix/smoke.toml"
LIB = Path(os.environ.get("UAVJAM_WORLD_LIB", spec.REPO / "build/release/libujworld.so")).resolve()
OLD = "00000000deadbeef"   # the code version the stored entries were made at


def test_code_version_at_a_commit_is_the_working_trees(tmp_path: Path) -> None:
    repo = tmp_path / "r"
    (repo / "training/uavjam_rl").mkdir(parents=True)
    (repo / "training/uavjam_rl/a.py").write_text("x = 1\n")
    (repo / "training/uavjam_rl/README.md").write_text("doc\n")
    (repo / "training/uavjam_rl/export.py").write_text("y = 1\n")
    git = ["git", "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run(["git", "init", "-q"], cwd=repo, check=True)
    subprocess.run([*git, "add", "-A"], cwd=repo, check=True)
    subprocess.run([*git, "commit", "-qm", "one"], cwd=repo, check=True)
    assert spec.code_version_at("HEAD", repo) == spec.code_version(repo)
    (repo / "training/uavjam_rl/a.py").write_text("x = 2\n")
    subprocess.run([*git, "commit", "-qam", "two"], cwd=repo, check=True)
    assert spec.code_version_at("HEAD", repo) == spec.code_version(repo) != spec.code_version_at("HEAD~1", repo)
    (repo / "training/uavjam_rl/export.py").write_text("y = 2\n")   # NOT_CODE, as code_version counts it
    subprocess.run([*git, "commit", "-qam", "three"], cwd=repo, check=True)
    assert spec.code_version_at("HEAD", repo) == spec.code_version_at("HEAD~1", repo)
    assert spec.code_version_at("HEAD", repo, extra=spec.JAMMER_CODE) != spec.code_version_at("HEAD~1", repo,
                                                                                                 extra=spec.JAMMER_CODE)


def test_pick_evals_covers_every_policy_first() -> None:
    m = spec.load(SMOKE, code=OLD)
    pairs = [(t, t) for t in m.tasks]
    two = carry.pick_evals(pairs, 2)
    assert len(two) == 2 and all(n.kind == "eval" for _, n in two)
    assert {n.seed for _, n in two} == {1, 2}       # one policy, two seeds: spread over its rows
    assert len(carry.pick_evals(pairs, 99)) == sum(t.kind == "eval" for t in m.tasks)
    assert carry.pick_evals(pairs, 0) == []


@pytest.fixture(scope="module")
def old_store(tmp_path_factory: pytest.TempPathFactory) -> tuple[Store, list[tuple[spec.Task, spec.Task]]]:
    """The smoke matrix's seed 1 trained and evaluated with this tree's code, stored at the OLD addresses."""
    if not LIB.is_file():
        pytest.skip(f"{LIB} missing: make world-release")
    st = Store(tmp_path_factory.mktemp("store"))
    old, new = spec.load(SMOKE, code=OLD), spec.load(SMOKE)
    pairs = [(o, n) for o, n in zip(old.tasks, new.tasks) if o.seed == 1]
    opts = {"lib": str(LIB), "check_code": False}
    rec = {"finished_utc": "2026-12-25T10:00:00+00:00"}
    train = next(o for o, _ in pairs if o.kind == "train")
    res = execute(spec.as_dict(train), None, opts)
    assert res["ok"], res["log"].decode()[-2000:]
    st.put_train(train, res["files"], {**rec, "task": spec.as_dict(train)}, res["log"])
    for o, _ in pairs:
        if o.kind == "eval":
            ev = execute(spec.as_dict(o), {"ok": True, "files": res["files"]}, opts)
            assert ev["ok"], ev["log"].decode()[-2000:]
            st.put_eval(o, {**rec, "task": spec.as_dict(o), "record": ev["record"]}, ev["log"])
    return st, pairs


def test_rerun_with_the_same_code_gives_the_same_metrics(old_store) -> None:
    st, pairs = old_store
    evals = [p for p in pairs if p[1].kind == "eval"]
    out = carry.check_evals(spec.load(SMOKE), st, evals, LIB, log=io.StringIO())
    assert [r["key"] for r in out] == [n.key for _, n in evals]
    assert all(r["same"] and r["diff"] == [] for r in out)


def test_a_changed_result_is_caught_and_named(old_store, tmp_path: Path) -> None:
    st, pairs = old_store
    o, n = next(p for p in pairs if p[1].kind == "eval")
    rec = st.read_eval(o)
    rec["record"]["metrics"]["sr"]["value"] += 0.001  # as if today's code moved it
    tampered = Store(tmp_path)
    for src in (st.root / "train").iterdir():
        dst = tmp_path / "train" / src.name
        dst.mkdir(parents=True)
        for f in src.iterdir():
            (dst / f.name).write_bytes(f.read_bytes())
    tampered.write_json(tampered.eval_json(o), rec)
    out = carry.check_evals(spec.load(SMOKE), tampered, [(o, n)], LIB, log=io.StringIO())
    assert out[0]["same"] is False and out[0]["diff"] == ["sr"]


def test_move_keeps_the_note_and_frees_the_old_address(old_store, tmp_path: Path) -> None:
    st, pairs = old_store
    copy = Store(tmp_path)
    for o, _ in pairs:
        if o.kind == "train":
            copy.put_train(o, st.train_files(o, ("policy.pt", "provenance.json")),
                           json.loads((st.train_dir(o) / "task.json").read_text()), b"log")
        else:
            copy.put_eval(o, st.read_eval(o), b"log")
    move(copy, pairs, "carried", lambda o, n: {"from": o.address, "verified": {"evals": []}})
    for o, n in pairs:
        assert copy.done(n) and not copy.done(o)
        r = (json.loads((copy.train_dir(n) / "task.json").read_text()) if n.kind == "train"
             else copy.read_eval(n))
        assert r["carried"]["from"] == o.address and r["task"]["address"] == n.address


def test_training_check_builds_the_commit_and_compares_bytes() -> None:
    """HEAD's own worktree and build against this tree: the smoke training gives the same bytes (a tree whose
    code differs from HEAD in behaviour would not; the carry run records which)."""
    if not LIB.is_file():
        pytest.skip(f"{LIB} missing: make world-release")
    train = next(t for t in spec.load(SMOKE).tasks if t.kind == "train")
    out = carry.check_training("HEAD", train.argv, 1_000, LIB, log=io.StringIO())
    assert out["files"] == {"policy.pt": True, "validation.csv": True} and out["same"]
