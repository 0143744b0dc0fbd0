"""Environment steps per second: the C world (libujworld via uavjam_rl.world) beside numpy.

Usage: .venv/bin/python -m tools.bench.env [--reps 5] [--rep-seconds 0.3] [--batch 1 16 256]
                                           [--cpu N] [--strict]

One core: the process pins itself to one CPU (os.sched_setaffinity) and sets
OMP / OpenBLAS / MKL threads to 1 before numpy is imported. For each batch
size, both worlds run the default scenario (no jammer, 2 other UAVs on ORCA)
with uniformly random actions from a seeded numpy generator, finished slots
auto-reset under a mask (World.reset(mask=...)) with fresh episode indices; both
get the same actions and the same episodes. The actions are drawn before each
timed repetition; stepping and the resets are timed. Each repetition runs a fixed
number of steps, sized from a warm-up so that it takes about --rep-seconds; the
table gives the median of --reps repetitions (and the spread, min..max).

The C column is what Python training gets: uavjam_rl.world.World.step (ctypes,
with its argument checks) on the release build (`make world-release`). The numpy
column is tools/bench/numpy_baseline.py, the same physics vectorised over the batch (see
its docstring for what it includes and simplifies).

Targets: >= 200,000 env-steps/s at 256 episodes per batch, and the C
world >= 20x the numpy baseline at batch 1. Exit status 0, or 1 with --strict
when a target is missed.
"""
from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"  # before numpy is imported (OPENBLAS_CORETYPE is left as it is)

import argparse  # noqa: E402
import platform  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any, Callable  # noqa: E402

TARGET_256 = 200_000.0
TARGET_RATIO_1 = 20.0
SEED = 20240901


def pin(cpu: int | None) -> int:
    """Pin this process to one CPU (the given one, else CPU 0 if allowed, else the first allowed)."""
    allowed = sorted(os.sched_getaffinity(0))
    if cpu is None:
        cpu = 0 if 0 in allowed else allowed[0]
    os.sched_setaffinity(0, {cpu})
    return cpu


def threadpool_report() -> str:
    try:
        from threadpoolctl import threadpool_info  # type: ignore[import-not-found]
    except ImportError:
        return "threadpoolctl not installed"
    pools = threadpool_info()
    if not pools:
        return "threadpoolctl: no native thread pools loaded"
    return "threadpoolctl: " + "; ".join(
        f"{p.get('internal_api')} {p.get('version')} num_threads={p.get('num_threads')}"
        f"{' coretype=' + str(p.get('architecture')) if p.get('architecture') else ''}" for p in pools)


class Runner:
    """Steps one world with random actions and auto-reset, the same way for C and numpy."""

    def __init__(self, make: Callable[[int], Any], batch: int, n_actions: int) -> None:
        import numpy as np

        self.np = np
        self.world = make(batch)
        self.batch = batch
        self.n_actions = n_actions
        self.rng = np.random.default_rng(SEED)
        self.next_episode = batch
        self.world.reset(SEED, np.arange(batch, dtype=np.uint64))

    def run(self, steps: int) -> float:
        """Seconds for `steps` batched steps (with auto-resets)."""
        np = self.np
        actions = self.rng.integers(0, self.n_actions, size=(steps, self.batch), dtype=np.int32)
        episodes = np.zeros(self.batch, np.uint64)
        world = self.world
        t0 = time.perf_counter()
        for a in actions:
            _, _, term, trunc, _ = world.step(a)
            done = term | trunc
            if done.any():
                k = int(done.sum())
                episodes[done] = np.arange(self.next_episode, self.next_episode + k, dtype=np.uint64)
                self.next_episode += k
                world.reset(SEED, episodes, mask=done)
        return time.perf_counter() - t0


