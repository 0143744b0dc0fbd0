"""Paper Tables II, III, IV and VI (ground jamming and its defences) from committed policies.

Usage: python -m tools.paper.ground [--tables 2,3,4,6,gen,nodes] [--episodes 5000] [--seed 1000]
       [--gen-episodes 1000] [--no-figures] [--report-only] [--out results] [--policy-dir DIR]

`make paper-ground` runs everything with 5000 episodes. Each table is evaluated on the same
episodes (0..N-1 of world seed 1000, disjoint from the training seeds >= 1,000,000) and written
to results/ground/table<key>.json with every figure and its provenance; the report
(results/ground_jamming.md) is then rebuilt from whatever table JSON files are present, so each
part can be re-run alone (`--tables 3`) and every number in the markdown comes from a JSON record.

  2    no-defence policy and the scripted pilot: no jammer, continuous 1e-3/3 W jammer at the
       paper's five positions (paper Table II)
  3    VJ policy (virtual jammer at (0,0) in training only) on the same rows (paper Table III)
  4    HST policy (threshold 3.9 in training, tested at 3.5) on the same rows (paper Table IV)
  6    periodic jammer at (0,0), 1e-3/2 W on 40 s and 1e-3/2.5 W on 50 s per minute (phase from
       the episode seed), against the no-defence, VJ and HST policies (paper Table VI), and the
       scripted pilot for reference
  gen  every policy under a continuous jammer at 8 positions that are not the paper's, drawn
       once uniformly in [-30, 30]^2 from a fixed seed (a defence must not be tuned to the
       table's positions), with fewer episodes (--gen-episodes)
  nodes  per-node outcomes (closest approach of the UAV, data left) binned by the node's distance
       from (0, 0), for every policy with no jammer, the continuous and a periodic jammer at (0, 0)
       (--gen-episodes episodes)

The report adds: the paper's numbers beside ours, a mechanical sentence on agreement per
table, the failure causes of every row (collision / late arrival / no arrival / incomplete
data), the quality bar (pass/fail per item with the numbers), reliable-transmission
radii from libuavjam's channel model, and a hand-written discussion from
results/ground_jamming.notes.md (text before the first `<!-- notes: KEY -->` marker follows
Table II; a section after `<!-- notes: 3 -->` follows Table III, and so on for 4, 6, gen,
quality, nodes, channel, figures). Figures: paper Fig. 3 a-d (results/fig3{a,b,c,d}_*.png) and Fig. 4
(results/fig4_periodic.png).

The paper's printed numbers come from tools/paper/paper_numbers.json (tools.paper.numbers); the
test jammer positions and periodic jammers from the scenario file (report.scenario_facts). The
table framework (rows x sources x columns, evaluation with reuse, provenance, markdown) is
tools/paper/report.py, shared with tools/paper/power.py.

Extending: a table is a list of jammer rows x a list of sources (who plays: a policy through an
engine, or the scripted pilot) x a list of metric columns (COLUMNS). An engine is one entry in
ENGINES: "c" (libuavjam's uavjam_step with the committed header libuavjam/policies/<policy>.h,
as uavjam_rl.evaluate --engine c) is there already, so a C line in a table is one more source, e.g.
Source("none_c", "D3QN, no defence, C fixed point", ground_policy("none"), "c") in `tables()`. Headers exist
for the policies exported with `make export` (none, vj and hst). Engines "oracle" and
"oracle-on-time" fly the world's full-knowledge oracle planner (uj_world_oracle_actions; DESIGN.md,
Oracle planner): it is a row of Tables II, VI and gen in both modes, the bound beside the policies;
Tables III and IV show Table II's oracle rows (same rows, episodes and test world: borrow_oracle_rows). Every table has DR over the successful episodes (the paper's) and over all episodes.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np
import numpy.typing as npt

from tools.paper import numbers
from tools.paper import report as rp
from tools.paper.report import COLUMNS, Record, Row, Source, pick, policy_path
from uavjam_rl import provenance as prov
from uavjam_rl.env import outcome_arrays
from uavjam_rl.world import DEFAULT_SCENARIO, JammerKind, Layout, WorldConfig

REPO = rp.REPO
GEN_SEED = 5          # numpy default_rng seed of the generalisation positions
GEN_COUNT = 8
GEN_BOX = (-30.0, 30.0)
ALL_TABLES = ("2", "3", "4", "6", "on", "c", "gen", "nodes")
ROMAN = {"2": "II", "3": "III", "4": "IV", "6": "VI"}
POWER_BEGIN, POWER_END = "<!-- power-study:begin -->", "<!-- power-study:end -->"   # tools/paper/power.py's section

# ---------------------------------------------------------------- paper numbers
PAPER = numbers.load()          # tools/paper/paper_numbers.json: the paper's printed tables


# ---------------------------------------------------------------- specs
@dataclass(frozen=True)
class Table:
    key: str
    title: str
    rows: list[Row]
    sources: list[Source]
    episodes: int
    what: str                       # one sentence on what is evaluated


# The committed policies of these tables (training/policies/<name>/ and their headers libuavjam/policies/<name>.h):
# the no-defence policy of scenario v3 (v2's deadline 200 s and goal paid on arrival, the collision term alpha2 100
# with a 6 m buffer; trained at twice the ground recipe's budget, 1.6M env steps) and the defences of scenario v4 (v3 with the data term alpha1 2; the reasons are in the
# scenario files' `changes`).
GROUND_POLICIES = {"none": "none_v3_long", "vj": "vj_v4", "hst": "hst_v4"}
# The scenario these tables fly: every engine and record reads it. v2, v3 and v4 differ in reward weights only, so
# SR, DR, TR, CR and NR of a policy are the same in all three; the reward column prices v3's terms for every policy.
GROUND_SCENARIO = DEFAULT_SCENARIO.with_name("scenario_v3.json")


def ground_policy(defence: str) -> str:
    """The committed policy name of a defence (none | vj | hst) in these tables, e.g. vj_v4."""
    return GROUND_POLICIES[defence]


SOURCES = {
    "none": Source("none", "D3QN, no defence", ground_policy("none")),
    "vj": Source("vj", "D3QN, VJ defence", ground_policy("vj")),
    "hst": Source("hst", "D3QN, HST defence", ground_policy("hst")),
    "pilot": Source("pilot", "scripted pilot", None, "pilot"),
    "oracle": Source("oracle", "oracle planner, collect all", None, "oracle"),
    "oracle_ot": Source("oracle_ot", "oracle planner, on time", None, "oracle-on-time"),
    # the same policies flown by libuavjam itself (uavjam_step, committed Q16 header): the flight path
    "none_c": Source("none_c", "no defence, C fixed point", ground_policy("none"), "c"),
    "vj_c": Source("vj_c", "VJ defence, C fixed point", ground_policy("vj"), "c"),
    "hst_c": Source("hst_c", "HST defence, C fixed point", ground_policy("hst"), "c"),
}


def horizon_s() -> float:
    """The episode horizon of these tables (horizon_factor x deadline of GROUND_SCENARIO)."""
    return float(rp.typed_scenario(GROUND_SCENARIO).time.horizon_s)


def base_config() -> WorldConfig:
    """The test world: the scenario's deadline (200 s in v2 and v3) and threshold (3.5), no virtual jammer."""
    cfg = WorldConfig.from_scenario(GROUND_SCENARIO, vj_enabled=False)  # the scenario's deadline
    if abs(cfg.sinr_threshold - rp.scenario_facts(GROUND_SCENARIO).sinr_threshold) > 1e-6:
        raise RuntimeError(f"test threshold {cfg.sinr_threshold} is not the scenario's")
    return cfg


