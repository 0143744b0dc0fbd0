"""PROTOTYPE (not wired into make, not used by any table): quantisation-aware distillation of a
committed policy into a student whose folded weights lie on the int8 per-channel grid.

Why: the int8 weights of `make export` cap the int path's agreement with the trained float model
at ~96-97% (near-tie Q values; see training/export.py). If the committed float model is itself
int8-representable, the int path differs from it only by the int16 activations.

  PYTHONPATH=. .venv/bin/python training/experiments/qat_prototype.py \
      --policy training/policies/none_d100/policy.pt --steps 3000 --episodes 2000

Measured on 2026-12-14 (none_d100, 3000 Adam steps of batch 1024 at lr 3e-5 on 120k rollout states,
~1 min on 2 cores): student vs teacher greedy agreement 90.7% (the near-ties again); int path
(Q16, the export's arithmetic) vs the student 99.84% on 100k rollout states of seed 1000, mean |dQ|
6e-4; SR/DR/TR over 2000 episodes of seed 1000: no jammer teacher 98.7/97.3/99.2, student
98.8/97.4/99.2; jammer at (0,0) teacher 66.8/78.6/67.4, student 71.4/78.6/71.8.
To make it the product: a batch-norm-free QNetwork variant (or identity batch-norms) so the student
is a committed policy, export of the student with nearest rounding, and every table re-run.
"""
from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

import numpy as np
import torch

from training import export as E
from training import provenance as prov
from training.evaluate import load_policy, run_episodes
from training.metrics import summarize
from training.world import JammerKind, WorldConfig


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--policy", type=Path, default=Path("training/policies/none_d100/policy.pt"))
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--lr", type=float, default=3e-5)
    ap.add_argument("--episodes", type=int, default=2000, help="SR/DR check of teacher and student (0: skip)")
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args()
    torch.manual_seed(a.seed)
    net, _ = load_policy(a.policy)
    meta = E.load_meta(a.policy)
    scen = Path(meta["scenario"])
    cfgs = E.world_configs(meta, scen)
    calib = E.sample_states(net, 4000, E.CALIB_SEED, cfgs, scen, 32)
    train_x = E.sample_states(net, 120000, E.CALIB_SEED + 1, cfgs, scen, 500)
    test_x = E.sample_states(net, 100000, prov.EVAL_SEED_DEFAULT, cfgs, scen, 666)
    fm = E.fold(net)
    amax = np.abs(calib.astype(np.float64)).max(0)
    s_in = np.where(amax > 0, amax, 1.0) / E.Q16
    s_in = 1.0 / (1.0 / s_in).astype(np.float32).astype(np.float64)  # the scale C applies
    layers = list(fm["hidden"]) + [fm["adv"], fm["value"]]
    ws = [torch.nn.Parameter(torch.tensor(w)) for w, _ in layers]
    bs = [torch.nn.Parameter(torch.tensor(b)) for _, b in layers]
    col0 = torch.tensor(s_in)
    nh = len(fm["hidden"])

    def fq(w: torch.Tensor, k: int) -> torch.Tensor:
        """int8 per-row fake quantisation (straight-through), in the export's units (input scale in layer 0)."""
        we = w * col0 if k == 0 else w
        sw = we.detach().abs().amax(1, keepdim=True).clamp_min(1e-12) / E.Q8
        wq = we + (torch.clamp(torch.round(we / sw), -E.Q8, E.Q8) * sw - we).detach()
        return wq / col0 if k == 0 else wq

    def fwd(x: torch.Tensor) -> torch.Tensor:
        h = x
        for k in range(nh):
            h = torch.relu(h @ fq(ws[k], k).T + bs[k])
        adv = h @ fq(ws[nh], nh).T + bs[nh]
        v = h @ fq(ws[nh + 1], nh + 1).T + bs[nh + 1]
        return v + adv - adv.mean(1, keepdim=True)

    x = torch.tensor(train_x, dtype=torch.float64)
    t = torch.tensor(E.torch_q(net, train_x))
    opt = torch.optim.Adam(ws + bs, lr=a.lr)
    for it in range(a.steps):
        idx = torch.randint(0, x.shape[0], (1024,))
        q, tt = fwd(x[idx]), t[idx]
        gap = (q - q.max(1, keepdim=True).values) - (tt - tt.max(1, keepdim=True).values)
        loss = ((q - tt) ** 2).mean() + 10.0 * (gap ** 2).mean()
        opt.zero_grad()
        loss.backward()
        opt.step()
        if it % 500 == 0:
            print(f"step {it}: loss {loss.item():.3g}", flush=True)
    with torch.no_grad():
        sw = [fq(w, k).numpy() for k, w in enumerate(ws)]
    sfm = {"hidden": [(sw[k], bs[k].detach().numpy()) for k in range(nh)],
           "adv": (sw[nh], bs[nh].detach().numpy()), "value": (sw[nh + 1], bs[nh + 1].detach().numpy())}
    _, sa, sv = E.float_forward(sfm, test_x)
    qs = sv[:, None] + sa - sa.mean(1, keepdims=True)
    print(f"student vs teacher greedy agreement: {np.mean(qs.argmax(1) == E.torch_q(net, test_x).argmax(1)):.4f}")
    io = E.int_forward(E.quantise(sfm, calib, 16, bias_correction=False, gptq=False), test_x)
    print(f"int path (Q16) vs student: {np.mean(io['action'] == qs.argmax(1)):.5f} on {len(test_x)} states, "
          f"mean |dQ| {np.abs(io['q'] - qs).mean():.3g}")
    if a.episodes:
        base = WorldConfig.from_scenario(deadline_s=100.0)
        student = lambda obs, world: E.float_forward(sfm, obs)[1].argmax(1)  # noqa: E731
        for lab, cfg in (("no jammer", base),
                         ("(0,0)", replace(base, jammer=JammerKind.CONTINUOUS, jammer_pos=(0.0, 0.0)))):
            for who, pol in (("teacher", net), ("student", student)):
                m = summarize(run_episodes(pol, a.episodes, prov.EVAL_SEED_DEFAULT, cfg))
                print(f"{lab:>9} {who}: SR {100 * m.sr.value:.1f} DR {100 * m.dr.value:.1f} TR {100 * m.tr.value:.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
