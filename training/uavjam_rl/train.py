"""Train the typical UAV's policy with D3QN (or DDQN / DQN) on the batched world.

  python -m uavjam_rl.train --recipe ground-d100 --defence none|vj|hst --seed 1 --out training/runs/<name>
  python -m uavjam_rl.train --defence hst --total-steps N [--algo d3qn|ddqn|dqn] [--vj-pos X Y] \
      [--vj-power W] [--vj-on MIN MAX] [--no-vj-equal-energy] [--hst-threshold 3.9] [--gamma ...] [--target-sync ...] [--replay-ratio ...] ...
  python -m uavjam_rl.train --recipe ijdef --uav-jammer training/runs/j1_s1/j1.ujpb [--jammer-always-sensed] \
      --seed 1 --out training/runs/vd1_s1          # pi^Vd: the defence against a frozen intelligent jammer

CleanRL-style single file: one dataclass of arguments (every field is a flag with its help
text), named recipes (RECIPES: the defaults that made the committed policies; `--help` lists
them, explicit flags override them, provenance.json records the recipe), a seeding block, the
set-up, the loop, logging, and the artefacts. Deadline, VJ power and HST threshold default to
the scenario's (read with the world's loader, uavjam_rl.scenario). Evaluation on the test seeds is separate
(uavjam_rl.evaluate); during training a greedy validation on its own seed gives the curves
and picks the best checkpoint.

Loop: `n_envs` episodes run in one UavJamVectorEnv (SAME_STEP autoreset). Each vector
step: epsilon-greedy actions from the online net (batch-norm eval), step, store
(obs, action, reward, final obs, done) for every slot, then `replay_ratio * n_envs`
gradient updates (fraction carried over) once `learning_starts` env steps are in the
buffer. done = terminated (arrival) or truncated (horizon): the observation holds the time
left (negative after the deadline, and the horizon is a fixed 1.5 x deadline), so the
horizon is part of the state and the episode's end is a true terminal.

Defence against the intelligent UAV jammer (paper Sections V, VI-C; `--defence ijdef`, recipe ijdef):
`--uav-jammer` names a trained jammer (a .ujpb blob from `python -m uavjam_rl.export --blob`, or a jammer
policy header compiled into the world), which flies FROZEN inside the world by libuavjam's forward pass in
training and in validation (uavjam_rl.defence: DefenceVectorEnv, evaluate_vs_jammer), at its training power
(`--uav-jammer-power`) and deadline (`--jammer-deadline`), both read from the jammer's provenance.json beside
the blob. `--defence ijdef` trains on the `ijdef` layout (base + the jammer's last 5 positions: sensed inside
the sensing radius, estimated by libuavjam's velocity filter outside = assumption-2;
`--jammer-always-sensed` = assumption-1) with the world's R^V_J (`--jammer-reward`, on by default with a
jammer: -alpha7 x (1 - d / d_b2) within d_b2 = reward.jammer_buffer_m of the jammer) and a loosened deadline
(`--deadline`, default the jammer's own, see its help). validation.csv gains the jammer's mean minimum
distance to the UAV, landing rate and SINR return; provenance.json a frozen_jammer section.
Without --uav-jammer nothing of this is used and a run is what it was.

Seeds: training episodes come from world seed 1_000_000 + seed, validation from
2_000_000 + seed; evaluation uses seeds below 1_000_000 (default 1000). See
uavjam_rl.provenance.

Outputs in --out: progress.csv (scalars every `log_every` env steps, over the last 100
training episodes), validation.csv, curves.png, checkpoint.pt (periodic: nets, optimiser,
counters; not the replay buffer), policy.pt (final online net, state dict only),
policy_best.pt (best validation score), provenance.json.
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import math
import os
import random
import sys
import time
from collections import deque
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np
import numpy.typing as npt
import torch
from tqdm import tqdm

from uavjam_rl import defence as dfn
from uavjam_rl import provenance as prov
from uavjam_rl.d3qn import ALGOS, LOSSES, Agent, AgentConfig, NStepCollector, ReplayBuffer
from uavjam_rl.env import UavJamVectorEnv
from uavjam_rl.evaluate import network_policy, run_episodes
from uavjam_rl.metrics import data_ratio, summarize
from uavjam_rl.scenario import V1_SCENARIO, load_scenario
from uavjam_rl.world import DEFAULT_SCENARIO, Layout, World, WorldConfig


def _opt(default: Any, help: str) -> Any:
    """A field of Args with its --help text."""
    return dataclasses.field(default=default, metadata={"help": help})


SCENARIO_VALUE = float("nan")  # a field left to the scenario file (resolved by parse_args)


@dataclasses.dataclass
class Args:
    # run
    out: str = _opt("training/runs/default", "output directory (progress.csv, policy.pt, provenance.json, ...)")
    seed: int = _opt(1, "run seed: torch, numpy, replay sampling; training world seed 1_000_000 + seed, "
                        "validation 2_000_000 + seed")
    recipe: str = _opt("", "named recipe: a set of defaults for a committed policy family (see below); "
                           "explicit flags still override it")
    total_steps: int = _opt(2_000_000, "env steps (transitions) to train, over all envs")
    max_wall_s: float = _opt(0.0, "stop early after this wall time in s (0: no limit)")
    threads: int = _opt(1, "torch threads (1 measured faster than 2 on 2 cores)")
    # world
    scenario: str = _opt(str(DEFAULT_SCENARIO), "scenario JSON of the world")
    lib: str = _opt("", "libujworld.so (empty: uavjam_rl.world's default)")
    defence: str = _opt("none", "none | vj (virtual jammer in training) | hst (higher SINR threshold in training) | "
                                "ijdef (pi^Vd, against the frozen --uav-jammer: layout ijdef, R^V_J, the loosened "
                                "deadline)")
    deadline: float = _opt(SCENARIO_VALUE, "mission deadline in s (default: the scenario's time.deadline_s; with "
                                           "--uav-jammer loosened, as the paper does without giving a value, to the "
                                           "jammer's own deadline --jammer-deadline, i.e. the horizon (1.5 x) of the "
                                           "policy it was trained against: 150 s for J1/J3, 300 s for J2/J4, so the "
                                           "mission ends when the jammer's does and the jammer attacks it only "
                                           "inside the time it was trained to fly)")
    layout: str = _opt("base", "feature layout of the observation: base | ijdef (base + the UAV jammer's last 5 "
                               "positions; needs --uav-jammer; --defence ijdef sets it)")
    vj_pos: tuple[float, float] = _opt((0.0, 0.0), "vj: the virtual jammer's position X Y in m")
    vj_power: float = _opt(SCENARIO_VALUE, "vj: the virtual jammer's power in W (default: the scenario's "
                                           "jammers.virtual_jammer.power_w)")
    vj_random: bool = _opt(False, "vj: the virtual jammer's position uniform in the area per episode")
    vj_on: tuple[float, float] = _opt((60.0, 60.0), "vj: the virtual jammer's on-time MIN MAX in s per 60 s, drawn "
                                                    "per episode uniform in [MIN, MAX] at a random phase (60 60: "
                                                    "always on, the paper's VJ)")
    vj_equal_energy: bool = _opt(True, "vj with --vj-on below 60: the virtual jammer transmits at --vj-power x 60 / "
                                       "on-time, the continuous VJ's energy, as the paper's periodic jammers are "
                                       "built from its continuous one (--no-vj-equal-energy: at --vj-power)")
    hst_threshold: float = _opt(SCENARIO_VALUE, "hst: the training SINR threshold (default: the scenario's "
                                                "channel.sinr_threshold_train_hst)")
    uav_jammer: str = _opt("", "the frozen intelligent UAV jammer, flown inside the world by libuavjam's forward "
                               "pass in training and validation: a policy blob (.ujpb, python -m uavjam_rl.export "
                               "--blob; its training provenance.json beside it is read) or the name of a jammer "
                               "policy header compiled into the world ('': no UAV jammer)")
    uav_jammer_power: float = _opt(SCENARIO_VALUE, "--uav-jammer: its transmit power in W (default: its training "
                                                   "power from its provenance, else the scenario's first "
                                                   "jammers.uav_jammer_powers_w)")
    jammer_deadline: float = _opt(SCENARIO_VALUE, "--uav-jammer: the jammer's own deadline in s, part of its "
                                                  "observation (default: its training deadline from its provenance, "
                                                  "else the scenario's uav_jammer.deadline_s)")
    jammer_reward: bool | None = _opt(None, "--uav-jammer: the typical UAV's jammer term R^V_J, -reward.alpha7_jammer "
                                            "x (1 - d / d_b2) a step within d_b2 = reward.jammer_buffer_m (15 m) of "
                                            "the jammer (default: on with --uav-jammer)")
    pursuer_every: int = _opt(0, "--uav-jammer: in every n-th env (and validation slot) the world's scripted pursuer "
                                 "flies instead of the trained jammer, at its power and deadline, so that the "
                                 "defence is not tuned to one jammer (0: never)")
    jammer_always_sensed: bool = _opt(False, "--uav-jammer: the typical UAV senses the jammer everywhere (the "
                                             "paper's assumption-1); default assumption-2: sensed within its sensing "
                                             "radius, estimated outside by libuavjam's velocity filter")
    n_envs: int = _opt(64, "episodes run side by side in the vector env")
    # agent (paper values where given)
    algo: str = _opt("d3qn", "d3qn | ddqn | dqn")
    hidden: tuple[int, ...] = _opt((256, 256, 128), "hidden layer widths")
    lr: float = _opt(3e-4, "Adam learning rate")
    weight_decay: float = _opt(1e-4, "Adam weight decay")
    batch_size: int = _opt(256, "transitions per gradient update")
    gamma: float = _opt(0.99, "discount factor")
    reward_scale: float = _opt(1.0, "rewards are multiplied by this before they are stored")
    late_penalty: float = _opt(0.0, "EXPERIMENTAL, training only: subtracted from the last reward of an episode "
                                    "that did not arrive by the deadline (not in the world)")
    loss: str = _opt("huber", "TD loss: " + " | ".join(LOSSES))
    grad_clip: float = _opt(10.0, "gradient norm clip")
    target_sync: int = _opt(1000, "gradient updates between hard target syncs")
    buffer_capacity: int = _opt(1_000_000, "replay buffer size (clipped to total_steps)")
    n_step: int = _opt(1, "n-step returns (paper: 1)")
    init_from: str = _opt("", "warm start: a policy file (state dict of the same network) whose weights start both "
                              "nets; a policy of fewer inputs is accepted when the run's layout extends its layout "
                              "(base -> ijdef: the new inputs start with zero weights)")
    # demonstrations (optional; off by default): DQfD's large-margin loss on a demonstrator's actions
    demo: str = _opt("", "demonstrator: '' (none) | pilot (the world's scripted pilot) | oracle | oracle-on-time "
                         "(the world's full-knowledge planner, uj_world_oracle_actions)")
    demo_act_steps: int = _opt(0, "demo: env steps at the start in which the demonstrator acts (epsilon-noised by "
                                  "--demo-eps) instead of the agent")
    demo_eps: float = _opt(0.1, "demo: probability of a uniform action in place of the demonstrator's while it acts")
    demo_weight: float = _opt(1.0, "demo: weight of the large-margin loss at the start")
    demo_anneal_steps: int = _opt(0, "demo: env steps over which the margin weight falls linearly to 0; after "
                                     "that the loss is the plain D3QN TD loss (required > 0 with --demo)")
    margin: float = _opt(0.8, "demo: margin of the large-margin loss (in reward units after --reward-scale)")
    # schedule
    eps_start: float = _opt(0.5, "epsilon at the start")
    eps_end: float = _opt(0.1, "epsilon after the decay")
    eps_decay_steps: int = _opt(0, "env steps of the linear epsilon decay (0: half of total_steps)")
    replay_ratio: float = _opt(0.125, "gradient updates per env step")
    learning_starts: int = _opt(10_000, "env steps before the first update")
    # logging
    log_every: int = _opt(10_000, "env steps between progress.csv rows")
    eval_every: int = _opt(100_000, "env steps between validations (0: only at the end)")
    eval_episodes: int = _opt(256, "greedy validation episodes")
    checkpoint_every: int = _opt(250_000, "env steps between checkpoint.pt writes (0: off)")
    progress: bool = _opt(True, "progress bar on stderr")
    stop_sr: float = _opt(0.0, "stop at the first validation with SR >= this and DR >= --stop-dr (0: off; "
                               "make bench-train uses 0.98)")
    stop_dr: float = _opt(0.0, "see --stop-sr")


@dataclasses.dataclass(frozen=True)
class Recipe:
    """Named defaults of Args for one family of runs (the committed policies, a paper figure)."""

    what: str
    values: dict[str, Any]


# The schedule of the v1 policies (training/policies/*_d100/provenance.json "args" records it), trained in
# scenario version 1 (scenario_v1_d100.json: deadline 100 s, goal reward on time only).
_COMMITTED = {"total_steps": 3_000_000, "max_wall_s": 1800.0, "eps_decay_steps": 400_000, "eval_every": 100_000,
              "reward_scale": 0.1, "n_step": 3, "target_sync": 2000, "replay_ratio": 0.0625}
# The v2 policies (none/vj/hst_d200): oracle demonstrations first, then D3QN alone. The world's full-knowledge
# planner (uj_world_oracle_actions, collect-all) flies the first 50k env steps (10% uniform actions) and labels
# every state of the first 250k (DAgger: the agent's own states too) for DQfD's large-margin loss, whose weight
# falls linearly from 1 to 0 by 250k env steps; the remaining 550k are the plain D3QN TD loss. gamma 0.995 (a
# 300-step horizon: at 0.99 a node 30 s away was worth less than the delay it adds to the goal reward, and pure
# D3QN runs dropped data, DR 73-80% at 600k env steps); exploration 0.1 -> 0.02 over 300k (the demonstrations
# explore). Probed on this machine (2 cores, shared): DR >= 99% from 150k env steps on; collisions fall once
# the margin loss is gone (CR 10% -> 4% between 400k and 450k env steps).
_GROUND = {"total_steps": 800_000, "max_wall_s": 0.0, "demo": "oracle", "demo_act_steps": 50_000,
           "demo_anneal_steps": 250_000, "demo_weight": 1.0, "margin": 0.8, "gamma": 0.995,
           "eps_start": 0.1, "eps_end": 0.02, "eps_decay_steps": 300_000, "reward_scale": 0.1, "n_step": 3,
           "target_sync": 2000, "replay_ratio": 0.0625, "eval_every": 50_000, "eval_episodes": 1000}
RECIPES: dict[str, Recipe] = {
    "ground": Recipe("the v2 no-defence / VJ / HST policies (none_d200, vj_d200, hst_d200; pick with --defence): "
                     "oracle demonstrations and the margin loss annealed to plain D3QN, 800k env steps, the "
                     "scenario's deadline (200 s)", dict(_GROUND)),
    "ground-d100": Recipe("the v1 no-defence / VJ / HST policies (none_d100, vj_d100, hst_d100): 30 min on one "
                          "core, in scenario v1 (deadline 100 s)", {**_COMMITTED, "scenario": str(V1_SCENARIO)}),
    "power-d100": Recipe("the committed Table V policies (none/hst x p18/p16): as ground-d100 in 20 min, with "
                         "--scenario firmware_sim/world/scenario_node_power_<p>.json",
                         {**_COMMITTED, "max_wall_s": 1200.0}),
    "ijdef": Recipe("the defence against an intelligent UAV jammer (pi^Vd_1..4, make train-defence; pass --uav-jammer): "
                    "ground's schedule (not tuned against a jammer) with --defence ijdef: the ijdef layout, R^V_J "
                    "and the loosened deadline", {**_GROUND, "defence": "ijdef"}),
    "fig9": Recipe("one Fig. 9 run (DQN / DDQN / D3QN, pick with --algo): the HST setting, 500k env steps, "
                   "scenario v1", {**_COMMITTED, "defence": "hst", "total_steps": 500_000, "max_wall_s": 0.0,
                                   "eval_every": 50_000, "scenario": str(V1_SCENARIO)}),
    # Table V in scenario v2: the ground recipe at another node power. Fig. 9 in scenario v2: fig9's schedule (plain
    # TD learning, no demonstrations: the figure compares the three learners, and the oracle's demonstrations and
    # margin loss would carry all three alike) in the default scenario (deadline 200 s, goal on arrival).
    "power": Recipe("the Table V policies in scenario v2 (none/hst x p18/p16 _d200): ground's schedule with "
                    "--scenario firmware_sim/world/scenario_node_power_<p>_d200.json", dict(_GROUND)),
    "fig9-d200": Recipe("one Fig. 9 run in scenario v2 (DQN / DDQN / D3QN, pick with --algo): fig9's schedule (no "
                        "demonstrations), the HST setting, 500k env steps, the default scenario (deadline 200 s)",
                        {**_COMMITTED, "defence": "hst", "total_steps": 500_000, "max_wall_s": 0.0,
                         "eval_every": 50_000}),
}


def recipe_epilog() -> str:
    lines = ["recipes (--recipe NAME sets these defaults; explicit flags override them):"]
    for name, r in RECIPES.items():
        vals = " ".join(f"--{k.replace('_', '-')} {v:g}" if isinstance(v, float) else f"--{k.replace('_', '-')} {v}"
                        for k, v in r.values.items())
        lines.append(f"  {name}: {r.what}\n      {vals}")
    return "\n".join(lines)


def _parser(defaults: dict[str, Any]) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m uavjam_rl.train", description=__doc__.splitlines()[0],
                                epilog=recipe_epilog(), formatter_class=argparse.RawDescriptionHelpFormatter)
    for f in dataclasses.fields(Args):
        flag = "--" + f.name.replace("_", "-")
        default = defaults[f.name]
        from_scenario = isinstance(default, float) and math.isnan(default)  # its help says where from
        help_ = f.metadata["help"] if from_scenario else f"{f.metadata['help']} (default: %(default)s)"
        if isinstance(f.default, bool):
            p.add_argument(flag, action=argparse.BooleanOptionalAction, default=default, help=f.metadata["help"])
        elif isinstance(f.default, tuple):
            typ = type(f.default[0]) if f.default else float
            p.add_argument(flag, type=typ, nargs="+", default=list(default), help=help_)
        elif f.name == "recipe":
            p.add_argument(flag, choices=[""] + list(RECIPES), default=default, help=help_)
        elif f.name == "jammer_reward":  # three states: on, off, or left to --uav-jammer
            p.add_argument(flag, action=argparse.BooleanOptionalAction, default=default, help=f.metadata["help"])
        else:
            p.add_argument(flag, type=type(f.default), default=default, help=help_)
    return p


def parse_args(argv: Sequence[str] | None = None) -> Args:
    """Every Args field is a --flag (underscores as dashes); tuples take several values.

    --recipe NAME replaces the defaults by the recipe's values first, so a flag given on the
    command line wins over the recipe. Fields left to the scenario (deadline, vj power, hst
    threshold) are read from it with the world's loader."""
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
    if a.defence not in DEFENCES:
        p.error(f"--defence must be none, vj, hst or ijdef, got {a.defence!r}")
    if a.algo not in ALGOS:
        p.error(f"--algo must be one of {ALGOS}")
    if a.loss not in LOSSES:
        p.error(f"--loss must be one of {LOSSES}")
    if len(a.vj_pos) != 2:
        p.error("--vj-pos takes X Y")
    if len(a.vj_on) != 2 or not (0.0 <= a.vj_on[0] <= a.vj_on[1] <= 60.0):
        p.error(f"--vj-on takes MIN MAX with 0 <= MIN <= MAX <= 60, got {a.vj_on!r}")
    if a.vj_equal_energy and tuple(a.vj_on) != (60.0, 60.0) and not a.vj_on[0] > 0.0:
        p.error("--vj-on MIN must be > 0 with --vj-equal-energy (the power is --vj-power x 60 / on-time)")
    if a.defence != "vj" and tuple(a.vj_on) != (60.0, 60.0):
        p.error("--vj-on shapes the virtual jammer: it needs --defence vj")
    if a.demo not in DEMONSTRATORS:
        p.error(f"--demo must be one of {', '.join(repr(d) for d in DEMONSTRATORS)}, got {a.demo!r}")
    if a.demo and a.demo_anneal_steps <= 0:
        p.error("--demo needs --demo-anneal-steps > 0 (the run must end on the plain D3QN loss)")
    if a.demo and (a.demo_act_steps > a.demo_anneal_steps):
        p.error("--demo-act-steps must not exceed --demo-anneal-steps")
    a = _resolve_uav_jammer(p, a, _explicit_layout(argv))
    if math.isnan(a.deadline):
        a = dataclasses.replace(a, deadline=load_scenario(a.scenario, a.lib or None).time.deadline_s)
    return a


