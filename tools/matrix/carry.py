"""Carry the matrix store across a code change that leaves results as they were, once a rerun here shows it.

Usage: python -m tools.matrix.carry --from REV [--verify-evals K] [--also KEY ...] [--train-key KEY] [--train-steps N] [--skip-train-check]
       [--lib build/release/libujworld.so] [--matrix tools/matrix/matrix.toml] [--store results/matrix] [--dry-run]

An edit of the code a result depends on (tools.matrix.spec.CODE_PATHS) gives every task a new address, so
`make matrix` would retrain and re-evaluate all of it, hours on this machine, even when the edit only adds an
option whose default keeps every episode as it was. This moves the entries that commit REV's code made to
today's addresses, but only after showing, on this machine, that today's code gives the same results:
- evaluations: K of the movable evaluations (spread over the policies, every len/K-th in key order) are run
  again with today's code from the stored trainings' files, and those named by --also (the rows the edit
  touches); every metric must equal the stored one exactly;
- training: one short training (N env steps at the flags of the first movable training, a validation at the
  end) runs with REV's code (a git worktree of REV with its own `make world-release`) and with today's;
  policy.pt must be the same bytes and validation.csv the same figures (its wall-time column aside).
If any check differs, nothing moves (exit 1). Each moved record keeps `carried: {from, old_code, commit,
verified}`, the checks that let it move. A jammer training's code version counts the jammer's trainer too
(spec.JAMMER_CODE); it is carried by the same checks when those files are the same at REV and today.
"""
from __future__ import annotations

import argparse
import csv
import filecmp
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Sequence

from tools.matrix import spec
from tools.matrix.readdress import move, movable
from tools.matrix.run import execute
from tools.matrix.store import Store

DEFAULT_LIB = spec.REPO / "build" / "release" / "libujworld.so"


def pick_evals(pairs: Sequence[tuple[spec.Task, spec.Task]], k: int) -> list[tuple[spec.Task, spec.Task]]:
    """Up to k evaluations, one per policy first (in key order), the rest spread evenly over the others."""
    evals = sorted((p for p in pairs if p[1].kind == "eval"), key=lambda p: p[1].key)
    if k <= 0 or not evals:
        return []
    by_policy: dict[str, list[tuple[spec.Task, spec.Task]]] = {}
    for p in evals:
        by_policy.setdefault(p[1].policy, []).append(p)
    firsts = [v[0] for v in by_policy.values()]
    if len(firsts) >= k:
        step = len(firsts) / k
        return [firsts[int((i + 0.5) * step)] for i in range(k)]
    rest = [p for p in evals if p not in firsts]
    step = max(1.0, len(rest) / max(1, k - len(firsts)))
    return firsts + [rest[int((i + 0.5) * step)] for i in range(min(k - len(firsts), len(rest)))]


def check_evals(m: spec.Matrix, store: Store, chosen: Sequence[tuple[spec.Task, spec.Task]], lib: Path,
                log: Any = sys.stdout) -> list[dict[str, Any]]:
    """Rerun each chosen evaluation with today's code; one {key, same, wall_s, diff} per evaluation."""
    out: list[dict[str, Any]] = []
    for t_old, t_new in chosen:
        pol = m.policies[t_new.policy]
        if pol.trainer == "committed":
            files = {n: (spec.REPO / pol.path / n).read_bytes() for n in (pol.evaluate, "provenance.json")}
        else:  # the training this evaluation was made from: at its old address (this run moves it with the rest)
            files = _old_train_files(store, t_new.needs, pol.evaluate, t_old.spec.get("train", ""))
        t0 = time.time()
        res = execute(spec.as_dict(t_new), {"ok": True, "files": files}, {"lib": str(lib), "repo": str(spec.REPO)})
        if not res.get("ok"):
            raise RuntimeError(f"{t_new.key}: the rerun failed:\n{res.get('log', b'').decode(errors='replace')[-2000:]}")
        stored = store.read_eval(t_old)["record"]["metrics"]
        again = res["record"]["metrics"]
        diff = sorted(k for k in set(stored) | set(again) if stored.get(k) != again.get(k))
        out.append({"key": t_new.key, "same": not diff, "wall_s": round(time.time() - t0, 1), "diff": diff})
        print(f"  eval {t_new.key}: {'same metrics' if not diff else 'DIFFERS in ' + ', '.join(diff)} "
              f"({out[-1]['wall_s']} s)", file=log, flush=True)
    return out


