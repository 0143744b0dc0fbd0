"""Train the intelligent UAV jammer with D3QN against a frozen typical UAV (paper Sections IV-C, IV-D, VI-C).

  python -m uavjam_rl.train_jammer --recipe jammer --uav-policy none_d100 --power 3.333e-4 --seed 1 \
      --out training/runs/j1_s1                      # J1 (make train-jammer J=1 SEED=1)
  python -m uavjam_rl.train_jammer --uav-policy pilot --total-steps 20000 --hidden 64 32 --out /tmp/j

CleanRL-style single file, the companion of uavjam_rl.train: one dataclass of arguments (every field
is a flag with its help text), a named recipe (RECIPES; explicit flags override it), a seeding block,
the set-up, the loop, logging, a separate greedy validation, and the artefacts. The learner is
uavjam_rl.d3qn's (Agent, ReplayBuffer, NStepCollector): the network is the paper's jammer D3QN, two
hidden layers (256, 128), each Linear -> BatchNorm1d -> ReLU, and a dueling head; batch-norm in eval
mode when acting and for targets, train mode in the gradient step (QNetwork.forward_bn).

The world: uavjam_rl.jammer_env.UavJammerVectorEnv. The typical UAV is a frozen committed policy header
(`--uav-policy`, e.g. none_d100 = pi^V_1; "pilot": the world's scripted pilot) flown by libuavjam's
fixed-point C path inside the world; the jammer sees libuavjam's `jammer` layout (164 features), acts
in Discrete(37) and is rewarded per the scenario's `uav_jammer` block.

What follows the frozen policy (read from training/policies/<name>/provenance.json where it exists):
  * the typical UAV's deadline (`--deadline`, default its training deadline world_config.deadline_s:
    100 s for the v1 policies, else the scenario's time.deadline_s) and feature layout;
  * the jammer's deadline (`--jammer-deadline`, default the horizon, time.horizon_factor x deadline:
    150 s against a 100 s policy, which is the scenario's uav_jammer.deadline_s, 300 s against 200 s);
  * the scenario (`--scenario`, default the committed file the policy was trained in,
    uavjam_rl.scenario.policy_scenario). A version 1 file has no uav_jammer block; its successor
    scenario_default.json differs from it only in the deadline (overridden above), the goal-reward
    rule (the typical UAV's reward, unused here) and that block, so it is used instead.

Validation: `--eval-episodes` greedy jammer episodes 0..N-1 of world seed 2_000_000 + seed (one slot
per episode, so the list is fixed), every `--eval-every` env steps and at the end. Recorded: the
jammer's mean return (and its SINR and closing parts, the mean minimum distance, landing, collision
and no-fly rates) and the typical UAV's SR, DR, TR, CR under that attack (info["final_info"]).
policy_best.pt is the checkpoint of the highest validation jammer return (the jammer's objective;
SR and DR of that validation are recorded beside it in provenance.json).

Seeds: training world seed 1_000_000 + seed, validation 2_000_000 + seed (uavjam_rl.provenance);
torch, numpy, replay sampling and exploration are seeded by --seed, torch runs on --threads (1),
so a run is reproducible on one machine.

Outputs in --out: progress.csv, validation.csv, curves.png, policy.pt (final online net, state dict),
policy_best.pt, provenance.json (command, args, seeds, scenario sha256, the frozen UAV policy with
its header and policy sha256, world config, env steps, updates, wall time, best).
Export: `python -m uavjam_rl.export --policy <out>/policy_best.pt --name NAME --out NAME.h --blob NAME.ujpb`
(calibration on jammer observations; the blob flies in World.set_jammer_policy_blob).
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import math
import sys
import time
from collections import deque
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import torch
from tqdm import tqdm

from uavjam_rl import provenance as prov
from uavjam_rl.d3qn import LOSSES, Agent, AgentConfig, NStepCollector, ReplayBuffer, greedy_actions
from uavjam_rl.jammer_env import PILOT, UavJammerVectorEnv, jammer_config
from uavjam_rl.metrics import data_ratio
from uavjam_rl.scenario import V1_SCENARIO, ScenarioError, load_scenario, policy_scenario
from uavjam_rl.train import Recipe, _jsonable, epsilon_at, seed_everything
from uavjam_rl.world import DEFAULT_SCENARIO, REPO_ROOT, Layout, WorldConfig, policy_info, policy_names

UNSET = float("nan")  # a field resolved from the frozen policy or the scenario (parse_args)
POLICIES_DIR = REPO_ROOT / "training" / "policies"
HEADERS_DIR = REPO_ROOT / "libuavjam" / "policies"


def _opt(default: Any, help: str) -> Any:
    """A field of Args with its --help text."""
    return dataclasses.field(default=default, metadata={"help": help})


@dataclasses.dataclass
class Args:
    # run
    out: str = _opt("training/runs/jammer", "output directory (progress.csv, policy.pt, provenance.json, ...)")
    seed: int = _opt(1, "run seed: torch, numpy, replay sampling, exploration; training world seed "
                        "1_000_000 + seed, validation 2_000_000 + seed")
    recipe: str = _opt("", "named recipe (see below); explicit flags still override it")
    total_steps: int = _opt(200_000, "jammer env steps (transitions) to train, over all envs")
    max_wall_s: float = _opt(0.0, "stop early after this wall time in s (0: no limit)")
    threads: int = _opt(1, "torch threads")
    # world
    uav_policy: str = _opt("none_d100", "the frozen typical UAV: a committed policy header compiled into the world "
                                        "(libuavjam/policies/<name>.h), or 'pilot' (the scripted pilot)")
    power: float = _opt(UNSET, "the jammer's transmit power in W (default: the scenario's first "
                               "jammers.uav_jammer_powers_w, 1e-3/3 W; the paper's J3/J4 use 1e-4)")
    deadline: float = _opt(UNSET, "the typical UAV's deadline in s (default: the frozen policy's training "
                                  "deadline from its provenance, else the scenario's time.deadline_s)")
    jammer_deadline: float = _opt(UNSET, "the jammer's deadline in s (default: the horizon, "
                                         "time.horizon_factor x --deadline: 150 s for 100 s, 300 s for 200 s)")
    scenario: str = _opt("", "scenario JSON (default: the frozen policy's training scenario, a version 1 file "
                             "replaced by scenario_default.json; 'pilot': scenario_default.json)")
    lib: str = _opt("", "libujworld.so (empty: uavjam_rl.world's default)")
    n_envs: int = _opt(64, "episodes run side by side in the vector env")
    # agent (paper Section VI where given)
    hidden: tuple[int, ...] = _opt((256, 128), "hidden layer widths (paper: the jammer's DNN is (256, 128))")
    lr: float = _opt(3e-4, "Adam learning rate (paper)")
    weight_decay: float = _opt(1e-4, "Adam weight decay (paper: regularisation 1e-4)")
    batch_size: int = _opt(256, "transitions per gradient update (paper)")
    gamma: float = _opt(0.99, "discount factor (not given by the paper)")
    reward_scale: float = _opt(1.0, "rewards are multiplied by this before they are stored")
    loss: str = _opt("huber", "TD loss: " + " | ".join(LOSSES))
    grad_clip: float = _opt(10.0, "gradient norm clip")
    target_sync: int = _opt(1000, "gradient updates between hard target syncs")
    buffer_capacity: int = _opt(1_000_000, "replay buffer size (paper; clipped to total_steps)")
    n_step: int = _opt(1, "n-step returns")
    # schedule
    eps_start: float = _opt(0.5, "epsilon at the start (paper)")
    eps_end: float = _opt(0.1, "epsilon after the decay (paper)")
    eps_decay_steps: int = _opt(0, "env steps of the linear epsilon decay (0: half of total_steps)")
    replay_ratio: float = _opt(0.125, "gradient updates per env step")
    learning_starts: int = _opt(10_000, "env steps before the first update")
    # logging
    log_every: int = _opt(10_000, "env steps between progress.csv rows")
    eval_every: int = _opt(50_000, "env steps between validations (0: only at the end)")
    eval_episodes: int = _opt(256, "greedy validation episodes (one world slot each)")
    progress: bool = _opt(True, "progress bar on stderr (--no-progress: off)")


# The schedule of the typical UAV's v1 policies (uavjam_rl.train's ground-d100), kept for the jammer: the
# paper gives the network, optimiser, batch, exploration and memory but no step count or target period.
# Chosen here, not tuned: 1M env steps, reward scale 0.1 (jammer returns span about -1000..+300), n-step 3,
# target sync 2000, replay ratio 0.0625, epsilon 0.5 -> 0.1 over 400k, validation of 500 episodes every 50k.
RECIPES: dict[str, Recipe] = {
    "jammer": Recipe("the intelligent jammers J1-J4 (make train-jammer): paper network, optimiser, batch, epsilon "
                     "0.5 -> 0.1 and memory; step count and the rest as the typical UAV's v1 schedule",
                     {"total_steps": 1_000_000, "reward_scale": 0.1, "n_step": 3, "target_sync": 2000,
                      "replay_ratio": 0.0625, "eps_decay_steps": 400_000, "eval_every": 50_000,
                      "eval_episodes": 500}),
}


def _recipe_epilog() -> str:
    lines = ["recipes (--recipe NAME sets these defaults; explicit flags override them):"]
    for name, r in RECIPES.items():
        vals = " ".join(f"--{k.replace('_', '-')} {v}" for k, v in r.values.items())
        lines.append(f"  {name}: {r.what}\n      {vals}")
    return "\n".join(lines)


def _parser(defaults: dict[str, Any]) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m uavjam_rl.train_jammer", description=__doc__.splitlines()[0],
                                epilog=_recipe_epilog(), formatter_class=argparse.RawDescriptionHelpFormatter)
    for f in dataclasses.fields(Args):
        flag, default = "--" + f.name.replace("_", "-"), defaults[f.name]
        unset = isinstance(default, float) and math.isnan(default)
        help_ = f.metadata["help"] if unset else f"{f.metadata['help']} (default: %(default)s)"
        if isinstance(f.default, bool):
            p.add_argument(flag, action=argparse.BooleanOptionalAction, default=default, help=f.metadata["help"])
        elif isinstance(f.default, tuple):
            p.add_argument(flag, type=int, nargs="+", default=list(default), help=help_)
        elif f.name == "recipe":
            p.add_argument(flag, choices=[""] + list(RECIPES), default=default, help=help_)
        else:
            p.add_argument(flag, type=type(f.default), default=default, help=help_)
    return p


# ---------------------------------------------------------------- the frozen typical UAV and the world
@dataclasses.dataclass(frozen=True)
class FrozenUav:
    """The typical UAV the jammer trains against: a committed header (or the pilot) and what its provenance says."""

    name: str
    kind: str | None              # header kind (q16, ...); None for the pilot
    policy_sha256: str | None     # source sha256 the header records (the policy.pt it was exported from)
    header_sha256: str | None     # sha256 of libuavjam/policies/<name>.h, where the file is here
    provenance: str | None        # training/policies/<name>/provenance.json, repo-relative, where it exists
    deadline_s: float | None      # its training deadline (provenance world_config.deadline_s)
    layout: str                   # its feature layout (provenance feature_layout.name; base by default)
    scenario: Path | None         # the committed scenario it was trained in (policy_scenario), if found


def frozen_uav(name: str, lib: str | None) -> FrozenUav:
    """Resolve --uav-policy. ValueError naming the problem for a header the world does not have."""
    if name == PILOT:
        return FrozenUav(PILOT, None, None, None, None, None, Layout.BASE.value, None)
    have = policy_names(lib)
    if name not in have:
        raise ValueError(f"--uav-policy {name!r}: no committed policy header libuavjam/policies/{name}.h in the "
                         f"world library (it has: {', '.join(have) or 'none'}, or 'pilot'); export the policy "
                         f"(make export) and rebuild the world (make world-release)")
    kind, src = policy_info(name, lib)
    hdr = HEADERS_DIR / f"{name}.h"
    pj = POLICIES_DIR / name / "provenance.json"
    meta = json.loads(pj.read_text()) if pj.is_file() else {}
    wc = meta.get("world_config") or {}
    scen: Path | None = None
    if meta:
        try:
            scen = policy_scenario(meta)
        except LookupError as e:
            print(f"note: {name}: {e}", file=sys.stderr)
    return FrozenUav(name, kind, src or None, prov.sha256_file(hdr) if hdr.is_file() else None,
                     str(pj.relative_to(REPO_ROOT)) if pj.is_file() else None,
                     float(wc["deadline_s"]) if wc.get("deadline_s") is not None else None,
                     str((meta.get("feature_layout") or {}).get("name") or Layout.BASE.value), scen)


def jammer_scenario(a: Args, uav: FrozenUav) -> Path:
    """--scenario, else the frozen policy's (its version 1 file -> scenario_default.json), else the default."""
    if a.scenario:
        return Path(a.scenario)
    if uav.scenario is None:
        if uav.provenance is not None:
            raise ValueError(f"--uav-policy {uav.name}: its training scenario (in {uav.provenance}) is not a committed "
                             f"file; pass --scenario")
        return DEFAULT_SCENARIO
    if uav.scenario.resolve() == V1_SCENARIO.resolve():
        return DEFAULT_SCENARIO
    return uav.scenario


