"""Statistics over training seeds from a matrix's store: spread, interquartile mean and its bootstrap 95% interval.

Usage: python -m tools.matrix.stats [--matrix tools/matrix/matrix.toml] [--store results/matrix]
       [--out FILE.md] [--json FILE.json] [--reps 2000]

For one configuration (a policy of the matrix, trained over seeds 1..N; a committed policy on a row that flies
a matrix jammer: over that jammer's seeds) and one evaluation row, each seed gives one SR and one DR (the metrics of `uavjam_rl.evaluate` over the row's episodes). Over the seeds:
n, mean, sample std, min, max, and the interquartile mean (IQM, the 25%-trimmed mean of rliable:
scipy.stats.trim_mean(x, 0.25)) with its stratified bootstrap 95% interval (rliable
library.get_interval_estimates, percentile method, resampling seeds within each row). With fewer than 4
seeds the IQM trims nothing and equals the mean; the interval still shows how far one seed moves it.
Several rows at once (table_statistics) give the IQM over seeds x rows, stratified by row.

The paper scripts call `policy_row_statistics(policy, row)` (one cell) or `table_statistics(policy, rows)`;
`markdown_table` renders a list of cells. No Ray here (rliable only).
"""
from __future__ import annotations

import argparse
import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np
import numpy.typing as npt

from tools.matrix import spec
from tools.matrix.store import Store

REPO = spec.REPO
DEFAULT_MATRIX = REPO / "tools/matrix/matrix.toml"
DEFAULT_STORE = REPO / "results/matrix"
METRICS = ("sr", "dr")
DEFAULT_REPS = 2000      # bootstrap replications: 10000 took 13 s per cell at load 10 here (rliable loops in Python)
BOOTSTRAP_SEED = 0


@dataclass(frozen=True)
class SeedStats:
    """Spread and IQM of one metric over seeds (fractions, not percent); nan where a seed has no value."""

    n: int
    mean: float
    std: float            # sample standard deviation (ddof 1); 0 for one seed
    min: float
    max: float
    iqm: float
    ci_lo: float          # stratified bootstrap 95% interval of the IQM
    ci_hi: float

    def as_dict(self) -> dict[str, float | int]:
        return asdict(self)


def iqm(scores: npt.ArrayLike) -> float:
    """Interquartile mean of all values (rliable.metrics.aggregate_iqm)."""
    from rliable import metrics
    return float(metrics.aggregate_iqm(np.asarray(scores, dtype=np.float64)))


def seed_stats(scores: npt.ArrayLike, reps: int = DEFAULT_REPS, seed: int = BOOTSTRAP_SEED) -> SeedStats:
    """Statistics of `scores`, shape (n_seeds,) or (n_seeds, n_rows), over seeds; reproducible for a given seed.

    rliable's StratifiedBootstrap draws from numpy's global generator: it is seeded here and restored after.
    """
    from rliable import library, metrics
    x = np.asarray(scores, dtype=np.float64)
    if x.ndim == 1:
        x = x[:, None]
    if x.ndim != 2 or x.shape[0] < 1:
        raise ValueError(f"scores must be (n_seeds,) or (n_seeds, n_rows), got shape {x.shape}")
    n = int(x.shape[0])
    if not np.all(np.isfinite(x)):
        nan = math.nan
        return SeedStats(n, nan, nan, nan, nan, nan, nan, nan)
    per_seed = x.mean(axis=1)
    std = float(per_seed.std(ddof=1)) if n > 1 else 0.0
    point = float(metrics.aggregate_iqm(x))
    if n == 1:
        lo = hi = point
    else:
        state = np.random.get_state()
        try:
            np.random.seed(seed)
            _, ci = library.get_interval_estimates({"x": x}, lambda s: np.array([metrics.aggregate_iqm(s)]),
                                                   reps=reps)
        finally:
            np.random.set_state(state)
        lo, hi = float(ci["x"][0, 0]), float(ci["x"][1, 0])
    return SeedStats(n, float(per_seed.mean()), std, float(per_seed.min()), float(per_seed.max()), point, lo, hi)


# ---------------------------------------------------------------- reading the store
def _metric(record: Mapping[str, Any], key: str) -> float:
    v = record["record"]["metrics"][key]
    v = v["value"] if isinstance(v, Mapping) else v
    return math.nan if v is None else float(v)


def per_seed(m: spec.Matrix, store: Store, policy: str, row: str, episodes: int | None = None,
             exact: bool = False) -> dict[int, dict[str, Any]]:
    """seed -> {sr, dr, key, address, current, path} for the evaluations of `policy` on `row` in the store.

    current: the record's address is the one this matrix computes now (same code version, recipe, row).
    exact=False also takes, for a seed without a current record, its newest record under another address.
    """
    tasks = [t for t in m.tasks if t.kind == "eval" and t.policy == policy and t.row == row
             and (episodes is None or t.episodes == episodes)]
    if not tasks:
        raise KeyError(f"matrix {m.name} has no evaluation of {policy} on {row}"
                       + (f" with {episodes} episodes" if episodes else ""))
    eps = episodes if episodes is not None else max(t.episodes for t in tasks)
    out: dict[int, dict[str, Any]] = {}
    for t in (t for t in tasks if t.episodes == eps):
        path = store.eval_json(t)
        current = path.is_file()
        if not current and not exact:
            found = store.find_evals(t.key)
            path = found[0] if found else path
        if path.is_file():
            rec = json.loads(path.read_text())
            out[t.seed] = {"sr": _metric(rec, "sr"), "dr": _metric(rec, "dr"), "key": t.key,
                           "address": rec["task"]["address"], "current": current, "path": str(path),
                           "episodes": eps}
    return out


