"""Paper Table V (node and jammer power) and the Fig. 9 counterpart (DQN / DDQN / D3QN) from committed files.

Usage: python -m tools.paper.power [--parts table5,radii,fig9] [--episodes 5000] [--seed 1000]
       [--out results] [--policy-dir DIR] [--fig9-dir DIR] [--report-only]

`make paper-power` runs every part with 5000 episodes per row, reading only committed files:
the Table V policies in training/policies/{none,hst}_{p18,p16}_d200/ (promoted from the experiment
matrix's store by `make promote-power`) and the Fig. 9 trainings in the matrix store,
results/matrix/train/fig9_<algo>_s<seed>-<address>/ (progress.csv, validation.csv, provenance.json;
`make matrix ONLY=fig9` makes them). Both in scenario v2 (deadline 200 s, goal reward on arrival).

  table5  for each node power (10^-1.8 W and 10^-1.6 W, scenario files
          firmware_sim/world/scenario_node_power_p18_d200.json / _p16_d200.json): the no-defence policy
          retrained for that node power with no jammer and with a continuous jammer at (0, 0) of
          the paper's two powers (1e-3 and 2e-3 W; 2e-3 and 4e-3 W), the HST policy (threshold 3.9
          in training) retrained for that node power on the same rows (the paper's "Defense" row is
          the stronger jammer), the scripted pilot for scale and the oracle planner (both modes) as
          the bound. Episodes 0..N-1 of seed 1000 per
          row, test threshold 3.5. One JSON per node power: results/power/table5_<p>.json.
  radii   reliable-transmission radii of libuavjam's channel model for every power setting, with
          and without each jammer (results/power/radii.json), and the jammer power that makes an
          attack over a node as strong as the default 1e-3/3 W one at 0.01 W.
  fig9    mean training return (last 100 episodes) vs env steps and vs gradient updates, mean and
          min-max over 3 seeds per algorithm (results/fig9_convergence.png), and the updates,
          wall time and env steps to the first validation with SR >= 95% (results/power/fig9.json).

The report results/power_study.md is rebuilt from results/power/*.json (so each part can be
re-run alone), with the hand-written discussion of results/power_study.notes.md (text before the
first `<!-- notes: KEY -->` follows Table V; sections `radii` and `fig9` follow those parts). The
same content is put into results/ground_jamming.md between `<!-- power-study:begin -->` and
`<!-- power-study:end -->` (tools.paper.ground keeps that section when it rebuilds the file).

The paper's printed Table V comes from tools/paper/paper_numbers.json (tools.paper.numbers); rows,
evaluation, provenance and markdown from the shared framework tools/paper/report.py.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from tools.matrix.store import recorded_finish
from tools.paper import numbers
from tools.paper import report as rp
from tools.paper.report import Record, Row, Source, pick
from uavjam_rl import provenance as prov
from uavjam_rl.world import DEFAULT_SCENARIO, JammerKind, Layout, WorldConfig

REPO = rp.REPO
WORLD_DIR = REPO / "firmware_sim/world"
FIG9_DIR = REPO / "results/matrix/train"   # the matrix store's trainings: fig9_<algo>_s<seed>-<address>/
FIG9_ALGOS = ("dqn", "ddqn", "d3qn")
FIG9_SEEDS = (1, 2, 3)
SR_TARGET = 0.95
SECONDARY_TARGETS = (0.90, 0.80)   # reported beside the 95% target, which a 500k-step run may not reach
ALL_PARTS = ("table5", "table5c", "radii", "fig9")
C_BAR_POINTS = 0.5     # the C fixed-point path within this many points of PyTorch on every SR and DR
BEGIN, END = "<!-- power-study:begin -->", "<!-- power-study:end -->"
JAM_POS = (0.0, 0.0)
RADIUS_DISTANCES = (0.0, 10.0, 20.0, 30.0)


@dataclass(frozen=True)
class PowerSetting:
    """One node power of Table V: its scenario file and the paper's two jammer powers (W)."""

    key: str
    label: str
    node_power_w: float
    scenario: Path
    jammers_w: tuple[float, float]


POWERS: tuple[PowerSetting, ...] = (
    PowerSetting("p18", "10^-1.8 W", 10.0 ** -1.8, WORLD_DIR / "scenario_node_power_p18_d200.json", (1e-3, 2e-3)),
    PowerSetting("p16", "10^-1.6 W", 10.0 ** -1.6, WORLD_DIR / "scenario_node_power_p16_d200.json", (2e-3, 4e-3)),
)
PAPER = numbers.load()          # tools/paper/paper_numbers.json: the paper's printed tables


def paper5(power: str) -> dict[str, Mapping[str, float]]:
    """Paper Table V for one node power (p^J = (0, 0)): row -> {sr, dr, reward} as printed. Its "defence"
    row is the HST policy (threshold 3.9 in training) against the stronger jammer."""
    return {r.row: r.values for r in PAPER.tables["V"].rows if r.group == power}


def jam_label(p_w: float) -> str:
    """1e-3 W, 2e-3 W, ... (the paper's P^J = 10^-3, 2*10^-3)."""
    return f"{p_w * 1e3:g}e-3 W"


def sources(p: PowerSetting) -> dict[str, Source]:
    """The policies of one node power (training/policies/<def>_<p>_d200), the pilot and the oracle planner."""
    return {"none": Source("none", f"D3QN, no defence, trained at {p.label}", f"none_{p.key}_d200"),
            "hst": Source("hst", f"D3QN, HST defence, trained at {p.label}", f"hst_{p.key}_d200"),
            "pilot": Source("pilot", "scripted pilot", None, "pilot"),
            "oracle": Source("oracle", "oracle planner, collect all", None, "oracle"),
            "oracle_ot": Source("oracle_ot", "oracle planner, on time", None, "oracle-on-time")}


def c_sources(p: PowerSetting) -> dict[str, Source]:
    """The same two policies flown by libuavjam's fixed-point path (their committed headers, make export)."""
    return {"none": Source("none", f"D3QN, no defence, trained at {p.label}, C fixed point", f"none_{p.key}_d200", "c"),
            "hst": Source("hst", f"D3QN, HST defence, trained at {p.label}, C fixed point", f"hst_{p.key}_d200", "c")}


def check_scenario(p: PowerSetting) -> None:
    got = rp.scenario_facts(p.scenario).node_power_w
    if abs(got - p.node_power_w) > 1e-6 * p.node_power_w:
        raise RuntimeError(f"{p.scenario}: node power {got} W, expected {p.node_power_w} W ({p.label})")


def rows_for(p: PowerSetting) -> list[Row]:
    """No jammer, then the continuous jammer at (0, 0) at each paper power; scenario threshold, no VJ."""
    base = WorldConfig.from_scenario(p.scenario, vj_enabled=False)  # the scenario's deadline (200 s)
    out = [Row("no jammer", replace(base, jammer=JammerKind.NONE))]
    for w in p.jammers_w:
        out.append(Row(jam_label(w), replace(base, jammer=JammerKind.CONTINUOUS, jammer_pos=JAM_POS,
                                               jammer_power_w=w)))
    return out