def _old_train_dir(store: Store, key: str, evaluate: str, address: str) -> Path | None:
    """The stored training `key` at `address` if its `evaluate` file is on this machine (a fresh clone holds the
    records only: the .pt files stay on the machine that trained them)."""
    d = store.root / "train" / f"{key}-{address}"
    return d if (d / evaluate).is_file() else None


def _old_train_files(store: Store, key: str, evaluate: str, address: str) -> dict[str, bytes]:
    """That training's policy file and provenance.json, for the rerun."""
    d = _old_train_dir(store, key, evaluate, address)
    if d is None:
        raise FileNotFoundError(f"the store has no {evaluate} of training {key}-{address} on this machine")
    return {n: (d / n).read_bytes() for n in (evaluate, "provenance.json") if (d / n).is_file()}


def _train(repo: Path, lib: Path, argv: Sequence[str], steps: int, out: Path, pythonpath: str | None) -> None:
    env = dict(os.environ, UAVJAM_WORLD_LIB=str(lib))
    if pythonpath is not None:
        env["PYTHONPATH"] = pythonpath
    cmd = [sys.executable, "-m", "uavjam_rl.train", *argv, "--total-steps", str(steps), "--eval-every", "0",
           "--eval-episodes", "64", "--learning-starts", str(min(2_000, steps // 2)), "--threads", "1",
           "--no-progress", "--max-wall-s", "0", "--out", str(out), "--lib", str(lib)]
    subprocess.run(cmd, cwd=repo, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def _validation(run: Path) -> list[dict[str, str]]:
    """validation.csv without its wall-time column."""
    with open(run / "validation.csv", newline="") as f:
        return [{k: v for k, v in row.items() if k != "wall_s"} for row in csv.DictReader(f)]


def check_training(rev: str, argv: Sequence[str], steps: int, lib: Path, log: Any = sys.stdout,
                   repo: Path = spec.REPO) -> dict[str, Any]:
    """The same short training with REV's code (a worktree of `repo`) and today's; {argv, steps, same, files}."""
    with tempfile.TemporaryDirectory(prefix="uavjam-carry-") as tmp_s:
        tmp = Path(tmp_s)
        old = tmp / "old"
        subprocess.run(["git", "worktree", "add", "--detach", "-f", str(old), rev], cwd=repo, check=True,
                       capture_output=True)
        try:
            print(f"  building REV {rev}'s world in {old} (make world-release) ...", file=log, flush=True)
            subprocess.run(["make", "-s", "-j2", "world-release"], cwd=old, check=True, capture_output=True)
            old_lib = old / "build" / "release" / "libujworld.so"
            t0 = time.time()
            _train(old, old_lib, argv, steps, tmp / "run_old", f"{old / 'training'}{os.pathsep}{old}")
            _train(repo, lib, argv, steps, tmp / "run_new", None)
            same = {"policy.pt": filecmp.cmp(tmp / "run_old" / "policy.pt", tmp / "run_new" / "policy.pt",
                                             shallow=False),
                    "validation.csv": _validation(tmp / "run_old") == _validation(tmp / "run_new")}
            print(f"  training ({steps} env steps, {' '.join(argv)}): "
                  + ", ".join(f"{f} {'same bytes' if s else 'DIFFERS'}" for f, s in same.items())
                  + f" ({time.time() - t0:.0f} s for both)", file=log, flush=True)
            return {"argv": list(argv), "steps": steps, "same": all(same.values()), "files": same}
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(old)], cwd=repo, capture_output=True)
            shutil.rmtree(old, ignore_errors=True)


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.matrix.carry", description=__doc__.splitlines()[0])
    p.add_argument("--from", dest="rev", required=True, help="the commit whose code made the store's entries")
    p.add_argument("--matrix", type=Path, default=spec.REPO / "tools/matrix/matrix.toml")
    p.add_argument("--store", type=Path, default=spec.REPO / "results/matrix")
    p.add_argument("--lib", type=Path, default=DEFAULT_LIB, help="today's libujworld.so")
    p.add_argument("--verify-evals", type=int, default=6, help="evaluations rerun with today's code (default 6)")
    p.add_argument("--also", nargs="+", default=[], metavar="KEY",
                   help="evaluations to rerun besides (keys such as vj_v3_s1@p_2_40_e5000: the rows an edit touches)")
    p.add_argument("--train-key", default="", metavar="KEY",
                   help="the training whose flags the training check runs (default: the first movable one; name "
                        "one whose code path the edit touches, e.g. vj_v3_s1 for a virtual-jammer edit)")
    p.add_argument("--train-steps", type=int, default=20_000, help="env steps of the training check (default 20000)")
    p.add_argument("--skip-train-check", action="store_true",
                   help="no training check (only when today's edit cannot reach the trainer; the record says so)")
    p.add_argument("--dry-run", action="store_true", help="list what would move and check nothing")
    a = p.parse_args(argv)
    if a.verify_evals < 1:
        p.error("--verify-evals must be >= 1: a carry that reruns nothing shows nothing")
    if a.train_steps < 1_000:
        p.error("--train-steps must be >= 1000, enough for the trainer's updates to run")
    store = Store(a.store)
    old_code = spec.code_version_at(a.rev)
    old_jam = spec.code_version_at(a.rev, extra=spec.JAMMER_CODE)
    m = spec.load(a.matrix)
    print(f"code version at {a.rev}: {old_code} (jammer trainings {old_jam}); today's: {m.code} ({m.code_jammer})")
    if old_code == m.code:
        print("nothing to carry: the code is the same")
        return 0
    pairs = movable(a.matrix, store, old_code, old_jam)
    print(f"{len(pairs)} entries at the old addresses: "
          f"{sum(o.kind == 'train' for o, _ in pairs)} trainings, {sum(o.kind == 'eval' for o, _ in pairs)} evaluations")
    if a.dry_run or not pairs:
        for o, n in pairs:
            print(f"  {n.key}: {o.address} -> {n.address}")
        return 0
    if not a.lib.is_file():
        p.error(f"{a.lib} is missing: make world-release")
    def rerunnable(t_old: spec.Task, t_new: spec.Task) -> bool:   # a committed policy, or its training is here
        pol = m.policies[t_new.policy]
        return pol.trainer == "committed" or _old_train_dir(store, t_new.needs, pol.evaluate,
                                                            t_old.spec.get("train", "")) is not None
    can = [(o, n) for o, n in pairs if n.kind == "eval" and rerunnable(o, n)]
    print(f"{len(can)} of the evaluations can be rerun here (the others' trainings left their .pt files elsewhere)")
    chosen = pick_evals(can, a.verify_evals)
    by_key = {n.key: (o, n) for o, n in pairs if n.kind == "eval"}
    unknown = [k for k in a.also if k not in by_key]
    if unknown:
        p.error(f"--also: {', '.join(unknown)} are not movable evaluations (see --dry-run)")
    chosen += [by_key[k] for k in a.also if by_key[k] not in chosen]
    evals = check_evals(m, store, chosen, a.lib)
    verified: dict[str, Any] = {"evals": evals}
    if not a.skip_train_check:
        trains = [n for o, n in pairs if n.kind == "train" and n.spec.get("trainer", "train") == "train"]
        if a.train_key and a.train_key not in {n.key for n in trains}:
            p.error(f"--train-key {a.train_key} is not a movable training of the typical UAV (see --dry-run)")
        first = next((n for n in trains if n.key == a.train_key or not a.train_key), None)
        if first is not None:
            verified["training"] = check_training(a.rev, first.argv, a.train_steps, a.lib)
    else:
        verified["training"] = "skipped (--skip-train-check)"
    ok = all(e["same"] for e in evals) and (not isinstance(verified.get("training"), dict)
                                            or verified["training"]["same"])
    if not ok:
        print("a check differs: nothing moved (today's code changes results; `make matrix` reruns what it must)")
        return 1
    move(store, pairs, "carried", lambda o, n: {
        "from": o.address, "old_code": old_jam if n.spec.get("trainer") == "jammer" else old_code,
        "commit": a.rev, "verified": verified})
    print(f"moved {len(pairs)} entries to today's addresses")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