def continuous_rows(base: WorldConfig, positions: Sequence[tuple[float, float]], nojam: bool = True) -> list[Row]:
    out = [Row("no jammer", replace(base, jammer=JammerKind.NONE))] if nojam else []
    for x, y in positions:
        out.append(Row(f"({x:g}, {y:g})", replace(base, jammer=JammerKind.CONTINUOUS, jammer_pos=(x, y))))
    return out


def periodic_label(power_w: float, on_s: float) -> str:
    return f"periodic 1e-3/{1e-3 / power_w:.2g} W, {on_s:g} s/min"


def periodic_rows(base: WorldConfig) -> list[Row]:
    per = sorted(rp.scenario_facts(GROUND_SCENARIO).periodic, reverse=True)  # 1e-3/2 W first, as the paper
    out = [Row("no jammer", replace(base, jammer=JammerKind.NONE))]
    for power_w, on_s in per:
        out.append(Row(periodic_label(power_w, on_s),
                       replace(base, jammer=JammerKind.PERIODIC, jammer_pos=(0.0, 0.0),
                               jammer_power_w=power_w, jammer_on_s=on_s)))
    return out


def on_phase_rows(base: WorldConfig) -> list[Row]:
    """The periodic jammers' on-phase held on: a continuous jammer at (0, 0) at each periodic power, beside the
    continuous 1e-3/3 W one. What a policy or planner that does not wait for the off-phase faces while it is on."""
    facts = rp.scenario_facts(GROUND_SCENARIO)
    out = [Row("(0, 0)", replace(base, jammer=JammerKind.CONTINUOUS, jammer_pos=(0.0, 0.0)))]
    for power_w, on_s in sorted(facts.periodic, reverse=True):
        out.append(Row(f"always on at 1e-3/{1e-3 / power_w:.2g} W (the {on_s:g} s/min jammer's power)",
                       replace(base, jammer=JammerKind.CONTINUOUS, jammer_pos=(0.0, 0.0), jammer_power_w=power_w)))
    return out


def gen_positions() -> list[tuple[float, float]]:
    rng = np.random.default_rng(GEN_SEED)
    xy = rng.uniform(GEN_BOX[0], GEN_BOX[1], size=(GEN_COUNT, 2))
    return [(round(float(x), 1), round(float(y), 1)) for x, y in xy]


def tables(episodes: int, gen_episodes: int) -> dict[str, Table]:
    base = base_config()
    paper_rows = continuous_rows(base, rp.scenario_facts(GROUND_SCENARIO).test_positions_m)
    s = SOURCES
    oracles = [s["oracle"], s["oracle_ot"]]   # the full-knowledge bound (DESIGN.md, Oracle planner)
    return {
        "2": Table("2", "Table II: no defence under a continuous jammer", paper_rows, [s["none"], s["pilot"], *oracles],
                   episodes, "the no-defence policy, the scripted pilot and the oracle planner"),
        "3": Table("3", "Table III: defence with a virtual jammer (VJ)", paper_rows, [s["vj"], *oracles], episodes,
                   "the VJ policy and the oracle planner (virtual 1e-3/3 W jammer at (0,0) in training only; none in the test)"),
        # The oracle rows of Table IV are Table II's (same rows, episodes and test world; borrow_oracle_rows):
        # at about 40 episodes/s they would cost 5 minutes a row again.
        "4": Table("4", "Table IV: defence with a higher SINR threshold (HST)", paper_rows, [s["hst"]], episodes,
                   "the HST policy and the oracle planner (threshold 3.9 in training, tested at 3.5)"),
        "6": Table("6", "Table VI: periodic jammer at (0, 0)", periodic_rows(base),
                   [s["none"], s["vj"], s["hst"], s["pilot"], *oracles], episodes,
                   "the no-defence, VJ and HST policies, the scripted pilot (which hovers until a node is done, "
                   "so it waits out the jammer) and the oracle planner"),
        "on": Table("on", "The periodic jammers' on-phase, held on (why the periodic jammer is the harsher one here)",
                    on_phase_rows(base), [s["none"], s["vj"], s["hst"], *oracles], min(gen_episodes, episodes),
                    "every policy and the oracle planner under a continuous jammer at (0, 0) at the power of each "
                    "periodic jammer (equal energy: 1e-3/3 W x 60 / on-time), beside the 1e-3/3 W one; the collect-all "
                    "oracle's DR is the share of the data that can be collected while the periodic jammer is on"),
        "c": Table("c", "The mission through libuavjam's fixed-point path beside PyTorch",
                   [paper_rows[0], paper_rows[1]],
                   [s["none"], s["none_c"], s["vj"], s["vj_c"], s["hst"], s["hst_c"]], episodes,
                   "each committed policy flown by PyTorch (float32, batch forward) and by libuavjam's uavjam_step "
                   "with its committed header (int8 weights, int16 activations) on the same episodes"),
        "gen": Table("gen", "Generalisation: continuous jammer at positions that are not the paper's",
                     continuous_rows(base, gen_positions(), nojam=False), [s["none"], s["vj"], s["hst"], *oracles],
                     min(gen_episodes, episodes), "every policy and the oracle planner"),
        "nodes": Table("nodes", "Where the data is left: per-node outcomes", node_rows(base),
                       [s["none"], s["vj"], s["hst"]], min(gen_episodes, episodes),
                       "every policy, per node: closest approach of the typical UAV and data left at the end"),
    }


# ---------------------------------------------------------------- evaluation
def _torch_engine(source: Source, config: WorldConfig, episodes: int, seed: int) -> npt.NDArray[Any]:
    from uavjam_rl.evaluate import load_policy, run_episodes
    assert source.policy is not None
    net, meta = load_policy(policy_path(source.policy))
    layout = (meta or {}).get("feature_layout", {}).get("name", "base")
    return run_episodes(net, episodes, seed, replace(config, layout=Layout(layout)), scenario=GROUND_SCENARIO)


def _pilot_engine(source: Source, config: WorldConfig, episodes: int, seed: int) -> npt.NDArray[Any]:
    from uavjam_rl.evaluate import run_episodes
    return run_episodes("pilot", episodes, seed, config, scenario=GROUND_SCENARIO)


def _oracle_engine(source: Source, config: WorldConfig, episodes: int, seed: int) -> npt.NDArray[Any]:
    """The world's full-knowledge oracle planner (uj_world_oracle_actions), engine 'oracle' or 'oracle-on-time'."""
    from uavjam_rl.evaluate import run_episodes
    return run_episodes(source.engine, episodes, seed, config, scenario=GROUND_SCENARIO)