def resolve(a: Args, uav: FrozenUav) -> Args:
    """Fill scenario, power, deadline and jammer deadline; ValueError for values out of range."""
    scen_path = jammer_scenario(a, uav)
    try:
        scn = load_scenario(scen_path, a.lib or None)
    except ScenarioError as e:
        raise ValueError(f"--scenario {scen_path}: {e}") from None
    if scn.uav_jammer is None:
        raise ValueError(f"scenario {scen_path} has no uav_jammer block (a version 1 file): no jammer agent in it")
    power = scn.jammers.uav_jammer_powers_w[0] if math.isnan(a.power) else a.power
    deadline = a.deadline if not math.isnan(a.deadline) else (uav.deadline_s or scn.time.deadline_s)
    jdl = scn.time.horizon_factor * deadline if math.isnan(a.jammer_deadline) else a.jammer_deadline
    for flag, v in (("--power", power), ("--deadline", deadline), ("--jammer-deadline", jdl)):
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"{flag} must be a positive finite number, got {v!r}")
    return dataclasses.replace(a, scenario=str(scen_path), power=float(power), deadline=float(deadline),
                               jammer_deadline=float(jdl))


def parse_args(argv: Sequence[str] | None = None) -> tuple[Args, FrozenUav]:
    """Every Args field is a --flag (underscores as dashes); --recipe sets defaults first. Returns the
    resolved Args (no field left unset) and the frozen UAV; bad input ends with a parser error naming it."""
    base = {f.name: f.default for f in dataclasses.fields(Args)}
    pre = argparse.ArgumentParser(add_help=False)
    pre.add_argument("--recipe", default="")
    known, _ = pre.parse_known_args(argv)
    p = _parser(base)
    if known.recipe:
        if known.recipe not in RECIPES:
            p.error(f"--recipe must be one of {', '.join(RECIPES)}, got {known.recipe!r}")
        p = _parser({**base, **RECIPES[known.recipe].values})
    ns = p.parse_args(argv)
    a = Args(**{k: (tuple(v) if isinstance(v, list) else v) for k, v in vars(ns).items()})
    checks = [(a.loss in LOSSES, f"--loss must be one of {LOSSES}"),
              (a.n_envs >= 1 and a.total_steps >= 1 and a.eval_episodes >= 1,
               "--n-envs, --total-steps and --eval-episodes must be >= 1"),
              (len(a.hidden) >= 1 and min(a.hidden) > 0, "--hidden sizes must be positive"),
              (math.isnan(a.power) or (math.isfinite(a.power) and a.power > 0),
               f"--power must be a positive number of W, got {a.power!r}")]
    for ok, msg in checks:
        if not ok:
            p.error(msg)
    try:
        uav = frozen_uav(a.uav_policy, a.lib or None)
        return resolve(a, uav), uav
    except ValueError as e:
        p.error(str(e))
        raise  # unreachable: p.error exits


