"""Train the typical UAV's policy with D3QN (or DDQN / DQN) on the batched world.

  python -m uavjam_rl.train --defence none|vj|hst --deadline 100 --seed 1 --total-steps N \
      --out training/runs/<name> [--algo d3qn|ddqn|dqn] [--vj-pos X Y] [--vj-power W] \
      [--hst-threshold 3.9] [--gamma ...] [--target-sync ...] [--replay-ratio ...] ...

CleanRL-style single file: one dataclass of arguments (every field is a flag), a seeding
block, the loop, logging, and the artefacts. Evaluation on the test seeds is separate
(uavjam_rl.evaluate); during training a greedy validation on its own seed gives the curves
and picks the best checkpoint.

Loop: `n_envs` episodes run in one UavJamVectorEnv (SAME_STEP autoreset). Each vector
step: epsilon-greedy actions from the online net (batch-norm eval), step, store
(obs, action, reward, final obs, done) for every slot, then `replay_ratio * n_envs`
gradient updates (fraction carried over) once `learning_starts` env steps are in the
buffer. done = terminated (arrival) or truncated (horizon): the observation holds the time
left (negative after the deadline, and the horizon is a fixed 1.5 x deadline), so the
horizon is part of the state and the episode's end is a true terminal.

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
from typing import Any, Sequence

import numpy as np
import torch
from tqdm import tqdm

from uavjam_rl import provenance as prov
from uavjam_rl.d3qn import ALGOS, LOSSES, Agent, AgentConfig, NStepCollector, ReplayBuffer
from uavjam_rl.env import UavJamVectorEnv
from uavjam_rl.evaluate import run_episodes
from uavjam_rl.metrics import data_ratio, summarize
from uavjam_rl.world import DEFAULT_SCENARIO, Layout, WorldConfig


@dataclasses.dataclass
class Args:
    # run
    out: str = "training/runs/default"
    seed: int = 1
    total_steps: int = 2_000_000       # env steps (transitions), over all envs
    max_wall_s: float = 0.0            # stop early after this wall time (0: no limit)
    threads: int = 1                   # torch threads (1 measured faster than 2 on 2 cores)
    # world
    scenario: str = str(DEFAULT_SCENARIO)
    lib: str = ""                      # libujworld.so ("" : default)
    defence: str = "none"              # none | vj | hst
    deadline: float = 100.0
    layout: str = "base"
    vj_pos: tuple[float, float] = (0.0, 0.0)
    vj_power: float = float("nan")     # W; nan: the scenario's virtual_jammer.power_w
    vj_random: bool = False            # VJ position uniform in the area per episode
    hst_threshold: float = float("nan")  # nan: the scenario's sinr_threshold_train_hst
    n_envs: int = 64
    # agent (paper values where given)
    algo: str = "d3qn"
    hidden: tuple[int, ...] = (256, 256, 128)
    lr: float = 3e-4
    weight_decay: float = 1e-4
    batch_size: int = 256
    gamma: float = 0.99
    reward_scale: float = 1.0          # rewards are multiplied by this before they are stored
    late_penalty: float = 0.0          # EXPERIMENTAL, training only: subtracted from the last reward of
                                       # an episode that did not arrive by the deadline (not in the world)
    loss: str = "huber"
    grad_clip: float = 10.0
    target_sync: int = 1000            # gradient updates between hard target syncs
    buffer_capacity: int = 1_000_000   # clipped to total_steps
    n_step: int = 1                    # n-step returns (paper: 1)
    # schedule
    eps_start: float = 0.5
    eps_end: float = 0.1
    eps_decay_steps: int = 0           # env steps of the linear decay (0: half of total_steps)
    replay_ratio: float = 0.125        # gradient updates per env step
    learning_starts: int = 10_000      # env steps before the first update
    # logging
    log_every: int = 10_000            # env steps between progress.csv rows
    eval_every: int = 100_000          # env steps between validations (0: only at the end)
    eval_episodes: int = 256
    checkpoint_every: int = 250_000    # env steps between checkpoint.pt writes (0: off)
    progress: bool = True


def parse_args(argv: Sequence[str] | None = None) -> Args:
    """Every Args field is a --flag (underscores as dashes); tuples take several values."""
    p = argparse.ArgumentParser(prog="python -m uavjam_rl.train", description=__doc__.splitlines()[0])
    for f in dataclasses.fields(Args):
        flag = "--" + f.name.replace("_", "-")
        default = f.default
        if isinstance(default, bool):
            p.add_argument(flag, action=argparse.BooleanOptionalAction, default=default)
        elif isinstance(default, tuple):
            typ = type(default[0]) if default else float
            p.add_argument(flag, type=typ, nargs="+", default=list(default))
        else:
            p.add_argument(flag, type=type(default), default=default)
    ns = p.parse_args(argv)
    a = Args(**{k: (tuple(v) if isinstance(v, list) else v) for k, v in vars(ns).items()})
    if a.defence not in ("none", "vj", "hst"):
        p.error(f"--defence must be none, vj or hst, got {a.defence!r}")
    if a.algo not in ALGOS:
        p.error(f"--algo must be one of {ALGOS}")
    if a.loss not in LOSSES:
        p.error(f"--loss must be one of {LOSSES}")
    if len(a.vj_pos) != 2:
        p.error("--vj-pos takes X Y")
    return a


def world_config(a: Args) -> WorldConfig:
    """The training world: no jammer; VJ adds a virtual continuous jammer; HST raises the threshold."""
    scn = json.loads(Path(a.scenario).read_text())
    over: dict[str, Any] = {"deadline_s": a.deadline, "layout": Layout(a.layout)}
    if a.defence == "vj":
        vj = scn["jammers"]["virtual_jammer"]
        over.update(vj_enabled=True, vj_random_pos=a.vj_random, vj_pos=tuple(a.vj_pos),
                    vj_power_w=float(vj["power_w"]) if math.isnan(a.vj_power) else a.vj_power)
    elif a.defence == "hst":
        thr = scn["channel"]["sinr_threshold_train_hst"] if math.isnan(a.hst_threshold) else a.hst_threshold
        over["sinr_threshold"] = float(thr)
    return WorldConfig.from_scenario(a.scenario, a.lib or None, **over)


def agent_config(a: Args) -> AgentConfig:
    return AgentConfig(algo=a.algo, hidden=a.hidden, lr=a.lr, weight_decay=a.weight_decay,
                       batch_size=a.batch_size, gamma=a.gamma, loss=a.loss, grad_clip=a.grad_clip,
                       target_sync=a.target_sync, buffer_capacity=min(a.buffer_capacity, a.total_steps),
                       n_step=a.n_step)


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


def main(argv: Sequence[str] | None = None) -> int:
    a = parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    t_start = time.time()

    # ---- seeding
    random.seed(a.seed)
    np.random.seed(a.seed)
    torch.manual_seed(a.seed)
    torch.set_num_threads(a.threads)
    rng = np.random.default_rng(a.seed)
    train_seed = prov.TRAIN_SEED_BASE + a.seed
    valid_seed = prov.VALID_SEED_BASE + a.seed

    # ---- world, agent, buffer
    wcfg = world_config(a)
    env = UavJamVectorEnv(a.n_envs, wcfg, a.scenario, a.lib or None)
    obs_size, n_actions = env.single_observation_space.shape[0], int(env.single_action_space.n)
    acfg = agent_config(a)
    agent = Agent(obs_size, n_actions, acfg)
    rb = ReplayBuffer(acfg.buffer_capacity, obs_size, seed=a.seed)
    nstep = NStepCollector(a.n_step, env.num_envs, obs_size, a.gamma)
    print(f"train: {a.algo} defence {a.defence}, {obs_size} features ({a.layout}), {n_actions} actions, "
          f"{a.n_envs} envs, world seed {train_seed}, {a.total_steps} env steps, replay ratio "
          f"{a.replay_ratio}, gamma {a.gamma}, target sync {a.target_sync}, threads {a.threads}",
          file=sys.stderr)

    static_prov = {
        "scenario": prov.scenario_record(a.scenario),
        "feature_layout": prov.layout_record(a.layout, a.lib or None),
        "git": prov.git_record(),
        "software": prov.software_record(),
    }

    # ---- logging
    prog_f = open(out / "progress.csv", "w", newline="")
    prog_fields = ["env_steps", "updates", "episodes", "mean_return", "sr", "dr", "tr", "cr", "nr",
                   "loss", "q_mean", "epsilon", "wall_s", "env_steps_per_s", "updates_per_s"]
    prog_w = csv.DictWriter(prog_f, fieldnames=prog_fields)
    prog_w.writeheader()
    val_f = open(out / "validation.csv", "w", newline="")
    val_fields = ["env_steps", "updates", "wall_s", "episodes", "sr", "dr", "tr", "cr", "nr", "return", "score"]
    val_w = csv.DictWriter(val_f, fieldnames=val_fields)
    val_w.writeheader()
    progress_rows: list[dict[str, Any]] = []
    valid_rows: list[dict[str, Any]] = []
    recent: deque[dict[str, float]] = deque(maxlen=100)
    losses: list[float] = []
    qs: list[float] = []
    best = {"score": -math.inf, "env_steps": None, "updates": None}

    def validate(step: int) -> dict[str, Any]:
        rows = run_episodes(agent.q, a.eval_episodes, valid_seed, wcfg, a.eval_episodes,
                            a.scenario, a.lib or None)
        m = summarize(rows)
        ok = (rows["on_time"] != 0) & (rows["n_collisions"] == 0)
        score = float((ok * data_ratio(rows["collected"], rows["total"])).mean())  # SR x DR, jointly
        r = {"env_steps": step, "updates": agent.updates, "wall_s": round(time.time() - t_start, 2),
             "episodes": a.eval_episodes, "sr": m.sr.value, "dr": m.dr.value, "tr": m.tr.value,
             "cr": m.cr.value, "nr": m.nr.value, "return": m.reward.value, "score": score}
        val_w.writerow(r)
        val_f.flush()
        valid_rows.append(r)
        if score > best["score"]:
            best.update(score=score, env_steps=step, updates=agent.updates)
            torch.save(agent.q.state_dict(), out / "policy_best.pt")
        return r

    def checkpoint(step: int, episodes: int) -> None:
        torch.save({**agent.state(), "env_steps": step, "episodes": episodes, "args": dataclasses.asdict(a),
                    "rng": rng.bit_generator.state, "rb_rng": rb.rng.bit_generator.state},
                   out / "checkpoint.pt")

    # ---- loop
    obs, _ = env.reset(seed=train_seed)
    step, episodes, update_credit = 0, 0, 0.0
    next_log, next_eval, next_ckpt = a.log_every, (a.eval_every or math.inf), (a.checkpoint_every or math.inf)
    last_log_t, last_log_step, last_log_upd = time.time(), 0, 0
    stop_reason = "total_steps"
    bar = tqdm(total=a.total_steps, unit="step", unit_scale=True, disable=not a.progress,
               file=sys.stderr, mininterval=2.0, smoothing=0.05)
    while step < a.total_steps:
        eps = epsilon_at(step, a)
        actions = agent.act(obs, eps, rng)
        next_obs, rewards, term, trunc, info = env.step(actions)
        done = term | trunc
        real_next = info["final_obs"] if "final_obs" in info else next_obs
        if a.late_penalty and "final_info" in info:
            late = info["_final_info"] & ~info["final_info"]["on_time"]
            rewards = rewards - a.late_penalty * late
        tr = nstep.push(obs, actions, rewards * a.reward_scale, real_next, done)
        if tr[0].shape[0]:
            rb.add(*tr)
        obs = next_obs
        step += env.num_envs
        bar.update(env.num_envs)

        if "final_info" in info:
            fi, mask = info["final_info"], info["_final_info"]
            for i in np.flatnonzero(mask):
                recent.append({"return": float(fi["return"][i]), "success": bool(fi["success"][i]),
                               "on_time": bool(fi["on_time"][i]), "collided": bool(fi["collided"][i]),
                               "nfz": bool(fi["nfz"][i]),
                               "ratio": float(fi["collected"][i] / fi["total"][i]) if fi["total"][i] > 0 else 1.0})
                episodes += 1

        if step >= a.learning_starts:
            update_credit += a.replay_ratio * env.num_envs
            while update_credit >= 1.0:
                loss, qm = agent.update(rb.sample(acfg.batch_size))
                losses.append(loss)
                qs.append(qm)
                update_credit -= 1.0

        if step >= next_log or step >= a.total_steps:
            next_log += a.log_every
            now = time.time()
            succ = [e for e in recent if e["success"]]
            row = {
                "env_steps": step, "updates": agent.updates, "episodes": episodes,
                "mean_return": np.mean([e["return"] for e in recent]) if recent else "",
                "sr": np.mean([e["success"] for e in recent]) if recent else "",
                "dr": np.mean([e["ratio"] for e in succ]) if succ else "",
                "tr": np.mean([e["on_time"] for e in recent]) if recent else "",
                "cr": np.mean([e["collided"] for e in recent]) if recent else "",
                "nr": np.mean([e["nfz"] for e in recent]) if recent else "",
                "loss": np.mean(losses) if losses else "", "q_mean": np.mean(qs) if qs else "",
                "epsilon": eps, "wall_s": round(now - t_start, 2),
                "env_steps_per_s": round((step - last_log_step) / max(now - last_log_t, 1e-9), 1),
                "updates_per_s": round((agent.updates - last_log_upd) / max(now - last_log_t, 1e-9), 1),
            }
            row = {k: (round(float(v), 5) if isinstance(v, (float, np.floating)) else v) for k, v in row.items()}
            prog_w.writerow(row)
            prog_f.flush()
            progress_rows.append(row)
            losses.clear()
            qs.clear()
            last_log_t, last_log_step, last_log_upd = now, step, agent.updates
            fmt = lambda v, pc=True: "-" if v == "" else (f"{100 * v:.0f}%" if pc else f"{v:.3g}")  # noqa: E731
            bar.set_postfix_str(f"ret {fmt(row['mean_return'], False)} SR {fmt(row['sr'])} DR {fmt(row['dr'])} "
                                f"CR {fmt(row['cr'])} loss {fmt(row['loss'], False)} eps {eps:.2f} "
                                f"upd {agent.updates}", refresh=False)
        if step >= next_eval:
            next_eval += a.eval_every
            r = validate(step)
            tqdm.write(f"[valid {step}] SR {100 * r['sr']:.1f}% DR {100 * r['dr']:.1f}% TR {100 * r['tr']:.1f}% "
                       f"CR {100 * r['cr']:.1f}% NR {100 * r['nr']:.1f}% ret {r['return']:.1f}", file=sys.stderr)
        if step >= next_ckpt:
            next_ckpt += a.checkpoint_every
            checkpoint(step, episodes)
        if a.max_wall_s > 0 and time.time() - t_start >= a.max_wall_s:
            stop_reason = "max_wall_s"
            break
    bar.close()

    # ---- final validation and artefacts
    r = validate(step)
    print(f"[valid final {step}] SR {100 * r['sr']:.1f}% DR {100 * r['dr']:.1f}% TR {100 * r['tr']:.1f}% "
          f"CR {100 * r['cr']:.1f}% NR {100 * r['nr']:.1f}% ret {r['return']:.1f}", file=sys.stderr)
    checkpoint(step, episodes)
    torch.save(agent.q.state_dict(), out / "policy.pt")
    prog_f.close()
    val_f.close()
    wall = time.time() - t_start
    record = {
        "command": prov.command("uavjam_rl.train", (sys.argv[1:] if argv is None else argv)),
        "args": _jsonable(dataclasses.asdict(a)),
        "agent_config": _jsonable(dataclasses.asdict(acfg)),
        "world_config": _jsonable(vars(wcfg)),
        "seed": a.seed,
        "seeds": {"train_world_seed": train_seed, "valid_world_seed": valid_seed,
                  "convention": "training >= 1_000_000 + seed, validation 2_000_000 + seed, "
                                "evaluation < 1_000_000 (default 1000)"},
        **static_prov,
        "git_at_end": prov.git_record(),
        "obs_size": obs_size, "n_actions": n_actions,
        "network": agent.q.arch(),
        "env_steps": step, "updates": agent.updates, "episodes": episodes,
        "wall_s": round(wall, 1), "stop_reason": stop_reason,
        "policy": {"file": "policy.pt", "sha256": prov.sha256_file(out / "policy.pt"),
                   "what": "online net at the end of training"},
        "policy_best": {"file": "policy_best.pt", "sha256": prov.sha256_file(out / "policy_best.pt"),
                        "what": f"best validation score (mean of success x data ratio over "
                                f"{a.eval_episodes} episodes of seed {valid_seed})", **best},
        "final_validation": r,
    }
    (out / "provenance.json").write_text(json.dumps(prov.portable(_jsonable(record)), indent=2))
    plot_curves(out, progress_rows, valid_rows)
    env.close()
    print(f"done: {step} env steps, {agent.updates} updates, {episodes} episodes, {wall:.0f} s "
          f"({step / wall:.0f} env steps/s, {agent.updates / wall:.1f} updates/s); wrote {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