def _c_engine(source: Source, config: WorldConfig, episodes: int, seed: int) -> npt.NDArray[Any]:
    """Decisions by libuavjam (uavjam_step) with the committed policy header <policy>.h (uavjam_rl.evaluate --engine c)."""
    from uavjam_rl.evaluate import run_episodes
    assert source.policy is not None
    return run_episodes("onboard", episodes, seed, config, scenario=GROUND_SCENARIO, onboard=source.policy)


Engine = Callable[[Source, WorldConfig, int, int], npt.NDArray[Any]]
ENGINES: dict[str, Engine] = {"torch": _torch_engine, "pilot": _pilot_engine, "c": _c_engine,
                              "oracle": _oracle_engine, "oracle-on-time": _oracle_engine}


class BarProgress(rp.Progress):
    """evaluate_rows on a tqdm bar: one console line per new evaluation."""

    def __init__(self, bar: Any, table: str, episodes: int) -> None:
        self.bar, self.table, self.episodes = bar, table, episodes

    def start(self, src: Source, row: Row) -> None:
        self.bar.set_postfix_str(f"table {self.table}: {src.key} {row.label}")

    def done(self, src: Source, row: Row, entry: Record, fresh: bool) -> None:
        if fresh:
            self.bar.update(self.episodes)
            self.bar.write(f"  table {self.table} {src.key:>5} {row.label:>30}: " + rp.line(entry["metrics"])
                           + f"  ({entry['wall_s']:.1f} s)")
        elif not entry.get("reused_from"):
            self.bar.update(self.episodes)  # the same evaluation in an earlier table


def earlier_results(out: Path, seed: int, todo: Sequence[Table]) -> dict[rp.CacheKey, Record]:
    """Evaluations already recorded in <out>/ground/table*.json that this run would repeat (report.earlier_results)."""
    return rp.earlier_results((out / "ground").glob("table*.json"), seed, [src for t in todo for src in t.sources])


# The oracle planner flies about 40 episodes/s here (its per-step lookahead and replanning), a policy about 300:
# its rows take the first ORACLE_EPISODES of the table's episodes (the same list, cut), which the report says.
ORACLE_EPISODES = 1000


def source_episodes(src: Source, episodes: int) -> int:
    return min(episodes, ORACLE_EPISODES) if src.engine in ("oracle", "oracle-on-time") else episodes


def evaluate_table(tab: Table, seed: int, cache: dict[rp.CacheKey, Record], bar: Any) -> Record:
    t0 = time.perf_counter()
    results: list[Record] = []
    for src in tab.sources:
        n = source_episodes(src, tab.episodes)
        results += rp.evaluate_rows([src], tab.rows, n,
                                    lambda src, row, n: ENGINES[src.engine](src, row.config, n, seed), cache,
                                    BarProgress(bar, tab.key, n))
    return {
        "table": tab.key, "title": tab.title, "what": tab.what, "episodes": tab.episodes, "seed": seed,
        "episode_indices": [0, tab.episodes - 1],
        "rows": [r.label for r in tab.rows], "sources": {s.key: rp.source_record(s) for s in tab.sources},
        "scenario": prov.scenario_record(GROUND_SCENARIO), "world_lib": rp.world_lib_record(),
        "git": prov.git_record(), "software": prov.software_record(),
        "command": prov.command("tools.paper.ground", sys.argv[1:]),
        "results": results, "wall_s": round(time.perf_counter() - t0, 1),
        **({"positions": gen_positions(), "positions_rule":
            f"numpy.random.default_rng({GEN_SEED}).uniform({GEN_BOX[0]:g}, {GEN_BOX[1]:g}, size=({GEN_COUNT}, 2)), "
            "rounded to 0.1 m"} if tab.key == "gen" else {}),
    }


# ---------------------------------------------------------------- per-node analysis
NODE_BINS = (0.0, 5.0, 10.0, 15.0, 20.0, 30.0, 45.0)   # node distance from the jammer position (0, 0), m


def _policy_fn(source: Source) -> Any:
    from uavjam_rl.rollout import scripted_pilot
    from uavjam_rl.evaluate import load_policy, network_policy
    if source.policy is None:
        return scripted_pilot
    return network_policy(load_policy(policy_path(source.policy))[0])


def node_outcomes(source: Source, config: WorldConfig, episodes: int, seed: int) -> dict[str, Any]:
    """Per node of episodes 0..n-1: distance from (0, 0), closest approach of the typical UAV (at the
    ends of each 1 s step), and the fraction of its data left at the end; per episode: success."""
    from uavjam_rl.world import World
    if source.engine not in ("torch", "pilot"):
        raise ValueError(f"node analysis supports the torch and pilot engines, not {source.engine}")
    policy = _policy_fn(source)
    with World(episodes, config, GROUND_SCENARIO) as world:
        n = world.n_envs
        obs = world.reset(seed, np.arange(n, dtype=np.int64))
        lay = [world.nodes(i) for i in range(n)]
        k = max(len(nl.remaining) for nl in lay)
        xy = np.full((n, k, 2), np.nan, np.float64)
        init = np.zeros((n, k), np.float64)
        for i, nl in enumerate(lay):
            xy[i, :len(nl.remaining)] = nl.xy
            init[i, :len(nl.remaining)] = nl.remaining
        min_d = np.full((n, k), np.inf)
        left = np.full((n, k), np.nan)
        success = np.zeros(n, np.bool_)
        running = np.ones(n, np.bool_)

        def approach() -> None:
            uav = world.positions().uav.astype(np.float64)
            d = np.hypot(*(uav[:, None, :] - xy).transpose(2, 0, 1))
            np.minimum(min_d, np.where(running[:, None], d, np.inf), out=min_d)

        approach()
        while running.any():
            _, _, _, _, info = world.step(np.asarray(policy(obs, world)).reshape(n))
            approach()
            done = np.flatnonzero(info["done"] != 0)
            for i in done[running[done]]:
                rem = world.nodes(int(i)).remaining
                left[i, :len(rem)] = rem
            if done.size:
                out = outcome_arrays(info)
                fresh = done[running[done]]
                success[fresh] = out["success"][fresh]
                running[fresh] = False
                mask = np.zeros(n, np.bool_)
                mask[done] = True
                obs = world.reset(seed, np.arange(n, dtype=np.int64), mask)  # fillers, not counted
    valid = init > 0
    dist = np.hypot(xy[..., 0], xy[..., 1])
    frac_left = np.where(valid, left / np.where(valid, init, 1.0), np.nan)
    return {"dist": dist[valid], "min_d": min_d[valid], "frac_left": frac_left[valid],
            "success": np.broadcast_to(success[:, None], valid.shape)[valid]}


def node_summary(o: Mapping[str, Any]) -> list[dict[str, Any]]:
    out = []
    for lo, hi in zip(NODE_BINS[:-1], NODE_BINS[1:]):
        sel = (o["dist"] >= lo) & (o["dist"] < hi)
        m = int(sel.sum())
        if m == 0:
            continue
        fl, md = o["frac_left"][sel], o["min_d"][sel]
        out.append({"bin_m": [lo, hi], "nodes": m, "mean_closest_approach_m": float(md.mean()),
                    "median_closest_approach_m": float(np.median(md)),
                    "fully_collected": float((fl <= 1e-3).mean()), "mean_fraction_left": float(fl.mean()),
                    "never_within_5m": float((md > 5.0).mean())})
    return out


