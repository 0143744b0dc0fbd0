"""Paper Tables VII, VIII and IX (the intelligent UAV jammer and the defence against it) from committed policies.

Usage: python -m tools.paper.intelligent [--tables 7,8,9] [--episodes 5000] [--seed 1000] [--engine torch|c]
       [--report-only] [--no-reuse] [--out results] [--policy-dir DIR]

`make paper-intelligent` runs all three tables with 5000 episodes per row (mk/intelligent.mk). Every row is
flown on episodes 0..N-1 of world seed 1000 (disjoint from the training seeds >= 1,000,000) and written to
results/intelligent/table<key>.json with its provenance; the report results/intelligent_jammer.md is rebuilt
from whichever of those files exist, so one table can be re-run alone (`--tables 9`) and every number in the
markdown comes from a JSON record.

  7  the undefended typical-UAV policies pi^V_1 (training/policies/none_d100: scenario v1 file
     firmware_sim/world/scenario_v1_d100.json, deadline 100 s) and pi^V_2 (none_d200: scenario_default.json,
     deadline 200 s) with no jammer, each in its own training scenario and deadline (paper Table VII)
  8  each undefended policy against the intelligent jammers trained on it: pi^V_1 against J1 and J3, pi^V_2
     against J2 and J4 (paper Table VIII)
  9  each defence pi^Vd_K (training/policies/vd<K>, retrained against J_K: layout ijdef, R^V_J, the loosened
     deadline) against its own J_K (the paper's bold rows), and pi^Vd_2 and pi^Vd_4 against all four jammers
     (paper Table IX); the assumption-1 defences training/policies/vd<K>_a1, where committed, against their J_K
     (not a paper row)

The jammers are the committed folders training/policies/j<K>/ (K = 1..4): j<K>.ujpb, the exported blob that
flies inside the world by libuavjam's forward pass (uavjam_rl.defence), and provenance.json, the jammer run's
(its frozen UAV policy, power and deadlines). J1 attacks none_d100 and J2 none_d200 at 1e-3/3 W, J3 and J4 the
same at 1e-4 W. A row flies as `python -m uavjam_rl.evaluate --policy <policy> --uav-jammer <blob>` does, in
process (uavjam_rl.defence.evaluate_vs_jammer): the jammer at its training power and its own deadline, the
typical UAV at its own deadline, feature layout, sensing assumption and R^V_J term (its provenance), a policy of
scenario v1 (no uav_jammer block) in scenario_default.json. A row whose policy or jammer is not committed is
not evaluated: the record lists it and the report prints one line for it ("pi^Vd_1 vs J1: not trained yet
(training/policies/vd1 missing)"). A jammer blob without its provenance.json, or one trained against another
policy than its table says, stops the run with an error naming it (its power and deadline would be guesses).

`--engine c` flies each typical-UAV policy that has a committed header compiled into the world (exported from
that very policy file, sha256 checked) by libuavjam's uavjam_step instead of PyTorch; the others stay on
PyTorch, and the record says which engine flew each row. Its records go to <out>/intelligent/table<k>_c.json,
beside the PyTorch ones, and the report compares the two engines' SR and DR row by row (the bar: within 0.5
points on the bold rows).

Columns: SR, DR (over the successful episodes, the paper's), DR over all episodes, TR, CR, NR, each with its
95% interval (Wilson for rates, normal for DR), and the jammer's mean minimum distance to the typical UAV (m);
the paper compares no rewards in this section (they stay in the JSON). The paper's printed numbers
(tools/paper/paper_numbers.json, tools.paper.numbers) are printed under our rows.

Reuse: a row already recorded in <out>/intelligent/table*.json with the same seed, episodes, world config,
scenario, engine, policy file (sha256), header (sha256, engine c), jammer blob and its provenance (sha256) and
world library (sha256) is taken from there (deterministic evaluation: the same numbers), and names the file and
commit it was evaluated at; `--no-reuse` evaluates again.

Hand-written discussion comes from results/intelligent_jammer.notes.md (absent or empty: none): text before the
first `<!-- notes: KEY -->` marker follows Table VII; sections after `<!-- notes: 8 -->`, `<!-- notes: 9 -->`,
`<!-- notes: jammers -->` and `<!-- notes: policies -->` follow Table VIII, Table IX, the jammers and the policies.
The table framework (provenance, intervals, markdown cells, notes) is tools/paper/report.py.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping, Sequence

import numpy.typing as npt

from tools.paper import numbers
from tools.paper import report as rp
from tools.paper.report import COLUMNS, Column, Record, Source
from uavjam_rl import provenance as prov
from uavjam_rl.world import DEFAULT_SCENARIO, JammerKind, Layout, WorldConfig

if TYPE_CHECKING:  # uavjam_rl.defence is imported where a jammer flies (--report-only needs none of it)
    from uavjam_rl.defence import FrozenJammer

REPO = rp.REPO
ALL_TABLES = ("7", "8", "9", "u", "a")
ROMAN = {"7": "VII", "8": "VIII", "9": "IX"}   # ours: "u" jammers no table names, "a" the arms race
SUBDIR = "intelligent"                       # <out>/intelligent/table<key>.json
REPORT_NAME = "intelligent_jammer.md"
NOTES_NAME = "intelligent_jammer.notes.md"
PAPER = numbers.load()                       # tools/paper/paper_numbers.json

# SR, DR, DR (all episodes), TR, CR, NR: the report's metric columns (no reward: the paper compares none here)
METRIC_COLUMNS: list[Column] = [c for c in COLUMNS if c.key != "reward"]
MIN_DIST = Column("jammer min distance m", "min_dist_m", False)   # from the jammer's own outcome


class IntelligentError(RuntimeError):
    """A committed jammer or policy that cannot be flown as its table says (the message names it)."""


# ---------------------------------------------------------------- specs
@dataclass(frozen=True)
class JammerSpec:
    """A committed intelligent jammer: training/policies/j<k>/j<k>.ujpb beside its provenance.json."""

    key: str                 # "J1"
    k: int
    target: str              # the committed typical-UAV policy it was trained against ("": a pursuer)
    power_w: float           # the paper's power (a pursuer: the power it flies at)
    pursuer: bool = False    # the world's scripted pursuer (uavjam_rl.defence.pursuer): no file, no training
    name: str = ""           # its folder under training/policies (default j<k>)

    @property
    def folder(self) -> str:
        return self.name or f"j{self.k}"


JAMMERS: dict[str, JammerSpec] = {
    "J1": JammerSpec("J1", 1, "none_d100", 1e-3 / 3), "J2": JammerSpec("J2", 2, "none_d200", 1e-3 / 3),
    "J3": JammerSpec("J3", 3, "none_d100", 1e-4), "J4": JammerSpec("J4", 4, "none_d200", 1e-4),
    # jammers that no table of the paper names: the scripted pursuer (flies at the typical UAV all mission long)
    "P1": JammerSpec("P1", 0, "", 1e-3 / 3, pursuer=True), "P3": JammerSpec("P3", 0, "", 1e-4, pursuer=True),
    # J2's recipe with another training seed (make train-jammer J=2 SEED=2)
    "J2s2": JammerSpec("J2s2", 0, "none_d200", 1e-3 / 3, name="j2_s2"),
    # the arms race (mk/arms_race.mk): round 1's jammer, trained against pi^Vd_2
    "A1": JammerSpec("A1", 0, "vd2", 1e-3 / 3, name="ar1_j"),
    # round 2's jammer, trained against round 1's defence (ar1_d)
    "A2": JammerSpec("A2", 0, "ar1_d", 1e-3 / 3, name="ar2_j"),
}
PAPER_JAMMERS = ("J1", "J2", "J3", "J4")

SOURCES: dict[str, Source] = {
    "pi1": Source("pi1", "pi^V_1", "none_d100"),
    "pi2": Source("pi2", "pi^V_2", "none_d200"),
    **{f"pid{k}": Source(f"pid{k}", f"pi^Vd_{k}", f"vd{k}") for k in range(1, 5)},
    **{f"pid{k}_a1": Source(f"pid{k}_a1", f"pi^Vd_{k} (assumption-1)", f"vd{k}_a1") for k in range(1, 5)},
    "ard1": Source("ard1", "pi^Vd_2 round 1", "ar1_d"),
    "ard2": Source("ard2", "pi^Vd_2 round 2", "ar2_d"),
}


@dataclass(frozen=True)
class Pair:
    """One row: a typical-UAV policy (Source) against a jammer (JAMMERS key) or none."""

    source: str                      # SOURCES key
    jammer: str | None               # JAMMERS key; None: no jammer (Table VII)
    bold: bool = False               # a pi^Vd against the jammer it was retrained for (the paper's bold rows)
    optional: bool = False           # not a paper row: left out of the missing lines when not committed

    @property
    def label(self) -> str:
        who = SOURCES[self.source].label
        return f"{who} vs {self.jammer}" if self.jammer else f"{who}, no jammer"


@dataclass(frozen=True)
class Table:
    key: str
    title: str
    what: str
    pairs: tuple[Pair, ...]


def tables() -> dict[str, Table]:
    t9 = [Pair("pid1", "J1", bold=True), *(Pair("pid2", j, bold=j == "J2") for j in PAPER_JAMMERS),
          Pair("pid3", "J3", bold=True), *(Pair("pid4", j, bold=j == "J4") for j in PAPER_JAMMERS),
          *(Pair(f"pid{k}_a1", f"J{k}", optional=True) for k in range(1, 5))]
    tu = [Pair("pi1", "P1"), Pair("pi2", "P1"), *(Pair(f"pid{k}", p) for k in range(1, 5) for p in ("P1", "P3")),
          Pair("pi2", "J2s2"), Pair("pid2", "J2s2"), Pair("pid4", "J2s2")]
    return {
        "7": Table("7", "Table VII: the typical UAV's policies without a jammer",
                   "pi^V_1 (none_d100) and pi^V_2 (none_d200), each in its own training scenario and deadline, "
                   "no jammer",
                   (Pair("pi1", None), Pair("pi2", None))),
        "8": Table("8", "Table VIII: the undefended policies against the intelligent jammers",
                   "each undefended policy against the jammers trained on it (J1, J3 on pi^V_1; J2, J4 on pi^V_2), at "
                   "the policy's own deadline and layout; a scenario-v1 policy flies in scenario_default.json",
                   (Pair("pi1", "J1"), Pair("pi1", "J3"), Pair("pi2", "J2"), Pair("pi2", "J4"))),
        "9": Table("9", "Table IX: the defences pi^Vd against the intelligent jammers",
                   "each pi^Vd_K (ijdef layout, R^V_J, its loosened deadline) against its own J_K (bold), pi^Vd_2 and "
                   "pi^Vd_4 against all four jammers, and any committed assumption-1 defence against its own jammer",
                   tuple(t9)),
        "u": Table("u", "Beyond the paper: jammers that no table names",
                   "the undefended and the defended policies against the world's scripted pursuer (P1 at 1e-3/3 W, P3 "
                   "at 1e-4 W), which each step flies to where the typical UAV will be and stays on it for the whole "
                   "mission (its deadline is the UAV's), and J2s2, J2's recipe trained with another seed (seed 2) "
                   "against pi^V_2; no policy was trained against either",
                   tuple(tu)),
        "a": Table("a", "Beyond the paper: the arms race",
                   "round 0 is pi^Vd_2 against J2; round 1 trains a new jammer A1 against pi^Vd_2 (mk/arms_race.mk), "
                   "then retrains pi^Vd_2 against A1 (pi^Vd_2 round 1, bold), which is also flown against the older "
                   "jammer J2 and the scripted pursuer; round 2 does the same again: A2 against round 1's defence, "
                   "then that defence retrained against A2 (pi^Vd_2 round 2, bold), flown against every older jammer",
                   (Pair("pid2", "J2"), Pair("pid2", "A1"), Pair("ard1", "A1", bold=True), Pair("ard1", "J2"),
                    Pair("ard1", "P1"),
                    *(Pair(src, j, bold=src == "ard2" and j == "A2", optional=True)
                      for src, j in (("pid2", "A2"), ("ard1", "A2"), ("ard2", "A2"), ("ard2", "A1"), ("ard2", "J2"),
                                     ("ard2", "P1"))))),
    }


# ---------------------------------------------------------------- paths
def show(p: Path) -> str:
    """A path as the report and the records show it: repo-relative, else relative to the policy dir."""
    p = Path(p)
    if p.is_relative_to(REPO):
        return str(p.relative_to(REPO))
    if p.is_relative_to(rp.POLICY_DIR):
        return "<policy-dir>/" + str(p.relative_to(rp.POLICY_DIR)) if p != rp.POLICY_DIR else "<policy-dir>"
    return str(p)


def jammer_dir(spec: JammerSpec) -> Path:
    return rp.POLICY_DIR / spec.folder


def blob_path(spec: JammerSpec) -> Path:
    return jammer_dir(spec) / f"{spec.folder}.ujpb"


def scrub(obj: Any, prefixes: Mapping[str, str]) -> Any:
    """`obj` with each absolute prefix outside the repository replaced by its placeholder (after prov.portable,
    which makes the repository's own paths relative), so that no record names a machine's directory."""
    if isinstance(obj, dict):
        return {k: scrub(v, prefixes) for k, v in obj.items()}
    if isinstance(obj, list):
        return [scrub(v, prefixes) for v in obj]
    if isinstance(obj, str):
        for pre, ph in prefixes.items():
            obj = ph if obj == pre else obj.replace(pre + "/", ph + "/")
    return obj


def outside_prefixes(out: Path) -> dict[str, str]:
    """The policy dir and the output dir where they lie outside the repository (a test's tmp dirs)."""
    got: dict[str, str] = {}
    for p, ph in ((rp.POLICY_DIR, "<policy-dir>"), (Path(out).resolve(), "<out>"), (Path(out).absolute(), "<out>")):
        if not p.is_relative_to(REPO):
            got[str(p)] = ph
    return dict(sorted(got.items(), key=lambda kv: -len(kv[0])))   # the longer prefix first


def record_file(rec: Record, out: Path) -> str:
    return json.dumps(scrub(prov.portable(rec), outside_prefixes(out)), indent=2)


# ---------------------------------------------------------------- the jammers
def missing_jammer(spec: JammerSpec) -> str | None:
    """Why J<k> cannot fly (not committed, or its blob not exported), or None."""
    if spec.pursuer:
        return None
    if not jammer_dir(spec).is_dir():
        return f"{show(jammer_dir(spec))} missing"
    if not blob_path(spec).is_file():
        return (f"{show(blob_path(spec))} missing: export it (python -m uavjam_rl.export --policy "
                f"{show(jammer_dir(spec) / 'policy.pt')} --name {spec.folder} --out /tmp/{spec.folder}.h --blob "
                f"{show(blob_path(spec))})")
    return None


def load_jammer(spec: JammerSpec) -> FrozenJammer:
    """The committed jammer as uavjam_rl.defence.FrozenJammer, checked: its provenance.json is beside the blob, is a
    jammer run's, and names the typical UAV of its table. IntelligentError otherwise."""
    from uavjam_rl import defence as dfn
    if spec.pursuer:
        return dfn.pursuer(spec.power_w)
    blob = blob_path(spec)
    pj = blob.parent / "provenance.json"
    if not pj.is_file():
        raise IntelligentError(f"{spec.key}: {show(blob)} has no provenance.json beside it ({show(pj)}): the "
                               f"jammer's power and deadlines come from there; commit the jammer run's provenance.json")
    try:
        jam = dfn.resolve_jammer(str(blob))
    except ValueError as e:
        raise IntelligentError(f"{spec.key}: {e}") from None
    if jam.provenance is None:
        raise IntelligentError(f"{spec.key}: {show(pj)} is not a jammer training run's provenance (its feature layout "
                               f"is not 'jammer'): commit the provenance.json of uavjam_rl.train_jammer's run")
    if jam.target != spec.target:
        raise IntelligentError(f"{spec.key}: {show(pj)} says the jammer was trained against {jam.target!r}, but "
                               f"{spec.key} attacks {spec.target} (paper Section VI-C)")
    return jam


def jammer_record(spec: JammerSpec, jam: FrozenJammer) -> Record:
    """Blob, sha256, provenance, its training (power, deadlines, target, run) and the paper's settings."""
    rec = jam.record()
    if spec.pursuer:
        return {**rec, "key": spec.key, "folder": None, "paper": None, "training": None, "pursuer": True}
    meta = json.loads(Path(jam.provenance).read_text())
    rec.update({"key": spec.key, "folder": show(jammer_dir(spec)), "paper": {"target": spec.target,
                                                                              "power_w": spec.power_w},
                "training": {k: meta.get(k) for k in ("command", "seed", "env_steps", "updates", "episodes",
                                                      "wall_s", "stop_reason", "policy_best", "final_validation")}})
    pol = jammer_dir(spec) / "policy.pt"
    if pol.is_file():
        rec["policy"] = {"path": show(pol), "sha256": prov.sha256_file(pol)}
    return rec


# ---------------------------------------------------------------- the flights
@dataclass(frozen=True)
class Flight:
    """A resolved row: who flies (engine included), in which world and scenario, against which jammer."""

    pair: Pair
    source: Source
    scenario: Path
    config: WorldConfig
    jammer: FrozenJammer | None
    onboard: str | None              # the committed header flying the typical UAV (engine c)
    notes: tuple[str, ...]


def missing_policy(src: Source) -> str | None:
    assert src.policy is not None
    d = rp.POLICY_DIR / src.policy
    if not d.is_dir():
        return f"{show(d)} missing"
    if not rp.policy_path(src.policy).is_file():
        return f"{show(rp.policy_path(src.policy))} missing"
    return None


def missing_line(pair: Pair, reasons: Sequence[str]) -> str:
    """'pi^Vd_1 vs J1: not trained yet (training/policies/vd1 missing)'."""
    dirs = [r.removesuffix(" missing") for r in reasons if r.endswith(" missing") and "/" in r and ": " not in r]
    if len(dirs) == len(reasons):
        return f"{pair.label}: not trained yet ({', '.join(dirs)} missing)"
    return f"{pair.label}: not evaluated ({'; '.join(reasons)})"


def policy_meta(src: Source) -> dict[str, Any]:
    assert src.policy is not None
    pj = rp.policy_path(src.policy).parent / "provenance.json"
    return json.loads(pj.read_text()) if pj.is_file() else {}


def policy_world(src: Source) -> tuple[Path, WorldConfig, dict[str, Any], list[str]]:
    """The policy's own test world: its training scenario (provenance sha256), deadline and layout, no jammer and
    no virtual jammer, the scenario's threshold; with its training world_config and notes."""
    from uavjam_rl.scenario import policy_scenario
    meta = policy_meta(src)
    notes: list[str] = []
    scenario = DEFAULT_SCENARIO
    if not meta:
        notes.append(f"{src.label}: no provenance.json beside the policy: flown in {DEFAULT_SCENARIO.name} at its "
                     f"deadline, layout base")
    else:
        try:
            scenario = policy_scenario(meta)
        except LookupError as e:
            notes.append(f"{src.label}: {e}; flown in {DEFAULT_SCENARIO.name}")
    wc = meta.get("world_config") or {}
    over: dict[str, Any] = {"jammer": JammerKind.NONE, "vj_enabled": False,
                            "layout": Layout((meta.get("feature_layout") or {}).get("name") or "base")}
    if wc.get("deadline_s") is not None:
        over["deadline_s"] = float(wc["deadline_s"])
    return scenario, WorldConfig.from_scenario(scenario, **over), wc, notes


def jammer_world(ground: WorldConfig, scenario: Path, wc: Mapping[str, Any], jam: FrozenJammer
                 ) -> tuple[Path, WorldConfig]:
    """The jammer-agent world of `python -m uavjam_rl.evaluate --uav-jammer` (its _uav_jammer_world): the jammer's
    training power and own deadline, the typical UAV's deadline, layout and threshold, its training world's sensing
    assumption and R^V_J; a scenario without a uav_jammer block (v1) replaced by scenario_default.json."""
    from uavjam_rl import defence as dfn
    from uavjam_rl.scenario import load_scenario
    scen = scenario if load_scenario(scenario).uav_jammer is not None else DEFAULT_SCENARIO
    s = dfn.resolve_settings(jam, scen, deadline_s=ground.deadline_s,   # a pursuer: the whole mission long
                             jammer_deadline_s=ground.deadline_s if jam.kind == "pursuer" else None)
    cfg = dfn.defence_config(s, scen, layout=ground.layout, jammer_reward=bool(wc.get("jammer_reward", False)),
                             always_sensed=bool(wc.get("jammer_always_sensed", False)),
                             sinr_threshold=ground.sinr_threshold)
    dfn.check_jammer_flies(jam, cfg, scen)
    return scen, cfg


def resolve_engine(src: Source, engine: str) -> tuple[Source, str | None, str | None]:
    """(source with its engine, header name for engine c, note): engine c where the policy has a committed header
    exported from this very file, else PyTorch with a note saying why."""
    if engine == "torch":
        return src, None, None
    from uavjam_rl.evaluate import check_c_policy
    from uavjam_rl.world import policy_names
    assert src.policy is not None
    if src.policy not in policy_names():
        return src, None, (f"{src.label}: no header libuavjam/policies/{src.policy}.h in the world library, flown by "
                           f"PyTorch")
    try:
        check_c_policy(src.policy, rp.policy_path(src.policy))
    except (KeyError, ValueError) as e:
        return src, None, f"{src.label}: {e}; flown by PyTorch"
    return replace(src, engine="c", label=src.label + ", C fixed point"), src.policy, None


def defence_note(pair: Pair, src: Source, jam: FrozenJammer) -> str | None:
    """A pi^Vd against its own jammer: a note if its training flew another blob than the committed one."""
    if not pair.source.startswith("pid") or not (pair.bold or pair.optional):
        return None
    fj = policy_meta(src).get("frozen_jammer") or {}
    if fj.get("sha256") and fj["sha256"] != jam.sha256:
        return (f"{src.label} was retrained against a jammer blob of sha256 {fj['sha256'][:16]}... ({fj.get('blob')}), "
                f"not the committed {pair.jammer}'s ({jam.sha256[:16]}...)")
    return None


def resolve(pair: Pair, engine: str, jammers: Mapping[str, FrozenJammer]) -> Flight | list[str]:
    """The row's flight, or why it cannot be flown (missing policy and/or jammer)."""
    src = SOURCES[pair.source]
    reasons = [r for r in (missing_policy(src), None if pair.jammer is None else
                           missing_jammer(JAMMERS[pair.jammer])) if r]
    if reasons:
        return reasons
    scenario, ground, wc, notes = policy_world(src)
    flown, onboard, note = resolve_engine(src, engine)
    notes += [note] if note else []
    if pair.jammer is None:
        return Flight(pair, flown, scenario, ground, None, onboard, tuple(notes))
    jam = jammers[pair.jammer]
    scen, cfg = jammer_world(ground, scenario, wc, jam)
    spec = JAMMERS[pair.jammer]
    if not spec.pursuer and jam.scenario_sha256 and jam.scenario_sha256 != prov.scenario_record(scen)["sha256"]:
        notes.append(f"{pair.jammer} was trained in a scenario of sha256 {jam.scenario_sha256[:16]}..., flown here in "
                     f"{scen.name}")
    if not math.isclose(cfg.jammer_power_w, spec.power_w, rel_tol=1e-4):
        notes.append(f"{pair.jammer} flies at {power_text(cfg.jammer_power_w)}, the paper's {spec.key} at "
                     f"{power_text(spec.power_w)}")
    dn = defence_note(pair, src, jam)
    notes += [dn] if dn else []
    return Flight(pair, flown, scen, cfg, jam, onboard, tuple(notes))


# ---------------------------------------------------------------- evaluation
def source_record(src: Source) -> Record:
    """report.source_record (policy file, sha256, training) and, for a pi^Vd, the jammer blob it was retrained
    against (its provenance's frozen_jammer)."""
    rec = {**rp.source_record(src), "label": src.label}
    fj = policy_meta(src).get("frozen_jammer")
    if isinstance(fj, dict):
        rec["frozen_jammer"] = {k: fj.get(k) for k in ("blob", "sha256", "power_w", "jammer_deadline_s",
                                                       "uav_deadline_s", "layout", "assumption")}
    return rec


def eval_key(f: Flight, episodes: int, seed: int, lib_sha: str) -> dict[str, Any]:
    """Everything an evaluation's numbers depend on (deterministic world and policy): the reuse key."""
    assert f.source.policy is not None
    hdr = REPO / "libuavjam" / "policies" / f"{f.onboard}.h" if f.onboard else None
    return {"source": f.source.key, "engine": f.source.engine,
            "policy_sha256": prov.sha256_file(rp.policy_path(f.source.policy)),
            "header_sha256": prov.sha256_file(hdr) if hdr is not None and hdr.is_file() else None,
            "jammer": f.pair.jammer, "jammer_sha256": f.jammer.sha256 if f.jammer is not None else None,
            "jammer_provenance_sha256": (prov.sha256_file(f.jammer.provenance) if f.jammer is not None
                                         and f.jammer.provenance is not None else None),
            "config": rp.config_record(f.config), "scenario_sha256": prov.scenario_record(f.scenario)["sha256"],
            "episodes": episodes, "seed": seed, "world_lib_sha256": lib_sha}


def key_text(key: Mapping[str, Any]) -> str:
    return json.dumps(key, sort_keys=True)


def jammer_metrics(jrows: npt.NDArray[Any]) -> Record:
    """The jammer's side of the episodes: mean minimum distance to the typical UAV with its interval, landing rate,
    and the means of uavjam_rl.defence.jammer_summary."""
    from uavjam_rl import defence as dfn
    from uavjam_rl.jammer_env import jammer_outcome_arrays
    from uavjam_rl.metrics import mean_ci, wilson
    j = jammer_outcome_arrays(jrows)
    return {"min_dist_m": dataclasses.asdict(mean_ci(j["min_dist_m"], lo=0.0)),
            "landed": dataclasses.asdict(wilson(int(j["landed"].sum()), int(j["landed"].size))),
            "summary": dfn.jammer_summary(jrows)}


def play(f: Flight, episodes: int, seed: int) -> Record:
    """Episodes 0..n-1 of `seed` of one flight: metrics, failure causes and (with a jammer) the jammer's outcome."""
    from uavjam_rl import defence as dfn
    from uavjam_rl.evaluate import load_policy, policy_function, run_episodes
    assert f.source.policy is not None
    net, _ = load_policy(rp.policy_path(f.source.policy))
    policy: Any = "onboard" if f.onboard else net
    jm: Record | None = None
    if f.jammer is None:
        rows = run_episodes(policy, episodes, seed, f.config, scenario=f.scenario, onboard=f.onboard)
    else:
        rows, jrows = dfn.evaluate_vs_jammer(episodes, seed, f.config, f.jammer, policy_function(policy, f.onboard),
                                             min(episodes, 5000), f.scenario, None, False, f.onboard)
        jm = jammer_metrics(jrows)
    return {"metrics": rp.row_metrics(rows), "causes": rp.failure_causes(rows), "jammer_metrics": jm}


def earlier_results(out: Path) -> dict[str, Record]:
    """Evaluations recorded in <out>/intelligent/table*.json by their reuse key (eval_key). An entry that was itself
    reused keeps the file and commit where it was first evaluated."""
    cache: dict[str, Record] = {}
    for p in sorted((out / SUBDIR).glob("table*.json")):
        try:
            rec = json.loads(p.read_text())
        except (OSError, json.JSONDecodeError):
            continue
        for r in rec.get("results", []):
            if "key" not in r or "metrics" not in r:
                continue
            origin = r.get("reused_from") or {"file": show(p), "git": (rec.get("git") or {}).get("commit"),
                                              "world_lib": rec.get("world_lib")}
            cache.setdefault(key_text(r["key"]), {"metrics": r["metrics"], "causes": r.get("causes"),
                                                  "jammer_metrics": r.get("jammer_metrics"),
                                                  "wall_s": r.get("wall_s"), "reused_from": origin})
    return cache


def flight_world(f: Flight) -> Record:
    """The row's world in words and values (the report's worlds list)."""
    c = f.config
    rec: Record = {"scenario": prov.scenario_record(f.scenario), "uav_deadline_s": c.deadline_s,
                   "layout": c.layout.value, "sinr_threshold": c.sinr_threshold, "engine": f.source.engine}
    if f.jammer is not None:
        rec.update({"jammer_power_w": c.jammer_power_w, "jammer_deadline_s": c.jammer_deadline_s,
                    "assumption": 1 if c.jammer_always_sensed else 2, "jammer_reward": c.jammer_reward})
    return rec


def evaluate_table(tab: Table, episodes: int, seed: int, engine: str, cache: dict[str, Record],
                   jammers: Mapping[str, FrozenJammer], argv: Sequence[str]) -> Record:
    """Every row of `tab` whose policy and jammer are committed (reusing `cache`), and the rows that are not."""
    t0 = time.perf_counter()
    lib = rp.world_lib_record()
    results: list[Record] = []
    missing: list[Record] = []
    sources: dict[str, Record] = {}
    used_jammers: dict[str, Record] = {}
    for pair in tab.pairs:
        got = resolve(pair, engine, jammers)
        if isinstance(got, list):
            missing.append({"source": pair.source, "jammer": pair.jammer, "label": pair.label, "bold": pair.bold,
                            "optional": pair.optional, "reasons": got, "line": missing_line(pair, got)})
            continue
        key = eval_key(got, episodes, seed, lib["sha256"])
        fresh = key_text(key) not in cache
        if fresh:
            t1 = time.perf_counter()
            cache[key_text(key)] = {**play(got, episodes, seed), "wall_s": round(time.perf_counter() - t1, 2)}
        entry = cache[key_text(key)]
        print(f"  table {tab.key} {pair.label:>34}: " + rp.line(entry["metrics"], METRIC_COLUMNS)
              + (f"  ({entry['wall_s']:.1f} s)" if fresh else "  (reused)"), file=sys.stderr)
        sources.setdefault(pair.source, source_record(got.source))
        if pair.jammer is not None:
            used_jammers.setdefault(pair.jammer, jammer_record(JAMMERS[pair.jammer], jammers[pair.jammer]))
        results.append({"source": pair.source, "jammer": pair.jammer, "label": pair.label, "bold": pair.bold,
                        "optional": pair.optional, "key": key, "config": rp.config_record(got.config),
                        "world": flight_world(got), "episodes": episodes, "notes": list(got.notes), **entry})
    return {"table": tab.key, "title": tab.title, "what": tab.what, "episodes": episodes, "seed": seed,
            "episode_indices": [0, episodes - 1], "engine": engine,
            "rows": [{"source": p.source, "jammer": p.jammer, "label": p.label, "bold": p.bold, "optional": p.optional}
                     for p in tab.pairs],
            "sources": sources, "jammers": used_jammers, "policy_dir": show(rp.POLICY_DIR),
            "world_lib": lib, "git": prov.git_record(), "software": prov.software_record(),
            "command": prov.command("tools.paper.intelligent", list(argv)),
            "results": results, "missing": missing, "wall_s": round(time.perf_counter() - t0, 1)}


def committed_jammers(todo: Sequence[Table]) -> dict[str, FrozenJammer]:
    """Every jammer the tables need that is committed, loaded and checked once (IntelligentError if broken)."""
    need = sorted({p.jammer for t in todo for p in t.pairs if p.jammer is not None})
    return {k: load_jammer(JAMMERS[k]) for k in need if missing_jammer(JAMMERS[k]) is None}


# ---------------------------------------------------------------- markdown
def paper_for(table: str, r: Mapping[str, Any]) -> Mapping[str, float] | None:
    """The paper's printed values for a row (source key and jammer), or None (not a paper row)."""
    if r.get("optional") or table not in ROMAN:
        return None
    t = ROMAN[table]
    if table == "7":
        return PAPER.row(t, str(r["source"]))
    if table == "8":
        return PAPER.row(t, str(r["jammer"]))
    return PAPER.row(t, str(r["jammer"]), str(r["source"]))


def power_text(w: float | None) -> str:
    """A jammer power as the paper writes it where it is one of its values ('1e-3/3 W', '1e-4 W')."""
    if w is None:
        return "? W"
    for txt, v in (("1e-3/3 W", 1e-3 / 3), ("1e-4 W", 1e-4)):
        if math.isclose(w, v, rel_tol=1e-4):
            return txt
    return f"{w:.4g} W"


def _bold(text: str, on: bool) -> str:
    return f"**{text}**" if on else text


def row_cells(r: Mapping[str, Any], min_dist: bool) -> list[str]:
    cells = rp.metric_cells(r["metrics"], METRIC_COLUMNS)
    if min_dist:
        jm = r.get("jammer_metrics")
        cells.append(rp.fmt(jm["min_dist_m"], False) if jm else "-")
    return cells


def markdown_table(rec: Record) -> str:
    """Our row and the paper's line under it, in the table's order; a missing row keeps the paper's line. The
    jammer's minimum distance is a column where the table has a jammer."""
    min_dist = any(row["jammer"] is not None for row in rec["rows"])
    head = rp.table_head(["who", "jammer"], [*METRIC_COLUMNS, *([MIN_DIST] if min_dist else [])])
    have = {(r["source"], r["jammer"]): r for r in rec["results"]}
    lost = {(m["source"], m["jammer"]) for m in rec["missing"]}
    lines = []
    for row in rec["rows"]:
        k = (row["source"], row["jammer"])
        if k not in have and (k not in lost or row.get("optional")):
            continue
        src = SOURCES[row["source"]].label
        jam = row["jammer"] or "no jammer"
        if k in have:
            r = have[k]
            label = rec["sources"].get(row["source"], {}).get("label", src)
            lines.append(rp.md_row([_bold(label, row["bold"]), _bold(jam, row["bold"]), *row_cells(r, min_dist)]))
        pp = paper_for(rec["table"], row)
        if pp is not None:
            who = "paper" if k in have else f"paper ({src}: not evaluated, see below)"
            lines.append(rp.md_row([who, _bold(jam, row["bold"]), *rp.paper_cells(pp, METRIC_COLUMNS),
                                    *(["-"] if min_dist else [])]))
    return head + "\n".join(lines) + "\n"


def missing_markdown(rec: Record) -> str:
    lines = [m["line"] for m in rec["missing"] if not m.get("optional")]
    opt = [m for m in rec["missing"] if m.get("optional")]
    out = ""
    if lines:
        out += "Not evaluated:\n\n" + "\n".join(f"- {ln}" for ln in lines) + "\n"
    if opt and len(opt) == sum(1 for r in rec["rows"] if r.get("optional")):
        out += ("\nNo assumption-1 defence is committed (training/policies/vd<K>_a1: `make train-defence J=<K> "
                "ASSUMPTION=1`, not a paper row).\n")
    return out


def world_text(r: Mapping[str, Any]) -> str:
    w = r["world"]
    txt = (f"scenario `{w['scenario']['path']}`, the UAV's deadline {w['uav_deadline_s']:g} s, layout {w['layout']}, "
           f"threshold {w['sinr_threshold']:g}, engine {w['engine']}")
    if r["jammer"] is not None:
        txt += (f"; {r['jammer']} at {power_text(w['jammer_power_w'])}, its deadline {w['jammer_deadline_s']:g} s, "
                f"assumption-{w['assumption']}, R^V_J {'on' if w['jammer_reward'] else 'off'}")
    return txt


def worlds_markdown(rec: Record) -> str:
    if not rec["results"]:
        return ""
    out = ["Worlds (each row as flown):", ""]
    for r in rec["results"]:
        out.append(f"- {r['label']}: {world_text(r)}.")
        out += [f"  - note: {n}" for n in r.get("notes", [])]
    return "\n".join(out) + "\n"


def agreement_sentence(rec: Record) -> str:
    """Mechanical comparison of SR, DR and TR with the paper over the evaluated paper rows."""
    diffs: dict[str, list[tuple[float, str]]] = {"sr": [], "dr": [], "tr": []}
    inside = total = 0
    for r in rec["results"]:
        pp = paper_for(rec["table"], r)
        if pp is None:
            continue
        for k in diffs:
            m = r["metrics"][k]
            if m["n"] == 0 or k not in pp:
                continue
            diffs[k].append((100 * m["value"] - pp[k], r["label"]))
            total += 1
            inside += int(100 * m["lo"] - 1e-9 <= pp[k] <= 100 * m["hi"] + 1e-9)
    if total == 0:
        return ""
    txt = []
    for k, d in diffs.items():
        if d:
            worst = max(d, key=lambda t: abs(t[0]))
            txt.append(f"{k.upper()} {sum(x for x, _ in d) / len(d):+.1f} points on average (largest gap "
                       f"{worst[0]:+.1f} at {worst[1]})")
    n_rows = len({lab for d in diffs.values() for _, lab in d})
    return (f"Against the paper over {n_rows} evaluated row{'s' if n_rows != 1 else ''}: " + "; ".join(txt)
            + f". The paper's value lies inside our 95% interval for {inside} of {total} SR/DR/TR figures.\n")


def provenance_lines(rec: Record) -> str:
    srcs = "; ".join(f"{s['label']}: `{s['policy']}` (sha256 {s['policy_sha256'][:16]}...)"
                     + (f", header `{s['header']}`" if s.get("header") else "") for s in rec["sources"].values())
    jams = "; ".join(f"{k}: `{j['blob']}` (sha256 {j['sha256'][:16]}...), trained at "
                     f"{power_text(j['trained']['power_w'])} against {j['trained']['target']}, its deadline "
                     f"{j['trained']['jammer_deadline_s']:g} s, provenance `{j['provenance']}`"
                     if not j.get("pursuer") else f"{k}: the scripted pursuer at {power_text(j['trained']['power_w'])}"
                     for k, j in rec["jammers"].items())
    g = rec["git"]
    res = rec["results"]
    n_re = sum(1 for r in res if r.get("reused_from"))
    wall = sum(float(r.get("wall_s") or 0.0) for r in res)
    reused = sorted({str((r.get("reused_from") or {}).get("git"))[:12] for r in res if r.get("reused_from")})
    wl = rec["world_lib"]
    return (f"Provenance: {srcs or 'no policy evaluated'}"
            + (f"; jammers {jams}" if jams else "")
            + f"; world library `{wl['path']}` (sha256 {wl['sha256'][:16]}..."
            + (f"; {wl['note']}" if wl.get("note") else "") + ")"
            f"; episodes 0..{rec['episodes'] - 1} of seed {rec['seed']} ({rec['episodes']} per row); git "
            f"{str(g.get('commit'))[:12]}"
            + (f" (dirty tree: {', '.join(g.get('modified', []))})" if g.get("dirty") else "")
            + f"; evaluation wall time {wall:.1f} s summed over the rows"
            + (f" ({n_re} of {len(res)} recorded by an earlier run at git {', '.join(reused)} with the same files "
               f"and reused)" if n_re else "")
            + f". JSON: `{SUBDIR}/table{rec['table']}.json`.\n")


def jammers_markdown(recs: Sequence[Record]) -> str:
    seen: dict[str, Record] = {}
    for rec in recs:
        seen.update(rec.get("jammers", {}))
    if not seen:
        return ("No committed jammer was flown (training/policies/j1..j4: `make train-jammer J=<K> SEED=1`, then "
                "commit).\n")
    out = ["| jammer | folder | trained against (paper) | power (paper) | its deadline s | blob sha256 | run: env "
           "steps, wall s, stop | best validation: jammer return, UAV SR |",
           "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    pursuers = sorted(k for k in seen if seen[k].get("pursuer"))
    for k in sorted(seen):
        j = seen[k]
        if j.get("pursuer"):
            continue
        t, tr = j["training"], j["trained"]
        best = t.get("policy_best") or {}
        sr, ret = best.get("uav_sr"), best.get("jammer_return")
        out.append(f"| {k} | `{j['folder']}` | {tr['target']} ({j['paper']['target']}) | {power_text(tr['power_w'])} "
                   f"({power_text(j['paper']['power_w'])}) | {tr['jammer_deadline_s']:g} | {j['sha256'][:16]}... | "
                   f"{t.get('env_steps')}, {t.get('wall_s')}, {t.get('stop_reason')} | "
                   f"{'-' if ret is None else f'{ret:.1f}'}, {'-' if sr is None else f'{100 * sr:.1f}%'} |")
    if pursuers:
        out.append(f"\n{', '.join(pursuers)}: the world's scripted pursuer (uj_world_jammer_pursuer_actions), no "
                   "training and no file; " + "; ".join(f"{k} at {power_text(seen[k]['trained']['power_w'])}"
                                                       for k in pursuers) + ".")
    return "\n".join(out) + "\n"


def policies_markdown(recs: Sequence[Record]) -> str:
    seen: dict[str, Record] = {}
    for rec in recs:
        for s in rec["sources"].values():
            seen.setdefault(s["policy"], s)
    if not seen:
        return ""
    out = ["| policy | file | sha256 | run: env steps, updates, wall s, stop | trained against |",
           "| --- | --- | --- | --- | --- |"]
    for s in seen.values():
        t = s.get("training") or {}
        fj = s.get("frozen_jammer")
        against = (f"`{fj.get('blob')}` (sha256 {str(fj.get('sha256'))[:16]}..., assumption-{fj.get('assumption')})"
                   if fj else "no jammer")
        out.append(f"| {s['label']} | `{s['policy']}` | {s['policy_sha256'][:16]}... | {t.get('env_steps')}, "
                   f"{t.get('updates')}, {t.get('wall_s')}, {t.get('stop_reason')} | {against} |")
    return "\n".join(out) + "\n"


def c_path_markdown(torch_rec: Record, c_rec: Record) -> str:
    """The rows flown by libuavjam's fixed-point path (--engine c) beside the same rows in PyTorch: SR and DR and
    their differences in points (the bar: within 0.5 on the bold rows)."""
    have = {(r["source"], r["jammer"]): r for r in torch_rec["results"]}
    lines = [f"### {torch_rec['title'].split(':')[0]} through the C fixed-point path\n",
             f"{c_rec['episodes']} episodes per row, the same seeds, each policy with a committed header flown by "
             "libuavjam's uavjam_step inside the world (Q16: int8 weights, int16 activations), beside PyTorch's "
             "float network above.\n",
             "| who | jammer | SR % C | SR % PyTorch | SR diff | DR % C | DR % PyTorch | DR diff |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    worst = 0.0
    for r in c_rec["results"]:
        t = have.get((r["source"], r["jammer"]))
        if r["world"]["engine"] != "c" or t is None or t["episodes"] != r["episodes"]:
            continue
        cs, ts = r["metrics"]["sr"]["value"], t["metrics"]["sr"]["value"]
        cd, td = r["metrics"]["dr"]["value"], t["metrics"]["dr"]["value"]
        ds, dd = 100 * (cs - ts), 100 * (cd - td)
        if r["bold"]:
            worst = max(worst, abs(ds), abs(dd))
        lines.append(rp.md_row([_bold(r["label"].split(" vs ")[0], r["bold"]), _bold(r["jammer"] or "no jammer",
                                                                                     r["bold"]),
                                f"{100 * cs:.1f}", f"{100 * ts:.1f}", f"{ds:+.1f}", f"{100 * cd:.1f}", f"{100 * td:.1f}",
                                f"{dd:+.1f}"]))
    lines.append(f"\nLargest difference on a bold row: {worst:.1f} points (bar: 0.5).\n")
    return "\n".join(lines) + "\n"


MATRIX_STORE = REPO / "results" / "matrix"
MATRIX_LABELS = {"pi_v1": "pi^V_1", "pi_v2": "pi^V_2", **{f"vd{k}": f"pi^Vd_{k}" for k in range(1, 5)}}


def matrix_markdown(recs: Mapping[str, Mapping[str, Any]], store: Path = MATRIX_STORE) -> str:
    """The matrix's retraining of Tables VII-IX (tools/matrix: its own jammers j1-j4 and defences vd1-vd4, at the
    code version of the run) beside the committed rows of the same name: one line per (policy, row) the store
    holds. Empty when it holds none."""
    if not (store / "eval").is_dir():
        return ""
    from tools.matrix import spec as mspec
    from tools.matrix import stats as mstats
    m = mspec.load(mstats.DEFAULT_MATRIX)
    committed = {r["label"]: r["metrics"] for rec in recs.values() for r in rec.get("results", [])}
    lines = []
    for g in m.evals:
        for pname in g.policies:
            if pname not in MATRIX_LABELS:
                continue
            for rname in g.rows:
                c = mstats.policy_row_statistics(pname, rname, g.episodes, store=store, m=m)
                if not c["seeds"]:
                    continue
                j = m.rows[rname].settings.get("uav_jammer")
                label = MATRIX_LABELS[pname] + (f" vs J{j[1:]}" if j else ", no jammer")
                per = c["per_seed"]
                cur = all(v["current"] for v in per.values())
                vals = "; ".join(f"{100 * v['sr']:.1f} / {100 * v['dr']:.1f}" for _, v in sorted(per.items()))
                mine = committed.get(label)
                ref = (f"{100 * mine['sr']['value']:.1f} / {100 * mine['dr']['value']:.1f}" if mine else "-")
                lines.append(f"| {label} | {len(per)}{'' if cur else ' (earlier code)'} | {vals} | {ref} |")
    if not lines:
        return ""
    return ("## The matrix's retraining\n\n"
            "`make matrix` (tools/matrix/matrix.toml) trains its own jammers J1-J4 (against the committed pi^V_1 and "
            "pi^V_2 headers) and defences pi^Vd_1-4 (against the matrix jammer of the same seed, warm-started from the "
            "attacked policy's committed teacher), and flies them on the same 5000 episodes of seed 1000. A matrix "
            "policy is its training's float `policy_best.pt`; the committed pi^Vd are QAT students of earlier "
            "trainings, and the committed rows fly the committed jammers. So the two columns compare two trainings "
            "of the same recipe, not one policy on two engines. Figures are SR % / DR %, one value per seed "
            "(`make matrix-stats` has the statistics over seeds).\n\n"
            "| row | seeds | matrix SR / DR per seed | committed SR / DR |\n|---|---|---|---|\n"
            + "\n".join(lines) + "\n")


def write_report(out: Path) -> Path:
    """results/intelligent_jammer.md from the table JSON files present, with the hand-written notes merged in."""
    recs = {k: json.loads((out / SUBDIR / f"table{k}.json").read_text())
            for k in ALL_TABLES if (out / SUBDIR / f"table{k}.json").is_file()}
    notes = rp.read_notes(out / NOTES_NAME, first="7")
    specs = tables()
    parts = ["# The intelligent UAV jammer and the defence: paper Tables VII, VIII and IX\n",
             "Generated by `make paper-intelligent` (tools/paper/intelligent.py) from the committed policies "
             "(`training/policies/none_d100` = pi^V_1, `none_d200` = pi^V_2, `vd<K>` = pi^Vd_K) and jammers "
             "(`training/policies/j<K>/j<K>.ujpb`, flown frozen inside the world by libuavjam's forward pass at "
             "their training power and own deadline, both from the `provenance.json` beside the blob). Every figure "
             "below is in `results/intelligent/*.json` with its provenance. Figures are percentages with 95% "
             "intervals (Wilson for rates, normal for DR); DR is over the successful episodes (the paper's), DR (all "
             "episodes) over every episode; NR (no-fly-zone entries) and the jammer's mean minimum distance to the "
             "typical UAV are ours and have no paper column; rewards are not compared (the paper compares none "
             "here; they are in the JSON). Rows labelled paper are the paper's printed numbers; bold rows are a "
             "pi^Vd against the jammer it was retrained for, as in the paper.\n"]
    for k in ALL_TABLES:
        if k not in recs:
            parts.append(f"## {specs[k].title}\n\nNot evaluated yet: `python -m tools.paper.intelligent --tables "
                         f"{k}`.\n")
        else:
            rec = recs[k]
            body = (f"## {rec['title']}\n\n{rec['episodes']} episodes per row; {rec['what']}.\n\n"
                    + markdown_table(rec) + "\n")
            for extra in (missing_markdown(rec), agreement_sentence(rec), worlds_markdown(rec)):
                if extra:
                    body += extra + "\n"
            parts.append(body + provenance_lines(rec))
        if k in notes:
            parts.append(notes[k] + "\n")
        c_path = out / SUBDIR / f"table{k}_c.json"
        if k in recs and c_path.is_file():
            parts.append(c_path_markdown(recs[k], json.loads(c_path.read_text())))
    figs = out / SUBDIR / "figures.json"
    if figs.is_file():
        from tools.paper.intelligent_figs import figures_markdown
        parts.append(figures_markdown(json.loads(figs.read_text())))
        if "figures" in notes:
            parts.append(notes["figures"] + "\n")
    done = list(recs.values())
    parts.append("## The jammers\n\n" + jammers_markdown(done))
    if "jammers" in notes:
        parts.append(notes["jammers"] + "\n")
    mx = matrix_markdown(recs)
    if mx:
        parts.append(mx)
        if "matrix" in notes:
            parts.append(notes["matrix"] + "\n")
    pol = policies_markdown(done)
    if pol:
        parts.append("## Policies\n\n" + pol)
    if "policies" in notes:
        parts.append(notes["policies"] + "\n")
    md = out / REPORT_NAME
    md.write_text("\n".join(parts))
    return md


# ---------------------------------------------------------------- main
def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.paper.intelligent", description=__doc__.splitlines()[0])
    ap.add_argument("--tables", default=",".join(ALL_TABLES), help=f"comma list of {', '.join(ALL_TABLES)}")
    ap.add_argument("--episodes", type=int, default=5000, help="episodes per row")
    ap.add_argument("--seed", type=int, default=prov.EVAL_SEED_DEFAULT)
    ap.add_argument("--engine", choices=["torch", "c"], default="torch",
                    help="c: libuavjam's uavjam_step for each policy with a committed header (others PyTorch)")
    ap.add_argument("--out", default=str(REPO / "results"))
    ap.add_argument("--report-only", action="store_true", help="rebuild the markdown from <out>/intelligent/*.json")
    ap.add_argument("--no-reuse", action="store_true", help="evaluate again even what the records already hold")
    ap.add_argument("--threads", type=int, default=1, help="torch threads (fixed for determinism)")
    ap.add_argument("--policy-dir", default=str(rp.POLICY_DIR),
                    help="holds none_d100, none_d200, vd<K>[_a1] and the jammers j<K>")
    ap.add_argument("--world-lib-note", default="", help="recorded beside the world library's path and sha256")
    a = ap.parse_args(sys.argv[1:] if argv is None else argv)
    if a.world_lib_note:
        rp.WORLD_LIB_NOTE[:] = [a.world_lib_note]
    rp.set_policy_dir(a.policy_dir)
    if a.seed >= prov.TRAIN_SEED_BASE:
        ap.error(f"--seed {a.seed} is in the training/validation range")
    if a.episodes <= 0:
        ap.error("--episodes must be > 0")
    keys = [k.strip() for k in a.tables.split(",") if k.strip()]
    bad = [k for k in keys if k not in ALL_TABLES]
    if bad:
        ap.error(f"unknown tables {bad}; choose from {', '.join(ALL_TABLES)}")
    out = Path(a.out)
    (out / SUBDIR).mkdir(parents=True, exist_ok=True)
    if not a.report_only:
        import torch
        torch.set_num_threads(a.threads)
        todo = [tables()[k] for k in keys]
        try:
            jammers = committed_jammers(todo)
        except IntelligentError as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
        cache = {} if a.no_reuse else earlier_results(out)
        for tab in todo:
            rec = evaluate_table(tab, a.episodes, a.seed, a.engine, cache, jammers,
                                 sys.argv[1:] if argv is None else argv)
            path = out / SUBDIR / f"table{tab.key}{'_c' if a.engine == 'c' else ''}.json"   # C rows beside
            path.write_text(record_file(rec, out))
            print(f"table {tab.key}: {len(rec['results'])} rows evaluated, {len(rec['missing'])} not "
                  f"({rec['wall_s']:.0f} s) -> {path}", file=sys.stderr)
            for m in rec["missing"]:
                if not m["optional"]:
                    print(f"  {m['line']}", file=sys.stderr)
    md = write_report(out)
    print(f"wrote {md}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
