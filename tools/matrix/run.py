"""Run a matrix on Ray: train what the store lacks, evaluate what it lacks, one Ray task per training or row.

Usage: python -m tools.matrix.run [--matrix tools/matrix/matrix.toml] [--store results/matrix] [--dry-run]
       [--lib build/release/libujworld.so] [--seeds N] [--only REGEX] [--num-cpus N] [--max-retries 2]
       [--no-live] [--list] [--code-version HEX]

RAY_ADDRESS set: connect to that running cluster (every node needs this repository at the same code version,
built with `make deps world-release`, at the same path; a task on a node whose code version differs fails
with a message saying so). Unset: a local Ray started here with the machine's cores (--num-cpus to use fewer);
its workers run this working tree, so do not edit the code while a local run goes (the results would be filed
under the code version of the start).

Each task runs the project's own entry point in a subprocess (`python -m uavjam_rl.train` or
`python -m uavjam_rl.evaluate --json`), with one torch thread, and its log kept. Results travel back to the
driver through Ray's object store (a policy is ~0.3 MB) and the driver writes them into the store, atomically
(tools/matrix/store.py), so the store needs no shared file system and a killed run leaves nothing
half-written; the next run skips what exists (content addresses: tools/matrix/spec.py) and does the rest.
An evaluation waits for its training through Ray's dependencies, so evaluations start as soon as their
policy exists. A task whose worker process dies is retried by Ray (--max-retries); a task whose command
fails is reported with its log path and the rest of the matrix goes on (evaluations of a failed training
are reported as blocked). Exit status 0 when every task is done, 1 otherwise.
"""
from __future__ import annotations

import argparse
import ctypes
import datetime as dt
import json
import os
import re
import signal
import socket
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence, TextIO

from tools.matrix import spec
from tools.matrix.spec import Matrix, Task
from tools.matrix.store import Store

REPO = spec.REPO
DEFAULT_MATRIX = REPO / "tools/matrix/matrix.toml"
DEFAULT_STORE = REPO / "results/matrix"
DEFAULT_LIB = REPO / "build/release/libujworld.so"
KEEP_OUT = ("checkpoint.pt",)        # trainer files not brought back (resume state, ~4x the policy)
LOG_TAIL = 2000
STATES = ("queued", "running", "done", "failed", "blocked")
Result = dict[str, Any]


# ---------------------------------------------------------------- worker side (plain functions, no Ray)
def _die_with_parent() -> None:
    """In the child: get SIGKILL when the worker that started it dies (Linux prctl PR_SET_PDEATHSIG)."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)
    except (OSError, AttributeError):
        pass


def _inject_crash(task: Mapping[str, Any], opts: Mapping[str, Any], proc: subprocess.Popen[bytes]) -> None:
    """Fault injection for the tests: the first attempt of task `crash_once` kills its own worker mid-task."""
    key = opts.get("crash_once")
    if key != task["key"]:
        return
    marker = Path(opts["crash_marker_dir"]) / f"{task['key']}.crashed"
    if marker.exists():
        return
    marker.parent.mkdir(parents=True, exist_ok=True)
    marker.write_text(f"pid {os.getpid()}\n")
    time.sleep(float(opts.get("crash_after_s", 1.0)))
    proc.kill()
    os._exit(1)


def _where() -> str:
    """host name and, inside a Ray worker, the first 8 hex digits of its node id (nodes may share a host)."""
    host = socket.gethostname()
    try:
        import ray
        if ray.is_initialized():
            host += "/" + ray.get_runtime_context().get_node_id()[:8]
    except ImportError:
        pass
    return host


JAMMER_FILES = ("jammer.ujpb", "provenance.json")   # what a defence or a row needs of a jammer training


def _jammer_blob(work: Path, jdep: Mapping[str, Any]) -> Path:
    """Write a jammer training's blob beside its provenance.json (the defence trainer and evaluate read both)."""
    d = work / "jammer"
    d.mkdir()
    for name in JAMMER_FILES:
        (d / name).write_bytes(jdep["files"][name])
    return d / JAMMER_FILES[0]