# ---------------------------------------------------------------- Table V evaluation
def play(src: Source, cfg: WorldConfig, scenario: Path, episodes: int, seed: int) -> Any:
    """uj_info_t rows of episodes 0..n-1 of `seed` in the world of `scenario`."""
    from uavjam_rl.evaluate import check_c_policy, load_policy, run_episodes
    if src.policy is None:  # the scripted pilot or the oracle planner (engine pilot / oracle / oracle-on-time)
        return run_episodes(src.engine, episodes, seed, cfg, scenario=scenario)
    net, meta = load_policy(rp.policy_path(src.policy))
    if src.engine == "c":   # libuavjam's uavjam_step with the header exported from this very policy file
        check_c_policy(src.policy, rp.policy_path(src.policy))
        return run_episodes("onboard", episodes, seed, cfg, scenario=scenario, onboard=src.policy)
    trained = ((meta or {}).get("scenario") or {}).get("sha256")
    want = prov.scenario_record(scenario)["sha256"]
    if trained != want:
        raise RuntimeError(f"{rp.policy_path(src.policy)} was trained on scenario sha256 {trained}, "
                           f"not on {scenario} ({want})")
    layout = (meta or {}).get("feature_layout", {}).get("name", "base")
    return run_episodes(net, episodes, seed, replace(cfg, layout=Layout(layout)), scenario=scenario)


class PrintProgress(rp.Progress):
    """One stderr line per evaluated row."""

    def __init__(self, power: str) -> None:
        self.power = power

    def done(self, src: Source, row: Row, entry: Record, fresh: bool) -> None:
        print(f"  {self.power} {src.key:>5} {row.label:>10}: {rp.line(entry['metrics'])}  "
              f"({entry['wall_s']:.1f} s)", file=sys.stderr, flush=True)


def evaluate_power(p: PowerSetting, episodes: int, seed: int, argv: Sequence[str], engine: str = "torch") -> Record:
    """Every source on every row of one node power (engine c: the two policies through the C path); one JSON
    record with its provenance."""
    check_scenario(p)
    t0 = time.perf_counter()
    srcs, rows = (c_sources(p) if engine == "c" else sources(p)), rows_for(p)
    if engine == "c":
        results = paired_c_rows(p, list(srcs.values()), rows, episodes, seed)
    else:
        results = rp.evaluate_rows(list(srcs.values()), rows, episodes,
                                   lambda src, row, n: play(src, row.config, p.scenario, n, seed), {},
                                   PrintProgress(p.key))
    return {"table": f"5_{p.key}" + ("_c" if engine == "c" else ""), "engine": engine, "power": p.key,
            "label": p.label, "node_power_w": p.node_power_w,
            "deadline_s": rows[0].config.deadline_s,
            "jammers_w": list(p.jammers_w), "jammer_pos": list(JAM_POS), "episodes": episodes, "seed": seed,
            "episode_indices": [0, episodes - 1], "rows": [r.label for r in rows],
            "sources": {k: rp.source_record(s) for k, s in srcs.items()},
            "scenario": prov.scenario_record(p.scenario), "world_lib": rp.world_lib_record(),
            "git": prov.git_record(), "software": prov.software_record(),
            "command": prov.command("tools.paper.power", argv),
            "results": results, "wall_s": round(time.perf_counter() - t0, 1)}


def paired(c_eps: Any, t_eps: Any) -> dict[str, int]:
    """Episode by episode, the C path against PyTorch on the same episodes: how many fly the same trajectory (same
    steps, collisions, success and data), and how many succeed on one engine only."""
    from uavjam_rl.evaluate import outcome_arrays
    c, t = outcome_arrays(c_eps), outcome_arrays(t_eps)
    same = ((c["t_s"] == t["t_s"]) & (c["collided"] == t["collided"]) & (c["success"] == t["success"])
            & (np.abs(c["collected"] - t["collected"]) < 1e-3))
    return {"episodes": int(same.size), "same_trajectory": int(same.sum()),
            "c_only_success": int((c["success"] & ~t["success"]).sum()),
            "torch_only_success": int((t["success"] & ~c["success"]).sum())}


def paired_c_rows(p: PowerSetting, srcs: Sequence[Source], rows: Sequence[Row], episodes: int,
                  seed: int) -> list[Record]:
    """Each C-path row with its metrics and its pairing with PyTorch's run of the same policy file and episodes."""
    out = []
    prog = PrintProgress(p.key + " C")
    for src in srcs:
        for row in rows:
            t1 = time.perf_counter()
            c_eps = play(src, row.config, p.scenario, episodes, seed)
            wall = round(time.perf_counter() - t1, 2)
            t_eps = play(replace(src, engine="torch"), row.config, p.scenario, episodes, seed)
            entry = {"metrics": rp.row_metrics(c_eps), "causes": rp.failure_causes(c_eps), "wall_s": wall,
                     "paired_with_torch": paired(c_eps, t_eps)}
            prog.done(src, row, entry, True)
            out.append({"row": row.label, "source": src.key, "config": rp.config_record(row.config),
                        "episodes": episodes, **entry})
    return out


def paper_row(power: str, row: str, source: str) -> Mapping[str, float] | None:
    if source == "none":
        return paper5(power).get(row)
    if source == "hst" and row == jam_label(max(next(p for p in POWERS if p.key == power).jammers_w)):
        return paper5(power)["defence"]
    return None


def table5_markdown(recs: Sequence[Record]) -> str:
    # a column only where every row measured it (records written before DR over all episodes existed lack it)
    cols = [c for c in rp.COLUMNS if all(c.key in r["metrics"] for rec in recs for r in rec["results"])]
    out = []
    for rec in recs:
        for key, src in rec["sources"].items():
            for row in rec["rows"]:
                out.append(rp.md_row([rec["label"], row, src["label"],
                                      *rp.metric_cells(pick(rec, row, key)["metrics"], cols)]))
                pp = paper_row(rec["power"], row, key)
                if pp is not None:
                    who = "paper (\"Defense\")" if key == "hst" else "paper"
                    out.append(rp.md_row([rec["label"], row, who, *rp.paper_cells(pp, cols)]))
    return rp.table_head(["node power", "jammer at (0, 0)", "who"], cols) + "\n".join(out) + "\n"


def provenance_markdown(recs: Sequence[Record]) -> str:
    lines = []
    for rec in recs:
        pol = "; ".join(f"{s['label']}: `{s['policy']}` (sha256 {s['policy_sha256'][:16]}..., trained "
                        f"{s['training'].get('env_steps')} env steps / {s['training'].get('updates')} updates in "
                        f"{s['training'].get('wall_s')} s)" for s in rec["sources"].values() if "policy" in s)
        g = rec["git"]
        lines.append(f"- {rec['label']}: {pol}; scenario `{rec['scenario']['path']}` (hash "
                     f"{rec['scenario']['fnv1a32']}, sha256 {rec['scenario']['sha256'][:16]}...); world library "
                     f"`{rec['world_lib']['path']}` (sha256 {rec['world_lib']['sha256'][:16]}...); episodes 0.."
                     f"{rec['episodes'] - 1} of seed {rec['seed']} ({rec['episodes']} per row); git "
                     f"{str(g.get('commit'))[:12]}{' (dirty tree)' if g.get('dirty') else ''}; evaluation "
                     f"{rec['wall_s']:.0f} s. JSON: `power/table5_{rec['power']}.json`.")
    return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class ShapeCheck:
    what: str
    paper: bool
    ours: bool
    numbers: str


def _sr(rec: Record, row: str, src: str) -> float:
    return 100.0 * float(pick(rec, row, src)["metrics"]["sr"]["value"])