DEFENCES = ("none", "vj", "hst", "ijdef")


def _explicit_layout(argv: Sequence[str] | None) -> str | None:
    """The --layout given on the command line (None: left to its default or to --defence)."""
    pre = argparse.ArgumentParser(add_help=False, allow_abbrev=False)
    pre.add_argument("--layout", default=None)
    known, _ = pre.parse_known_args(argv)
    return known.layout


def _resolve_uav_jammer(p: argparse.ArgumentParser, a: Args, explicit_layout: str | None) -> Args:
    """The UAV jammer's flags. Without --uav-jammer: refuse every flag that needs it, jammer_reward off, the rest
    untouched. With it: the defence is none or ijdef (ijdef sets the layout), power and deadlines are filled
    (uavjam_rl.defence.resolve_settings: the jammer's training values, the UAV's deadline loosened to the
    jammer's), R^V_J defaults on, and the jammer is loaded once into a world of the run's config, so a blob or
    header the world refuses ends here with the world's reason. Bad input ends with p.error naming it."""
    if a.layout not in (Layout.BASE.value, Layout.IJDEF.value):
        p.error(f"--layout must be base or ijdef, got {a.layout!r}")
    lib = a.lib or None
    if not a.uav_jammer:
        if a.defence == "ijdef":
            p.error("--defence ijdef (pi^Vd) trains against a frozen intelligent jammer: pass --uav-jammer "
                    "BLOB.ujpb (python -m uavjam_rl.export --blob) or a jammer policy header name")
        if a.layout == Layout.IJDEF.value:
            p.error("--layout ijdef carries the UAV jammer's last positions: it needs --uav-jammer")
        needs = [flag for flag, used in (("--jammer-reward", a.jammer_reward is True),
                                         ("--jammer-always-sensed", a.jammer_always_sensed),
                                         ("--uav-jammer-power", not math.isnan(a.uav_jammer_power)),
                                         ("--jammer-deadline", not math.isnan(a.jammer_deadline))) if used]
        if needs:
            p.error(f"{', '.join(needs)} need{'s' if len(needs) == 1 else ''} --uav-jammer (a frozen UAV jammer)")
        return dataclasses.replace(a, jammer_reward=False)
    if a.defence in ("vj", "hst"):
        p.error(f"--defence {a.defence} trains without a real jammer; against --uav-jammer use --defence ijdef "
                f"(pi^Vd) or none")
    layout = a.layout
    if a.defence == "ijdef":
        if explicit_layout not in (None, Layout.IJDEF.value):
            p.error(f"--defence ijdef uses the ijdef layout, got --layout {explicit_layout}")
        layout = Layout.IJDEF.value
    for flag, v in (("--uav-jammer-power", a.uav_jammer_power), ("--jammer-deadline", a.jammer_deadline),
                    ("--deadline", a.deadline)):
        if not math.isnan(v) and not (math.isfinite(v) and v > 0):
            p.error(f"{flag} must be a positive finite number, got {v!r}")
    try:
        jam = dfn.resolve_jammer(a.uav_jammer, lib)
        s = dfn.resolve_settings(jam, a.scenario, lib, power_w=a.uav_jammer_power, deadline_s=a.deadline,
                                 jammer_deadline_s=a.jammer_deadline)
    except ValueError as e:
        p.error(str(e))
    if jam.scenario_sha256 is not None and jam.scenario_sha256 != prov.sha256_file(a.scenario):
        print(f"note: the jammer {a.uav_jammer} was trained in another scenario (sha256 {jam.scenario_sha256[:12]}) "
              f"than {a.scenario}", file=sys.stderr)
    a = dataclasses.replace(a, layout=layout, uav_jammer_power=s.power_w, deadline=s.deadline_s,
                            jammer_deadline=s.jammer_deadline_s,
                            jammer_reward=True if a.jammer_reward is None else a.jammer_reward)
    try:
        dfn.check_jammer_flies(jam, world_config(a), a.scenario, lib)
    except ValueError as e:
        p.error(str(e))
    return a


