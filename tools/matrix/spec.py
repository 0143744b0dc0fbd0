"""The matrix file (TOML) -> a list of tasks with content addresses, and what a store is missing.

No Ray here: the plan (`python -m tools.matrix.run --dry-run`) and the statistics read this module alone.

Content address of a task = sha256 of the canonical JSON of everything its result depends on:
  training   recipe name, the trainer's flags (recipe + seed), the scenario file's sha256, the seed, the
             code version;
  evaluation the address of the training it evaluates, which policy file of it, the row's settings
             (jammer, position, power, on-time, deadline, threshold, scenario and its sha256), the number
             of episodes, the episode seed, the code version.
Code version = sha256 over (path, sha256 of the content) of every file, tracked or untracked but not
ignored, under CODE_PATHS, as they are in the working tree (an uncommitted edit counts): the library,
the world simulator and the Python package, i.e. everything a trained policy or a metric can depend on.
Documentation (*.md), the committed policy headers (libuavjam/policies/*.h: data, not code), tests and
the package's modules that training and evaluation never run (NOT_CODE: export, QAT, the oracle's report, the
jammer's trainer, other front ends) are left out, so a re-export or a README edit does not retrain anything.
A jammer training also runs the jammer's trainer and the blob export (JAMMER_CODE): its code version counts
them too (`code_version(extra=JAMMER_CODE)`), so an edit of them retrains the jammers and what depends on
them, and nothing else. The matrix's own recipe table (tools/matrix/recipes.py) is not code: the flags it
gives are in each training's address already, so a new recipe retrains nothing. Nor are the scenario files
(SCENARIOS, firmware_sim/world/scenario_*.json): every task's address holds the sha256 of the scenario it runs,
so a new or edited scenario retrains what flies it, and nothing else.
"""
from __future__ import annotations

import dataclasses
import fnmatch
import hashlib
import json
import subprocess
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

from tools.matrix import recipes

REPO = Path(__file__).resolve().parents[2]
CODE_PATHS: tuple[str, ...] = ("libuavjam/src", "libuavjam/include", "firmware_sim/world", "training/uavjam_rl")
# Modules of the Python package that neither `uavjam_rl.train` nor `uavjam_rl.evaluate` runs (export, distillation,
# the oracle's bound report, the jammer's own trainer, other front ends): an edit of them retrains nothing.
NOT_CODE: frozenset[str] = frozenset(f"training/uavjam_rl/{m}.py" for m in (
    "export", "onnx_export", "qat", "oracle", "train_jammer", "pz_env", "sb3", "render",
    "_gymnasium_hook"))
# What a jammer training runs besides: the jammer's trainer and the export of its blob (NOT_CODE for the others).
JAMMER_CODE: tuple[str, ...] = ("training/uavjam_rl/train_jammer.py", "training/uavjam_rl/export.py")
# Scenario files: data that each task's address holds by sha256, not code (a path of `paths` that names one
# explicitly still counts it: tools.matrix.readdress's rule before scenarios stopped counting).
SCENARIOS = "firmware_sim/world/scenario_*.json"
POLICY_FILES = ("policy_best.pt", "policy.pt")
ROW_KEYS = ("jammer", "pos", "power_w", "on_s", "deadline_s", "threshold", "scenario", "uav_jammer")
TRAINERS = ("train", "jammer", "committed")   # uavjam_rl.train | uavjam_rl.train_jammer + its blob | a folder
ADDRESS_LEN = 16


def canonical(obj: Any) -> bytes:
    return json.dumps(obj, sort_keys=True, separators=(",", ":")).encode()


def address(obj: Any) -> str:
    """The content address of a task description (first ADDRESS_LEN hex digits of its sha256)."""
    return hashlib.sha256(canonical(obj)).hexdigest()[:ADDRESS_LEN]


def sha256_file(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def _code_files(repo: Path, paths: Sequence[str] = CODE_PATHS, extra: Sequence[str] = ()) -> list[str]:
    out = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard", "--", *paths],
                         cwd=repo, check=True, capture_output=True).stdout
    names = sorted({n for n in out.decode().split("\0") if n})
    return [n for n in names if not n.endswith(".md") and (repo / n).is_file()
            and not n.startswith("libuavjam/policies/") and (n not in NOT_CODE or n in extra)
            and (not fnmatch.fnmatchcase(n, SCENARIOS) or n in paths)]