def world_config(a: Args, uav: FrozenUav) -> WorldConfig:
    """The jammer-agent world (jammer_config) at the resolved power and deadlines, the UAV policy's layout."""
    return jammer_config(a.scenario, a.lib or None, power_w=a.power, deadline_s=a.deadline,
                         jammer_deadline_s=a.jammer_deadline, layout=Layout(uav.layout))


def agent_config(a: Args) -> AgentConfig:
    return AgentConfig(algo="d3qn", hidden=a.hidden, lr=a.lr, weight_decay=a.weight_decay, batch_size=a.batch_size,
                       gamma=a.gamma, loss=a.loss, grad_clip=a.grad_clip, target_sync=a.target_sync,
                       buffer_capacity=min(a.buffer_capacity, a.total_steps), n_step=a.n_step)


@dataclasses.dataclass
class Setup:
    """What a run trains with: the training and validation envs, the agent, the buffer, RNG and seeds."""

    wcfg: WorldConfig
    env: UavJammerVectorEnv
    valid_env: UavJammerVectorEnv
    acfg: AgentConfig
    agent: Agent
    rb: ReplayBuffer
    nstep: NStepCollector
    rng: np.random.Generator
    train_seed: int
    valid_seed: int


def build(a: Args, uav: FrozenUav, rng: np.random.Generator) -> Setup:
    wcfg = world_config(a, uav)
    lib = a.lib or None
    env = UavJammerVectorEnv(a.n_envs, uav.name, wcfg, a.scenario, lib)
    valid_env = UavJammerVectorEnv(a.eval_episodes, uav.name, wcfg, a.scenario, lib)
    obs_size, n_actions = env.single_observation_space.shape[0], int(env.single_action_space.n)
    acfg = agent_config(a)
    agent = Agent(obs_size, n_actions, acfg)
    rb = ReplayBuffer(acfg.buffer_capacity, obs_size, seed=a.seed)
    nstep = NStepCollector(a.n_step, env.num_envs, obs_size, a.gamma)
    su = Setup(wcfg, env, valid_env, acfg, agent, rb, nstep, rng, prov.TRAIN_SEED_BASE + a.seed,
               prov.VALID_SEED_BASE + a.seed)
    print(f"train_jammer: D3QN {list(a.hidden)} against {uav.name} (deadline {a.deadline:g} s), jammer "
          f"{a.power:.4g} W (deadline {a.jammer_deadline:g} s), {obs_size} features, {n_actions} actions, {a.n_envs} "
          f"envs, world seed {su.train_seed}, {a.total_steps} env steps{f' (recipe {a.recipe})' if a.recipe else ''}",
          file=sys.stderr)
    return su