def _cell(policy: str, rows: Sequence[str], seeds: list[int], values: dict[str, npt.NDArray[np.float64]],
          per: Any, expected: list[int], reps: int) -> dict[str, Any]:
    return {"policy": policy, "rows": list(rows), "seeds": seeds,
            "missing_seeds": [s for s in expected if s not in seeds], "per_seed": per,
            **{k: (seed_stats(values[k], reps).as_dict() if seeds else None) for k in METRICS}}


def policy_row_statistics(policy: str, row: str, episodes: int | None = None, store: Path = DEFAULT_STORE,
                          matrix: Path = DEFAULT_MATRIX, reps: int = DEFAULT_REPS, exact: bool = False,
                          m: spec.Matrix | None = None) -> dict[str, Any]:
    """One table cell over training seeds: the per-seed SR/DR and their statistics (see the module docstring).

    Returns {"policy", "rows": [row], "seeds", "missing_seeds", "per_seed": {seed: {sr, dr, key, address,
    current, path, episodes}}, "sr": SeedStats dict or None, "dr": ...}. Values are fractions.
    Raises KeyError when the matrix has no such evaluation.
    """
    m = m or spec.load(matrix)
    per = per_seed(m, Store(store), policy, row, episodes, exact)
    seeds = sorted(per)
    values = {k: np.array([per[s][k] for s in seeds]) for k in METRICS}
    return _cell(policy, [row], seeds, values, per, spec.expected_seeds(m, policy, row), reps)


def table_statistics(policy: str, rows: Sequence[str], episodes: int | None = None, store: Path = DEFAULT_STORE,
                     matrix: Path = DEFAULT_MATRIX, reps: int = DEFAULT_REPS, exact: bool = False,
                     m: spec.Matrix | None = None) -> dict[str, Any]:
    """A policy over several rows: IQM over seeds x rows, bootstrap stratified by row (seeds with every row)."""
    m = m or spec.load(matrix)
    st = Store(store)
    pers = {r: per_seed(m, st, policy, r, episodes, exact) for r in rows}
    seeds = sorted(set.intersection(*(set(p) for p in pers.values()))) if pers else []
    values = {k: np.array([[pers[r][s][k] for r in rows] for s in seeds]).reshape(len(seeds), len(rows))
              for k in METRICS}
    expected = sorted(set.intersection(*(set(spec.expected_seeds(m, policy, r)) for r in rows))) if rows else []
    return _cell(policy, rows, seeds, values, pers, expected, reps)


# ---------------------------------------------------------------- markdown
def _pct(v: float) -> str:
    return "nan" if not math.isfinite(v) else f"{100.0 * v:.1f}"


def _fmt(s: Mapping[str, Any] | None) -> tuple[str, str]:
    if s is None:
        return "-", "-"
    spread = f"{_pct(s['mean'])} ± {_pct(s['std'])} [{_pct(s['min'])}, {_pct(s['max'])}]"
    return spread, f"{_pct(s['iqm'])} [{_pct(s['ci_lo'])}, {_pct(s['ci_hi'])}]"


def markdown_table(cells: Sequence[Mapping[str, Any]], title: str = "") -> str:
    """Rows: policy, evaluation row(s), seeds; SR and DR as mean ± std [min, max] and IQM [95% CI], percent."""
    head = ("| policy | row | seeds | SR % mean ± std [min, max] | SR % IQM [95% CI] | "
            "DR % mean ± std [min, max] | DR % IQM [95% CI] |")
    lines = ([f"{title}", ""] if title else []) + [head, "|" + "---|" * 7]
    for c in cells:
        sr, sri = _fmt(c.get("sr"))
        dr, dri = _fmt(c.get("dr"))
        seeds = f"{len(c['seeds'])}" + (f" (missing {','.join(map(str, c['missing_seeds']))})"
                                        if c["missing_seeds"] else "")
        lines.append(f"| {c['policy']} | {' + '.join(c['rows'])} | {seeds} | {sr} | {sri} | {dr} | {dri} |")
    return "\n".join(lines) + "\n"


def all_cells(m: spec.Matrix, store: Path, reps: int = DEFAULT_REPS) -> list[dict[str, Any]]:
    """Every (policy, row) of the matrix's evaluation groups that has at least one stored seed."""
    cells = []
    for g in m.evals:
        for p in g.policies:
            for r in g.rows:
                c = policy_row_statistics(p, r, g.episodes, store, reps=reps, m=m)
                if c["seeds"]:
                    cells.append(c)
    return cells


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.matrix.stats", description=__doc__.splitlines()[0])
    ap.add_argument("--matrix", type=Path, default=DEFAULT_MATRIX)
    ap.add_argument("--store", type=Path, default=DEFAULT_STORE)
    ap.add_argument("--out", type=Path, default=None, help="markdown file (default: print)")
    ap.add_argument("--json", type=Path, default=None)
    ap.add_argument("--reps", type=int, default=DEFAULT_REPS, help="bootstrap replications")
    a = ap.parse_args(argv)
    m = spec.load(a.matrix)
    cells = all_cells(m, a.store, a.reps)
    md = markdown_table(cells, f"Matrix {m.name}: statistics over training seeds (store {a.store}, "
                               f"generated by python -m tools.matrix.stats)")
    if a.out:
        a.out.parent.mkdir(parents=True, exist_ok=True)
        a.out.write_text(md)
    else:
        print(md, end="")
    if a.json:
        a.json.parent.mkdir(parents=True, exist_ok=True)
        a.json.write_text(json.dumps(cells, indent=1, sort_keys=True, default=str) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
