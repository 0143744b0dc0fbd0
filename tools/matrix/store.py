"""The results store of a matrix: one entry per task, named by its key and content address, written atomically.

Layout under the store root (default results/matrix for `make matrix`, build/<you>/matrix-smoke for the smoke run):
  train/<key>-<address>/       a training: the trainer's files (policy_best.pt, policy.pt, provenance.json,
                               progress.csv, validation.csv, curves.png; not checkpoint.pt, the resume state)
                               and task.json (the task, host, attempts, wall time) and train.log
  eval/<key>-<address>.json    an evaluation: the task and the record of `uavjam_rl.evaluate --json`
  eval/<key>-<address>.log     its log
  failed/<key>-<address>.log   the log of a task that failed for good in the last run that tried it (and .json)
  runs/<utc time>.json         one summary per run: every task it ran, its state, attempts and wall time
  tmp/                         entries being written; a killed run leaves only this, which the next run empties

An entry is written under tmp/ and then renamed into place (one rename on one file system), so it is there
whole or not at all; `done` is "the entry exists". No Ray here.
"""
from __future__ import annotations

import json
import os
import shutil
import uuid
from pathlib import Path
from typing import Any, Mapping

from tools.matrix.spec import Task

JSON_INDENT = 1


class Store:
    def __init__(self, root: Path) -> None:
        self.root = Path(root)

    # ---- paths
    def train_dir(self, t: Task) -> Path:
        return self.root / "train" / f"{t.key}-{t.address}"

    def eval_json(self, t: Task) -> Path:
        return self.root / "eval" / f"{t.key}-{t.address}.json"

    def failed_log(self, t: Task) -> Path:
        return self.root / "failed" / f"{t.key}-{t.address}.log"

    def entry(self, t: Task) -> Path:
        return self.train_dir(t) if t.kind == "train" else self.eval_json(t)

    def done(self, t: Task) -> bool:
        if t.kind == "train":
            return (self.train_dir(t) / "task.json").is_file()
        return self.eval_json(t).is_file()

    # ---- writes
    def _tmp(self, name: str) -> Path:
        d = self.root / "tmp"
        d.mkdir(parents=True, exist_ok=True)
        return d / f"{name}.{uuid.uuid4().hex[:8]}"

    def clean_tmp(self) -> int:
        """Remove what a killed run left half-written; returns how many entries."""
        d = self.root / "tmp"
        if not d.is_dir():
            return 0
        n = 0
        for p in d.iterdir():
            shutil.rmtree(p) if p.is_dir() else p.unlink()
            n += 1
        return n

    def write_bytes(self, path: Path, data: bytes) -> None:
        """Atomic: temp file in tmp/, fsync, rename."""
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = self._tmp(path.name)
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)

    def write_json(self, path: Path, obj: Any) -> None:
        self.write_bytes(path, (json.dumps(obj, indent=JSON_INDENT, sort_keys=True) + "\n").encode())

    def put_train(self, t: Task, files: Mapping[str, bytes], task_record: Mapping[str, Any], log: bytes) -> Path:
        """A training's files as one directory, renamed into place whole."""
        final = self.train_dir(t)
        tmp = self._tmp(final.name)
        tmp.mkdir()
        for name, data in files.items():
            (tmp / name).write_bytes(data)
        (tmp / "train.log").write_bytes(log)
        (tmp / "task.json").write_text(json.dumps(task_record, indent=JSON_INDENT, sort_keys=True) + "\n")
        final.parent.mkdir(parents=True, exist_ok=True)
        if final.exists():                 # written by a concurrent run: keep the first
            shutil.rmtree(tmp)
        else:
            os.rename(tmp, final)
        self.failed_log(t).unlink(missing_ok=True)
        return final

    def put_eval(self, t: Task, record: Mapping[str, Any], log: bytes) -> Path:
        self.write_bytes(self.eval_json(t).with_suffix(".log"), log)
        self.write_json(self.eval_json(t), record)
        self.failed_log(t).unlink(missing_ok=True)
        return self.eval_json(t)

    def put_failed(self, t: Task, record: Mapping[str, Any], log: bytes) -> Path:
        path = self.failed_log(t)
        self.write_bytes(path, log)
        self.write_json(path.with_suffix(".json"), record)
        return path

    # ---- reads
    def train_files(self, t: Task, names: tuple[str, ...]) -> dict[str, bytes]:
        d = self.train_dir(t)
        return {n: (d / n).read_bytes() for n in names if (d / n).is_file()}

    def read_eval(self, t: Task) -> dict[str, Any]:
        return json.loads(self.eval_json(t).read_text())

    def find_evals(self, key: str) -> list[Path]:
        """Every stored evaluation of this key (any address), newest recorded finish first."""
        d = self.root / "eval"
        if not d.is_dir():
            return []
        hits = [p for p in d.glob(f"{key}-*.json") if _is_address(p.name[len(key) + 1:-5])]
        return sorted(hits, key=recorded_finish, reverse=True)

    def find_trains(self, key: str) -> list[Path]:
        """Every stored training folder of this key (any address), newest recorded finish first."""
        d = self.root / "train"
        if not d.is_dir():
            return []
        hits = [p for p in d.glob(f"{key}-*") if _is_address(p.name[len(key) + 1:]) and (p / "task.json").is_file()]
        return sorted(hits, key=recorded_finish, reverse=True)


def _is_address(s: str) -> bool:
    return len(s) == 16 and s.isalnum()


def recorded_finish(entry: Path) -> tuple[str, str]:
    """(the finish time its record holds, ISO UTC; its name) for ordering entries newest first. Not the file's
    mtime: a clone's checkout gives every file the same one."""
    rec = entry / "task.json" if entry.is_dir() else entry
    try:
        when = str(json.loads(rec.read_text()).get("finished_utc", ""))
    except (OSError, ValueError):
        when = ""
    return when, entry.name