# ---------------------------------------------------------------- logging
EPISODE_KEYS = ("jammer_return", "sinr_return", "closing_return", "min_dist_m")
PROGRESS_FIELDS = ["env_steps", "updates", "episodes", "jammer_return", "sinr_return", "closing_return",
                   "min_dist_m", "landed", "uav_sr", "uav_dr", "loss", "q_mean", "epsilon", "wall_s",
                   "env_steps_per_s", "updates_per_s"]
VALIDATION_FIELDS = ["env_steps", "updates", "wall_s", "episodes", "jammer_return", "sinr_return", "closing_return",
                     "min_dist_m", "landed", "jammer_collided", "jammer_nfz", "uav_sr", "uav_dr", "uav_tr", "uav_cr",
                     "uav_data_all"]


class CsvLog:
    """One CSV file, flushed per row; the rows are kept for the curves."""

    def __init__(self, path: Path, fields: list[str]) -> None:
        self._f = open(path, "w", newline="")
        self._w = csv.DictWriter(self._f, fieldnames=fields)
        self._w.writeheader()
        self.rows: list[dict[str, Any]] = []

    def write(self, row: dict[str, Any]) -> None:
        self._w.writerow(row)
        self._f.flush()
        self.rows.append(row)

    def close(self) -> None:
        self._f.close()