def node_rows(base: WorldConfig) -> list[Row]:
    per = periodic_rows(base)
    return [Row("no jammer", replace(base, jammer=JammerKind.NONE)),
            Row("(0, 0)", replace(base, jammer=JammerKind.CONTINUOUS, jammer_pos=(0.0, 0.0))), per[1]]


def evaluate_nodes(tab: Table, seed: int, bar: Any) -> Record:
    t0 = time.perf_counter()
    results = []
    for src in tab.sources:
        for row in tab.rows:
            bar.set_postfix_str(f"nodes: {src.key} {row.label}")
            t1 = time.perf_counter()
            o = node_outcomes(src, row.config, tab.episodes, seed)
            results.append({"row": row.label, "source": src.key, "config": rp.config_record(row.config),
                            "bins": node_summary(o), "wall_s": round(time.perf_counter() - t1, 2)})
            bar.update(tab.episodes)
    return {
        "table": tab.key, "title": tab.title, "what": tab.what, "episodes": tab.episodes, "seed": seed,
        "episode_indices": [0, tab.episodes - 1], "rows": [r.label for r in tab.rows],
        "sources": {s.key: rp.source_record(s) for s in tab.sources},
        "scenario": prov.scenario_record(GROUND_SCENARIO), "world_lib": rp.world_lib_record(),
        "git": prov.git_record(), "command": prov.command("tools.paper.ground", sys.argv[1:]),
        "results": results, "wall_s": round(time.perf_counter() - t0, 1),
        "bins_rule": "nodes binned by their distance from (0, 0), where the jammer of these rows is; closest "
                     "approach = least horizontal UAV-node distance at the ends of the 1 s steps",
    }


def nodes_markdown(rec: Record, facts: Mapping[str, Any] | None) -> str:
    head = ("| who | jammer | node distance from (0, 0) m | nodes | mean closest approach m | fully collected % | "
            "mean data left % | never within 5 m % |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n")
    lines = []
    for key, src in rec["sources"].items():
        for row in rec["rows"]:
            r = pick(rec, row, key)
            for b in r["bins"]:
                lines.append(f"| {src['label']} | {row} | {b['bin_m'][0]:g}-{b['bin_m'][1]:g} | {b['nodes']} | "
                             f"{b['mean_closest_approach_m']:.1f} | {100 * b['fully_collected']:.1f} | "
                             f"{100 * b['mean_fraction_left']:.1f} | {100 * b['never_within_5m']:.1f} |")
    return head + "\n".join(lines) + "\n"


# ---------------------------------------------------------------- formatting
def paper_for(table: str, row: str, source: str) -> Mapping[str, float] | None:
    """The paper's printed values for a row and source of table 2, 3, 4 or 6 (tools/paper/paper_numbers.json)."""
    if source in ("pilot", "oracle", "oracle_ot") or table not in ROMAN:
        return None
    t = ROMAN[table]
    if table == "6":   # attack rows: the no-defence policy; "Defense" rows: beside both the VJ and the HST policy
        if row == "no jammer":
            return PAPER.row(t, row) if source == "none" else None
        return PAPER.row(t, row, "attack" if source == "none" else "defence")
    return PAPER.row(t, row)


def paper_label(table: str, row: str, source: str) -> str:
    if table in ("3", "4") and row == "no jammer":
        return "paper (Table II's no-jammer row, repeated)"
    if table == "6" and source in ("vj", "hst"):
        return "paper (\"Defense\", which one unstated)"
    return "paper"


def markdown_table(rec: Record) -> str:
    """The table's rows with the paper's printed line under each row and source it has one for."""
    def paper(row: str, key: str) -> tuple[str, Mapping[str, float]] | None:
        pp = paper_for(rec["table"], row, key)
        return None if pp is None else (paper_label(rec["table"], row, key), pp)
    return rp.markdown_table(rec, paper, COLUMNS)


def c_vs_torch(rec: Record) -> str:
    """SR and DR through the C path within 0.5 points of PyTorch on the same episodes."""
    lines = ["| policy | jammer | SR torch / C | DR torch / C | within 0.5 points |", "| --- | --- | --- | --- | --- |"]
    ok_all = True
    for key in rec["sources"]:
        if not key.endswith("_c"):
            continue
        base = key[:-2]
        for row in rec["rows"]:
            mt, mc = pick(rec, row, base)["metrics"], pick(rec, row, key)["metrics"]
            d = [abs(_v(mc, k) - _v(mt, k)) for k in ("sr", "dr")]
            ok = all(x <= 0.5 for x in d)
            ok_all &= ok
            lines.append(f"| {rec['sources'][base]['label']} | {row} | {_v(mt, 'sr'):.2f} / {_v(mc, 'sr'):.2f} | "
                         f"{_v(mt, 'dr'):.2f} / {_v(mc, 'dr'):.2f} | {'yes' if ok else '**no**'} "
                         f"(SR {d[0]:.2f}, DR {d[1]:.2f}) |")
    head = ("C path against PyTorch (required: SR and DR within 0.5 points on the same episodes): "
            + ("every row within 0.5 points." if ok_all else "**not every row within 0.5 points**.") + "\n\n")
    return head + "\n".join(lines) + "\n"


def agreement_sentence(rec: Record) -> str:
    """Mechanical comparison of SR, DR, TR with the paper over the rows that have paper numbers."""
    parts = []
    for key, src in rec["sources"].items():
        diffs: dict[str, list[tuple[float, str]]] = {"sr": [], "dr": [], "tr": []}
        inside = total = 0
        for row in rec["rows"]:
            pp = paper_for(rec["table"], row, key)
            if pp is None or (rec["table"] in ("3", "4") and row == "no jammer"):
                continue
            m = pick(rec, row, key)["metrics"]
            for k in diffs:
                if m[k]["n"] == 0:
                    continue
                diffs[k].append((100 * m[k]["value"] - pp[k], row))
                total += 1
                inside += int(100 * m[k]["lo"] - 1e-9 <= pp[k] <= 100 * m[k]["hi"] + 1e-9)
        if total == 0:
            continue
        txt = []
        for k, d in diffs.items():
            if not d:
                continue
            mean = sum(x for x, _ in d) / len(d)
            worst = min(d, key=lambda t: t[0])
            txt.append(f"{k.upper()} {mean:+.1f} points on average (most below the paper: {worst[0]:+.1f} at {worst[1]})")
        parts.append(f"**{src['label']}** against the paper over {len(diffs['sr'])} rows: " + "; ".join(txt)
                     + f". The paper's value lies inside our 95% interval for {inside} of {total} SR/DR/TR figures.")
    if rec["table"] in ("3", "4"):
        parts.append("The paper printed no no-jammer row for its defended policies (its first row repeats Table II's), "
                     "so that row is left out of the comparison.")
    return "\n".join(f"- {p}" for p in parts) + "\n"