def shape_checks(recs: Mapping[str, Record]) -> list[ShapeCheck]:
    """The qualitative claims of the paper's Table V, each judged on the paper's numbers and on ours."""
    out: list[ShapeCheck] = []
    for p in POWERS:
        if p.key not in recs:
            continue
        rec, pp = recs[p.key], paper5(p.key)
        lo, hi = (jam_label(w) for w in p.jammers_w)
        s0, s1, s2 = (_sr(rec, r, "none") for r in ("no jammer", lo, hi))
        out.append(ShapeCheck(f"{p.label}: SR falls with the jammer, more with the stronger one (no defence)",
                              pp["no jammer"]["sr"] > pp[lo]["sr"] > pp[hi]["sr"], s0 > s1 > s2,
                              f"ours {s0:.1f} > {s1:.1f} > {s2:.1f}; paper {pp['no jammer']['sr']:g} > "
                              f"{pp[lo]['sr']:g} > {pp[hi]['sr']:g}"))
        r0, r2 = (float(pick(rec, r, "none")["metrics"]["reward"]["value"]) for r in ("no jammer", hi))
        out.append(ShapeCheck(f"{p.label}: the stronger jammer costs more than half the no-jammer reward",
                              pp[hi]["reward"] < 0.5 * pp["no jammer"]["reward"], r2 < 0.5 * r0,
                              f"ours {r2:.1f} of {r0:.1f}; paper {pp[hi]['reward']:g} of {pp['no jammer']['reward']:g}"))
        sd = _sr(rec, hi, "hst")
        out.append(ShapeCheck(f"{p.label}: HST against {hi} recovers SR to within 2 points of no-jammer SR",
                              pp["defence"]["sr"] >= pp["no jammer"]["sr"] - 2, sd >= s0 - 2,
                              f"ours {sd:.1f} vs {s0:.1f}; paper {pp['defence']['sr']:g} vs {pp['no jammer']['sr']:g}"))
        out.append(ShapeCheck(f"{p.label}: HST against {hi} beats no defence against it (SR)",
                              pp["defence"]["sr"] > pp[hi]["sr"], sd > s2,
                              f"ours {sd:.1f} vs {s2:.1f}; paper {pp['defence']['sr']:g} vs {pp[hi]['sr']:g}"))
    if "p18" in recs and "p16" in recs:
        common = jam_label(2e-3)
        a, b = _sr(recs["p18"], common, "none"), _sr(recs["p16"], common, "none")
        pa, pb = paper5("p18")[common]["sr"], paper5("p16")[common]["sr"]
        out.append(ShapeCheck(f"the same {common} jammer hurts the higher node power less (SR at 10^-1.6 > at 10^-1.8)",
                              pb > pa, b > a, f"ours {b:.1f} vs {a:.1f}; paper {pb:g} vs {pa:g}"))
    return out


def shape_markdown(checks: Sequence[ShapeCheck]) -> str:
    if not checks:
        return ""
    agree = sum(c.paper == c.ours for c in checks)
    yn = {True: "yes", False: "no"}
    out = (f"Shape of the paper's Table V: {agree} of {len(checks)} claims come out the same in ours.\n\n"
           "| claim | paper | ours | numbers (SR %, reward) |\n| --- | --- | --- | --- |\n")
    out += "\n".join(f"| {c.what} | {yn[c.paper]} | {yn[c.ours]}{'' if c.paper == c.ours else ' (**differs**)'} | "
                     f"{c.numbers} |" for c in checks)
    return out + "\n"


def agreement_markdown(recs: Sequence[Record]) -> str:
    """Per node power: SR and DR differences from the paper and how often its value lies in our interval."""
    lines = []
    for rec in recs:
        diffs: dict[str, list[float]] = {"sr": [], "dr": []}
        inside = total = 0
        for key in ("none", "hst"):
            for row in rec["rows"]:
                pp = paper_row(rec["power"], row, key)
                if pp is None:
                    continue
                m = pick(rec, row, key)["metrics"]
                for k in diffs:
                    if m[k]["n"] == 0:
                        continue
                    diffs[k].append(100 * m[k]["value"] - pp[k])
                    total += 1
                    inside += int(100 * m[k]["lo"] - 1e-9 <= pp[k] <= 100 * m[k]["hi"] + 1e-9)
        if total:
            lines.append(f"- {rec['label']}: SR {np.mean(diffs['sr']):+.1f} points and DR {np.mean(diffs['dr']):+.1f} "
                         f"points from the paper on average over its 4 rows; the paper's value lies inside our 95% "
                         f"interval for {inside} of {total} SR/DR figures.")
    return "\n".join(lines) + "\n"