def _r(v: Any) -> Any:
    """A CSV cell: floats rounded to 5 digits, NaN as empty."""
    if isinstance(v, (float, np.floating)):
        return "" if math.isnan(float(v)) else round(float(v), 5)
    return v


def episode_outcomes(info: dict[str, Any]) -> list[dict[str, float]]:
    """The outcomes of the episodes that ended in this step (from info["final_info"])."""
    if "final_info" not in info:
        return []
    fi = info["final_info"]
    out = []
    for i in np.flatnonzero(info["_final_info"]):
        e = {k: float(fi[k][i]) for k in EPISODE_KEYS}
        e.update(landed=float(fi["landed"][i]), jammer_collided=float(fi["jammer_collisions"][i] > 0),
                 jammer_nfz=float(fi["jammer_nfz"][i] > 0), success=float(fi["success"][i]),
                 on_time=float(fi["on_time"][i]), collided=float(fi["collided"][i]),
                 ratio=float(data_ratio(fi["collected"][i], fi["total"][i])), slot=int(i))
        out.append(e)
    return out


def summary(eps: Sequence[dict[str, float]]) -> dict[str, float]:
    """Means over episodes: the jammer's outcome and the typical UAV's SR, DR (over successes), TR, CR."""
    def mean(k: str, rows: Sequence[dict[str, float]] = eps) -> float:
        return float(np.mean([e[k] for e in rows])) if rows else math.nan
    succ = [e for e in eps if e["success"]]
    return {**{k: mean(k) for k in EPISODE_KEYS}, "landed": mean("landed"), "jammer_collided": mean("jammer_collided"),
            "jammer_nfz": mean("jammer_nfz"), "uav_sr": mean("success"), "uav_dr": mean("ratio", succ),
            "uav_tr": mean("on_time"), "uav_cr": mean("collided"), "uav_data_all": mean("ratio")}