def gen_summary(rec: Record, paper_recs: Mapping[str, Record]) -> str:
    """Mean SR/DR/TR per policy over the 8 generalisation positions beside the paper's 5."""
    head = ("| who | positions | episodes per position | mean SR % | min SR % (where) | mean DR % | mean TR % |\n"
            "| --- | --- | --- | --- | --- | --- | --- |\n")
    lines = []
    for key, src in rec["sources"].items():
        groups: list[tuple[str, Record, list[str]]] = [("8 others (this table)", rec, list(rec["rows"]))]
        pr = next((r for r in paper_recs.values() if key in r["sources"] and r["table"] in ("2", "3", "4")), None)
        if pr is not None:
            groups.insert(0, (f"paper's 5 (Table {ROMAN[pr['table']]})", pr, [r for r in pr["rows"] if r != "no jammer"]))
        for name, r, rows in groups:
            ms = [pick(r, row, key)["metrics"] for row in rows]
            sr = [100 * m["sr"]["value"] for m in ms]
            dr = [100 * m["dr"]["value"] for m in ms if m["dr"]["n"]]
            tr = [100 * m["tr"]["value"] for m in ms]
            i = int(np.argmin(sr))
            lines.append(f"| {src['label']} | {name} | {r['episodes']} | {np.mean(sr):.1f} | {sr[i]:.1f} {rows[i]} | "
                         f"{np.mean(dr):.1f} | {np.mean(tr):.1f} |")
    return head + "\n".join(lines) + "\n"


# ---------------------------------------------------------------- quality bar
@dataclass(frozen=True)
class Check:
    item: str
    measured: str
    required: str
    ok: bool
    bound: str = ""                 # the oracle planner's figure on the same row (what the world allows)


def _v(m: Mapping[str, Any], k: str) -> float:
    return 100.0 * float(m[k]["value"])


def _bound(rec: Record, row: str, k: str) -> str:
    """The oracle's figure for metric k on `row`: on-time mode (SR, DR) as 'on time / collect all'."""
    vals = []
    for src in ("oracle_ot", "oracle"):
        try:
            vals.append(f"{_v(pick(rec, row, src)['metrics'], k):.1f}")
        except (KeyError, StopIteration, ValueError):
            continue
    return " / ".join(vals)


# The bar (5000 test episodes per row), in percent: (SR, DR) minima per policy and kind of row.
BAR_NOJAM = {"none": (98.0, 99.0), "vj": (98.0, 98.0), "hst": (98.0, 98.0)}
BAR_CONTINUOUS = {"none": (None, 95.0), "vj": (97.0, 97.0), "hst": (97.0, 97.0)}
BAR_PERIODIC = {"vj": (96.0, 95.0), "hst": (96.0, 95.0)}


def quality_bar(recs: Mapping[str, Record]) -> tuple[list[Check], list[str]]:
    """The quality bar from tables 2, 3, 4 and 6 (all on the same episodes), each item with the oracle's bound."""
    notes: list[str] = []
    need = [k for k in ("2", "3", "4", "6") if k not in recs]
    if need:
        return [], [f"quality bar needs tables {', '.join(need)} (missing)"]
    keys = {(recs[k]["episodes"], recs[k]["seed"], recs[k]["scenario"]["sha256"]) for k in ("2", "3", "4", "6")}
    if len(keys) != 1:
        notes.append("WARNING: tables 2, 3, 4, 6 were not evaluated on the same episodes/scenario: " + repr(sorted(keys)))
    checks: list[Check] = []

    def need_at_least(lab: str, rec: Record, row: str, key: str, k: str, lo: float | None, bound_rec: Record) -> None:
        if lo is None:
            return
        m = pick(rec, row, key)["metrics"]
        checks.append(Check(f"{lab}, {row}: {k.upper()} >= {lo:g}%", f"{_v(m, k):.1f}", f">= {lo:.1f}",
                            _v(m, k) >= lo, _bound(bound_rec, row, k)))

    for key, tk in (("none", "2"), ("vj", "3"), ("hst", "4")):
        rec = recs[tk]
        lab = rec["sources"][key]["label"]
        for k, lo in zip(("sr", "dr"), BAR_NOJAM[key]):
            need_at_least(lab, rec, "no jammer", key, k, lo, recs["2"])
        for row in rec["rows"]:
            if row != "no jammer":
                for k, lo in zip(("sr", "dr"), BAR_CONTINUOUS[key]):
                    need_at_least(lab, rec, row, key, k, lo, recs["2"])
    per = recs["6"]
    for key, (lo_sr, lo_dr) in BAR_PERIODIC.items():
        lab = per["sources"][key]["label"]
        for row in per["rows"]:
            if row != "no jammer":
                need_at_least(lab, per, row, key, "sr", lo_sr, per)
                need_at_least(lab, per, row, key, "dr", lo_dr, per)
    cont = pick(recs["2"], "(0, 0)", "none")["metrics"]
    for row in per["rows"]:
        if row == "no jammer":
            continue
        m = pick(per, row, "none")["metrics"]
        for k in ("sr", "dr"):
            checks.append(Check(f"no defence, {row} costs less than continuous at (0, 0): {k.upper()}",
                                f"{_v(m, k):.1f}", f"> {_v(cont, k):.1f} (continuous (0, 0))", _v(m, k) > _v(cont, k),
                                _bound(per, row, k)))
    notes.append("The bound column is the oracle planner on the same row (on time / collect all; its rows fly the "
                 "first 1000 of the episodes): what a full-knowledge planner achieves in this world. Point estimates "
                 "are compared; the 95% intervals are in the tables. The C path's bar (within 0.5 points of PyTorch) "
                 "is checked in its own section.")
    return checks, notes


def quality_markdown(checks: Sequence[Check], notes: Sequence[str]) -> str:
    if not checks:
        return "\n".join(notes) + "\n"
    npass = sum(c.ok for c in checks)
    out = (f"{npass} of {len(checks)} items pass.\n\n| item | measured % | required % | result | oracle bound % |\n"
           "| --- | --- | --- | --- | --- |\n")
    out += "\n".join(f"| {c.item} | {c.measured} | {c.required} | {'pass' if c.ok else '**FAIL**'} | {c.bound or '-'} |"
                     for c in checks)
    return out + "\n\n" + "\n".join(f"- {n}" for n in notes) + "\n"