def code_version(repo: Path = REPO, extra: Sequence[str] = (), paths: Sequence[str] = CODE_PATHS) -> str:
    """sha256 (16 hex) over the files that affect results (see the module docstring); `extra`: modules of
    NOT_CODE that count for this kind of task (JAMMER_CODE for a jammer training); `paths`: another rule
    (tools.matrix.readdress checks an older one)."""
    h = hashlib.sha256()
    for name in _code_files(repo, paths, extra):
        h.update(name.encode() + b"\0" + bytes.fromhex(sha256_file(repo / name)) + b"\n")
    return h.hexdigest()[:ADDRESS_LEN]


def code_version_at(rev: str, repo: Path = REPO, extra: Sequence[str] = (), paths: Sequence[str] = CODE_PATHS) -> str:
    """code_version of the committed tree `rev` (a commit, tag or branch of `repo`'s git), by the same rule:
    the files of `paths` at that commit, less documentation, policy headers, NOT_CODE (but `extra`) and the
    scenario files (tools.matrix.carry: the code version of the commit a store was made at)."""
    out = subprocess.run(["git", "ls-tree", "-r", "-z", "--name-only", rev, "--", *paths],
                         cwd=repo, check=True, capture_output=True).stdout
    names = sorted({n for n in out.decode().split("\0") if n})
    names = [n for n in names if not n.endswith(".md") and not n.startswith("libuavjam/policies/")
             and (n not in NOT_CODE or n in extra) and (not fnmatch.fnmatchcase(n, SCENARIOS) or n in paths)]
    h = hashlib.sha256()
    for name in names:
        blob = subprocess.run(["git", "cat-file", "blob", f"{rev}:{name}"], cwd=repo, check=True,
                              capture_output=True).stdout
        h.update(name.encode() + b"\0" + bytes.fromhex(hashlib.sha256(blob).hexdigest()) + b"\n")
    return h.hexdigest()[:ADDRESS_LEN]


# ---------------------------------------------------------------- the matrix
@dataclass(frozen=True)
class Policy:
    """A configuration trained over several seeds: name, trainer recipe, seeds 1..n_seeds.

    trainer "train": `python -m uavjam_rl.train`; with `jammer` (a matrix jammer's name) it trains against that
    jammer's blob, seed paired by `pair_seed`. trainer "jammer": `python -m uavjam_rl.train_jammer`, then the
    blob export (`jammer.ujpb`, `jammer.h` beside its provenance.json) that defences and rows fly. trainer
    "committed": no training, the committed folder `path` (its policy.pt and provenance.json) is evaluated as it is.
    """

    name: str
    recipe: str
    n_seeds: int
    extra: tuple[str, ...] = ()     # flags after the recipe's (overrides, e.g. a shorter wall limit)
    evaluate: str = POLICY_FILES[0]  # which file of the training is evaluated
    group: str = ""                  # what it is for (Table II, Fig. 9, ...)
    trainer: str = "train"
    jammer: str = ""                 # trainer "train": the matrix jammer it is trained against
    path: str = ""                   # trainer "committed": the repository folder

    @property
    def seeds(self) -> list[int]:
        return list(range(1, self.n_seeds + 1))


def pair_seed(seed: int, n_seeds: int) -> int:
    """The seed of a jammer (n_seeds of them) that a policy's seed `seed` meets: the same one, cycling."""
    return (seed - 1) % n_seeds + 1


@dataclass(frozen=True)
class Row:
    """One evaluation setting: jammer kind, position (m), power (W), on-time (s per 60 s), deadline, threshold."""

    name: str
    settings: Mapping[str, Any]

    def evaluate_args(self) -> list[str]:
        """Flags of `python -m uavjam_rl.evaluate` for this row."""
        s = self.settings
        out = ["--jammer", str(s.get("jammer", "none"))]
        if "pos" in s:
            out += ["--jammer-pos", *(repr(float(v)) for v in s["pos"])]
        for key, flag in (("power_w", "--jammer-power"), ("on_s", "--jammer-on"), ("deadline_s", "--deadline"),
                          ("threshold", "--threshold")):
            if key in s:
                out += [flag, repr(float(s[key]))]
        if "scenario" in s:
            out += ["--scenario", str(s["scenario"])]
        return out


