"""Move store entries made under an older code-version rule to the addresses of today's rule, when the files
their results depend on are the very files of this tree.

Usage: python -m tools.matrix.readdress [--matrix tools/matrix/matrix.toml] [--store results/matrix]
       [--old-paths P ...] [--dry-run]

The old rule is a list of code paths (default: today's CODE_PATHS plus the scenario files of this tree, the
rule before scenarios stopped counting as code; the one before it also held tools/matrix/recipes.py). Its
code versions (plain and jammer trainings') are computed from this tree; `--old-paths` names the files it
counted, so a scenario file added since is left out by naming the others. An entry whose
recorded code version equals it was made by exactly these files. So it is the entry that today's rule would
make, and it moves to that address:
- a training folder is renamed;
- an evaluation's .json and .log are renamed, and the evaluation's training address in its spec follows.
Each moved record keeps `readdressed: {from, old_code}`. An entry of any other code version stays where it
is: it is stale under both rules. Nothing is written with --dry-run. No Ray here.
"""
from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
from typing import Any, Callable, Sequence

from tools.matrix import spec
from tools.matrix.store import Store

OLD_PATHS: tuple[str, ...] = (*spec.CODE_PATHS, *sorted(str(p.relative_to(spec.REPO))
                                                         for p in spec.REPO.glob(spec.SCENARIOS)))


def movable(matrix: Path, store: Store, old_code: str, old_jam: str, repo: Path = spec.REPO
            ) -> list[tuple[spec.Task, spec.Task]]:
    """(old task, today's task) pairs whose entry the store holds at the old code versions' address only."""
    new = spec.load(matrix, repo=repo)
    old = spec.load(matrix, repo=repo, code=old_code, code_jammer=old_jam)
    out: list[tuple[spec.Task, spec.Task]] = []
    for t_new, t_old in zip(new.tasks, old.tasks):
        assert t_new.key == t_old.key
        if t_new.address == t_old.address or store.done(t_new) or not store.done(t_old):
            continue
        out.append((t_old, t_new))
    return out


def move(store: Store, pairs: Sequence[tuple[spec.Task, spec.Task]], note_key: str,
         note: Callable[[spec.Task, spec.Task], dict[str, Any]]) -> None:
    """Move each old entry to today's address; its record gains `note_key: note(old, new)`."""
    for t_old, t_new in pairs:
        _move_one(store, t_old, t_new, note_key, note(t_old, t_new))


def readdress(matrix: Path, store: Store, old_paths: Sequence[str] = OLD_PATHS, repo: Path = spec.REPO,
              dry_run: bool = False) -> list[tuple[str, str, str]]:
    """Move what matches; returns (key, old address, new address) per moved entry."""
    old_code = spec.code_version(repo, paths=old_paths)
    old_jam = spec.code_version(repo, paths=old_paths, extra=spec.JAMMER_CODE)
    pairs = movable(matrix, store, old_code, old_jam, repo)
    if not dry_run:
        move(store, pairs, "readdressed", lambda o, n: {
            "from": o.address, "old_code": old_jam if n.spec.get("trainer") == "jammer" else old_code})
    return [(n.key, o.address, n.address) for o, n in pairs]


def _move_one(store: Store, t_old: spec.Task, t_new: spec.Task, note_key: str, note: dict[str, Any]) -> None:
    if t_new.kind == "train":
        src, dst = store.train_dir(t_old), store.train_dir(t_new)
        rec = json.loads((src / "task.json").read_text())
        rec.update({"task": spec.as_dict(t_new), note_key: note})
        store.write_json(src / "task.json", rec)
        os.rename(src, dst)
    else:
        src, dst = store.eval_json(t_old), store.eval_json(t_new)
        rec = json.loads(src.read_text())
        rec.update({"task": spec.as_dict(t_new), note_key: note})
        if src.with_suffix(".log").is_file():
            os.rename(src.with_suffix(".log"), dst.with_suffix(".log"))
        store.write_json(dst, rec)
        src.unlink()


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.matrix.readdress", description=__doc__.splitlines()[0])
    p.add_argument("--matrix", type=Path, default=spec.REPO / "tools/matrix/matrix.toml")
    p.add_argument("--store", type=Path, default=spec.REPO / "results/matrix")
    p.add_argument("--old-paths", nargs="+", default=list(OLD_PATHS), help="code paths of the old rule")
    p.add_argument("--dry-run", action="store_true")
    a = p.parse_args(argv)
    old_code = spec.code_version(paths=a.old_paths)
    print(f"old rule ({' '.join(a.old_paths)}): code version {old_code}; today's: {spec.code_version()}")
    moved = readdress(a.matrix, Store(a.store), a.old_paths, dry_run=a.dry_run)
    for key, src, dst in moved:
        print(f"  {key}: {src} -> {dst}")
    print(f"{'would move' if a.dry_run else 'moved'} {len(moved)} entries")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