# ---------------------------------------------------------------- validation
def validation_episodes(net: torch.nn.Module, env: UavJammerVectorEnv, seed: int) -> list[dict[str, float]]:
    """Episodes 0..n-1 of `seed` (n = env.num_envs, one per slot) under the greedy jammer (batch-norm eval)."""
    obs, _ = env.reset(seed=seed)
    got: dict[int, dict[str, float]] = {}
    while len(got) < env.num_envs:
        obs, _, _, _, info = env.step(greedy_actions(net, obs))
        for e in episode_outcomes(info):
            got.setdefault(int(e["slot"]), e)  # slot i's first episode is episode i of the seed
    return [got[i] for i in range(env.num_envs)]


def validate(a: Args, su: Setup, log: CsvLog, best: dict[str, Any], out: Path, step: int, t_start: float
             ) -> dict[str, Any]:
    """Greedy validation; a higher jammer return than the best so far saves policy_best.pt."""
    s = summary(validation_episodes(su.agent.q, su.valid_env, su.valid_seed))
    row = {"env_steps": step, "updates": su.agent.updates, "wall_s": round(time.time() - t_start, 2),
           "episodes": a.eval_episodes, **{k: _r(v) for k, v in s.items()}}
    log.write(row)
    if s["jammer_return"] > best["jammer_return"]:
        best.update(jammer_return=s["jammer_return"], uav_sr=s["uav_sr"], uav_dr=s["uav_dr"], env_steps=step,
                    updates=su.agent.updates)
        torch.save(su.agent.q.state_dict(), out / "policy_best.pt")
    return row


def _valid_text(r: dict[str, Any]) -> str:
    pc = lambda v: "-" if v == "" else f"{100 * v:.1f}%"  # noqa: E731
    return (f"jammer return {r['jammer_return']} (SINR {r['sinr_return']}, closing {r['closing_return']}), "
            f"UAV SR {pc(r['uav_sr'])} DR {pc(r['uav_dr'])} TR {pc(r['uav_tr'])} CR {pc(r['uav_cr'])}")


# ---------------------------------------------------------------- loop
def progress_row(step: int, updates: int, episodes: int, recent: deque[dict[str, float]], losses: list[float],
                 qs: list[float], eps: float, now: float, t_start: float, last: tuple[float, int, int]
                 ) -> dict[str, Any]:
    """One progress.csv row: means over the last 100 training episodes and the updates since the last row."""
    s = summary(list(recent))
    dt = max(now - last[0], 1e-9)
    row = {"env_steps": step, "updates": updates, "episodes": episodes,
           **{k: s[k] for k in ("jammer_return", "sinr_return", "closing_return", "min_dist_m", "landed",
                                "uav_sr", "uav_dr")},
           "loss": float(np.mean(losses)) if losses else math.nan, "q_mean": float(np.mean(qs)) if qs else math.nan,
           "epsilon": eps, "wall_s": round(now - t_start, 2), "env_steps_per_s": round((step - last[1]) / dt, 1),
           "updates_per_s": round((updates - last[2]) / dt, 1)}
    return {k: _r(v) for k, v in row.items()}