# ---------------------------------------------------------------- channel facts
def channel_facts() -> dict[str, Any]:
    """Reliable-transmission radii (libuavjam) that explain the defences' behaviour."""
    from uavjam_rl.libuavjam import load as load_channel

    scn, ch = rp.typed_scenario(GROUND_SCENARIO).channel, load_channel()
    facts = rp.scenario_facts(GROUND_SCENARIO)
    thr, thr_hst = facts.sinr_threshold, facts.sinr_threshold_train_hst
    alpha, h = scn.path_loss_exponent, scn.uav_altitude_m

    def radius(threshold: float, p_jam: float = 0.0, d: float = 0.0) -> float:
        i = scn.noise_w + (ch.jammer_interference_w(p_jam, alpha, d, h, 0.0) if p_jam else 0.0)
        return ch.reliable_radius_m(scn.node_power_w, alpha, h, threshold, i)

    pc = facts.continuous_power_w
    r_hst = radius(thr_hst)
    rows = [{"case": f"no jammer, threshold {thr:g}", "radius_m": radius(thr)},
            {"case": f"no jammer, threshold {thr_hst:g} (HST training)", "radius_m": r_hst}]
    for d in (0.0, 5.0, 10.0, 15.0, 20.0, 30.0, 40.0):
        rows.append({"case": f"continuous 1e-3/3 W jammer {d:g} m from the node, threshold {thr:g}",
                     "radius_m": radius(thr, pc, d)})
    for pw, on in sorted(facts.periodic, reverse=True):
        for d in (0.0, 10.0, 20.0, 30.0):
            rows.append({"case": f"periodic 1e-3/{1e-3 / pw:.2g} W jammer while on, {d:g} m from the node, "
                                 f"threshold {thr:g}", "radius_m": radius(thr, pw, d)})
    lo, hi = 0.0, 100.0  # distance beyond which the jammed radius at 3.5 is at least the HST training radius
    if radius(thr, pc, 0.0) < r_hst:
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if radius(thr, pc, mid) < r_hst else (lo, mid)
    return {"radii": rows, "hst_cover_distance_m": hi,
            "hst_cover_rule": f"distance from a 1e-3/3 W jammer beyond which a node's reliable radius at threshold "
                              f"{thr:g} is at least its radius at {thr_hst:g} without a jammer ({r_hst:.2f} m)"}


def channel_markdown(facts: Mapping[str, Any]) -> str:
    out = "| case | reliable radius m |\n| --- | --- |\n"
    out += "\n".join(f"| {r['case']} | {r['radius_m']:.2f} |" if r["radius_m"] >= 0 else f"| {r['case']} | none |"
                     for r in facts["radii"])
    return out + f"\n\nThe {facts['hst_cover_rule']} is {facts['hst_cover_distance_m']:.1f} m.\n"


# ---------------------------------------------------------------- figures
FIG3 = {"none": [("fig3a_no_jammer.png", False), ("fig3b_jammer_0_0.png", True)],
        "vj": [("fig3c_vj_jammer_0_0.png", True)], "hst": [("fig3d_hst_jammer_0_0.png", True)]}


def draw_figures(out: Path, seed: int, episode: int, policies: Sequence[str]) -> list[Path]:
    from tools.paper.draw_episode import draw, episode_title, run_episode  # matplotlib only when drawing
    from tools.paper.region_map import draw_named_figure, load_scenario  # the view the drawing modules take
    from uavjam_rl.libuavjam import load as load_channel
    from uavjam_rl.evaluate import load_policy, network_policy

    scn, ch = load_scenario(GROUND_SCENARIO), load_channel()
    base = base_config()
    paths, recs = [], []
    for name in policies:
        net, _ = load_policy(policy_path(ground_policy(name)))
        for fname, jam in FIG3[name]:
            cfg = replace(base, jammer=JammerKind.CONTINUOUS, jammer_pos=(0.0, 0.0)) if jam else base
            traj = run_episode(seed, episode, cfg, policy=network_policy(net))
            p = out / fname
            draw(p, traj, scn, cfg, ch, episode_title(seed, episode, SOURCES[name].label, cfg, traj))
            paths.append(p)
            recs.append({"file": fname, "source": rp.source_record(SOURCES[name]), "seed": seed, "episode": episode,
                         "config": rp.config_record(cfg),
                         "outcome": {k: (v.item() if hasattr(v, "item") else v) for k, v in traj.outcome.items()}})
    p4 = out / "fig4_periodic.png"
    draw_named_figure("fig4_periodic.png", p4, ch, scn, seed=0)
    paths.append(p4)
    (out / "ground" / "figures.json").write_text(json.dumps(
        {"fig3": recs, "fig4": {"file": p4.name, "node_layout_seed": 0, "scenario": prov.scenario_record(GROUND_SCENARIO)},
         "world_lib": rp.world_lib_record(), "git": prov.git_record()}, indent=2, default=str))
    return paths


# ---------------------------------------------------------------- report
def provenance_lines(rec: Record) -> str:
    return rp.provenance_lines(rec, f"ground/table{rec['table']}.json")