def _commands(task: Mapping[str, Any], dep: Mapping[str, Any] | None, jdep: Mapping[str, Any] | None,
              work: Path, lib: str) -> tuple[list[list[str]], Path]:
    """The subprocess command lines of a task, run in order, and where its result will be."""
    py = [sys.executable, "-m"]
    argv = list(task["argv"])
    if jdep is not None:
        argv += ["--uav-jammer", str(_jammer_blob(work, jdep))]
    if task["kind"] == "train":
        out = work / "out"
        if task["spec"].get("trainer") == "jammer":
            return [[*py, "uavjam_rl.train_jammer", *argv, "--out", str(out), "--lib", lib],
                    [*py, "uavjam_rl.export", "--policy", str(out / "policy_best.pt"), "--name", "jammer",
                     "--out", str(out / "jammer.h"), "--blob", str(out / "jammer.ujpb")]], out
        return [[*py, "uavjam_rl.train", *argv, "--out", str(out), "--lib", lib]], out
    assert dep is not None
    pol = work / "policy"
    pol.mkdir()
    for name, data in dep["files"].items():
        (pol / name).write_bytes(data)
    out = work / "record.json"
    return [[*py, "uavjam_rl.evaluate", "--policy", str(pol / task["spec"]["policy_file"]), *argv,
             "--json", str(out), "--lib", lib]], out


def execute(task: Mapping[str, Any], dep: Mapping[str, Any] | None, opts: Mapping[str, Any],
            board: Any = None, jdep: Mapping[str, Any] | None = None) -> Result:
    """Run one task (a dict of spec.Task) here; returns the result (never raises for a failing command).

    dep: the result of the training an evaluation needs (or a committed policy's files); jdep: that of the
    jammer training a defence or a row needs."""
    t0 = time.time()
    host = _where()
    if board is not None:   # wait for it: a worker that dies next must still count as a try
        import ray
        ray.get(board.started.remote(task["key"], host, os.getpid(), t0), timeout=60)
    base: Result = {"key": task["key"], "address": task["address"], "host": host, "pid": os.getpid(),
                    "started": t0, "ok": False, "blocked": False, "files": {}, "record": None, "log": b""}
    repo = Path(opts.get("repo", REPO))
    want = task["spec"]["code"]
    if opts.get("check_code", True):
        have = spec.code_version(repo, extra=spec.JAMMER_CODE if task["spec"].get("trainer") == "jammer" else ())
        if have != want:
            return {**base, "wall_s": time.time() - t0,
                    "log": f"code version here ({host}:{repo}) is {have}, the matrix's is {want}\n".encode()}
        for rel, sha in task["spec"].get("inputs", {}).items():   # committed files the training reads here
            mine = spec.sha256_file(repo / rel) if (repo / rel).is_file() else "missing"
            if mine != sha:
                return {**base, "wall_s": time.time() - t0,
                        "log": f"{rel} here ({host}:{repo}) has sha256 {mine}, the matrix's is {sha}\n".encode()}
    if task["kind"] == "eval" and (dep is None or not dep.get("ok")):
        return {**base, "blocked": True, "wall_s": time.time() - t0,
                "log": f"blocked: training {task['needs']} did not finish\n".encode()}
    if task.get("jammer_needs") and (jdep is None or not jdep.get("ok")):
        return {**base, "blocked": True, "wall_s": time.time() - t0,
                "log": f"blocked: jammer training {task['jammer_needs']} did not finish\n".encode()}
    with tempfile.TemporaryDirectory(prefix=f"uavjam-matrix-{task['address']}-") as work_s:
        work = Path(work_s)
        cmds, out = _commands(task, dep, jdep if task.get("jammer_needs") else None, work, str(opts["lib"]))
        env = {**os.environ, "UAVJAM_WORLD_LIB": str(opts["lib"])}    # the export's calibration world
        log_path = work / "log.txt"
        rc = 0
        with open(log_path, "wb") as log:
            for cmd in cmds:
                log.write(("$ " + " ".join(cmd) + "\n").encode())
                log.flush()
                proc = subprocess.Popen(cmd, cwd=repo, stdout=log, stderr=subprocess.STDOUT, env=env,
                                        preexec_fn=_die_with_parent)
                _inject_crash(task, opts, proc)
                rc = proc.wait()
                if rc != 0:
                    break
        res = {**base, "returncode": rc, "log": log_path.read_bytes(), "wall_s": time.time() - t0}
        if rc != 0:
            return res
        if task["kind"] == "train":
            res["files"] = {p.name: (_portable_json(p.read_bytes(), work) if p.suffix == ".json"
                                     else p.read_bytes().replace(f"{out}/".encode(), b"") if p.suffix == ".h"
                                     else p.read_bytes())
                            for p in sorted(out.iterdir()) if p.is_file() and p.name not in KEEP_OUT}
            res["ok"] = any(n in res["files"] for n in spec.POLICY_FILES)
        else:
            res["record"] = _portable(json.loads(out.read_text()), work)
            res["ok"] = True
        return res