@dataclass(frozen=True)
class EvalGroup:
    """Policies x rows, each over `episodes` episodes 0..N-1 of world seed `seed`; `scenario` (a repository
    path, or ""): the scenario of every row that names none (the policies' own, so the reward column prices
    what they were trained on)."""

    name: str
    policies: tuple[str, ...]
    rows: tuple[str, ...]
    episodes: int
    seed: int
    scenario: str = ""


@dataclass(frozen=True)
class Task:
    kind: str                        # "train" | "eval"
    key: str                         # readable and unique in the matrix: none_d100_s1, none_d100_s1@c_0_0_e5000
    address: str
    spec: Mapping[str, Any]          # what the address was computed from
    argv: tuple[str, ...]            # entry point flags (without --out/--json/--policy/--lib)
    policy: str
    seed: int
    row: str = ""
    episodes: int = 0
    needs: str = ""                  # key of the training an evaluation needs ("" for a committed policy)
    expect_s: float | None = None    # expected wall time on one core (s), trainings only
    jammer_needs: str = ""           # key of the jammer training a defence or a row needs

    @property
    def entry(self) -> str:
        return f"{self.kind}/{self.key}-{self.address}"


@dataclass
class Matrix:
    name: str
    policies: dict[str, Policy]
    rows: dict[str, Row]
    evals: list[EvalGroup]
    source: Path
    code: str = ""
    code_jammer: str = ""            # the code version of jammer trainings (JAMMER_CODE counted)
    tasks: list[Task] = field(default_factory=list)

    def task(self, key: str) -> Task:
        for t in self.tasks:
            if t.key == key:
                return t
        raise KeyError(key)


def _file_sha256(repo: Path, rel: str, cache: dict[str, str]) -> str:
    """sha256 of a repository file (a scenario, a committed input), computed once per expansion."""
    if rel not in cache:
        cache[rel] = sha256_file(repo / rel)
    return cache[rel]


def load(path: Path, repo: Path = REPO, code: str | None = None, seeds: int | None = None,
         code_jammer: str | None = None) -> Matrix:
    """Read a matrix file and expand it into tasks (trainings first, then evaluations).

    `seeds` overrides every policy's seed count (a quick way to ask for more or fewer seeds). `code` and
    `code_jammer` override the code versions (tools.matrix.readdress: an older rule's; `code` alone derives the
    jammers' from it).
    Raises ValueError on an inconsistent file (unknown recipe, policy or row; duplicate names).
    """
    doc = tomllib.loads(Path(path).read_text())
    top = doc.get("matrix", {})
    default_seeds = int(top.get("seeds", 3))
    policies: dict[str, Policy] = {}
    for p in doc.get("policy", []):
        if p["name"] in policies:
            raise ValueError(f"{path}: policy {p['name']} twice")
        n = int(seeds if seeds is not None else p.get("seeds", default_seeds))
        if n < 1:
            raise ValueError(f"{path}: policy {p['name']}: seeds must be >= 1")
        policies[p["name"]] = _policy(Path(path), p, n)
    rows: dict[str, Row] = {}
    for name, s in doc.get("row", {}).items():
        bad = set(s) - set(ROW_KEYS)
        if bad:
            raise ValueError(f"{path}: row {name}: unknown settings {sorted(bad)} (known: {ROW_KEYS})")
        rows[name] = Row(name, dict(s))
    evals: list[EvalGroup] = []
    for e in doc.get("eval", []):
        for p in e["policies"]:
            if p not in policies:
                raise ValueError(f"{path}: eval {e.get('name', '')}: unknown policy {p}")
        for r in e["rows"]:
            if r not in rows:
                raise ValueError(f"{path}: eval {e.get('name', '')}: unknown row {r}")
        evals.append(EvalGroup(str(e.get("name", "")), tuple(e["policies"]), tuple(e["rows"]),
                               int(e.get("episodes", top.get("episodes", 5000))),
                               int(e.get("seed", top.get("eval_seed", 1000))), str(e.get("scenario", ""))))
        if evals[-1].scenario and not (repo / evals[-1].scenario).is_file():
            raise ValueError(f"{path}: eval {e.get('name', '')}: scenario {evals[-1].scenario} is not in {repo}")
    for pol in policies.values():
        if pol.jammer and (pol.jammer not in policies or policies[pol.jammer].trainer != "jammer"):
            raise ValueError(f"{path}: policy {pol.name}: jammer {pol.jammer!r} is not a policy with trainer 'jammer'")
    for r in rows.values():
        j = r.settings.get("uav_jammer")
        if j is not None and (j not in policies or policies[j].trainer != "jammer"):
            raise ValueError(f"{path}: row {r.name}: uav_jammer {j!r} is not a policy with trainer 'jammer'")
    m = Matrix(str(top.get("name", Path(path).stem)), policies, rows, evals, Path(path))
    m.code = code if code is not None else code_version(repo)
    m.code_jammer = (code_jammer if code_jammer is not None
                     else address({"code": code, "jammer_code": JAMMER_CODE}) if code is not None
                     else code_version(repo, extra=JAMMER_CODE))
    m.tasks = expand(m, repo)
    return m