def c_path_markdown(recs: Sequence[Record], c_recs: Mapping[str, Record]) -> tuple[str, float | None]:
    """Table V through libuavjam's fixed-point path beside PyTorch: per row SR and DR and their differences in
    points; returns the markdown and the largest difference (None: nothing to compare)."""
    lines = ["| node power | who | row | SR % C | SR % PyTorch | SR diff | DR % C | DR % PyTorch | DR diff | "
             "same trajectory % | success on C only / PyTorch only |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    worst: float | None = None
    for rec in recs:
        c = c_recs.get(rec["power"])
        if c is None or c["episodes"] != rec["episodes"] or c["seed"] != rec["seed"]:
            continue
        for key in ("none", "hst"):
            for row in rec["rows"]:
                t, m = pick(rec, row, key)["metrics"], pick(c, row, key)["metrics"]
                diffs = []
                cells = []
                for k in ("sr", "dr"):
                    cv, tv = m[k]["value"], t[k]["value"]
                    if cv is None or tv is None:
                        cells += ["-", "-", "-"]
                        continue
                    d = 100 * (cv - tv)
                    diffs.append(abs(d))
                    cells += [f"{100 * cv:.1f}", f"{100 * tv:.1f}", f"{d:+.1f}"]
                if diffs:
                    worst = max(worst or 0.0, *diffs)
                pr = pick(c, row, key).get("paired_with_torch")
                cells.append(f"{100 * pr['same_trajectory'] / pr['episodes']:.1f} | {pr['c_only_success']} / "
                             f"{pr['torch_only_success']}" if pr else "- | -")
                lines.append(rp.md_row([rec["label"], key, row, *cells]))
    if worst is None:
        return "", None
    verdict = "meets" if worst <= C_BAR_POINTS + 1e-9 else "misses"
    return ("\n".join(lines) + f"\n\nLargest difference: {worst:.1f} points; it {verdict} the bar "
            f"(within {C_BAR_POINTS:g} points on every SR and DR). Same trajectory: the episode has the same steps, "
            "collisions, outcome and data on both paths; the last column counts the episodes that succeed on one "
            "path only (their difference over the episodes is the SR difference).\n"), worst


# ---------------------------------------------------------------- radii
def _radius(ch: Any, scn: Any, node_w: float, thr: float, p_jam: float, d: float) -> float:
    c = scn.channel
    i = c.noise_w + (ch.jammer_interference_w(p_jam, c.path_loss_exponent, d, c.uav_altitude_m, 0.0) if p_jam else 0.0)
    return float(ch.reliable_radius_m(node_w, c.path_loss_exponent, c.uav_altitude_m, thr, i))


def _peak(ch: Any, scn: Any, node_w: float, p_jam: float) -> float:
    c = scn.channel
    i = ch.jammer_interference_w(p_jam, c.path_loss_exponent, 0.0, c.uav_altitude_m, 0.0) if p_jam else 0.0
    return float(ch.sinr(ch.rx_power_w(node_w, c.path_loss_exponent, 0.0, c.uav_altitude_m), c.noise_w, i))


def equivalent_power(ch: Any, scn: Any, node_w: float, target_r: float, thr: float) -> float:
    """Jammer power (W) at the node that leaves it the radius `target_r` (bisection on a log scale)."""
    lo, hi = 1e-6, 1.0
    for _ in range(80):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if _radius(ch, scn, node_w, thr, mid, 0.0) > target_r else (lo, mid)
    return math.sqrt(lo * hi)


def equivalent_threshold(ch: Any, scn: Any, thr: float, p_jam: float) -> float:
    """Training threshold that, with no jammer, cuts a node's SINR margin as a jammer at the node does:
    thr * (noise + interference) / noise (the SINR over the node scales by noise / (noise + interference))."""
    c = scn.channel
    i = ch.jammer_interference_w(p_jam, c.path_loss_exponent, 0.0, c.uav_altitude_m, 0.0)
    return float(thr * (c.noise_w + i) / c.noise_w)


def radii_facts() -> Record:
    """Reliable radii (libuavjam) of the default setting and each Table V node power, with and without jammers."""
    from uavjam_rl.libuavjam import load as load_channel

    ch = load_channel()
    dflt = rp.typed_scenario(DEFAULT_SCENARIO)
    facts = rp.scenario_facts(DEFAULT_SCENARIO)
    thr, thr_hst, pc = facts.sinr_threshold, facts.sinr_threshold_train_hst, facts.continuous_power_w
    settings = [("default", "0.01 W (Tables II-IV)", DEFAULT_SCENARIO, (pc,))]
    settings += [(p.key, p.label, p.scenario, p.jammers_w) for p in POWERS]
    target = _radius(ch, dflt, facts.node_power_w, thr, pc, 0.0)
    out = []
    for key, label, path, jams in settings:
        scn = rp.typed_scenario(path)
        w = scn.channel.node_power_w
        cases = [{"jammer_w": 0.0, "distance_m": None, "threshold": t, "radius_m": _radius(ch, scn, w, t, 0.0, 0.0)}
                 for t in (thr, thr_hst)]
        for pj in jams:
            for d in RADIUS_DISTANCES:
                for t in (thr, thr_hst):
                    cases.append({"jammer_w": pj, "distance_m": d, "threshold": t,
                                  "radius_m": _radius(ch, scn, w, t, pj, d)})
        out.append({"key": key, "label": label, "scenario": prov.scenario_record(path), "node_power_w": w,
                    "jammers_w": list(jams), "cases": cases,
                    "peak_sinr": {"no jammer": _peak(ch, scn, w, 0.0),
                                  **{jam_label(pj): _peak(ch, scn, w, pj) for pj in jams}},
                    "equivalent_jammer_w": equivalent_power(ch, scn, w, target, thr),
                    "equivalent_threshold": {jam_label(pj): equivalent_threshold(ch, scn, thr, pj) for pj in jams}})
    return {"settings": out, "threshold": thr, "threshold_hst": thr_hst, "default_jammer_w": pc,
            "noise_w": dflt.channel.noise_w, "altitude_m": dflt.channel.uav_altitude_m, "channel_lib": str(ch.path),
            "equivalent_rule": f"jammer power at the node that leaves the reliable radius at threshold {thr:g} of the "
                               f"default attack (0.01 W node, 1e-3/3 W jammer at the node): {target:.2f} m"}


def _case(s: Mapping[str, Any], pj: float, d: float | None, t: float) -> float:
    for c in s["cases"]:
        if c["jammer_w"] == pj and c["distance_m"] == d and abs(c["threshold"] - t) < 1e-9:
            return float(c["radius_m"])
    raise KeyError((s["key"], pj, d, t))


def _r(v: float) -> str:
    return f"{v:.1f}" if v >= 0 else "none"


def radii_markdown(f: Mapping[str, Any]) -> str:
    thr, th = f["threshold"], f["threshold_hst"]
    dist = " | ".join(f"{d:g} m" for d in RADIUS_DISTANCES)
    out = [f"Radius (m) of the disc at {f['altitude_m']:g} m altitude over which a node is served (SINR >= "
           f"threshold), noise {f['noise_w']:g} W plus the jammer's interference evaluated over the node; the jammer "
           f"columns give the node's distance from the jammer. Test threshold {thr:g}; in brackets the HST training "
           f"threshold {th:g}. JSON: `power/radii.json`.\n",
           f"| node power | jammer | peak SINR over the node | no jammer | jammer {dist} from the node |",
           "| --- | --- | --- | --- | " + " | ".join("---" for _ in RADIUS_DISTANCES) + " |"]
    for s in f["settings"]:
        nj = f"{_r(_case(s, 0.0, None, thr))} ({_r(_case(s, 0.0, None, th))})"
        out.append(f"| {s['label']} | none | {s['peak_sinr']['no jammer']:.2f} | {nj} | "
                   + " | ".join("-" for _ in RADIUS_DISTANCES) + " |")
        for pj in s["jammers_w"]:
            lab = "1e-3/3 W" if s["key"] == "default" else jam_label(pj)
            cells = " | ".join(f"{_r(_case(s, pj, d, thr))} ({_r(_case(s, pj, d, th))})" for d in RADIUS_DISTANCES)
            out.append(f"| {s['label']} | {lab} | {s['peak_sinr'][jam_label(pj)]:.2f} | {nj} | {cells} |")
    out.append("")
    out.append(f"Equivalent attack: the {f['equivalent_rule']}. "
               + "; ".join(f"{s['label']}: {s['equivalent_jammer_w'] * 1e3:.2f}e-3 W" for s in f["settings"]) + ".")
    if all("equivalent_threshold" in s for s in f["settings"]):
        out.append("")
        out.append(f"HST's stand-in for a jammer: with no jammer, a training threshold thr' = {thr:g} x (noise + "
                   "interference) / noise leaves a node the SINR margin that the jammer at the node leaves at "
                   f"{thr:g}; HST trains at {th:g}. "
                   + "; ".join(f"{'1e-3/3 W' if s['key'] == 'default' else k} "
                               f"at {s['label']}: thr' = {v:.2f}" for s in f["settings"]
                               for k, v in s["equivalent_threshold"].items()) + ".")
    return "\n".join(out) + "\n"


def strength(ratio: float) -> str:
    """How a jammer power compares with the power that matches the default attack."""
    return "about as strong as the default attack" if 0.9 <= ratio <= 1.1 else (
        "milder than the default attack" if ratio < 0.9 else "stronger than the default attack")


def radii_sentence(f: Mapping[str, Any], checks: Sequence[ShapeCheck]) -> str:
    thr = f["threshold"]
    by = {s["key"]: s for s in f["settings"]}
    d = by["default"]
    parts = [f"Higher node power widens every disc: with no jammer the radius is {_case(d, 0.0, None, thr):.1f} m at "
             f"0.01 W"]
    for p in POWERS:
        if p.key in by:
            parts.append(f"{_case(by[p.key], 0.0, None, thr):.1f} m at {p.label}")
    txt = ", ".join(parts) + ". "
    jam = []
    for p in POWERS:
        if p.key in by:
            s = by[p.key]
            jam.append(f"at {p.label} a jammer at the node leaves "
                       + " and ".join(f"{_r(_case(s, pj, 0.0, thr))} m ({jam_label(pj)})" for pj in p.jammers_w))
    txt += (f"The default attack (1e-3/3 W at the node) leaves {_r(_case(d, d['jammers_w'][0], 0.0, thr))} m; "
            + "; ".join(jam) + ". The jammer power that leaves a node at the jammer the default attack's radius is "
            + " and ".join(f"{by[p.key]['equivalent_jammer_w'] * 1e3:.2f}e-3 W at {p.label}" for p in POWERS if p.key in by)
            + "; measured against it, the paper's jammers are: "
            + "; ".join(f"{jam_label(pj)} at {p.label} {strength(pj / by[p.key]['equivalent_jammer_w'])} "
                        f"({pj / by[p.key]['equivalent_jammer_w']:.2f} x)" for p in POWERS if p.key in by for pj in p.jammers_w)
            + f". The noise ({f['noise_w']:g} W) does not grow with the node power, so the jammer must grow faster "
            "than the node power to keep the same effect.")
    if checks:
        agree = sum(c.paper == c.ours for c in checks)
        txt += (f" The paper's shape holds in {agree} of {len(checks)} claims"
                + ("; these differ: " + "; ".join(c.what for c in checks if c.paper != c.ours) + "." if agree < len(checks)
                   else ".") + "")
    return txt + "\n"


# ---------------------------------------------------------------- Fig. 9
def read_csv(path: Path) -> list[dict[str, float]]:
    with open(path, newline="") as f:
        return [{k: (math.nan if v in ("", None) else float(v)) for k, v in r.items()} for r in csv.DictReader(f)]


@dataclass(frozen=True)
class Fig9Run:
    name: str
    algo: str
    seed: int
    progress: list[dict[str, float]]
    validation: list[dict[str, float]]
    provenance: Record | None          # None: the run had not finished when its logs were collected
    folder: str = ""                   # the folder read (a matrix store entry's <key>-<address>)


def load_fig9(root: Path) -> list[Fig9Run]:
    """The Fig. 9 runs under root: a folder fig9_<algo>_s<seed>/ (a trainer's --out), or else the newest matrix
    store entry fig9_<algo>_s<seed>-<address>/ (a store holds one per code version that trained it)."""
    out = []
    for algo in FIG9_ALGOS:
        for seed in FIG9_SEEDS:
            name = f"fig9_{algo}_s{seed}"
            d = root / name
            if not (d / "progress.csv").is_file():
                cands = [c for c in root.glob(f"{name}-*") if (c / "progress.csv").is_file()]
                if not cands:
                    continue
                d = max(cands, key=recorded_finish)
            pj = d / "provenance.json"
            val = read_csv(d / "validation.csv") if (d / "validation.csv").is_file() else []
            out.append(Fig9Run(name, algo, seed, read_csv(d / "progress.csv"), val,
                               json.loads(pj.read_text()) if pj.is_file() else None, d.name))
    return out


def first_reach(val: Sequence[Mapping[str, float]], target: float = SR_TARGET) -> Mapping[str, float] | None:
    """The first validation with SR >= target."""
    return next((r for r in val if r["sr"] >= target - 1e-12), None)


def stays_reach(val: Sequence[Mapping[str, float]], target: float = SR_TARGET) -> Mapping[str, float] | None:
    """The first validation from which every later one has SR >= target."""
    hit = None
    for r in val:
        if r["sr"] >= target - 1e-12:
            hit = hit or r
        else:
            hit = None
    return hit


KEEP = ("env_steps", "updates", "wall_s")


def _pick(h: Mapping[str, float] | None) -> dict[str, float] | None:
    return {k: h[k] for k in KEEP} if h else None


def run_summary(r: Fig9Run) -> Record:
    last = r.progress[-1]
    tail = [x["mean_return"] for x in r.progress[-10:] if not math.isnan(x["mean_return"])]
    val = list({v["env_steps"]: v for v in r.validation}.values())   # the final validation may repeat the last
    pv = r.provenance or {}
    return {"run": r.name, "algo": r.algo, "seed": r.seed, "finished": r.provenance is not None,
            "env_steps": pv.get("env_steps", last["env_steps"]), "updates": pv.get("updates", last["updates"]),
            "wall_s": pv.get("wall_s", last["wall_s"]), "stop_reason": pv.get("stop_reason", "unfinished"),
            "validations": len(val),
            "first_sr95": _pick(first_reach(val)), "stays_sr95": _pick(stays_reach(val)),
            "first_sr": {f"{t:g}": _pick(first_reach(val, t)) for t in SECONDARY_TARGETS},
            "mean_validation_sr": float(np.mean([v["sr"] for v in val])) if val else None,
            "final_validation_sr": val[-1]["sr"] if val else None,
            "best_validation_score": max((v["score"] for v in val), default=None),
            "final_mean_return": float(np.mean(tail)) if tail else None,
            "command": pv.get("command"), "agent_config": pv.get("agent_config")}


def _reach_stats(hits: Sequence[Mapping[str, float]]) -> dict[str, Any]:
    return {"reached": len(hits), **{f"mean_{k}": (float(np.mean([h[k] for h in hits])) if hits else None)
                                     for k in KEEP}}


def _mean(xs: Sequence[float | None]) -> float | None:
    v = [x for x in xs if x is not None]
    return float(np.mean(v)) if v else None


def algo_summary(runs: Sequence[Record]) -> dict[str, Record]:
    out = {}
    for algo in FIG9_ALGOS:
        rs = [r for r in runs if r["algo"] == algo]
        out[algo] = {"runs": len(rs), "finished": sum(r["finished"] for r in rs),
                     **_reach_stats([r["first_sr95"] for r in rs if r["first_sr95"]]),
                     "secondary": {t: _reach_stats([r["first_sr"][t] for r in rs if r["first_sr"].get(t)])
                                   for t in (f"{x:g}" for x in SECONDARY_TARGETS)},
                     "mean_validation_sr": _mean([r["mean_validation_sr"] for r in rs]),
                     "mean_best_score": _mean([r["best_validation_score"] for r in rs]),
                     "mean_final_return": _mean([r["final_mean_return"] for r in rs]),
                     "mean_run_wall_s": _mean([r["wall_s"] for r in rs])}
    return out


def fastest(summ: Mapping[str, Mapping[str, Any]], target: float = SR_TARGET) -> Record:
    """Rank by seeds that reached SR >= target (more first), then by mean updates to the first such validation."""
    cand = [a for a in FIG9_ALGOS if summ[a]["runs"]]
    key = lambda a: (-summ[a]["reached"], summ[a]["mean_updates"] if summ[a]["mean_updates"] is not None else math.inf)  # noqa: E731
    order = sorted(cand, key=key)
    top = [a for a in order if order and key(a) == key(order[0]) and summ[a]["reached"] > 0]
    return {"order": order, "fastest": top[0] if len(top) == 1 else None, "tied": top if len(top) > 1 else [],
            "any_reached": bool(top), "d3qn_fastest": top == ["d3qn"], "target": target,
            "rule": f"more seeds reaching validation SR >= {100 * target:g}% first, then fewer mean gradient updates "
                    "to the first such validation"}


def curve_stats(runs: Sequence[Fig9Run], x_key: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """x grid (of the longest run); mean, min, max of mean_return over the seeds whose logs reach each x."""
    xs = [np.array([p[x_key] for p in r.progress]) for r in runs]
    ys = [np.array([p["mean_return"] for p in r.progress]) for r in runs]
    grid = max(xs, key=lambda x: x[-1])
    stack = np.vstack([np.where(grid <= x[-1], np.interp(grid, x, y), np.nan) for x, y in zip(xs, ys)])
    return grid, np.nanmean(stack, axis=0), np.nanmin(stack, axis=0), np.nanmax(stack, axis=0)


def draw_fig9(runs: Sequence[Fig9Run], path: Path, title_note: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pv = next((r.provenance for r in runs if r.provenance), None) or {}
    fig, ax = plt.subplots(1, 3, figsize=(16, 4.8))
    colours = {"dqn": "C0", "ddqn": "C1", "d3qn": "C2"}
    for algo in FIG9_ALGOS:
        rs = [r for r in runs if r.algo == algo]
        if not rs:
            continue
        lab = f"{algo.upper()} ({len(rs)} seed{'s' if len(rs) > 1 else ''})"
        for a_, key, scale in ((ax[0], "env_steps", 1e3), (ax[1], "updates", 1e3)):
            g, mu, lo, hi = curve_stats(rs, key)
            a_.plot(g / scale, mu, color=colours[algo], label=lab)
            a_.fill_between(g / scale, lo, hi, color=colours[algo], alpha=0.2)
        for r in rs:
            ax[2].plot([v["updates"] / 1e3 for v in r.validation], [100 * v["sr"] for v in r.validation], "o-",
                       ms=3, lw=1, color=colours[algo], alpha=0.7, label=lab if r is rs[0] else None)
    for a_, xl in ((ax[0], "env steps (k)"), (ax[1], "gradient updates (k)")):
        a_.set_xlabel(xl)
        a_.set_ylabel("return per episode (mean of last 100 training episodes)")
        a_.set_yscale("symlog", linthresh=100.0)
    ax[2].axhline(100 * SR_TARGET, color="k", ls=":", lw=1)
    ax[2].set_xlabel("gradient updates (k)")
    n_val = pv.get("args", {}).get("eval_episodes")
    ax[2].set_ylabel(f"validation SR % (greedy, {f'{n_val} episodes, ' if n_val else ''}threshold 3.9)")
    ax[2].set_ylim(0, 101)
    ax[0].set_title("training return vs env steps (mean, min-max band)")
    ax[1].set_title("training return vs updates (mean, min-max band)")
    ax[2].set_title(f"validation SR per seed (line: {100 * SR_TARGET:g}%)")
    for a_ in ax:
        a_.grid(alpha=0.3)
        a_.legend(fontsize=8, loc="lower right")
    dl = pv.get("world_config", {}).get("deadline_s")
    fig.suptitle("DQN / DDQN / D3QN in the HST setting (threshold 3.9 in training, no jammer"
                 + (f"; deadline {dl:g} s)" if dl else ")")
                 + (f"\nINCOMPLETE: {title_note}" if title_note else ""), fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)


def fig9_record(root: Path, fig_path: Path) -> Record | None:
    runs = load_fig9(root)
    if not runs:
        return None
    summ = [run_summary(r) for r in runs]
    missing = [f"fig9_{a}_s{s}" for a in FIG9_ALGOS for s in FIG9_SEEDS if not any(r.name == f"fig9_{a}_s{s}" for r in runs)]
    unfinished = [r.name for r in runs if r.provenance is None]
    note = "; ".join(x for x in (f"missing {', '.join(missing)}" if missing else "",
                                 f"unfinished {', '.join(unfinished)}" if unfinished else "") if x)
    draw_fig9(runs, fig_path, note)
    algos = algo_summary(summ)
    files = {r.name: {n: prov.sha256_file(root / (r.folder or r.name) / n)
                      for n in ("progress.csv", "validation.csv", "provenance.json")
                      if (root / (r.folder or r.name) / n).is_file()} for r in runs}
    folders = {r.name: r.folder or r.name for r in runs}
    secondary = {f"{t:g}": fastest({a: {"runs": s["runs"], **s["secondary"][f"{t:g}"]} for a, s in algos.items()}, t)
                 for t in SECONDARY_TARGETS}
    pv = next((r.provenance for r in runs if r.provenance), None) or {}
    return {"runs": summ, "algos": algos, "ranking": fastest(algos), "ranking_secondary": secondary,
            "deadline_s": pv.get("world_config", {}).get("deadline_s"),
            "validation_episodes": pv.get("args", {}).get("eval_episodes"),
            "missing": missing, "unfinished": unfinished,
            "logs": str(root.relative_to(REPO)) if root.is_relative_to(REPO) else str(root), "log_sha256": files, "folders": folders,
            "figure": fig_path.name, "sr_target": SR_TARGET, "git": prov.git_record()}


def _reach(h: Mapping[str, float] | None) -> str:
    return (f"{int(h['updates']):,} | {h['wall_s']:.0f} | {int(h['env_steps']):,}") if h else "not reached | - | -"


def verdict(rk: Mapping[str, Any]) -> str:
    """One sentence: is D3QN the fastest to SR >= target, as the paper's Fig. 9 says?"""
    paper = "the paper's Fig. 9 (\"D3QN is more rewarding and converges much faster\")"
    t = f"{100 * rk.get('target', SR_TARGET):g}%"
    if not rk["any_reached"]:
        return f"No algorithm reached validation SR >= {t} in these logs, so this target neither confirms nor refutes {paper}."
    if rk["d3qn_fastest"]:
        return f"To SR >= {t}, D3QN is the fastest, as in {paper}."
    if rk["tied"]:
        who = " and ".join(a.upper() for a in rk["tied"])
        if "d3qn" in rk["tied"]:
            return (f"To SR >= {t}, **{who} tie** as the fastest: D3QN is not faster than "
                    + " and ".join(a.upper() for a in rk["tied"] if a != "d3qn")
                    + f" here, so this target does not show {paper}.")
        return f"To SR >= {t}, **{who} tie** as the fastest: **D3QN is not the fastest**, against {paper}."
    return f"To SR >= {t}, **D3QN is not the fastest: {str(rk['fastest']).upper()} is**, against {paper}."


def order_text(rk: Mapping[str, Any], stats: Mapping[str, Mapping[str, Any]]) -> str:
    return ", ".join(f"{a.upper()} ({stats[a]['reached']}/{stats[a]['runs']} seeds"
                     + (f", {stats[a]['mean_updates']:,.0f} updates" if stats[a]["mean_updates"] is not None else "")
                     + ")" for a in rk["order"])


def secondary_markdown(rec: Record) -> str:
    """Per algorithm: seeds and mean updates to the lower SR targets, mean validation SR over the run, final return."""
    ts = [f"{t:g}" for t in SECONDARY_TARGETS]
    out = ["| algorithm | " + " | ".join(f"to SR >= {100 * float(t):g}%: seeds, mean updates, mean wall s" for t in ts)
           + " | mean validation SR over the run % | best validation score (SR x DR), mean of seeds | final training "
           "return |", "| --- | " + " | ".join("---" for _ in ts) + " | --- | --- | --- |"]
    for a, s in rec["algos"].items():
        if not s["runs"]:
            continue
        cells = []
        for t in ts:
            x = s["secondary"][t]
            cells.append(f"{x['reached']}/{s['runs']}, {x['mean_updates']:,.0f}, {x['mean_wall_s']:.0f}" if x["reached"]
                         else f"0/{s['runs']}, -, -")
        mv = f"{100 * s['mean_validation_sr']:.1f}" if s["mean_validation_sr"] is not None else "-"
        fr = f"{s['mean_final_return']:.1f}" if s["mean_final_return"] is not None else "-"
        bs = f"{s['mean_best_score']:.3f}" if s.get("mean_best_score") is not None else "-"
        out.append(f"| {a.upper()} | " + " | ".join(cells) + f" | {mv} | {bs} | {fr} |")
    return "\n".join(out) + "\n"


FIG9_SEED_MEASURES = (("mean_validation_sr", "mean validation SR over the run %", 100.0),
                      ("final_validation_sr", "final validation SR %", 100.0),
                      ("best_validation_score", "best validation score (SR x DR) %", 100.0))


def fig9_seed_statistics(rec: Record) -> str:
    """Per algorithm, over its training seeds: mean ± sample std [min, max] and the IQM with its stratified
    bootstrap 95% interval (rliable, tools.matrix.stats.seed_stats) of each run-level measure."""
    from tools.matrix.stats import seed_stats  # rliable: a requirement of make deps (requirements-matrix.txt)

    head = ("| algorithm | seeds | " + " | ".join(f"{t}: mean ± std [min, max] | IQM [95% CI]" for _, t, _ in
                                                  FIG9_SEED_MEASURES) + " |")
    out = [head, "| --- | --- | " + " | ".join("--- | ---" for _ in FIG9_SEED_MEASURES) + " |"]
    for algo in FIG9_ALGOS:
        runs = [r for r in rec["runs"] if r["algo"] == algo]
        if not runs:
            continue
        cells = []
        for key, _, k in FIG9_SEED_MEASURES:
            v = [float(r[key]) for r in runs if r.get(key) is not None]
            if not v:
                cells += ["-", "-"]
                continue
            st = seed_stats(v)
            cells += [f"{k * st.mean:.1f} ± {k * st.std:.1f} [{k * st.min:.1f}, {k * st.max:.1f}]",
                      f"{k * st.iqm:.1f} [{k * st.ci_lo:.1f}, {k * st.ci_hi:.1f}]"]
        out.append(f"| {algo.upper()} | {len(runs)} | " + " | ".join(cells) + " |")
    return ("Over training seeds (rliable: with 3 seeds the IQM trims nothing and equals the mean; its interval is the "
            "stratified bootstrap over seeds, 2000 replications):\n\n" + "\n".join(out) + "\n")


def fig9_markdown(rec: Record) -> str:
    store = any(k != v for k, v in rec.get("folders", {}).items())
    out = [f"Logs: `{rec['logs']}/fig9_<algo>_s<seed>{'-<address>' if store else ''}/` (progress.csv, validation.csv, "
           "provenance.json; "
           + ("the experiment matrix's trainings (`make matrix ONLY=fig9`; the folders are in `power/fig9.json`); "
              if store else "") + "sha256 in "
           "`power/fig9.json`). Figure: `fig9_convergence.png`: the mean return over the last 100 training episodes "
           "(logged every 10k env steps) against env steps and against gradient updates, mean over the seeds with "
           "the min-max band (symmetric-log y axis, linear within +-100), and each seed's validation SR. Validation is greedy, "
           f"{rec.get('validation_episodes') or 'N'} episodes of the run's validation seed, in the training world (HST: "
           "threshold 3.9), every 50k env steps"
           + (f"; deadline {rec['deadline_s']:g} s" if rec.get("deadline_s") else "") + ".\n"]
    if rec["missing"] or rec["unfinished"]:
        out.append(f"**Incomplete:** {'missing runs: ' + ', '.join(rec['missing']) + '. ' if rec['missing'] else ''}"
                   f"{'unfinished when collected (figures up to the last logged step): ' + ', '.join(rec['unfinished']) + '.' if rec['unfinished'] else ''}\n")
    out += ["| algorithm | seed | updates to SR >= 95% | wall s | env steps | stays >= 95% from (updates) | final "
            "valid. SR % | best valid. score | final return (last 100k steps) | run: env steps, updates, wall s |",
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rec["runs"]:
        st = f"{int(r['stays_sr95']['updates']):,}" if r["stays_sr95"] else "-"
        fv = f"{100 * r['final_validation_sr']:.1f}" if r["final_validation_sr"] is not None else "-"
        bs = f"{r['best_validation_score']:.3f}" if r["best_validation_score"] is not None else "-"
        fr = f"{r['final_mean_return']:.1f}" if r["final_mean_return"] is not None else "-"
        out.append(f"| {r['algo'].upper()} | {r['seed']} | {_reach(r['first_sr95'])} | {st} | {fv} | {bs} | {fr} | "
                   f"{int(r['env_steps']):,}, {int(r['updates']):,}, {r['wall_s']:.0f}"
                   f"{'' if r['finished'] else ' (unfinished)'} |")
    for a, s in rec["algos"].items():
        if not s["runs"]:
            continue
        m = (f"{s['mean_updates']:,.0f} | {s['mean_wall_s']:.0f} | {s['mean_env_steps']:,.0f}" if s["reached"]
             else "not reached | - | -")
        fr = f"{s['mean_final_return']:.1f}" if s["mean_final_return"] is not None else "-"
        out.append(f"| **{a.upper()} mean** | {s['reached']} of {s['runs']} reached | {m} | - | - | - | {fr} | "
                   f"mean run wall {s['mean_run_wall_s']:.0f} s |")
    rk = rec["ranking"]
    algos = rec["algos"]
    out.append("")
    out.append(f"Order ({rk['rule']}): {order_text(rk, algos)}. " + verdict(rk))
    out.append("")
    out.append("Lower targets and threshold-free measures (the mean of every validation SR of a run is larger for a "
               "run that gets good sooner):\n")
    out.append(secondary_markdown(rec))
    out.append(fig9_seed_statistics(rec))
    for t, rk2 in rec.get("ranking_secondary", {}).items():
        st = {a: {"runs": s["runs"], **s["secondary"][t]} for a, s in algos.items()}
        out.append(f"- Order ({rk2['rule']}): {order_text(rk2, st)}. " + verdict(rk2))
    sc = {a: s["mean_best_score"] for a, s in algos.items() if s.get("mean_best_score") is not None}
    if sc:
        out.append(f"- Highest best validation score (success x data ratio, what picks a checkpoint), mean over seeds: "
                   f"{max(sc, key=lambda k: sc[k]).upper()} ("
                   + ", ".join(f"{k.upper()} {v:.3f}" for k, v in sorted(sc.items(), key=lambda kv: -kv[1])) + ").")
    mv = {a: s["mean_validation_sr"] for a, s in algos.items() if s["mean_validation_sr"] is not None}
    if mv:
        best_v = max(mv, key=lambda k: mv[k])
        out.append(f"- Highest mean validation SR over the run: {best_v.upper()} ("
                   + ", ".join(f"{k.upper()} {100 * v:.1f}%" for k, v in sorted(mv.items(), key=lambda kv: -kv[1])) + ").")
    out.append("")
    rew = {a: s["mean_final_return"] for a, s in algos.items() if s["mean_final_return"] is not None}
    if rew:
        best = max(rew, key=lambda k: rew[k])
        out.append(f"- Most rewarding at the end of the budget (mean training return over the last 100k env steps, mean "
                   f"over seeds): {best.upper()} ("
                   + ", ".join(f"{k.upper()} {v:.1f}" for k, v in sorted(rew.items(), key=lambda kv: -kv[1])) + ").")
    out.append("Mean over the seeds that reached the target; the validation grid is 50k env steps (3,125 updates), "
               "so differences below that are not resolved. Wall times are of runs that shared two cores with another "
               "training run and with evaluations, so they compare only roughly.")
    return "\n".join(out) + "\n"


# ---------------------------------------------------------------- report
def load_json(path: Path) -> Record | None:
    return json.loads(path.read_text()) if path.is_file() else None


def report_body(out: Path, h: str) -> str:
    """The study's markdown with section headings at level `h` (## or ###)."""
    recs = [r for r in (load_json(out / "power" / f"table5_{p.key}.json") for p in POWERS) if r]
    c_recs = {r["power"]: r for r in (load_json(out / "power" / f"table5_{p.key}_c.json") for p in POWERS) if r}
    by = {r["power"]: r for r in recs}
    radii = load_json(out / "power" / "radii.json")
    f9 = load_json(out / "power" / "fig9.json")
    notes = rp.read_notes(out / "power_study.notes.md")
    checks = shape_checks(by)
    parts = []
    if recs:
        ep = {r["episodes"] for r in recs}
        parts.append(f"{h} Table V: node power and jammer power, jammer at (0, 0)\n\n"
                     f"{'/'.join(str(e) for e in sorted(ep))} episodes per row (episodes 0..N-1 of seed "
                     f"{recs[0]['seed']}), test threshold 3.5, deadline "
                     f"{'/'.join(f'{d:g}' for d in sorted({r.get('deadline_s', 100.0) for r in recs}))} s, each node power "
                     "in its own scenario file. "
                     "The paper's jammer powers (its P^J = 10^-3, 2*10^-3, 4*10^-3, in W as everywhere in the paper) are "
                     "3, 6 and 12 times our Tables II-IV continuous jammer (1e-3/3 W); the paper prints SR, DR and reward "
                     "only; the HST rows at the weaker jammer and with no jammer are ours, as is the pilot. 95% intervals "
                     "(Wilson for rates, normal for DR and reward); DR is over successful episodes.\n\n"
                     + table5_markdown(recs) + "\n" + provenance_markdown(recs) + "\n" + agreement_markdown(recs)
                     + "\n" + shape_markdown(checks) + "\n"
                     + "Failure causes (mutually exclusive outcomes, as in Tables II-VI):\n\n" + rp.causes_table(recs) + "\n")
        if "2" in notes:
            parts.append(notes["2"] + "\n")
        c_md, _ = c_path_markdown(recs, c_recs)
        if c_md:
            parts.append(f"{h} Table V through the C fixed-point path\n\n"
                         "The two policies of each node power flown by libuavjam's uavjam_step inside the world (their "
                         "committed headers, exported from the very policy files above: Q16, int8 weights and int16 "
                         "activations), on the same episodes, beside PyTorch's float network (`make paper-power "
                         "PARTS=table5c`, results/power/table5_<p>_c.json).\n\n" + c_md)
    if radii:
        parts.append(f"{h} Reliable-transmission radii of the Table V settings (libuavjam channel model)\n\n"
                     + radii_markdown(radii) + "\n" + radii_sentence(radii, checks) + "\n")
        if "radii" in notes:
            parts.append(notes["radii"] + "\n")
    if f9:
        parts.append(f"{h} Fig. 9 counterpart: DQN, DDQN and D3QN in the HST setting\n\n"
                     f"![Fig. 9 counterpart](fig9_convergence.png)\n\n" + fig9_markdown(f9) + "\n")
        if "fig9" in notes:
            parts.append(notes["fig9"] + "\n")
    return "\n".join(parts)


def write_reports(out: Path) -> tuple[Path, Path]:
    md = out / "power_study.md"
    md.write_text("# Node and jammer power (paper Table V) and the DQN / DDQN / D3QN comparison (Fig. 9)\n\n"
                  "Generated by `make paper-power` (tools/paper/power.py) from the committed policies "
                  "`training/policies/{none,hst}_{p18,p16}_d200/` and the Fig. 9 trainings of the experiment matrix "
                  "(`results/matrix/train/fig9_*`); "
                  "every figure is in `results/power/*.json` with its provenance.\n\n" + report_body(out, "##"))
    gj = out / "ground_jamming.md"
    section = (f"{BEGIN}\n## Node and jammer power (paper Table V) and Fig. 9\n\nGenerated by `make paper-power` "
               "(tools/paper/power.py); also in `power_study.md`, JSON in `power/`.\n\n" + report_body(out, "###")
               + f"\n{END}\n")
    text = gj.read_text() if gj.is_file() else ""
    text = rp.replace_section(text, BEGIN, END, section)
    gj.write_text(text)
    return md, gj


# ---------------------------------------------------------------- main
def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", default=",".join(ALL_PARTS), help=f"comma list of {', '.join(ALL_PARTS)}")
    ap.add_argument("--powers", default=",".join(p.key for p in POWERS), help="Table V node powers (p18, p16)")
    ap.add_argument("--episodes", type=int, default=5000, help="episodes per Table V row")
    ap.add_argument("--seed", type=int, default=prov.EVAL_SEED_DEFAULT)
    ap.add_argument("--out", default=str(REPO / "results"))
    ap.add_argument("--policy-dir", default=str(rp.POLICY_DIR), help="holds <def>_<p>_d200/policy.pt")
    ap.add_argument("--fig9-dir", default=str(FIG9_DIR), help="holds fig9_<algo>_s<seed>/ or the matrix store's fig9_<algo>_s<seed>-<address>/ training logs")
    ap.add_argument("--threads", type=int, default=1, help="torch threads (fixed for determinism)")
    ap.add_argument("--report-only", action="store_true", help="rebuild the markdown from results/power/*.json")
    a = ap.parse_args(argv)
    rp.set_policy_dir(a.policy_dir)
    if a.seed >= prov.TRAIN_SEED_BASE:
        ap.error(f"--seed {a.seed} is in the training/validation range")
    parts = [k.strip() for k in a.parts.split(",") if k.strip()]
    if bad := [k for k in parts if k not in ALL_PARTS]:
        ap.error(f"unknown parts {bad}; choose from {ALL_PARTS}")
    keys = [k.strip() for k in a.powers.split(",") if k.strip()]
    if bad := [k for k in keys if k not in {p.key for p in POWERS}]:
        ap.error(f"unknown powers {bad}")
    out = Path(a.out)
    (out / "power").mkdir(parents=True, exist_ok=True)
    if not a.report_only:
        if "table5" in parts:
            import torch
            torch.set_num_threads(a.threads)
            for p in POWERS:
                if p.key in keys:
                    rec = evaluate_power(p, a.episodes, a.seed, list(sys.argv[1:] if argv is None else argv))
                    (out / "power" / f"table5_{p.key}.json").write_text(json.dumps(prov.portable(rec), indent=2))
                    print(f"table V {p.key}: {rec['wall_s']:.0f} s -> {out / 'power' / f'table5_{p.key}.json'}")
        if "table5c" in parts:
            for p in POWERS:
                if p.key in keys:
                    rec = evaluate_power(p, a.episodes, a.seed, list(sys.argv[1:] if argv is None else argv), "c")
                    path = out / "power" / f"table5_{p.key}_c.json"
                    path.write_text(json.dumps(prov.portable(rec), indent=2))
                    print(f"table V {p.key}, C path: {rec['wall_s']:.0f} s -> {path}")
        if "radii" in parts:
            (out / "power" / "radii.json").write_text(json.dumps(prov.portable(radii_facts()), indent=2))
        if "fig9" in parts:
            rec9 = fig9_record(Path(a.fig9_dir), out / "fig9_convergence.png")
            if rec9 is None:
                print(f"fig9: no logs under {a.fig9_dir}", file=sys.stderr)
            else:
                (out / "power" / "fig9.json").write_text(json.dumps(prov.portable(rec9), indent=2))
                print(f"wrote {out / 'fig9_convergence.png'}")
    for md in write_reports(out):
        print(f"wrote {md}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
