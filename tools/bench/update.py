"""One D3QN gradient update on one core: where its time goes, today's learner beside the old one.

Usage:
  python -m tools.bench.update [--batch 256] [--updates 400] [--warmup 50] [--threads 1] [--json FILE]

What is timed: the update of uavjam_rl.d3qn.Agent on the typical UAV's network (149 features,
(256, 256, 128), batch-norm, dueling head, 37 actions) from a replay buffer of random states:
sample, double-DQN target (two forward passes, batch-norm in eval mode), the training forward
pass, backward, gradient clipping and the Adam step. Two learners run interleaved, update by
update, in this one process, so a load change on the machine hits both alike, and the table
gives medians (ms) with their ratio:

  * "old": the learner as it was before the profile (kept here only as the baseline): the nets'
    modes toggled with nn.Module.train()/eval() around the target and the training pass, the
    default (per-tensor, for-loop) Adam, clip_grad_norm_ without foreach;
  * "new": uavjam_rl.d3qn.Agent.update as it is (QNetwork.forward_bn, fused Adam, foreach clip).

Both compute the same update (the test suite checks forward_bn against forward); only the time
differs. Per-phase medians are timed for each with perf_counter around each phase.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Callable

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from uavjam_rl.d3qn import Agent, AgentConfig, ReplayBuffer, margin_loss

OBS, NA = 149, 37
PHASES = ("sample", "target", "forward", "backward", "clip", "adam")


def _old_update(agent: Agent, opt: torch.optim.Optimizer, rb: ReplayBuffer, bs: int, t: dict[str, list[float]]
                ) -> None:
    cfg = agent.cfg
    c0 = time.perf_counter()
    b = rb.sample(bs)
    c1 = time.perf_counter()
    with torch.no_grad():
        agent.q.eval()
        agent.target.eval()
        qt = agent.target(b["next_obs"])
        a_star = agent.q(b["next_obs"]).argmax(1, keepdim=True)
        y = b["rewards"] + cfg.gamma ** cfg.n_step * (1 - b["dones"]) * qt.gather(1, a_star).squeeze(1)
        agent.q.train()
    c2 = time.perf_counter()
    q_sa = agent.q(b["obs"]).gather(1, b["actions"].view(-1, 1)).squeeze(1)
    loss = F.smooth_l1_loss(q_sa, y)
    c3 = time.perf_counter()
    opt.zero_grad(set_to_none=True)
    loss.backward()
    c4 = time.perf_counter()
    nn.utils.clip_grad_norm_(agent.q.parameters(), cfg.grad_clip)
    c5 = time.perf_counter()
    opt.step()
    float(loss.item())
    c6 = time.perf_counter()
    for k, v in zip(PHASES, (c1 - c0, c2 - c1, c3 - c2, c4 - c3, c5 - c4, c6 - c5)):
        t[k].append(v)


def _new_update(agent: Agent, rb: ReplayBuffer, bs: int, t: dict[str, list[float]], margin_w: float) -> None:
    """Agent.update split into the same phases (the same calls, in the same order)."""
    from uavjam_rl.d3qn import td_target
    cfg = agent.cfg
    c0 = time.perf_counter()
    b = rb.sample(bs)
    c1 = time.perf_counter()
    y = td_target(agent.q, agent.target, b["rewards"], b["next_obs"], b["dones"], cfg.gamma ** cfg.n_step, True)
    c2 = time.perf_counter()
    q_all = agent.q.forward_bn(b["obs"], bn_train=True)
    loss = F.smooth_l1_loss(q_all.gather(1, b["actions"].view(-1, 1)).squeeze(1), y)
    if margin_w > 0:
        loss = loss + margin_w * margin_loss(q_all, b["expert"], cfg.margin)
    c3 = time.perf_counter()
    agent.opt.zero_grad(set_to_none=True)
    loss.backward()
    c4 = time.perf_counter()
    nn.utils.clip_grad_norm_(agent.q.parameters(), cfg.grad_clip, foreach=True)
    c5 = time.perf_counter()
    agent.opt.step()
    float(loss.item())
    c6 = time.perf_counter()
    for k, v in zip(PHASES, (c1 - c0, c2 - c1, c3 - c2, c4 - c3, c5 - c4, c6 - c5)):
        t[k].append(v)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.bench.update", description=__doc__.splitlines()[0])
    ap.add_argument("--batch", type=int, default=256, help="transitions per update (default: %(default)s)")
    ap.add_argument("--updates", type=int, default=400, help="timed updates per learner (default: %(default)s)")
    ap.add_argument("--warmup", type=int, default=50, help="untimed updates first (default: %(default)s)")
    ap.add_argument("--threads", type=int, default=1, help="torch threads (default: %(default)s)")
    ap.add_argument("--json", type=Path, default=None, help="write the figures here")
    a = ap.parse_args(argv)
    if a.batch <= 0 or a.updates <= 0 or a.warmup < 0 or a.threads <= 0:
        ap.error("--batch, --updates and --threads must be > 0, --warmup >= 0")
    torch.manual_seed(0)
    torch.set_num_threads(a.threads)
    g = np.random.default_rng(0)
    n = 50_000
    rb = ReplayBuffer(n, OBS, seed=0)
    rb.add(g.normal(size=(n, OBS)).astype(np.float32), g.integers(0, NA, n), g.normal(size=n),
           g.normal(size=(n, OBS)).astype(np.float32), (g.random(n) < 0.01).astype(np.float32),
           g.integers(-1, NA, n))
    cfg = AgentConfig(n_step=3, target_sync=10 ** 9)
    old, new, dem = Agent(OBS, NA, cfg), Agent(OBS, NA, cfg), Agent(OBS, NA, cfg)
    old_opt = torch.optim.Adam(old.q.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)  # the old default
    runs: dict[str, Callable[[dict[str, list[float]]], None]] = {
        "old": lambda t: _old_update(old, old_opt, rb, a.batch, t),
        "new": lambda t: _new_update(new, rb, a.batch, t, 0.0),
        "new + margin loss": lambda t: _new_update(dem, rb, a.batch, t, 1.0),
    }
    times: dict[str, dict[str, list[float]]] = {k: {p: [] for p in PHASES} for k in runs}
    scratch: dict[str, list[float]] = {p: [] for p in PHASES}
    for _ in range(a.warmup):
        for f in runs.values():
            f(scratch)
    for _ in range(a.updates):
        for k, f in runs.items():
            f(times[k])
    med = {k: {p: float(np.median(v[p])) * 1e3 for p in PHASES} for k, v in times.items()}
    tot = {k: float(np.median(np.sum([v[p] for p in PHASES], axis=0))) * 1e3 for k, v in times.items()}
    print(f"one update, batch {a.batch}, {a.threads} thread(s), median of {a.updates} interleaved updates (ms):")
    print("| learner | " + " | ".join(PHASES) + " | total | vs old |")
    print("| --- |" + " ---: |" * (len(PHASES) + 2))
    for k in runs:
        print(f"| {k} | " + " | ".join(f"{med[k][p]:.2f}" for p in PHASES) +
              f" | {tot[k]:.2f} | {tot['old'] / tot[k]:.2f}x |")
    if a.json:
        a.json.parent.mkdir(parents=True, exist_ok=True)
        a.json.write_text(json.dumps({"batch": a.batch, "threads": a.threads, "updates": a.updates,
                                      "phase_ms": med, "total_ms": tot}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