def defence_settings(a: Args) -> dfn.DefenceSettings:
    """The resolved jammer settings of a run with --uav-jammer (parse_args filled them)."""
    return dfn.DefenceSettings(a.uav_jammer_power, a.deadline, a.jammer_deadline)


def world_config(a: Args) -> WorldConfig:
    """The training world: no jammer; VJ adds a virtual continuous jammer; HST raises the threshold; with
    --uav-jammer a UAV jammer agent (uavjam_rl.defence.defence_config) at the resolved power and deadlines,
    the run's layout, R^V_J and sensing assumption (the jammer's policy is installed per world)."""
    if a.uav_jammer:
        return dfn.defence_config(defence_settings(a), a.scenario, a.lib or None, layout=Layout(a.layout),
                                  jammer_reward=bool(a.jammer_reward), always_sensed=a.jammer_always_sensed)
    scn = load_scenario(a.scenario, a.lib or None)
    over: dict[str, Any] = {"deadline_s": a.deadline, "layout": Layout(a.layout)}
    if a.defence == "vj":
        power = scn.jammers.virtual_jammer.power_w if math.isnan(a.vj_power) else a.vj_power
        intermittent = tuple(a.vj_on) != (60.0, 60.0)
        over.update(vj_enabled=True, vj_random_pos=a.vj_random, vj_pos=tuple(a.vj_pos), vj_power_w=power,
                    vj_intermittent=intermittent, vj_on_min_s=float(a.vj_on[0]), vj_on_max_s=float(a.vj_on[1]),
                    vj_equal_energy=intermittent and a.vj_equal_energy)
    elif a.defence == "hst":
        thr = scn.channel.sinr_threshold_train_hst if math.isnan(a.hst_threshold) else a.hst_threshold
        over["sinr_threshold"] = float(thr)
    return WorldConfig.from_scenario(a.scenario, a.lib or None, **over)