def _portable(obj: Any, work: Path) -> Any:
    """A record without the task's temporary folder or this machine's repository path in it: '<work>/x' -> 'x',
    repository paths repo-relative (uavjam_rl.provenance.portable), so stored records are portable."""
    root = str(work) + "/"
    if isinstance(obj, dict):
        return {k: _portable(v, work) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_portable(v, work) for v in obj]
    if isinstance(obj, str):
        obj = obj.replace(root, "")
        from uavjam_rl import provenance as prov  # no Ray there; imported late so the driver starts fast
        return prov.portable(obj)
    return obj


def _portable_json(data: bytes, work: Path) -> bytes:
    try:
        obj = json.loads(data)
    except ValueError:
        return data
    return (json.dumps(_portable(obj, work), indent=2) + "\n").encode()


# ---------------------------------------------------------------- progress
@dataclass
class Entry:
    task: Task
    state: str = "queued"
    host: str = ""
    started: float | None = None
    wall_s: float | None = None
    attempts: int = 0
    note: str = ""


@dataclass
class Progress:
    """The live table: counts per state, the running tasks, the failures, the last finished."""

    entries: dict[str, Entry]
    t0: float = field(default_factory=time.time)
    out: TextIO = sys.stdout
    live: bool = True
    _drawn: int = 0

    def count(self) -> dict[str, int]:
        c = {s: 0 for s in STATES}
        for e in self.entries.values():
            c[e.state] += 1
        return c

    def lines(self, finished_shown: int = 6) -> list[str]:
        now = time.time()
        c = self.count()
        head = (f"matrix: {len(self.entries)} tasks  " + "  ".join(f"{s} {c[s]}" for s in STATES)
                + f"  wall {now - self.t0:7.1f} s")
        rows = [head, f"  {'task':44s} {'state':8s} {'try':>3s} {'wall s':>8s}  host/node"]
        running = [e for e in self.entries.values() if e.state == "running"]
        failed = [e for e in self.entries.values() if e.state in ("failed", "blocked")]
        done = sorted((e for e in self.entries.values() if e.state == "done" and e.started is not None),
                      key=lambda e: (e.started or 0) + (e.wall_s or 0))[-finished_shown:]
        queued = [e for e in self.entries.values() if e.state == "queued"][:3]
        for e in [*running, *failed, *done, *queued]:
            wall = (e.wall_s if e.wall_s is not None else (now - e.started) if e.started else None)
            w = f"{wall:8.1f}" if wall is not None else f"{'':8s}"
            rows.append(f"  {e.task.key[:44]:44s} {e.state:8s} {e.attempts:3d} {w}  {e.host} {e.note}".rstrip())
        more = c["queued"] - len(queued)
        if more > 0:
            rows.append(f"  ... {more} more queued")
        return rows

    def draw(self) -> None:
        if not self.live:
            return
        lines = self.lines()
        if self._drawn:
            self.out.write(f"\x1b[{self._drawn}F\x1b[J")
        self.out.write("\n".join(lines) + "\n")
        self.out.flush()
        self._drawn = len(lines)

    def event(self, e: Entry) -> None:
        """One line per change of state when the output is not a terminal."""
        if self.live:
            return
        wall = f" {e.wall_s:.1f} s" if e.wall_s is not None else ""
        self.out.write(f"[{time.time() - self.t0:7.1f} s] {e.task.key}: {e.state}{wall}"
                       f"{' on ' + e.host if e.host else ''}{' (try ' + str(e.attempts) + ')' if e.attempts > 1 else ''}"
                       f"{' ' + e.note if e.note else ''}\n")
        self.out.flush()


