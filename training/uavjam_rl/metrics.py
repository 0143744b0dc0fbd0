"""Evaluation metrics of the mission (the paper's SR, DR, TR, CR, NR), with 95% confidence intervals.

  SR  reached the goal by the deadline with no collision (fraction of episodes)
  TR  reached the goal by the deadline
  DR  mean, over successful (SR) episodes, of collected / total data
  CR  episodes with at least one collision
  NR  episodes with at least one no-fly-zone entry
  reward  mean undiscounted return

Rates carry Wilson score intervals; DR and reward carry normal-approximation
intervals (mean +- z * s / sqrt(m), s the sample standard deviation; DR's is
clipped to [0, 1]). An estimate over no samples is NaN.

Outcomes may be given as a structured array of uj_info_t (uavjam_rl.world.INFO_DTYPE),
a mapping of arrays (uavjam_rl.env.outcome_arrays, info["final_info"]) or a
sequence of mappings (one per episode). Keys: on_time; collided or n_collisions;
nfz or n_nfz; collected; total; return or ret.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any, Mapping, Sequence

import numpy as np
import numpy.typing as npt

Z95 = 1.959963984540054
FArray = npt.NDArray[np.float64]


@dataclasses.dataclass(frozen=True)
class Estimate:
    """A point estimate with its 95% interval, over n samples."""

    value: float
    lo: float
    hi: float
    n: int

    def fmt(self, percent: bool = False, digits: int = 2) -> str:
        s = 100.0 if percent else 1.0
        unit = "%" if percent else ""
        return f"{self.value * s:.{digits}f}{unit} [{self.lo * s:.{digits}f}, {self.hi * s:.{digits}f}] (n={self.n})"


@dataclasses.dataclass(frozen=True)
class Metrics:
    """SR, TR, DR, CR, NR and mean reward of a set of episodes."""

    episodes: int
    sr: Estimate
    tr: Estimate
    dr: Estimate
    cr: Estimate
    nr: Estimate
    reward: Estimate

    def as_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    def lines(self) -> list[str]:
        return [
            f"SR     {self.sr.fmt(True)}",
            f"DR     {self.dr.fmt(True)}",
            f"TR     {self.tr.fmt(True)}",
            f"CR     {self.cr.fmt(True)}",
            f"NR     {self.nr.fmt(True)}",
            f"reward {self.reward.fmt()}",
        ]


def wilson(k: int, n: int, z: float = Z95) -> Estimate:
    """Rate k / n with its Wilson score interval."""
    if n <= 0:
        return Estimate(math.nan, math.nan, math.nan, 0)
    p = k / n
    z2 = z * z
    den = 1.0 + z2 / n
    centre = (p + z2 / (2 * n)) / den
    half = z * math.sqrt(p * (1.0 - p) / n + z2 / (4 * n * n)) / den
    return Estimate(p, max(0.0, centre - half), min(1.0, centre + half), n)


def mean_ci(x: npt.ArrayLike, z: float = Z95, lo: float = -math.inf, hi: float = math.inf) -> Estimate:
    """Mean with a normal-approximation interval, clipped to [lo, hi]."""
    a = np.asarray(x, dtype=np.float64).ravel()
    m = a.size
    if m == 0:
        return Estimate(math.nan, math.nan, math.nan, 0)
    mu = float(a.mean())
    if m == 1:
        return Estimate(mu, math.nan, math.nan, 1)
    half = z * float(a.std(ddof=1)) / math.sqrt(m)
    return Estimate(mu, max(lo, mu - half), min(hi, mu + half), m)


def _columns(outcomes: Any) -> dict[str, FArray]:
    """Normalise outcomes to float64 columns on_time, collided, nfz, collected, total, ret."""
    if isinstance(outcomes, np.ndarray) and outcomes.dtype.names:
        cols: Mapping[str, Any] = {n: outcomes[n] for n in outcomes.dtype.names}
    elif isinstance(outcomes, Mapping):
        cols = outcomes
    else:
        rows: Sequence[Mapping[str, Any]] = list(outcomes)
        keys = set().union(*(r.keys() for r in rows)) if rows else set()
        cols = {k: np.array([r[k] for r in rows]) for k in keys if all(k in r for r in rows)}

    def pick(*names: str) -> FArray:
        for name in names:
            if name in cols:
                return np.asarray(cols[name], dtype=np.float64).ravel()
        raise KeyError(f"episode outcomes need one of the fields {names}")

    out = {
        "on_time": pick("on_time") != 0,
        "collided": pick("collided", "n_collisions") > 0,
        "nfz": pick("nfz", "n_nfz") > 0,
        "collected": pick("collected"),
        "total": pick("total"),
        "ret": pick("return", "ret"),
    }
    sizes = {v.size for v in out.values()}
    if len(sizes) != 1:
        raise ValueError(f"episode outcome fields differ in length: {sorted(sizes)}")
    return out


def data_ratio(collected: npt.ArrayLike, total: npt.ArrayLike) -> FArray:
    """collected / total per episode (1 where there was nothing to collect)."""
    c = np.asarray(collected, dtype=np.float64)
    t = np.asarray(total, dtype=np.float64)
    return np.where(t > 0, c / np.where(t > 0, t, 1.0), 1.0)


def summarize(outcomes: Any) -> Metrics:
    """SR, TR, DR, CR, NR and mean reward of the given episodes."""
    c = _columns(outcomes)
    n = int(c["on_time"].size)
    success = c["on_time"] & ~c["collided"]
    ratio = data_ratio(c["collected"], c["total"])
    return Metrics(
        episodes=n,
        sr=wilson(int(success.sum()), n),
        tr=wilson(int(c["on_time"].sum()), n),
        dr=mean_ci(ratio[success], lo=0.0, hi=1.0),
        cr=wilson(int(c["collided"].sum()), n),
        nr=wilson(int(c["nfz"].sum()), n),
        reward=mean_ci(c["ret"]),
    )