def train_loop(a: Args, su: Setup, logs: tuple[CsvLog, CsvLog], best: dict[str, Any], out: Path, t_start: float
               ) -> tuple[int, int, str]:
    """Act (epsilon-greedy), step, store, update, log and validate until total_steps (or max_wall_s).

    Returns (env steps, training episodes ended, stop reason)."""
    prog, valid = logs
    env, agent = su.env, su.agent
    recent: deque[dict[str, float]] = deque(maxlen=100)
    losses: list[float] = []
    qs: list[float] = []
    obs, _ = env.reset(seed=su.train_seed)
    step, episodes, credit = 0, 0, 0.0
    next_log, next_eval = a.log_every, (a.eval_every or math.inf)
    last = (time.time(), 0, 0)
    stop = "total_steps"
    bar = tqdm(total=a.total_steps, unit="step", unit_scale=True, disable=not a.progress, file=sys.stderr,
               mininterval=2.0, smoothing=0.05)
    while step < a.total_steps:
        eps = epsilon_at(step, a)
        actions = agent.act(obs, eps, su.rng)
        next_obs, rewards, term, trunc, info = env.step(actions)
        real_next = info["final_obs"] if "final_obs" in info else next_obs
        tr = su.nstep.push(obs, actions, rewards * a.reward_scale, real_next, term | trunc)
        if tr[0].shape[0]:
            su.rb.add(*tr)
        obs = next_obs
        step += env.num_envs
        bar.update(env.num_envs)
        ended = episode_outcomes(info)
        recent.extend(ended)
        episodes += len(ended)
        if step >= a.learning_starts:
            credit += a.replay_ratio * env.num_envs
            while credit >= 1.0:
                loss, qm = agent.update(su.rb.sample(su.acfg.batch_size))
                losses.append(loss)
                qs.append(qm)
                credit -= 1.0
        if step >= next_log or step >= a.total_steps:
            next_log += a.log_every
            now = time.time()
            row = progress_row(step, agent.updates, episodes, recent, losses, qs, eps, now, t_start, last)
            prog.write(row)
            losses.clear()
            qs.clear()
            last = (now, step, agent.updates)
            bar.set_postfix_str(f"jret {row['jammer_return']} UAV SR {row['uav_sr']} eps {eps:.2f} "
                                f"upd {agent.updates}", refresh=False)
        if step >= next_eval and step < a.total_steps:  # the end has its own validation
            next_eval += a.eval_every
            tqdm.write(f"[valid {step}] {_valid_text(validate(a, su, valid, best, out, step, t_start))}",
                       file=sys.stderr)
        if a.max_wall_s > 0 and time.time() - t_start >= a.max_wall_s:
            stop = "max_wall_s"
            break
    bar.close()
    return step, episodes, stop