def _policy(path: Path, p: Mapping[str, Any], n: int) -> Policy:
    trainer = str(p.get("trainer", "train"))
    if trainer not in TRAINERS:
        raise ValueError(f"{path}: policy {p['name']}: trainer must be one of {TRAINERS}, got {trainer!r}")
    if trainer == "committed":
        if not p.get("path"):
            raise ValueError(f"{path}: policy {p['name']}: a committed policy needs `path` (its folder)")
        return Policy(p["name"], "", 1, (), str(p.get("evaluate", "policy.pt")), str(p.get("group", "")),
                      trainer, "", str(p["path"]))
    if p.get("recipe") not in recipes.RECIPES:
        raise ValueError(f"{path}: policy {p['name']}: unknown recipe {p.get('recipe')!r}")
    if (trainer == "jammer") != (p["recipe"] in recipes.JAMMER_RECIPES):
        raise ValueError(f"{path}: policy {p['name']}: recipe {p['recipe']} is "
                         f"{'' if p['recipe'] in recipes.JAMMER_RECIPES else 'not '}a jammer recipe, trainer {trainer}")
    return Policy(p["name"], p["recipe"], n, tuple(str(a) for a in p.get("extra_args", [])),
                  str(p.get("evaluate", POLICY_FILES[0])), str(p.get("group", "")), trainer, str(p.get("jammer", "")))


def _inputs(repo: Path, argv: Sequence[str], cache: dict[str, str]) -> dict[str, str]:
    """Committed files a training reads (recipes.inputs_of) -> their sha256; ValueError if one is missing."""
    out = {}
    for rel in recipes.inputs_of(argv):
        if not (repo / rel).is_file():
            raise ValueError(f"a training reads {rel}, which is not in {repo}")
        out[rel] = _file_sha256(repo, rel, cache)
    return out