# ---------------------------------------------------------------- driver
@dataclass
class Options:
    lib: Path = DEFAULT_LIB
    max_retries: int = 2
    num_cpus: int | None = None
    live: bool | None = None          # None: when stdout is a terminal
    crash_once: str | None = None     # tests: the first attempt of this task kills its worker
    crash_marker_dir: Path | None = None
    check_code: bool | None = None    # workers compare their code version with the driver's; None: on a cluster
    out: TextIO = sys.stdout


@dataclass
class Outcome:
    entries: dict[str, Entry]
    wall_s: float
    summary_path: Path | None

    def keys(self, state: str) -> list[str]:
        return [k for k, e in self.entries.items() if e.state == state]


def _ray():
    import ray  # only here: nothing outside tools/matrix imports Ray
    return ray


def ensure_ray(num_cpus: int | None = None) -> None:
    """Connect to RAY_ADDRESS if set, else start a local Ray with num_cpus (default: the machine's cores)."""
    ray = _ray()
    if ray.is_initialized():
        return
    addr = os.environ.get("RAY_ADDRESS")
    if addr:
        ray.init(address=addr, log_to_driver=False)
    else:
        # address="local": a new instance even when another Ray runs on this machine (ray.init() would join
        # the last one started by `ray start` or a test cluster)
        ray.init(address="local", num_cpus=num_cpus or os.cpu_count() or 1, include_dashboard=False,
                 log_to_driver=False)


def _make_remote(max_retries: int):
    ray = _ray()
    remote = ray.remote(num_cpus=1, max_retries=max_retries, retry_exceptions=False)(execute)

    @ray.remote(num_cpus=0)
    class Board:
        """Where tasks say that they started (host, pid, time); the driver reads it for the live table."""

        def __init__(self) -> None:
            self.starts: dict[str, list[tuple[str, int, float]]] = {}

        def started(self, key: str, host: str, pid: int, t: float) -> None:
            self.starts.setdefault(key, []).append((host, pid, t))

        def snapshot(self) -> dict[str, list[tuple[str, int, float]]]:
            return self.starts

    return remote, Board