def measure(runner: Runner, reps: int, rep_seconds: float) -> tuple[float, float, float, int]:
    """(median, min, max) env-steps/s over reps, and the steps per repetition."""
    # warm-up, then size a repetition to about rep_seconds
    steps = 8
    while True:
        el = runner.run(steps)
        if el >= 0.05 or steps >= 1 << 20:
            break
        steps *= 4
    steps = max(20, int(steps * rep_seconds / el))
    rates = [steps * runner.batch / runner.run(steps) for _ in range(reps)]
    return statistics.median(rates), min(rates), max(rates), steps


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--batch", type=int, nargs="+", default=[1, 16, 256], help="episodes per batch")
    ap.add_argument("--reps", type=int, default=5, help="timed repetitions per world and batch size")
    ap.add_argument("--rep-seconds", type=float, default=0.3, help="target length of one repetition")
    ap.add_argument("--cpu", type=int, default=None, help="CPU to pin to (default 0)")
    ap.add_argument("--scenario", type=Path, default=None, help="scenario JSON (default: the default scenario)")
    ap.add_argument("--lib", type=Path, default=None, help="libujworld.so (default build/release)")
    ap.add_argument("--strict", action="store_true", help="exit 1 when a target is missed")
    args = ap.parse_args(argv)

    cpu = pin(args.cpu)
    import numpy as np

    repo = Path(__file__).resolve().parents[2]
    if str(repo) not in sys.path:
        sys.path.insert(0, str(repo))
    from tools.bench.numpy_baseline import NumpyWorld
    from uavjam_rl import provenance as prov
    from uavjam_rl.world import DEFAULT_SCENARIO, World, WorldConfig

    scenario = args.scenario or DEFAULT_SCENARIO
    config = WorldConfig.from_scenario(scenario, args.lib)
    probe = World(1, config, scenario, args.lib)
    n_actions = probe.n_actions
    probe.close()

    print("== environment steps per second, random actions, auto-reset (make bench)")
    print(f"   one core: pinned to CPU {cpu} (affinity {sorted(os.sched_getaffinity(0))}); "
          f"OMP/OPENBLAS/MKL_NUM_THREADS=1; OPENBLAS_CORETYPE={os.environ.get('OPENBLAS_CORETYPE', '(unset)')}; "
          f"{threadpool_report()}")
    print(f"   python {platform.python_version()}, numpy {np.__version__}; scenario {prov.portable(str(scenario))}; "
          f"jammer {config.jammer.value}; {n_actions} actions; median of {args.reps} repetitions of ~{args.rep_seconds} s")
    print("   C = libujworld through uavjam_rl.world.World (ctypes); numpy = tools/bench/numpy_baseline.py, same physics")
    print()
    hdr = f"{'batch':>6} {'C env-steps/s':>15} {'(min..max)':>21} {'numpy env-steps/s':>18} {'(min..max)':>19} {'ratio':>8}"
    print(hdr)
    print("-" * len(hdr))
    results: dict[int, tuple[float, float]] = {}
    for b in args.batch:
        c_run = Runner(lambda n: World(n, config, scenario, args.lib), b, n_actions)
        n_run = Runner(lambda n: NumpyWorld.from_config(n, config, scenario), b, n_actions)
        c_med, c_lo, c_hi, _ = measure(c_run, args.reps, args.rep_seconds)
        n_med, n_lo, n_hi, _ = measure(n_run, args.reps, args.rep_seconds)
        c_run.world.close()
        results[b] = (c_med, n_med)
        print(f"{b:>6} {c_med:>15,.0f} {f'({c_lo:,.0f}..{c_hi:,.0f})':>21} {n_med:>18,.0f} "
              f"{f'({n_lo:,.0f}..{n_hi:,.0f})':>19} {c_med / n_med:>7.1f}x", flush=True)
    print()
    ok = True
    if 256 in results:
        c = results[256][0]
        passed = c >= TARGET_256
        ok &= passed
        print(f"target: >= {TARGET_256:,.0f} env-steps/s at batch 256: {c:,.0f}  {'PASS' if passed else 'FAIL'}")
    if 1 in results:
        r = results[1][0] / results[1][1]
        passed = r >= TARGET_RATIO_1
        ok &= passed
        print(f"target: >= {TARGET_RATIO_1:.0f}x the numpy baseline at batch 1: {r:.1f}x  {'PASS' if passed else 'FAIL'}")
    return 0 if ok or not args.strict else 1


if __name__ == "__main__":
    sys.exit(main())