def expand(m: Matrix, repo: Path = REPO) -> list[Task]:
    """Tasks of a matrix with their addresses (jammers, then the other trainings, then evaluations); an
    evaluation listed twice is kept once. A spec holds the keys below only where they apply, so the addresses
    of plain trainings and rows do not depend on the jammer machinery."""
    hashes: dict[str, str] = {}
    trains: dict[str, Task] = {}
    order = sorted((p for p in m.policies.values() if p.trainer != "committed"), key=lambda p: p.trainer != "jammer")
    for p in order:
        for seed in p.seeds:
            argv = recipes.trainer_args(p.recipe, seed, p.extra)
            scenario = recipes.scenario_of(argv)
            jammer = p.trainer == "jammer"
            spec = {"kind": "train", "recipe": p.recipe, "argv": argv, "scenario": scenario,
                    "scenario_sha256": _file_sha256(repo, scenario, hashes), "seed": seed,
                    "code": m.code_jammer if jammer else m.code}
            if jammer:
                spec["trainer"] = "jammer"
            inputs = _inputs(repo, argv, hashes)
            if inputs:
                spec["inputs"] = inputs
            jkey = ""
            if p.jammer:
                jkey = f"{p.jammer}_s{pair_seed(seed, m.policies[p.jammer].n_seeds)}"
                spec["jammer"] = trains[jkey].address
            key = f"{p.name}_s{seed}"
            trains[key] = Task("train", key, address(spec), spec, tuple(argv), p.name, seed,
                               expect_s=recipes.expected_wall_s(p.recipe), jammer_needs=jkey)
    evals: dict[str, Task] = {}
    for g in m.evals:
        for pname in g.policies:
            p = m.policies[pname]
            for rname in g.rows:
                row = m.rows[rname]
                if g.scenario and "scenario" not in row.settings:
                    row = Row(rname, {**row.settings, "scenario": g.scenario})
                jname = row.settings.get("uav_jammer")
                argv = [*row.evaluate_args(), "--episodes", str(g.episodes), "--seed", str(g.seed),
                        "--threads", "1", "--no-progress"]
                scenario = str(row.settings.get("scenario", recipes.DEFAULT_SCENARIO))
                base = {"kind": "eval", "policy_file": p.evaluate,
                        "row": {k: row.settings[k] for k in sorted(row.settings)}, "argv": argv,
                        "scenario": scenario, "scenario_sha256": _file_sha256(repo, scenario, hashes),
                        "episodes": g.episodes, "seed": g.seed, "code": m.code}
                if p.trainer == "committed":    # one evaluation, or one per seed of the row's jammer
                    pairs = [(js, f"{pname}_j{js}@{rname}_e{g.episodes}") for js in m.policies[jname].seeds] \
                        if jname else [(1, f"{pname}@{rname}_e{g.episodes}")]
                    for js, key in pairs:
                        spec = {**base, "committed": {n: _file_sha256(repo, f"{p.path}/{n}", hashes)
                                                      for n in (p.evaluate, "provenance.json")}}
                        jkey = _row_jammer(spec, trains, jname, js)
                        evals.setdefault(key, Task("eval", key, address(spec), spec, tuple(argv), pname, js,
                                                   rname, g.episodes, jammer_needs=jkey))
                    continue
                for seed in p.seeds:
                    tr = trains[f"{pname}_s{seed}"]
                    spec = {**base, "train": tr.address}
                    jkey = _row_jammer(spec, trains, jname, pair_seed(seed, m.policies[jname].n_seeds) if jname else 0)
                    key = f"{pname}_s{seed}@{rname}_e{g.episodes}"
                    evals.setdefault(key, Task("eval", key, address(spec), spec, tuple(argv), pname, seed,
                                               rname, g.episodes, needs=tr.key, jammer_needs=jkey))
    return [*trains.values(), *evals.values()]


def _row_jammer(spec: dict[str, Any], trains: Mapping[str, Task], jname: str | None, js: int) -> str:
    """A row that flies a matrix jammer: its training's address goes into the spec; returns its key."""
    if not jname:
        return ""
    jt = trains[f"{jname}_s{js}"]
    spec["uav_jammer"] = jt.address
    return jt.key


def expected_seeds(m: Matrix, policy: str, row: str) -> list[int]:
    """The seeds a (policy, row) cell has: the policy's, or for a committed policy the row's jammer's (else [1])."""
    p = m.policies[policy]
    if p.trainer != "committed":
        return p.seeds
    j = m.rows[row].settings.get("uav_jammer")
    return m.policies[j].seeds if j else [1]


def as_dict(t: Task) -> dict[str, Any]:
    return dataclasses.asdict(t)


def describe(m: Matrix, done: Sequence[str]) -> str:
    """A few lines: how many trainings and evaluations, how many are missing."""
    done_set = set(done)
    n_train = sum(t.kind == "train" for t in m.tasks)
    n_eval = len(m.tasks) - n_train
    miss_train = sum(t.kind == "train" and t.key not in done_set for t in m.tasks)
    miss_eval = sum(t.kind == "eval" and t.key not in done_set for t in m.tasks)
    return (f"matrix {m.name} ({m.source.name}), code version {m.code}: {len(m.policies)} policies, "
            f"{n_train} trainings ({miss_train} missing), {n_eval} evaluations ({miss_eval} missing)")