# ---------------------------------------------------------------- artefacts
def plot_curves(out: Path, progress: list[dict[str, Any]], valid: list[dict[str, Any]]) -> None:
    """curves.png: jammer return, the typical UAV's SR / DR, distance, loss, epsilon (train and validation)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    col = lambda rows, k: np.array([np.nan if r[k] in ("", None) else float(r[k]) for r in rows])  # noqa: E731
    x = col(progress, "env_steps") / 1e3
    xv = col(valid, "env_steps") / 1e3 if valid else np.array([])
    panels = [("jammer return (mean, last 100 ep.)", "jammer_return", "jammer_return", 1),
              ("typical UAV SR (%)", "uav_sr", "uav_sr", 100), ("typical UAV DR (%)", "uav_dr", "uav_dr", 100),
              ("min distance jammer-UAV (m)", "min_dist_m", "min_dist_m", 1), ("TD loss", "loss", None, 1),
              ("epsilon", "epsilon", None, 1)]
    fig, ax = plt.subplots(2, 3, figsize=(14, 7.5))
    for a_, (title, kt, kv, s) in zip(ax.ravel(), panels):
        if progress:
            a_.plot(x, col(progress, kt) * s, label="train")
        if kv and valid:
            a_.plot(xv, col(valid, kv) * s, "o--", label="valid")
        a_.set_title(title)
        a_.set_xlabel("env steps (k)")
        a_.grid(alpha=0.3)
        a_.legend(fontsize=8)
    fig.suptitle(str(out))
    fig.tight_layout()
    fig.savefig(out / "curves.png", dpi=90)
    plt.close(fig)


def uav_record(uav: FrozenUav) -> dict[str, Any]:
    return {"name": uav.name, "kind": uav.kind, "policy_sha256": uav.policy_sha256,
            "header": f"libuavjam/policies/{uav.name}.h" if uav.header_sha256 else None,
            "header_sha256": uav.header_sha256, "provenance": uav.provenance, "deadline_s": uav.deadline_s,
            "layout": uav.layout,
            "scenario": prov.scenario_record(uav.scenario) if uav.scenario is not None else None}


def provenance_record(a: Args, uav: FrozenUav, su: Setup, argv: Sequence[str] | None, static: dict[str, Any],
                      step: int, episodes: int, stop: str, wall: float, best: dict[str, Any],
                      final: dict[str, Any], out: Path) -> dict[str, Any]:
    return {
        "command": prov.command("uavjam_rl.train_jammer", list(sys.argv[1:] if argv is None else argv)),
        "args": _jsonable(dataclasses.asdict(a)),
        "recipe": ({"name": a.recipe, "what": RECIPES[a.recipe].what, "values": RECIPES[a.recipe].values}
                   if a.recipe else None),
        "agent_config": _jsonable(dataclasses.asdict(su.acfg)),
        "world_config": _jsonable(vars(su.wcfg)),
        "frozen_uav": uav_record(uav),
        "seed": a.seed,
        "seeds": {"train_world_seed": su.train_seed, "valid_world_seed": su.valid_seed,
                  "convention": "training >= 1_000_000 + seed, validation 2_000_000 + seed, "
                                "evaluation < 1_000_000 (default 1000)"},
        **static,
        "git_at_end": prov.git_record(),
        "obs_size": su.agent.q.obs_size, "n_actions": su.agent.q.n_actions, "network": su.agent.q.arch(),
        "env_steps": step, "updates": su.agent.updates, "episodes": episodes, "wall_s": round(wall, 1),
        "stop_reason": stop,
        "policy": {"file": "policy.pt", "sha256": prov.sha256_file(out / "policy.pt"),
                   "what": "online net at the end of training"},
        "policy_best": {"file": "policy_best.pt", "sha256": prov.sha256_file(out / "policy_best.pt"),
                        "what": f"highest validation jammer return (mean over {a.eval_episodes} greedy episodes of "
                                f"seed {su.valid_seed}); uav_sr, uav_dr: the typical UAV's SR and DR in that "
                                f"validation", **_jsonable(best)},
        "final_validation": final,
    }


def main(argv: Sequence[str] | None = None) -> int:
    a, uav = parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    t_start = time.time()
    rng = seed_everything(a)
    su = build(a, uav, rng)
    static = {"scenario": prov.scenario_record(a.scenario), "feature_layout": prov.layout_record("jammer", a.lib or None),
              "uav_feature_layout": prov.layout_record(uav.layout, a.lib or None), "git": prov.git_record(),
              "software": prov.software_record()}
    logs = (CsvLog(out / "progress.csv", PROGRESS_FIELDS), CsvLog(out / "validation.csv", VALIDATION_FIELDS))
    best: dict[str, Any] = {"jammer_return": -math.inf, "uav_sr": None, "uav_dr": None, "env_steps": None,
                            "updates": None}
    step, episodes, stop = train_loop(a, su, logs, best, out, t_start)
    final = validate(a, su, logs[1], best, out, step, t_start)
    print(f"[valid final {step}] {_valid_text(final)}", file=sys.stderr)
    torch.save(su.agent.q.state_dict(), out / "policy.pt")
    for log in logs:
        log.close()
    wall = time.time() - t_start
    record = provenance_record(a, uav, su, argv, static, step, episodes, stop, wall, best, final, out)
    (out / "provenance.json").write_text(json.dumps(prov.portable(_jsonable(record)), indent=2))
    plot_curves(out, logs[0].rows, logs[1].rows)
    su.env.close()
    su.valid_env.close()
    print(f"done: {step} env steps, {su.agent.updates} updates, {episodes} episodes, {wall:.0f} s; wrote {out}",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
