"""The table/report framework of the paper reproduction (tools.paper.ground and tools.paper.power).

A table is rows (a world configuration each) x sources (who plays: a committed policy through an
engine, or the scripted pilot) x metric columns. This module has what both scripts share:

- specs: `Source`, `Row`, `Column`, `COLUMNS`, `policy_path()` (under `POLICY_DIR`, set by `set_policy_dir`);
- scenario facts: `scenario_facts()`, the one place where the scripts read the scenario file;
- evaluation: `evaluate_rows()` plays every source on every row through a `play` function and
  reuses what a cache already holds under `cache_key()` (source, engine, world config, episodes);
  `earlier_results()` fills that cache from recorded table JSON files whose policy and header files
  are unchanged (sha256); `failure_causes()` splits the episodes by outcome;
- provenance: `config_record()`, `source_record()`, `world_lib_record()`, `provenance_lines()`;
- markdown: `fmt()` (value with its 95% interval), `line()`, `pick()`, `table_head()`, `md_row()`,
  `markdown_table()`, `causes_table()`, `read_notes()` (hand-written notes by marker) and marked
  sections (`kept_section()`, `replace_section()`).
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import re
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

import numpy.typing as npt

from uavjam_rl import provenance as prov
from uavjam_rl.env import outcome_arrays
from uavjam_rl.metrics import data_ratio, mean_ci, summarize
from uavjam_rl.scenario import Scenario, load_scenario
from uavjam_rl.world import DEFAULT_SCENARIO, WorldConfig, load_library

REPO = Path(__file__).resolve().parents[2]
POLICY_DIR = REPO / "training/policies"
Record = dict[str, Any]


# ---------------------------------------------------------------- specs
@dataclass(frozen=True)
class Source:
    """Who plays a row: `policy` (a committed policy name) through `engine`, or the scripted pilot."""

    key: str
    label: str
    policy: str | None = None       # a committed policy name, e.g. none_d200 (<POLICY_DIR>/<name>/policy.pt)
    engine: str = "torch"


@dataclass(frozen=True)
class Row:
    label: str
    config: WorldConfig


@dataclass(frozen=True)
class Column:
    header: str
    key: str                        # metric key in Metrics.as_dict()
    percent: bool


COLUMNS: list[Column] = [Column("SR %", "sr", True), Column("DR %", "dr", True),
                         Column("DR (all episodes) %", "dr_all", True), Column("TR %", "tr", True),
                         Column("CR %", "cr", True), Column("NR %", "nr", True), Column("reward", "reward", False)]


def set_policy_dir(path: str | Path) -> None:
    """Where policy_path() looks (a --policy-dir option)."""
    global POLICY_DIR
    POLICY_DIR = Path(path).resolve()


def policy_path(name: str) -> Path:
    return POLICY_DIR / name / "policy.pt"


# ---------------------------------------------------------------- scenario facts
@dataclass(frozen=True)
class ScenarioFacts:
    """The scenario values the paper tables are built from."""

    path: Path
    test_positions_m: tuple[tuple[float, float], ...]   # continuous-jammer test positions (Tables II-IV)
    periodic: tuple[tuple[float, float], ...]           # (power_w, on_s_per_min) of the periodic jammers
    continuous_power_w: float
    node_power_w: float
    sinr_threshold: float                               # test threshold
    sinr_threshold_train_hst: float                     # the HST defence's training threshold


def typed_scenario(path: str | Path = DEFAULT_SCENARIO) -> Scenario:
    """The scenario file's typed view (uavjam_rl.scenario: the values the world's own loader validated)."""
    return load_scenario(path)


def scenario_version_name(path: str | Path) -> str:
    """'v<version>' of a scenario file (its "version", read by the world's loader), e.g. 'v3'."""
    return f"v{typed_scenario(path).version}"


def scenario_facts(path: str | Path = DEFAULT_SCENARIO) -> ScenarioFacts:
    """The one place the paper scripts read their facts from the scenario file (through its typed view)."""
    scn = typed_scenario(path)
    ch, jam = scn.channel, scn.jammers
    return ScenarioFacts(Path(path), tuple(jam.ground_positions_test_m),
                         tuple((p.power_w, p.on_s_per_min) for p in jam.periodic), jam.ground_continuous_power_w,
                         ch.node_power_w, ch.sinr_threshold, ch.sinr_threshold_train_hst)


# ---------------------------------------------------------------- provenance
WORLD_LIB_NOTE: list[str] = []   # --world-lib-note: how the world library was built, if not by this tree


def _rel(p: Path) -> str:
    return str(p.relative_to(REPO)) if p.is_relative_to(REPO) else str(p)


def config_record(cfg: WorldConfig) -> dict[str, Any]:
    return json.loads(json.dumps(dataclasses.asdict(cfg), default=lambda v: getattr(v, "value", str(v))))


def source_record(source: Source) -> dict[str, Any]:
    """Who played: the policy file and its sha256, how it was trained (provenance.json), the C header if any."""
    rec: dict[str, Any] = {"key": source.key, "label": source.label, "engine": source.engine}
    if source.policy is not None:
        p = policy_path(source.policy)
        meta = json.loads((p.parent / "provenance.json").read_text()) if (p.parent / "provenance.json").is_file() else {}
        rec.update({"policy": _rel(p), "policy_sha256": prov.sha256_file(p),
                    "training": {k: meta.get(k) for k in ("command", "seed", "env_steps", "updates", "episodes",
                                                          "wall_s", "stop_reason", "policy_best", "final_validation")},
                    "training_world_config": meta.get("world_config")})
        q = meta.get("qat")
        if isinstance(q, dict):  # policy.pt is the int8-grid student of teacher.pt (training/uavjam_rl/qat.py)
            rec["qat"] = {k: q.get(k) for k in ("teacher", "teacher_sha256", "command", "student_vs_teacher",
                                                "int_vs_student", "check")}
        if source.engine == "c":
            h = REPO / "libuavjam" / "policies" / f"{source.policy}.h"
            rec.update({"header": str(h.relative_to(REPO)), "header_sha256": prov.sha256_file(h)})
    return rec


def world_lib_record() -> dict[str, Any]:
    lib = Path(load_library()._name)
    rec = {"path": _rel(lib), "sha256": prov.sha256_file(lib)}
    if WORLD_LIB_NOTE:
        rec["note"] = WORLD_LIB_NOTE[0]
    return rec


def wall_text(rec: Record) -> str:
    """Evaluation wall time of the rows (their own recorded times, also for rows reused from an earlier run)."""
    res = rec.get("results", [])
    rows_s = sum(float(r.get("wall_s") or 0.0) for r in res)
    reused = sorted({str((r.get("reused_from") or {}).get("git"))[:12] for r in res if r.get("reused_from")})
    n_re = sum(1 for r in res if r.get("reused_from"))
    if not n_re:
        return f"evaluation wall time {rows_s:.0f} s"
    return (f"evaluation wall time {rows_s:.0f} s, summed over the rows ({n_re} of {len(res)} recorded by an earlier "
            f"run at git {', '.join(reused)} with the same policy and header files and reused; this run {rec['wall_s']:.0f} s)")


# who plays a row that has no policy file, by its engine
ENGINE_WHO = {
    "pilot": "the world's scripted pilot",
    "oracle": "the world's full-knowledge oracle planner (uj_world_oracle_actions), collecting everything",
    "oracle-on-time": "the world's full-knowledge oracle planner (uj_world_oracle_actions), leaving in time",
}


def provenance_lines(rec: Record, json_name: str) -> str:
    """One paragraph: who played (policy files, sha256), scenario, world library, episodes, git, wall time."""
    srcs = "; ".join(f"{s['label']}: `{s['policy']}` (sha256 {s['policy_sha256'][:16]}...)" if "policy" in s
                     else f"{s['label']}: {ENGINE_WHO.get(str(s.get('engine')), 'engine ' + str(s.get('engine')))}"
                     for s in rec["sources"].values())
    g = rec["git"]
    return (f"Provenance: {srcs}; scenario `{rec['scenario']['path']}` (hash {rec['scenario']['fnv1a32']}); "
            f"world library `{rec['world_lib']['path']}` (sha256 {rec['world_lib']['sha256'][:16]}..."
            f"{'; ' + rec['world_lib']['note'] if rec['world_lib'].get('note') else ''}); episodes 0..{rec['episodes'] - 1} of seed "
            f"{rec['seed']} ({rec['episodes']} per row); git {str(g.get('commit'))[:12]}"
            f"{' (dirty tree: ' + ', '.join(g.get('modified', [])) + ')' if g.get('dirty') else ''}; "
            f"{wall_text(rec)}. JSON: `{json_name}`.\n")


# ---------------------------------------------------------------- evaluation
CacheKey = tuple[str, str, int]
Play = Callable[[Source, Row, int], npt.NDArray[Any]]   # (source, row, episodes) -> uj_info_t rows


def cache_key(src: Source, config: WorldConfig | dict[str, Any], episodes: int) -> CacheKey:
    """Who (source and engine), the world config (a WorldConfig or its recorded form) and the episodes."""
    rec = config if isinstance(config, dict) else config_record(config)
    return (src.key + "/" + src.engine, json.dumps(rec, sort_keys=True), episodes)


def earlier_results(files: Iterable[Path], seed: int, sources: Iterable[Source]) -> dict[CacheKey, Record]:
    """Evaluations already recorded in table JSON `files` that a run of `sources` would repeat: same seed,
    episodes, world config, source and engine, the policy (and header) file unchanged (sha256), and the same
    world library (sha256 of libujworld.so, which links libuavjam: a change in either is a new build).
    Deterministic evaluation makes them the same numbers; each reused entry names the file and commit
    it came from."""
    want = {(src.key, src.engine): src for src in sources}
    now = {k: source_record(src) for k, src in want.items()}  # the files as they are (hashed once)
    lib_now = world_lib_record()["sha256"]
    cache: dict[CacheKey, Record] = {}
    for f in sorted(files):
        rec = json.loads(f.read_text())
        if rec.get("seed") != seed or "results" not in rec:
            continue
        if (rec.get("world_lib") or {}).get("sha256") != lib_now:
            continue  # another world or libuavjam build: its episodes may differ, so evaluate again
        scn = rec.get("scenario") or {}
        if scn.get("path") and scn.get("sha256"):
            p = Path(scn["path"]) if Path(scn["path"]).is_absolute() else REPO / scn["path"]
            if not p.is_file() or hashlib.sha256(p.read_bytes()).hexdigest() != scn["sha256"]:
                continue  # the world reads the scenario file at run time: an edited file is another world
        for r in rec["results"]:
            srec = rec["sources"].get(r["source"], {})
            k = (r["source"], srec.get("engine", "torch"))
            if k not in want or "metrics" not in r or "dr_all" not in r["metrics"]:
                continue
            if any(srec.get(h) != now[k].get(h) for h in ("policy_sha256", "header_sha256")):
                continue
            ck = cache_key(want[k], r["config"], r.get("episodes", rec["episodes"]))
            cache.setdefault(ck, {"metrics": r["metrics"], "causes": r.get("causes"), "wall_s": r.get("wall_s"),
                                  "reused_from": {"file": _rel(f), "git": rec.get("git", {}).get("commit"),
                                                  "world_lib": rec.get("world_lib")}})
    return cache


class Progress:
    """What evaluate_rows reports; the default says nothing (a tqdm bar or a print line overrides it)."""

    def start(self, src: Source, row: Row) -> None:
        """An evaluation of src on row begins."""

    def done(self, src: Source, row: Row, entry: Record, fresh: bool) -> None:
        """src on row has its entry: evaluated now (fresh) or taken from the cache."""


def evaluate_rows(sources: Sequence[Source], rows: Sequence[Row], episodes: int, play: Play,
                  cache: dict[CacheKey, Record], progress: Progress | None = None) -> list[Record]:
    """Every source on every row, source-major: {row, source, config, metrics, causes, wall_s[, reused_from]}.
    What `cache` holds under cache_key() is reused; new evaluations are added to it."""
    prog = progress or Progress()
    results: list[Record] = []
    for src in sources:
        for row in rows:
            ck = cache_key(src, row.config, episodes)
            fresh = ck not in cache
            if fresh:
                prog.start(src, row)
                t1 = time.perf_counter()
                eps = play(src, row, episodes)
                cache[ck] = {"metrics": row_metrics(eps), "causes": failure_causes(eps),
                             "wall_s": round(time.perf_counter() - t1, 2)}
            prog.done(src, row, cache[ck], fresh)
            results.append({"row": row.label, "source": src.key, "config": config_record(row.config),
                            "episodes": episodes, **cache[ck]})
    return results


def row_metrics(rows: npt.NDArray[Any]) -> dict[str, Any]:
    """summarize(rows).as_dict() and dr_all: collected / total averaged over ALL episodes (the paper's DR is over
    the successful ones only), with its normal-approximation 95% interval."""
    m = summarize(rows).as_dict()
    o = outcome_arrays(rows)
    m["dr_all"] = dataclasses.asdict(mean_ci(data_ratio(o["collected"], o["total"]), lo=0.0, hi=1.0))
    return m


def failure_causes(rows: npt.NDArray[Any]) -> dict[str, Any]:
    """Mutually exclusive episode outcomes (fractions) and the data shortfall of successes."""
    o = outcome_arrays(rows)
    n = max(1, int(o["on_time"].size))
    success, col, arrived, on_time = o["success"], o["collided"], o["arrived"], o["on_time"]
    ratio = data_ratio(o["collected"], o["total"])
    full = ratio >= 0.999
    late = ~col & arrived & ~on_time
    never = ~col & ~arrived
    t_arr = o["t_s"][arrived & ~col]
    return {
        "success": float(success.sum() / n),
        "collision": float(col.sum() / n),
        "late_arrival": float(late.sum() / n),
        "no_arrival": float(never.sum() / n),
        "success_full_data": float((success & full).sum() / n),
        "success_incomplete_data": float((success & ~full).sum() / n),
        "mean_data_ratio_all": float(ratio.mean()),
        "mean_arrival_s": float(t_arr.mean()) if t_arr.size else math.nan,
        "late_mean_data_ratio": float(ratio[late].mean()) if late.any() else math.nan,
    }


# ---------------------------------------------------------------- markdown
PaperLookup = Callable[[str, str], tuple[str, Mapping[str, float]] | None]   # (row, source key) -> (label, values)


def fmt(m: Mapping[str, Any], percent: bool) -> str:
    """A metric with its 95% interval: '84.8 [83.8, 85.8]' (percent: x 100); '-' when undefined."""
    if m["n"] == 0 or m["value"] != m["value"]:
        return "-"
    s = 100.0 if percent else 1.0
    return f"{s * m['value']:.1f} [{s * m['lo']:.1f}, {s * m['hi']:.1f}]"


def line(m: Mapping[str, Any], columns: Sequence[Column] = COLUMNS) -> str:
    """One console line of a row's metrics."""
    return "  ".join(f"{c.header.removesuffix(' %')} {fmt(m[c.key], c.percent)}" for c in columns)


def pick(rec: Record, row: str, source: str) -> Record:
    for r in rec["results"]:
        if r["row"] == row and r["source"] == source:
            return r
    raise KeyError(f"table {rec['table']}: no result for {source} / {row}")


def md_row(cells: Sequence[str]) -> str:
    return "| " + " | ".join(cells) + " |"


def table_head(lead: Sequence[str], columns: Sequence[Column]) -> str:
    """Header and rule lines of a markdown table: the lead columns, then one per metric."""
    return md_row([*lead, *(c.header for c in columns)]) + "\n" + md_row(["---"] * (len(lead) + len(columns))) + "\n"


def metric_cells(m: Mapping[str, Any], columns: Sequence[Column]) -> list[str]:
    """One cell per column; "n/a" where the record predates the metric (e.g. DR over all episodes in a
    record written before it was measured)."""
    return [fmt(m[c.key], c.percent) if c.key in m else "n/a" for c in columns]


def paper_cells(values: Mapping[str, float], columns: Sequence[Column]) -> list[str]:
    """The paper's printed values as printed (%g); '-' where it prints none."""
    return [f"{values[c.key]:g}" if c.key in values else "-" for c in columns]


def markdown_table(rec: Record, paper: PaperLookup | None = None, columns: Sequence[Column] = COLUMNS) -> str:
    """Row-major table of a record: for each row each source's metrics, then the paper's line for that
    row and source (when `paper` gives one)."""
    lines = []
    for row in rec["rows"]:
        for key, src in rec["sources"].items():
            lines.append(md_row([row, src["label"], *metric_cells(pick(rec, row, key)["metrics"], columns)]))
            pp = paper(row, key) if paper else None
            if pp is not None:
                lines.append(md_row([row, pp[0], *paper_cells(pp[1], columns)]))
    return table_head(["jammer", "who"], columns) + "\n".join(lines) + "\n"


def causes_table(recs: Sequence[Record]) -> str:
    head = ("| table | who | jammer | success % | collision % | late arrival % | no arrival % | "
            "success, all data % | success, data missing % | mean arrival s |\n"
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n")
    lines = []
    for rec in recs:
        for key, src in rec["sources"].items():
            for row in rec["rows"]:
                c = pick(rec, row, key)["causes"]
                lines.append(f"| {rec['table']} | {src['label']} | {row} | {100 * c['success']:.1f} | "
                             f"{100 * c['collision']:.1f} | {100 * c['late_arrival']:.1f} | {100 * c['no_arrival']:.1f} | "
                             f"{100 * c['success_full_data']:.1f} | {100 * c['success_incomplete_data']:.1f} | "
                             f"{c['mean_arrival_s']:.1f} |")
    return head + "\n".join(lines) + "\n"


def read_notes(path: Path, first: str = "2") -> dict[str, str]:
    """Hand-written discussion by marker: text before the first `<!-- notes: KEY -->` is key `first`."""
    if not path.is_file():
        return {}
    parts = re.split(r"^<!--\s*notes:\s*(\S+)\s*-->\s*$", path.read_text(), flags=re.M)
    out = {first: parts[0].strip()}
    for k, v in zip(parts[1::2], parts[2::2]):
        out[k] = v.strip()
    return {k: v for k, v in out.items() if v}


def _section_re(begin: str, end: str) -> re.Pattern[str]:
    return re.compile(re.escape(begin) + r".*?" + re.escape(end) + r"\n?", re.S)


def kept_section(text: str, begin: str, end: str) -> str | None:
    """The marked section of `text` (markers and the newline after `end` included), if any."""
    m = _section_re(begin, end).search(text)
    return m.group(0) if m else None


def replace_section(text: str, begin: str, end: str, section: str) -> str:
    """`text` with its marked section replaced by `section` (which carries the markers), or `section`
    appended after one blank line when there is none."""
    pat = _section_re(begin, end)
    return pat.sub(lambda _m: section, text) if pat.search(text) else text.rstrip("\n") + "\n\n" + section