def training_lines(recs: Mapping[str, Record]) -> str:
    seen: dict[str, Any] = {}
    for rec in recs.values():
        for s in rec["sources"].values():
            if "policy" in s:
                seen[s["key"]] = s
    out = ["| policy | file | sha256 | made by | run: env steps, updates, wall s, stop | teacher = checkpoint at "
           "env steps (validation score) | policy.pt = int8-grid student (`make qat`): same action as the teacher, "
           "int path as the student (held-out states) |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for s in seen.values():
        t = s["training"]
        args = t.get("command") or []
        made_by = "python -m uavjam_rl.train " + " ".join(trainer_flags(args[3:]))  # args: python -m uavjam_rl.train ...
        best = t.get("policy_best") or {}
        score = best.get("score")
        best_txt = f"{best.get('env_steps')}" + (f" ({score:.3f})" if score is not None else "")
        q = s.get("qat")
        q_txt = (f"{100 * q['student_vs_teacher']:.1f}%, {100 * q['int_vs_student']:.2f}%" if q else
                 "no (policy.pt is the trained checkpoint itself)")
        out.append(f"| {s['label']} | `{s['policy']}` | {s['policy_sha256'][:16]}... | `{made_by}` | "
                   f"{t.get('env_steps')}, {t.get('updates')}, {t.get('wall_s')}, {t.get('stop_reason')} | {best_txt} | "
                   f"{q_txt} |")
    return "\n".join(out) + "\n"


# flags of a training command that say where and how it ran, not what it trained (dropped from "made by")
_RUN_FLAGS = {"--out": 1, "--lib": 1, "--threads": 1, "--no-progress": 0}


def trainer_flags(args: Sequence[str]) -> list[str]:
    """The flags of a trainer command that make the policy (recipe, defence, scenario, seed, ...), in their order."""
    out: list[str] = []
    i = 0
    while i < len(args):
        n = _RUN_FLAGS.get(args[i])
        if n is None:
            out.append(str(args[i]))
            i += 1
        else:
            i += 1 + n
    return out


def borrow_oracle_rows(rec: Record, donor: Record) -> Record:
    """`rec` with the oracle planner's rows of `donor` (Table II) added where `rec` has none of its own and the two
    tables share rows, episodes, seed and scenario: the oracle does not depend on the policy, so its rows are the
    same evaluation. The borrowed rows name the table they come from."""
    keys = [k for k in ("oracle", "oracle_ot") if k not in rec["sources"] and k in donor["sources"]]
    same = (donor["episodes"] == rec["episodes"] and donor["seed"] == rec["seed"] and donor["rows"] == rec["rows"]
            and donor["scenario"]["sha256"] == rec["scenario"]["sha256"])
    if not keys or not same:
        return rec
    out = dict(rec)
    out["sources"] = {**rec["sources"], **{k: {**donor["sources"][k], "from_table": donor["table"]} for k in keys}}
    out["results"] = [*rec["results"], *(r for r in donor["results"] if r["source"] in keys)]
    return out


# ---------------------------------------------------------------- statistics over training seeds (the matrix)
# Which matrix policies and rows a table's seed statistics cover (tools/matrix/matrix.toml).
SEED_TABLES: dict[str, tuple[list[str], list[str]]] = {
    "2": (["none"], ["nojam", "c_0_0", "c_20_20", "c_m20_30", "c_m20_m10", "c_10_m10"]),
    "3": (["vj"], ["nojam", "c_0_0", "c_20_20", "c_m20_30", "c_m20_m10", "c_10_m10"]),
    "4": (["hst"], ["nojam", "c_0_0", "c_20_20", "c_m20_30", "c_m20_m10", "c_10_m10"]),
    "6": (["none", "vj", "hst"], ["p_2_40", "p_25_50"]),
}
MATRIX_STORE = REPO / "results" / "matrix"


def seed_statistics(key: str, store: Path = MATRIX_STORE) -> tuple[str, list[dict[str, Any]]]:
    """Markdown and cells of the statistics over training seeds of table `key` from the matrix store
    (tools.matrix.stats: per seed the 5000-episode SR and DR of that seed's policy_best.pt; mean ± std
    [min, max]; IQM with its stratified bootstrap 95% interval). Empty when the table has none."""
    if key not in SEED_TABLES:
        return "", []
    if not (store / "eval").is_dir():
        return ("Statistics over training seeds: none yet (no matrix store at `results/matrix`; `make matrix` "
                "trains and evaluates the seeds).\n"), []
    from tools.matrix import spec as mspec
    from tools.matrix import stats as mstats
    m = mspec.load(mstats.DEFAULT_MATRIX)
    defs, rows = SEED_TABLES[key]
    cells = []
    for d in defs:
        for r in rows:
            try:
                c = mstats.policy_row_statistics(ground_policy(d), r, store=store, m=m)
            except KeyError:
                continue
            if c["seeds"]:
                cells.append(c)
    if not cells:
        return "Statistics over training seeds: the matrix store holds no evaluation of these rows yet.\n", []
    stale = sorted({s for c in cells for s, v in c["per_seed"].items() if not v["current"]})
    md = ("Over training seeds (`make matrix`, tools/matrix/matrix.toml; `python -m tools.matrix.stats`): each seed's "
          "float policy (its training's `policy_best.pt`) on the same 5000 episodes; mean ± sample std [min, max] and "
          "the interquartile mean with its stratified bootstrap 95% interval (rliable). The committed policy above is "
          "seed 1's int8-grid student.\n\n" + mstats.markdown_table(cells))
    if stale:
        which = ("Seed " + str(stale[0]) + " was") if len(stale) == 1 else ("Seeds " + ", ".join(map(str, stale)) + " were")
        md += ("\n" + which + " trained and evaluated by an earlier code version of the matrix (the records name it); "
               "a rerun of `make matrix` would retrain them.\n")
    return md, cells


def write_report(out: Path) -> Path:
    recs = {k: json.loads((out / "ground" / f"table{k}.json").read_text())
            for k in ALL_TABLES if (out / "ground" / f"table{k}.json").is_file()}
    notes = rp.read_notes(out / "ground_jamming.notes.md")
    facts_path = out / "ground" / "channel.json"
    facts = json.loads(facts_path.read_text()) if facts_path.is_file() else None
    checks, qnotes = quality_bar(recs)
    (out / "ground" / "quality_bar.json").write_text(json.dumps(
        {"checks": [dataclasses.asdict(c) for c in checks], "notes": qnotes,
         "from": {k: {"episodes": r["episodes"], "seed": r["seed"], "git": r["git"].get("commit")}
                  for k, r in recs.items() if k in ("2", "3", "4", "6")}}, indent=2))
    parts = [f"# Ground jamming and its defences: paper Tables II, III, IV and VI (scenario {rp.scenario_version_name(GROUND_SCENARIO)}, deadline {base_config().deadline_s:g} s)\n",
             "Generated by `make paper-ground` (tools/paper/ground.py) from the committed policies in "
             "`training/policies/`. Every figure below is in `results/ground/*.json` with its provenance. Test "
             "threshold 3.5 for every policy (the HST policy was trained at 3.9); the virtual jammer of the VJ "
             "policy is absent in every test. Figures are percentages with 95% intervals (Wilson for rates, normal "
             "for DR and reward); DR is over successful episodes; NR (no-fly-zone entries) is ours and has no paper "
             "column. Rows labelled paper are the paper's printed numbers.\n"]
    for k in ALL_TABLES:
        if k not in recs or k == "nodes":
            continue
        rec = borrow_oracle_rows(recs[k], recs["2"]) if k in ("3", "4") and "2" in recs else recs[k]
        n_or = sorted({r.get("episodes", rec["episodes"]) for r in rec["results"]
                       if r["source"] in ("oracle", "oracle_ot")} - {rec["episodes"]})
        parts.append(f"## {rec['title']}\n\n{rec['episodes']} episodes per row; {rec['what']}.\n"
                     + (f"The oracle planner's rows fly the first {n_or[0]} of these episodes (it is about 8x slower "
                        "than a policy); their intervals are wider accordingly.\n" if n_or else "")
                     + (f"Positions: {', '.join(f'({x:g}, {y:g})' for x, y in rec['positions'])}; drawn once by "
                        f"`{rec['positions_rule']}`, not chosen.\n" if k == "gen" else "")
                     + "\n" + markdown_table(rec) + "\n" + provenance_lines(rec) + "\n")
        if k == "c":
            parts.append(c_vs_torch(rec) + "\n")
        elif k not in ("gen", "on"):
            parts.append(agreement_sentence(rec) + "\n")
            seeds_md, cells = seed_statistics(k)
            if seeds_md:
                parts.append(seeds_md)
            if cells:
                (out / "ground" / f"seeds{k}.json").write_text(
                    json.dumps(prov.portable(json.loads(json.dumps(cells, default=str))), indent=1, sort_keys=True))
        elif k == "gen":
            parts.append(gen_summary(rec, recs) + "\n")
        if k in notes:
            parts.append(notes[k] + "\n")
    parts.append("## Quality bar\n\n" + quality_markdown(checks, qnotes) + "\n")
    if "quality" in notes:
        parts.append(notes["quality"] + "\n")
    if "nodes" in recs:
        rec = recs["nodes"]
        parts.append(f"## {rec['title']}\n\n{rec['episodes']} episodes per row; {rec['what']}; {rec['bins_rule']}. "
                     "A node counts as fully collected when less than 0.1% of its data is left.\n\n"
                     + nodes_markdown(rec, facts) + "\n" + provenance_lines(rec) + "\n")
        if "nodes" in notes:
            parts.append(notes["nodes"] + "\n")
    main = [r for k, r in recs.items() if k not in ("gen", "nodes", "on")]
    if main:
        parts.append("## Failure causes\n\nMutually exclusive outcomes of every episode: success (on time, no "
                     "collision), collision (any), late arrival (no collision, arrived after the deadline), no "
                     f"arrival (no collision, not at the goal at the {horizon_s():g} s horizon); successes split by whether all "
                     "data was collected (ratio >= 0.999). Mean arrival time over arrivals without collision.\n\n"
                     + rp.causes_table(main) + "\n")
    if facts is not None:
        parts.append("## Reliable-transmission radii (libuavjam channel model)\n\nRadius of the disc, at the UAV "
                     "altitude, over which a node is served (SINR >= threshold), with noise plus the jammer's "
                     "interference evaluated over the node. JSON: `ground/channel.json`.\n\n"
                     + channel_markdown(facts) + "\n")
    if "channel" in notes:
        parts.append(notes["channel"] + "\n")
    figs = [f for f in ("fig3a_no_jammer.png", "fig3b_jammer_0_0.png", "fig3c_vj_jammer_0_0.png",
                        "fig3d_hst_jammer_0_0.png", "fig4_periodic.png") if (out / f).is_file()]
    if figs:
        parts.append("## Figures\n\nTrajectories of one test episode (paper Fig. 3 a-d: no jammer; jammer at (0, 0) "
                     "with no defence, VJ, HST) and the reliable regions of the periodic powers while on (paper Fig. "
                     "4): " + ", ".join(f"`{f}`" for f in figs) + ".\n")
        fj = out / "ground" / "figures.json"
        if fj.is_file():
            fr = json.loads(fj.read_text())["fig3"]
            if fr:
                parts.append(f"The episode (episode {fr[0]['episode']} of seed {fr[0]['seed']}, fixed by `--fig-episode`, "
                             "not selected) ends as follows (JSON: `ground/figures.json`):\n\n"
                             "| figure | who | jammer | arrived at s | on time | data collected | collision steps | "
                             "return |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n"
                             + "\n".join(f"| `{r['file']}` | {r['source']['label']} | {r['config']['jammer']} | "
                                         f"{r['outcome']['t_s']:.0f} | {'yes' if r['outcome']['on_time'] else 'no'} | "
                                         f"{r['outcome']['collected']:.1f}/{r['outcome']['total']:.0f} | "
                                         f"{r['outcome']['n_collisions']} | {r['outcome']['return']:.1f} |" for r in fr)
                             + "\n")
        if "figures" in notes:
            parts.append(notes["figures"] + "\n")
    if recs:
        parts.append("## Policies\n\n" + training_lines(recs))
    md = out / "ground_jamming.md"
    # keep the section that tools/paper/power.py writes between its markers (Table V, Fig. 9)
    kept = rp.kept_section(md.read_text(), POWER_BEGIN, POWER_END) if md.is_file() else None
    md.write_text("\n".join(parts) + ("\n" + kept if kept else ""))
    return md


# ---------------------------------------------------------------- main
def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tables", default=",".join(ALL_TABLES), help=f"comma list of {', '.join(ALL_TABLES)}")
    ap.add_argument("--episodes", type=int, default=5000, help="episodes per row (tables 2, 3, 4, 6)")
    ap.add_argument("--gen-episodes", type=int, default=1000, help="episodes per row of the generalisation table")
    ap.add_argument("--seed", type=int, default=prov.EVAL_SEED_DEFAULT)
    ap.add_argument("--out", default=str(REPO / "results"))
    ap.add_argument("--fig-episode", type=int, default=3, help="episode of --seed drawn in Fig. 3")
    ap.add_argument("--no-figures", action="store_true")
    ap.add_argument("--figures-only", action="store_true", help="draw Figs. 3 a-d and 4, then rebuild the report")
    ap.add_argument("--report-only", action="store_true", help="rebuild the markdown from results/ground/*.json")
    ap.add_argument("--threads", type=int, default=1, help="torch threads (fixed for determinism)")
    ap.add_argument("--no-reuse", action="store_true",
                    help="evaluate again even what results/ground/*.json already records for the same policy file")
    ap.add_argument("--policy-dir", default=str(rp.POLICY_DIR), help="holds " + ", ".join(f"{n}/policy.pt" for n in GROUND_POLICIES.values()))
    ap.add_argument("--world-lib-note", default="", help="recorded beside the world library's path and sha256 "
                    "(e.g. how a UJWORLD_LIB build was made)")
    a = ap.parse_args(argv)
    if a.world_lib_note:
        rp.WORLD_LIB_NOTE[:] = [a.world_lib_note]
    rp.set_policy_dir(a.policy_dir)
    if a.seed >= prov.TRAIN_SEED_BASE:
        ap.error(f"--seed {a.seed} is in the training/validation range")
    keys = [k.strip() for k in a.tables.split(",") if k.strip()]
    bad = [k for k in keys if k not in ALL_TABLES]
    if bad:
        ap.error(f"unknown tables {bad}; choose from {ALL_TABLES}")
    out = Path(a.out)
    (out / "ground").mkdir(parents=True, exist_ok=True)
    if a.figures_only:
        for p in draw_figures(out, a.seed, a.fig_episode, ["none", "vj", "hst"]):
            print(f"wrote {p}")
    elif not a.report_only:
        import torch
        from tqdm import tqdm

        torch.set_num_threads(a.threads)
        specs = tables(a.episodes, a.gen_episodes)
        todo = [specs[k] for k in keys]
        total = sum(source_episodes(src, t.episodes) * len(t.rows) for t in todo for src in t.sources)
        cache: dict[rp.CacheKey, Record] = {} if a.no_reuse else earlier_results(out, a.seed, todo)
        if cache:
            print(f"reusing {len(cache)} evaluations recorded in results/ground/*.json (same seed, episodes, config "
                  "and policy sha256; --no-reuse to evaluate again)", file=sys.stderr)
        total -= sum(source_episodes(src, t.episodes) for t in todo if t.key != "nodes" for src in t.sources
                     for row in t.rows if rp.cache_key(src, row.config, source_episodes(src, t.episodes)) in cache)
        t0 = time.perf_counter()
        with tqdm(total=total, unit="ep", file=sys.stderr, smoothing=0.1) as bar:
            for tab in todo:
                rec = evaluate_nodes(tab, a.seed, bar) if tab.key == "nodes" else evaluate_table(tab, a.seed, cache, bar)
                (out / "ground" / f"table{tab.key}.json").write_text(json.dumps(prov.portable(rec), indent=2))
                bar.write(f"table {tab.key}: {rec['wall_s']:.0f} s -> {out / 'ground' / f'table{tab.key}.json'}")
        (out / "ground" / "channel.json").write_text(json.dumps(channel_facts(), indent=2))
        print(f"evaluations: {time.perf_counter() - t0:.0f} s")
        if not a.no_figures:
            pols = [p for p in ("none", "vj", "hst") if any(src.policy == ground_policy(p) for k in keys for src in specs[k].sources)]
            for p in draw_figures(out, a.seed, a.fig_episode, pols):
                print(f"wrote {p}")
    md = write_report(out)
    print(f"wrote {md}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
