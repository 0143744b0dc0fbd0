"""make bench-train: wall time of a D3QN training until it first reaches the no-jammer bar.

Usage:
  python -m tools.bench.train [--runs new,old] [--cap-s 1800] [--out build/bench/train] \
      [--md results/bench_train.md] [--png results/bench_train.png] [--parallel 2]

Each run is `python -m uavjam_rl.train` with its recipe (RUNS below) plus the bar: a greedy
validation of 1000 episodes (validation seed 2_000_000 + seed, no jammer, the scenario's deadline)
every 50,000 env steps, and the run stops at the first validation with SR >= 98% and DR >= 98%
(--stop-sr / --stop-dr), or at the cap. The runs go side by side (one core each, torch one
thread), so they share the machine alike. The report gives, per run: the wall time, env steps and
gradient updates at the first validation over the bar (or "not reached" with the best one), and
the curves of SR and DR against wall time in one PNG. The machine header (CPU, load) comes first:
only figures of one report compare.
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

BAR_SR, BAR_DR = 0.98, 0.98
EVAL = ["--eval-episodes", "1000", "--eval-every", "50000", "--stop-sr", str(BAR_SR), "--stop-dr", str(BAR_DR),
        "--checkpoint-every", "0", "--no-progress"]


@dataclasses.dataclass(frozen=True)
class Run:
    name: str
    what: str
    args: tuple[str, ...]


RUNS = {
    "new": Run("new", "today's learner: recipe ground (oracle demonstrations, margin loss annealed to the plain "
                      "D3QN loss)", ("--recipe", "ground", "--defence", "none")),
    "old": Run("old", "the learner of the v1 policies: recipe ground-d100's settings (no demonstrations) on today's "
                      "scenario", ("--recipe", "ground-d100", "--defence", "none", "--scenario",
                                   "firmware_sim/world/scenario_default.json")),
}


def _read_csv(path: Path) -> list[dict[str, Any]]:
    if not path.exists():
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def summary(out: Path) -> dict[str, Any]:
    """The first validation over the bar (or the best one) of a run directory."""
    rows = _read_csv(out / "validation.csv")
    for r in rows:
        if float(r["sr"]) >= BAR_SR and float(r["dr"]) >= BAR_DR:
            return {"reached": True, **{k: float(r[k]) for k in ("wall_s", "env_steps", "updates", "sr", "dr")}}
    if not rows:
        return {"reached": False}
    best = max(rows, key=lambda r: float(r["score"]))
    return {"reached": False, "validations": len(rows),
            "last_wall_s": float(rows[-1]["wall_s"]), "last_env_steps": float(rows[-1]["env_steps"]),
            **{f"best_{k}": float(best[k]) for k in ("wall_s", "env_steps", "updates", "sr", "dr")}}


def plot(outs: dict[str, Path], png: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for name, out in outs.items():
        rows = _read_csv(out / "validation.csv")
        t = [float(r["wall_s"]) / 60 for r in rows]
        ax[0].plot(t, [100 * float(r["sr"]) for r in rows], "o-", label=name)
        ax[1].plot(t, [100 * float(r["dr"]) for r in rows], "o-", label=name)
    for a_, lab in zip(ax, ("SR (%)", "DR (%)")):
        a_.axhline(100 * BAR_SR, color="k", lw=0.8, ls="--")
        a_.set_xlabel("wall time (min)")
        a_.set_ylabel(f"validation {lab}, 1000 episodes")
        a_.set_ylim(0, 101)
        a_.grid(alpha=0.3)
        a_.legend()
    fig.suptitle("make bench-train: time to SR >= 98% and DR >= 98% with no jammer")
    fig.tight_layout()
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=90)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.bench.train", description=__doc__.splitlines()[0])
    ap.add_argument("--runs", default="new,old", help="comma-separated runs of RUNS (default: %(default)s)")
    ap.add_argument("--cap-s", type=float, default=1800.0, help="wall-time cap per run in s (default: %(default)s)")
    ap.add_argument("--seed", type=int, default=1, help="training seed of every run (default: %(default)s)")
    ap.add_argument("--out", type=Path, default=Path("build/bench/train"), help="run directories")
    ap.add_argument("--md", type=Path, default=None, help="write the report (markdown) here")
    ap.add_argument("--png", type=Path, default=None, help="write the curves here")
    ap.add_argument("--header", type=Path, default=None, help="machine header to put first (tools/bench/machine.sh)")
    ap.add_argument("--extra", default="", help="more flags for every run (e.g. '--total-steps 20000' for a smoke run)")
    a = ap.parse_args(argv)
    names = [n for n in a.runs.split(",") if n]
    bad = [n for n in names if n not in RUNS]
    if bad or not names:
        ap.error(f"--runs: unknown {bad}; known: {', '.join(RUNS)}")
    if a.cap_s <= 0:
        ap.error("--cap-s must be > 0")
    outs = {n: a.out / n for n in names}
    procs: dict[str, subprocess.Popen[bytes]] = {}
    t0 = time.time()
    for n in names:
        outs[n].mkdir(parents=True, exist_ok=True)
        cmd = [sys.executable, "-m", "uavjam_rl.train", *RUNS[n].args, *EVAL, "--seed", str(a.seed),
               "--max-wall-s", str(a.cap_s), "--out", str(outs[n]), *a.extra.split()]
        log = open(outs[n] / "train.log", "wb")
        print(f"bench-train: {n}: {' '.join(cmd[1:])} (log {outs[n] / 'train.log'})", file=sys.stderr)
        procs[n] = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)
    done: set[str] = set()
    while len(done) < len(procs):
        time.sleep(10)
        for n, p in procs.items():
            if n not in done and p.poll() is not None:
                done.add(n)
                print(f"bench-train: {n} finished (exit {p.returncode}) after {time.time() - t0:.0f} s",
                      file=sys.stderr)
        live = ", ".join(f"{n}: {len(_read_csv(outs[n] / 'validation.csv'))} validations" for n in names)
        print(f"bench-train: {time.time() - t0:.0f} s; {live}", file=sys.stderr, flush=True)
    failed = [n for n, p in procs.items() if p.returncode != 0]
    lines = [a.header.read_text().rstrip(), ""] if a.header and a.header.exists() else []
    lines += ["# make bench-train", "",
              f"Time until a greedy validation of 1000 episodes (no jammer) first reaches SR >= {BAR_SR:.0%} and "
              f"DR >= {BAR_DR:.0%}; validations every 50,000 env steps, cap {a.cap_s:.0f} s per run, the runs side "
              f"by side, one core each. Run directories: {a.out}.", "",
              "| run | what | reached | wall (min) | env steps | updates | SR | DR |",
              "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: |"]
    res = {}
    for n in names:
        s = summary(outs[n])
        res[n] = s
        if s.get("reached"):
            lines.append(f"| {n} | {RUNS[n].what} | yes | {s['wall_s'] / 60:.1f} | {s['env_steps']:,.0f} | "
                         f"{s['updates']:,.0f} | {100 * s['sr']:.1f} | {100 * s['dr']:.1f} |")
        elif "best_sr" in s:
            lines.append(f"| {n} | {RUNS[n].what} | no, in {s['last_wall_s'] / 60:.1f} min; best validation at "
                         f"{s['best_wall_s'] / 60:.1f} min | - | {s['last_env_steps']:,.0f} (all) | "
                         f"{s['best_updates']:,.0f} (at best) | {100 * s['best_sr']:.1f} | {100 * s['best_dr']:.1f} |")
        else:
            lines.append(f"| {n} | {RUNS[n].what} | no validation | - | - | - | - | - |")
    if a.png:
        plot(outs, a.png)
        lines += ["", f"Curves: {a.png.name}"]
    text = "\n".join(lines) + "\n"
    print(text)
    if a.md:
        a.md.parent.mkdir(parents=True, exist_ok=True)
        a.md.write_text(text)
        a.md.with_suffix(".json").write_text(json.dumps({"runs": {n: {"what": RUNS[n].what, "args": list(RUNS[n].args),
                                                                      **res[n]} for n in names},
                                                         "cap_s": a.cap_s, "seed": a.seed}, indent=2) + "\n")
    if failed:
        print(f"bench-train: runs failed: {failed} (logs in {a.out})", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