def task_record(t: Task, res: Mapping[str, Any], attempts: int, m: Matrix) -> dict[str, Any]:
    return {"task": spec.as_dict(t), "matrix": {"name": m.name, "file": str(m.source.relative_to(REPO))
                                                 if m.source.is_relative_to(REPO) else str(m.source)},
            "host": res.get("host"), "attempts": attempts, "wall_s": round(float(res.get("wall_s", 0.0)), 3),
            "finished_utc": dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds")}


def run_matrix(m: Matrix, store: Store, tasks: Sequence[Task], opts: Options) -> Outcome:
    """Submit `tasks` (trainings and evaluations of `m` missing from `store`) to Ray and write what comes back."""
    ray = _ray()
    ensure_ray(opts.num_cpus)
    remote, Board = _make_remote(opts.max_retries)
    board = Board.remote()
    check = opts.check_code if opts.check_code is not None else bool(os.environ.get("RAY_ADDRESS"))
    wopts = {"lib": str(opts.lib), "repo": str(REPO), "check_code": check,
             "crash_once": opts.crash_once,
             "crash_marker_dir": str(opts.crash_marker_dir) if opts.crash_marker_dir else None}
    entries = {t.key: Entry(t) for t in tasks}
    live = opts.live if opts.live is not None else opts.out.isatty()
    prog = Progress(entries, out=opts.out, live=live)
    todo = {t.key for t in tasks}
    refs: dict[str, Any] = {}
    def upstream(t: Task, key: str, names: tuple[str, ...]) -> Any:
        """The ref of a training this run schedules, else its stored files put into the object store."""
        if key in refs:
            return refs[key]
        tr = m.task(key)
        if not store.done(tr):
            raise RuntimeError(f"{t.key}: training {key} is neither done nor scheduled")
        return ray.put({"ok": True, "files": store.train_files(tr, names)})

    for t in tasks:   # jammers, then trainings, then evaluations in m.tasks: a task's upstream refs exist first
        dep: Any = None
        pol = m.policies[t.policy]
        if t.kind == "eval" and pol.trainer == "committed":
            files = {n: (REPO / pol.path / n).read_bytes() for n in (pol.evaluate, "provenance.json")}
            dep = ray.put({"ok": True, "files": files})
        elif t.kind == "eval":
            dep = upstream(t, t.needs, (pol.evaluate, "provenance.json"))
        jdep = upstream(t, t.jammer_needs, JAMMER_FILES) if t.jammer_needs else None
        refs[t.key] = remote.remote(spec.as_dict(t), dep, wopts, board, jdep)
    pending = {refs[k]: k for k in todo}
    last_draw = 0.0
    while pending:
        ready, _ = ray.wait(list(pending), num_returns=1, timeout=1.0)
        starts = ray.get(board.snapshot.remote())
        for key, s in starts.items():
            e = entries.get(key)
            if e is None:
                continue
            e.attempts = len(s)
            if e.state == "queued":
                e.state, e.host, e.started = "running", s[-1][0], s[-1][2]
                prog.event(e)
            elif e.state == "running" and s[-1][2] != e.started:
                e.host, e.started, e.note = s[-1][0], s[-1][2], "(retried: worker died)"
                prog.event(e)
        for ref in ready:
            key = pending.pop(ref)
            e = entries[key]
            try:
                res = ray.get(ref)
            except Exception as exc:  # noqa: BLE001 - a worker that died more than max_retries times, a Ray error
                blocked = any(k in entries and entries[k].state != "done" for k in (e.task.needs, e.task.jammer_needs)
                              if k)
                res = {"ok": False, "blocked": blocked, "log": f"{type(exc).__name__}: {exc}\n".encode(),
                       "wall_s": time.time() - (e.started or prog.t0), "host": e.host}
            e.wall_s = float(res.get("wall_s", 0.0))
            e.host = str(res.get("host") or e.host)
            e.attempts = max(e.attempts, 1)
            rec = task_record(e.task, res, e.attempts, m)
            if res.get("ok"):
                if e.task.kind == "train":
                    store.put_train(e.task, res["files"], rec, res["log"])
                else:
                    store.put_eval(e.task, {**rec, "record": res["record"]}, res["log"])
                e.state = "done"
            else:
                path = store.put_failed(e.task, {**rec, "returncode": res.get("returncode")}, res["log"])
                e.state = "blocked" if res.get("blocked") else "failed"
                e.note = f"log: {path}"
            prog.event(e)
        if time.time() - last_draw >= 1.0 or not pending:
            prog.draw()
            last_draw = time.time()
    wall = time.time() - prog.t0
    summary = write_summary(m, store, entries, wall)
    return Outcome(entries, wall, summary)


def write_summary(m: Matrix, store: Store, entries: Mapping[str, Entry], wall_s: float) -> Path:
    stamp = dt.datetime.now(dt.timezone.utc).strftime("%Y%m%dT%H%M%SZ")
    rec = {"matrix": m.name, "code": m.code, "wall_s": round(wall_s, 3),
           "tasks": [{"key": e.task.key, "kind": e.task.kind, "address": e.task.address, "state": e.state,
                      "attempts": e.attempts, "wall_s": None if e.wall_s is None else round(e.wall_s, 3),
                      "host": e.host} for e in entries.values()]}
    path = store.root / "runs" / f"{stamp}-{os.getpid()}.json"
    store.write_json(path, rec)
    return path


def summary_lines(out: Outcome) -> list[str]:
    es = list(out.entries.values())
    c = {s: sum(e.state == s for e in es) for s in STATES}
    busy = sum(e.wall_s or 0.0 for e in es)
    lines = [f"summary: {len(es)} tasks: " + ", ".join(f"{c[s]} {s}" for s in STATES if c[s])
             + f"; matrix wall {out.wall_s:.1f} s, task time {busy:.1f} s"
             + (f" (x{busy / out.wall_s:.2f} parallel)" if out.wall_s > 0 else "")]
    for kind in ("train", "eval"):
        w = sorted(e.wall_s for e in es if e.task.kind == kind and e.state == "done" and e.wall_s is not None)
        if w:
            lines.append(f"  {kind}: {len(w)} done, wall per task min {w[0]:.1f} s, median {w[len(w) // 2]:.1f} s, "
                         f"max {w[-1]:.1f} s")
    for e in es:
        if e.state in ("failed", "blocked"):
            lines.append(f"  {e.state.upper()} {e.task.key} (tries {e.attempts}): {e.note}")
    retried = [e.task.key for e in es if e.attempts > 1]
    if retried:
        lines.append(f"  retried after a worker died: {', '.join(retried)}")
    if out.summary_path is not None:
        lines.append(f"  run record: {out.summary_path}")
    return lines


EVAL_EXPECT_S = 10.0   # one 5000-episode row as a task on a free core: measured 9.6 s (6.4 s of episodes,
                       # 3.2 s of start-up: Python, torch, the world library)
ESTIMATE_CORES = (2, 16, 64, 256)


def estimate_wall_s(tasks: Sequence[Task], cores: int, eval_s: float = EVAL_EXPECT_S,
                    unknown_train_s: float = 0.0) -> float:
    """Makespan of `tasks` on `cores` one-core slots by list scheduling: a task may start when the tasks it
    needs (its training, its jammer) are done, and of those that may, the one with the longest chain of work
    after it goes first (critical path; with no jammers: longest trainings first, each evaluation as soon as
    its training is done). What Ray's scheduler does with these dependencies, less its overhead; tasks done
    before (not in `tasks`) count as done at 0."""
    import heapq
    dur = {t.key: (t.expect_s or unknown_train_s) if t.kind == "train" else eval_s for t in tasks}
    deps = {t.key: [k for k in (t.needs, t.jammer_needs) if k and k in dur] for t in tasks}
    after: dict[str, list[str]] = {k: [] for k in dur}
    for k, ds in deps.items():
        for d in ds:
            after[d].append(k)
    tail: dict[str, float] = {}

    def chain(k: str) -> float:                  # this task and the longest chain of tasks waiting on it
        if k not in tail:
            tail[k] = dur[k] + max((chain(a) for a in after[k]), default=0.0)
        return tail[k]

    end: dict[str, float] = {}
    free = [0.0] * cores
    left = sorted(dur, key=lambda k: -chain(k))
    while left:
        k = next(k for k in left if all(d in end for d in deps[k]))
        left.remove(k)
        start = max(heapq.heappop(free), max((end[d] for d in deps[k]), default=0.0))
        end[k] = start + dur[k]
        heapq.heappush(free, end[k])
    return max(end.values(), default=0.0)


def plan_lines(m: Matrix, store: Store, todo: Sequence[Task]) -> list[str]:
    done = [t.key for t in m.tasks if store.done(t)]
    lines = [spec.describe(m, done), f"store {store.root}"]
    for p in m.policies.values():
        if p.trainer == "committed":
            lines.append(f"  {p.name:16s} committed {p.path}  {p.group}")
            continue
        n_done = sum(store.done(m.task(f"{p.name}_s{s}")) for s in p.seeds)
        what = f"recipe {p.recipe:10s}" + (f" vs {p.jammer}" if p.jammer else "")
        lines.append(f"  {p.name:16s} {what} seeds {p.n_seeds} ({n_done} trained)  {p.group}")
    train_s = [t.expect_s for t in todo if t.kind == "train" and t.expect_s]
    if train_s:
        n_eval = sum(t.kind == "eval" for t in todo)
        lines.append(f"  missing trainings of known duration: {len(train_s)}, {sum(train_s) / 3600:.1f} core-h "
                     f"(longest {max(train_s) / 60:.0f} min); {n_eval} evaluations at ~{EVAL_EXPECT_S:g} s")
        lines.append("  expected wall: " + ", ".join(f"{c} cores {estimate_wall_s(todo, c) / 3600:.2f} h"
                                                     for c in ESTIMATE_CORES))
    return lines


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.matrix.run", description=__doc__.splitlines()[0])
    p.add_argument("--matrix", type=Path, default=DEFAULT_MATRIX)
    p.add_argument("--store", type=Path, default=DEFAULT_STORE)
    p.add_argument("--lib", type=Path, default=DEFAULT_LIB, help="libujworld.so the tasks use")
    p.add_argument("--dry-run", action="store_true", help="print the plan (what is missing) and stop")
    p.add_argument("--seeds", type=int, default=None, help="seeds per policy for every policy (overrides the file)")
    p.add_argument("--only", default=None, help="regex on task keys: run only the matching missing tasks "
                                                 "(and the trainings they need)")
    p.add_argument("--num-cpus", type=int, default=None, help="local Ray: cores to use (default: all)")
    p.add_argument("--max-retries", type=int, default=2, help="retries of a task whose worker died")
    p.add_argument("--no-live", action="store_true", help="one line per event instead of the redrawn table")
    p.add_argument("--list", action="store_true", help="with --dry-run: every missing task")
    p.add_argument("--code-version", default=None,
                   help="file results under this code version instead of the tree's (tests; a pinned store)")
    a = p.parse_args(argv)
    m = spec.load(a.matrix, seeds=a.seeds, code=a.code_version)
    store = Store(a.store)
    cleaned = store.clean_tmp()
    todo = [t for t in m.tasks if not store.done(t)]
    if a.only:
        rx = re.compile(a.only)
        keep = {t.key for t in todo if rx.search(t.key)}
        by_key = {t.key: t for t in todo}
        grow = set(keep)
        while grow:                              # what they need, and what that needs (a defence's jammer)
            grow = {k for t in (by_key[g] for g in grow) for k in (t.needs, t.jammer_needs)
                    if k in by_key and k not in keep}
            keep |= grow
        todo = [t for t in todo if t.key in keep]
    for line in plan_lines(m, store, todo):
        print(line)
    if cleaned:
        print(f"  removed {cleaned} half-written entries of a killed run from {store.root / 'tmp'}")
    print(f"  to run: {sum(t.kind == 'train' for t in todo)} trainings, {sum(t.kind == 'eval' for t in todo)} evaluations")
    if a.dry_run:
        if a.list:
            for t in todo:
                print(f"    {t.kind:5s} {t.key:44s} {t.address}")
        return 0
    if not todo:
        print("nothing to do")
        return 0
    if not a.lib.is_file():
        print(f"no {a.lib}: build it with `make world-release` (or pass --lib)", file=sys.stderr)
        return 2
    out = run_matrix(m, store, todo, Options(lib=a.lib.resolve(), max_retries=a.max_retries, num_cpus=a.num_cpus,
                                             live=False if a.no_live else None))
    for line in summary_lines(out):
        print(line)
    return 0 if all(e.state == "done" for e in out.entries.values()) else 1


if __name__ == "__main__":
    raise SystemExit(main())