def agent_config(a: Args) -> AgentConfig:
    return AgentConfig(algo=a.algo, hidden=a.hidden, lr=a.lr, weight_decay=a.weight_decay,
                       batch_size=a.batch_size, gamma=a.gamma, loss=a.loss, grad_clip=a.grad_clip,
                       target_sync=a.target_sync, buffer_capacity=min(a.buffer_capacity, a.total_steps),
                       n_step=a.n_step, margin=a.margin)


Demonstrator = Callable[[World], npt.NDArray[np.int32]]
DEMONSTRATORS: dict[str, Demonstrator | None] = {
    "": None,
    "pilot": lambda w: w.pilot_actions().copy(),
    "oracle": lambda w: w.oracle_actions("collect-all").copy(),
    "oracle-on-time": lambda w: w.oracle_actions("on-time").copy(),
}


def margin_weight_at(step: int, a: Args) -> float:
    """The large-margin loss's weight: demo_weight falling linearly to 0 over demo_anneal_steps."""
    if not a.demo:
        return 0.0
    return a.demo_weight * max(0.0, 1.0 - step / a.demo_anneal_steps)


def epsilon_at(step: int, a: Args) -> float:
    n = a.eps_decay_steps if a.eps_decay_steps > 0 else max(1, a.total_steps // 2)
    frac = min(1.0, step / n)
    return a.eps_start + frac * (a.eps_end - a.eps_start)


def _jsonable(x: Any) -> Any:
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if hasattr(x, "value") and not isinstance(x, (int, float, str)):
        return x.value
    if isinstance(x, float) and math.isnan(x):
        return None
    return x


def plot_curves(out: Path, progress: list[dict[str, Any]], valid: list[dict[str, Any]]) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    if not progress:
        return
    x = np.array([float(r["env_steps"]) for r in progress]) / 1e3
    col = lambda rows, k: np.array([np.nan if r[k] in ("", None, "nan") else float(r[k]) for r in rows])  # noqa: E731
    xv = np.array([float(r["env_steps"]) for r in valid]) / 1e3 if valid else np.array([])
    fig, ax = plt.subplots(2, 3, figsize=(14, 7.5))
    panels = [
        ("return (mean, last 100 ep.)", [("mean_return", "train")], [("return", "valid")]),
        ("SR / TR (%)", [("sr", "SR train"), ("tr", "TR train")], [("sr", "SR valid"), ("tr", "TR valid")]),
        ("DR (%)", [("dr", "train")], [("dr", "valid")]),
        ("CR / NR (%)", [("cr", "CR train"), ("nr", "NR train")], [("cr", "CR valid"), ("nr", "NR valid")]),
        ("TD loss", [("loss", "loss")], []),
        ("epsilon / mean Q", [("epsilon", "epsilon")], []),
    ]
    pct = {"sr", "tr", "dr", "cr", "nr"}
    for a_, (title, tr, va) in zip(ax.ravel(), panels):
        for k, lab in tr:
            a_.plot(x, col(progress, k) * (100 if k in pct else 1), label=lab)
        for k, lab in va:
            if valid:
                a_.plot(xv, col(valid, k) * (100 if k in pct else 1), "o--", label=lab)
        a_.set_title(title)
        a_.set_xlabel("env steps (k)")
        a_.grid(alpha=0.3)
        a_.legend(fontsize=8)
    ax[0, 0].set_yscale("symlog", linthresh=100.0)  # early wandering episodes score ~ -2000
    ax[1, 1].set_yscale("log")
    ax2 = ax[1, 2].twinx()
    ax2.plot(x, col(progress, "q_mean"), color="C3", label="mean Q(s,a)")
    ax2.legend(fontsize=8, loc="lower right")
    fig.suptitle(str(out))
    fig.tight_layout()
    fig.savefig(out / "curves.png", dpi=90)
    plt.close(fig)


# ---------------------------------------------------------------- seeding, world, agent, buffer
@dataclasses.dataclass
class Setup:
    """What a run trains with: its world, agent, replay buffer, exploration RNG and world seeds."""

    wcfg: WorldConfig
    env: UavJamVectorEnv
    acfg: AgentConfig
    agent: Agent
    rb: ReplayBuffer
    nstep: NStepCollector
    rng: np.random.Generator
    train_seed: int
    valid_seed: int
    obs_size: int
    n_actions: int
    jammer: dfn.FrozenJammer | None = None  # the frozen UAV jammer (--uav-jammer), flown in training and validation


def seed_everything(a: Args) -> np.random.Generator:
    """Python, numpy and torch seeds, torch threads; the exploration RNG."""
    random.seed(a.seed)
    np.random.seed(a.seed)
    torch.manual_seed(a.seed)
    torch.set_num_threads(a.threads)
    return np.random.default_rng(a.seed)


def plain_head(sd: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """A dueling network's state dict with its head rewritten as the plain head of the same Q-function:
    Q = V + A - mean(A) is linear in the last hidden layer, so q.weight = A.w - mean_rows(A.w) + V.w and
    q.bias = A.b - mean(A.b) + V.b give the same Q-values (DQN and DDQN warm-started from a D3QN policy start
    from its very decisions)."""
    out = {k: v for k, v in sd.items() if not k.startswith(("value.", "advantage."))}
    aw, ab, vw, vb = sd["advantage.weight"], sd["advantage.bias"], sd["value.weight"], sd["value.bias"]
    out["q.weight"] = aw - aw.mean(dim=0, keepdim=True) + vw
    out["q.bias"] = ab - ab.mean() + vb
    return out


def warm_start(agent: Agent, path: Path) -> None:
    """Load `path` (a saved QNetwork state dict) into the online and target nets. Every tensor must match in
    shape, except the first layer's weight, which may have fewer input columns than the run's: the layouts are
    prefix-extended (ijdef = base + the jammer block), so the loaded columns map to the same features and the
    extra inputs start at zero weight (the loaded policy's decisions are unchanged until training moves them).
    A dueling policy loads into a plain-head network (--algo dqn|ddqn) as the same Q-function (plain_head)."""
    if not path.is_file():
        raise SystemExit(f"--init-from {path}: no such file")
    sd = torch.load(path, map_location="cpu", weights_only=True)
    own = agent.q.state_dict()
    if "q.weight" in own and "value.weight" in sd:
        sd = plain_head(sd)
    if set(sd) != set(own):
        raise SystemExit(f"--init-from {path}: another network (tensors {sorted(set(sd) ^ set(own))[:4]} differ)")
    first = next(k for k in own if k.endswith("weight"))
    for k, t in sd.items():
        if t.shape == own[k].shape:
            continue
        if k == first and t.shape[0] == own[k].shape[0] and t.shape[1] < own[k].shape[1]:
            w = torch.zeros_like(own[k])
            w[:, :t.shape[1]] = t
            sd[k] = w
            continue
        raise SystemExit(f"--init-from {path}: {k} has shape {tuple(t.shape)}, this run needs {tuple(own[k].shape)}")
    agent.q.load_state_dict(sd)
    agent.target.load_state_dict(sd)


def build(a: Args, rng: np.random.Generator) -> Setup:
    """The training world (UavJamVectorEnv), the agent, the replay buffer and the n-step collector."""
    wcfg = world_config(a)
    jammer: Any = dfn.resolve_jammer(a.uav_jammer, a.lib or None) if a.uav_jammer else None
    if jammer is not None and a.pursuer_every > 0:
        jammer = dfn.WithPursuer(jammer, a.pursuer_every)
    elif a.pursuer_every < 0 or (a.pursuer_every > 0 and jammer is None):
        raise SystemExit("--pursuer-every needs --uav-jammer and a count >= 1")
    env = (UavJamVectorEnv(a.n_envs, wcfg, a.scenario, a.lib or None) if jammer is None
           else dfn.DefenceVectorEnv(a.n_envs, wcfg, jammer, a.scenario, a.lib or None))
    obs_size, n_actions = env.single_observation_space.shape[0], int(env.single_action_space.n)
    acfg = agent_config(a)
    agent = Agent(obs_size, n_actions, acfg)
    if a.init_from:
        warm_start(agent, Path(a.init_from))
    rb = ReplayBuffer(acfg.buffer_capacity, obs_size, seed=a.seed)
    nstep = NStepCollector(a.n_step, env.num_envs, obs_size, a.gamma)
    su = Setup(wcfg, env, acfg, agent, rb, nstep, rng, prov.TRAIN_SEED_BASE + a.seed, prov.VALID_SEED_BASE + a.seed,
               obs_size, n_actions, jammer)
    if jammer is not None:
        print(f"train: against the frozen UAV jammer {a.uav_jammer} ({jammer.kind}) at {a.uav_jammer_power:.4g} W, "
              f"jammer deadline {a.jammer_deadline:g} s, UAV deadline {a.deadline:g} s, R^V_J "
              f"{'on' if a.jammer_reward else 'off'}, assumption-{1 if a.jammer_always_sensed else 2}",
              file=sys.stderr)
    print(f"train: {a.algo} defence {a.defence}{f' (recipe {a.recipe})' if a.recipe else ''}, {obs_size} features "
          f"({a.layout}), {n_actions} actions, {a.n_envs} envs, world seed {su.train_seed}, {a.total_steps} env "
          f"steps, replay ratio {a.replay_ratio}, gamma {a.gamma}, target sync {a.target_sync}, threads {a.threads}",
          file=sys.stderr)
    return su


# ---------------------------------------------------------------- logging
PROGRESS_FIELDS = ["env_steps", "updates", "episodes", "mean_return", "sr", "dr", "tr", "cr", "nr",
                   "loss", "q_mean", "epsilon", "margin_weight", "wall_s", "env_steps_per_s", "updates_per_s"]
VALIDATION_FIELDS = ["env_steps", "updates", "wall_s", "episodes", "sr", "dr", "tr", "cr", "nr", "return", "score"]
# with --uav-jammer: the frozen jammer's mean minimum distance to the UAV (m), landing rate and SINR return
VALIDATION_JAMMER_FIELDS = ["jammer_min_dist_m", "jammer_landed", "jammer_sinr_return"]


class Logs:
    """progress.csv and validation.csv (flushed per row), the rows kept for the curves, the best validation."""

    def __init__(self, out: Path, t_start: float, validation_fields: Sequence[str] = tuple(VALIDATION_FIELDS)) -> None:
        self.out, self.t_start = out, t_start
        self._prog_f = open(out / "progress.csv", "w", newline="")
        self._prog_w = csv.DictWriter(self._prog_f, fieldnames=PROGRESS_FIELDS)
        self._prog_w.writeheader()
        self._val_f = open(out / "validation.csv", "w", newline="")
        self._val_w = csv.DictWriter(self._val_f, fieldnames=list(validation_fields))
        self._val_w.writeheader()
        self.progress_rows: list[dict[str, Any]] = []
        self.valid_rows: list[dict[str, Any]] = []
        self.best: dict[str, Any] = {"score": -math.inf, "env_steps": None, "updates": None}

    def progress(self, row: dict[str, Any]) -> None:
        self._prog_w.writerow(row)
        self._prog_f.flush()
        self.progress_rows.append(row)

    def validation(self, row: dict[str, Any]) -> None:
        self._val_w.writerow(row)
        self._val_f.flush()
        self.valid_rows.append(row)

    def close(self) -> None:
        self._prog_f.close()
        self._val_f.close()


def validate(a: Args, su: Setup, logs: Logs, step: int) -> dict[str, Any]:
    """Greedy episodes of the validation seed; a better SR x DR score saves policy_best.pt. With --uav-jammer the
    same frozen jammer flies the validation episodes, and its outcome joins the row."""
    jrow: dict[str, Any] = {}
    if su.jammer is not None:
        rows, jrows = dfn.evaluate_vs_jammer(a.eval_episodes, su.valid_seed, su.wcfg, su.jammer,
                                             network_policy(su.agent.q), a.eval_episodes, a.scenario, a.lib or None)
        js = dfn.jammer_summary(jrows)
        jrow = {"jammer_min_dist_m": round(js["min_dist_m"], 4), "jammer_landed": round(js["landed"], 4),
                "jammer_sinr_return": round(js["sinr_return"], 4)}
    else:
        rows = run_episodes(su.agent.q, a.eval_episodes, su.valid_seed, su.wcfg, a.eval_episodes,
                            a.scenario, a.lib or None)
    m = summarize(rows)
    ok = (rows["on_time"] != 0) & (rows["n_collisions"] == 0)
    score = float((ok * data_ratio(rows["collected"], rows["total"])).mean())  # SR x DR, jointly
    r = {"env_steps": step, "updates": su.agent.updates, "wall_s": round(time.time() - logs.t_start, 2),
         "episodes": a.eval_episodes, "sr": m.sr.value, "dr": m.dr.value, "tr": m.tr.value,
         "cr": m.cr.value, "nr": m.nr.value, "return": m.reward.value, "score": score, **jrow}
    logs.validation(r)
    if score > logs.best["score"]:
        logs.best.update(score=score, env_steps=step, updates=su.agent.updates)
        torch.save(su.agent.q.state_dict(), logs.out / "policy_best.pt")
    return r


def checkpoint(a: Args, su: Setup, out: Path, step: int, episodes: int) -> None:
    torch.save({**su.agent.state(), "env_steps": step, "episodes": episodes, "args": dataclasses.asdict(a),
                "rng": su.rng.bit_generator.state, "rb_rng": su.rb.rng.bit_generator.state},
               out / "checkpoint.pt")


def _valid_text(r: dict[str, Any]) -> str:
    return (f"SR {100 * r['sr']:.1f}% DR {100 * r['dr']:.1f}% TR {100 * r['tr']:.1f}% "
            f"CR {100 * r['cr']:.1f}% NR {100 * r['nr']:.1f}% ret {r['return']:.1f}")


# ---------------------------------------------------------------- loop
def _finished_episodes(info: dict[str, Any], recent: deque[dict[str, float]]) -> int:
    """Outcomes of the episodes that ended in this step, into `recent`; their count."""
    if "final_info" not in info:
        return 0
    fi, mask = info["final_info"], info["_final_info"]
    n = 0
    for i in np.flatnonzero(mask):
        recent.append({"return": float(fi["return"][i]), "success": bool(fi["success"][i]),
                       "on_time": bool(fi["on_time"][i]), "collided": bool(fi["collided"][i]),
                       "nfz": bool(fi["nfz"][i]),
                       "ratio": float(fi["collected"][i] / fi["total"][i]) if fi["total"][i] > 0 else 1.0})
        n += 1
    return n


def _progress_row(step: int, updates: int, episodes: int, recent: deque[dict[str, float]], losses: list[float],
                  qs: list[float], eps: float, mw: float, now: float, t_start: float, last: tuple[float, int, int]
                  ) -> dict[str, Any]:
    """One progress.csv row: scalars over the last 100 training episodes and the updates since the last row."""
    last_t, last_step, last_upd = last
    succ = [e for e in recent if e["success"]]
    row = {
        "env_steps": step, "updates": updates, "episodes": episodes,
        "mean_return": np.mean([e["return"] for e in recent]) if recent else "",
        "sr": np.mean([e["success"] for e in recent]) if recent else "",
        "dr": np.mean([e["ratio"] for e in succ]) if succ else "",
        "tr": np.mean([e["on_time"] for e in recent]) if recent else "",
        "cr": np.mean([e["collided"] for e in recent]) if recent else "",
        "nr": np.mean([e["nfz"] for e in recent]) if recent else "",
        "loss": np.mean(losses) if losses else "", "q_mean": np.mean(qs) if qs else "",
        "epsilon": eps, "margin_weight": mw, "wall_s": round(now - t_start, 2),
        "env_steps_per_s": round((step - last_step) / max(now - last_t, 1e-9), 1),
        "updates_per_s": round((updates - last_upd) / max(now - last_t, 1e-9), 1),
    }
    return {k: (round(float(v), 5) if isinstance(v, (float, np.floating)) else v) for k, v in row.items()}


def _bar_text(row: dict[str, Any], eps: float, updates: int) -> str:
    fmt = lambda v, pc=True: "-" if v == "" else (f"{100 * v:.0f}%" if pc else f"{v:.3g}")  # noqa: E731
    return (f"ret {fmt(row['mean_return'], False)} SR {fmt(row['sr'])} DR {fmt(row['dr'])} "
            f"CR {fmt(row['cr'])} loss {fmt(row['loss'], False)} eps {eps:.2f} upd {updates}")


def train_loop(a: Args, su: Setup, logs: Logs, out: Path) -> tuple[int, int, str]:
    """Act, step, store, update, log, validate and checkpoint until total_steps (or max_wall_s).

    Returns (env steps, training episodes ended, stop reason)."""
    env, agent, t_start = su.env, su.agent, logs.t_start
    recent: deque[dict[str, float]] = deque(maxlen=100)
    losses: list[float] = []
    qs: list[float] = []
    obs, _ = env.reset(seed=su.train_seed)
    step, episodes, update_credit = 0, 0, 0.0
    next_log, next_eval, next_ckpt = a.log_every, (a.eval_every or math.inf), (a.checkpoint_every or math.inf)
    last = (time.time(), 0, 0)
    stop_reason = "total_steps"
    bar = tqdm(total=a.total_steps, unit="step", unit_scale=True, disable=not a.progress,
               file=sys.stderr, mininterval=2.0, smoothing=0.05)
    demonstrator = DEMONSTRATORS[a.demo]
    while step < a.total_steps:
        eps = epsilon_at(step, a)
        mw = margin_weight_at(step, a)
        # the demonstrator's action for this obs (the world holds the same state): the label of
        # the margin loss while its weight is > 0, and the behaviour while step < demo_act_steps
        labels = demonstrator(env.world) if demonstrator is not None and mw > 0.0 else None
        if labels is not None and step < a.demo_act_steps:
            actions = labels.astype(np.int64)
            noisy = su.rng.random(actions.shape[0]) < a.demo_eps
            if noisy.any():
                actions[noisy] = su.rng.integers(0, su.n_actions, size=int(noisy.sum()))
        else:
            actions = agent.act(obs, eps, su.rng)
        next_obs, rewards, term, trunc, info = env.step(actions)
        done = term | trunc
        real_next = info["final_obs"] if "final_obs" in info else next_obs
        if a.late_penalty and "final_info" in info:
            late = info["_final_info"] & ~info["final_info"]["on_time"]
            rewards = rewards - a.late_penalty * late
        tr = su.nstep.push_labeled(obs, actions, rewards * a.reward_scale, real_next, done, labels)
        if tr[0].shape[0]:
            su.rb.add(*tr)
        obs = next_obs
        step += env.num_envs
        bar.update(env.num_envs)
        episodes += _finished_episodes(info, recent)

        if step >= a.learning_starts:
            update_credit += a.replay_ratio * env.num_envs
            while update_credit >= 1.0:
                loss, qm = agent.update(su.rb.sample(su.acfg.batch_size), mw)
                losses.append(loss)
                qs.append(qm)
                update_credit -= 1.0

        if step >= next_log or step >= a.total_steps:
            next_log += a.log_every
            now = time.time()
            row = _progress_row(step, agent.updates, episodes, recent, losses, qs, eps, mw, now, t_start, last)
            logs.progress(row)
            losses.clear()
            qs.clear()
            last = (now, step, agent.updates)
            bar.set_postfix_str(_bar_text(row, eps, agent.updates), refresh=False)
        if step >= next_eval:
            next_eval += a.eval_every
            v = validate(a, su, logs, step)
            tqdm.write(f"[valid {step}] {_valid_text(v)}", file=sys.stderr)
            if a.stop_sr > 0 and v["sr"] >= a.stop_sr and v["dr"] >= a.stop_dr:
                stop_reason = "bar"
                break
        if step >= next_ckpt:
            next_ckpt += a.checkpoint_every
            checkpoint(a, su, out, step, episodes)
        if a.max_wall_s > 0 and time.time() - t_start >= a.max_wall_s:
            stop_reason = "max_wall_s"
            break
    bar.close()
    return step, episodes, stop_reason


# ---------------------------------------------------------------- final validation and artefacts
def provenance_record(a: Args, su: Setup, logs: Logs, argv: Sequence[str] | None, static_prov: dict[str, Any],
                      step: int, episodes: int, stop_reason: str, wall: float, final: dict[str, Any]
                      ) -> dict[str, Any]:
    out = logs.out
    return {
        "command": prov.command("uavjam_rl.train", (sys.argv[1:] if argv is None else argv)),
        "args": _jsonable(dataclasses.asdict(a)),
        "recipe": ({"name": a.recipe, "what": RECIPES[a.recipe].what, "values": RECIPES[a.recipe].values}
                   if a.recipe else None),
        "agent_config": _jsonable(dataclasses.asdict(su.acfg)),
        "world_config": _jsonable(vars(su.wcfg)),
        "seed": a.seed,
        "seeds": {"train_world_seed": su.train_seed, "valid_world_seed": su.valid_seed,
                  "convention": "training >= 1_000_000 + seed, validation 2_000_000 + seed, "
                                "evaluation < 1_000_000 (default 1000)"},
        **static_prov,
        "git_at_end": prov.git_record(),
        "obs_size": su.obs_size, "n_actions": su.n_actions,
        "network": su.agent.q.arch(),
        "env_steps": step, "updates": su.agent.updates, "episodes": episodes,
        "wall_s": round(wall, 1), "stop_reason": stop_reason,
        "policy": {"file": "policy.pt", "sha256": prov.sha256_file(out / "policy.pt"),
                   "what": "online net at the end of training"},
        "policy_best": {"file": "policy_best.pt", "sha256": prov.sha256_file(out / "policy_best.pt"),
                        "what": f"best validation score (mean of success x data ratio over "
                                f"{a.eval_episodes} episodes of seed {su.valid_seed})", **logs.best},
        "final_validation": final,
        **({"frozen_jammer": frozen_jammer_record(a, su)} if su.jammer is not None else {}),
    }


def frozen_jammer_record(a: Args, su: Setup) -> dict[str, Any]:
    """The frozen UAV jammer of a --uav-jammer run: which one (blob path and sha256, or header), its training
    provenance, and the settings it flew with (power, deadlines, layout, sensing assumption, R^V_J and its
    constants from the scenario)."""
    assert su.jammer is not None
    rw = load_scenario(a.scenario, a.lib or None).reward
    return {**su.jammer.record(), "power_w": a.uav_jammer_power, "jammer_deadline_s": a.jammer_deadline,
            "uav_deadline_s": a.deadline, "layout": a.layout, "always_sensed": a.jammer_always_sensed,
            "assumption": 1 if a.jammer_always_sensed else 2,
            "jammer_reward": {"on": bool(a.jammer_reward), "alpha7_jammer": rw.alpha7_jammer,
                              "jammer_buffer_m": rw.jammer_buffer_m},
            "validation": "the same frozen jammer flies every validation episode"}


def main(argv: Sequence[str] | None = None) -> int:
    a = parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    t_start = time.time()
    rng = seed_everything(a)
    su = build(a, rng)
    static_prov = {
        "scenario": prov.scenario_record(a.scenario),
        "feature_layout": prov.layout_record(a.layout, a.lib or None),
        "git": prov.git_record(),
        "software": prov.software_record(),
    }
    logs = Logs(out, t_start) if su.jammer is None else Logs(out, t_start, VALIDATION_FIELDS + VALIDATION_JAMMER_FIELDS)
    step, episodes, stop_reason = train_loop(a, su, logs, out)

    final = validate(a, su, logs, step)
    print(f"[valid final {step}] {_valid_text(final)}", file=sys.stderr)
    checkpoint(a, su, out, step, episodes)
    torch.save(su.agent.q.state_dict(), out / "policy.pt")
    logs.close()
    wall = time.time() - t_start
    record = provenance_record(a, su, logs, argv, static_prov, step, episodes, stop_reason, wall, final)
    (out / "provenance.json").write_text(json.dumps(prov.portable(_jsonable(record)), indent=2))
    plot_curves(out, logs.progress_rows, logs.valid_rows)
    su.env.close()
    print(f"done: {step} env steps, {su.agent.updates} updates, {episodes} episodes, {wall:.0f} s "
          f"({step / wall:.0f} env steps/s, {su.agent.updates / wall:.1f} updates/s); wrote {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
