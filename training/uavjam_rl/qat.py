"""Quantisation-aware distillation: make a trained D3QN policy int8-representable for libuavjam.

  python -m uavjam_rl.qat --teacher training/policies/none_d100/teacher.pt \
      --out training/policies/none_d100/policy.pt          # or: make qat NAME=none_d100

Why. `make export` rounds the folded float weights to int8 per output channel. For a policy trained in
float, that rounding alone moves the greedy action in 3-4% of rollout states (the top-2 Q gap has a
median of 0.1% of max|Q|: near-ties that 8-bit weights cannot resolve). The remedy is to make the
committed float model itself int8-representable: its folded weights lie exactly on the int8
per-channel grid that the export uses, so the exported int path differs from it only by the int16
activations and the rounding of the biases.

What. A student with the teacher's shapes, initialised from the teacher's batch-norm-folded weights,
whose weights pass through a fake quantiser in every forward pass (per output row, symmetric, 127
levels, straight-through gradient; in the first layer in the export's units, i.e. the weight times
the per-feature input scale, which is fixed here and stored with the student). It is fitted to the
teacher's Q-values (squared error on Q plus `gap_weight` x squared error on Q - max Q, the quantity
the greedy action depends on) on states from greedy rollouts:
  * round 0: the teacher's rollouts in the distillation worlds;
  * rounds 1..dagger_rounds: the student's own rollouts, labelled by the teacher (DAgger), so the
    student is fitted where it actually flies.
The distillation worlds (--worlds): `training` (default), the teacher's own training world as its
provenance records it (no jammer for the no-defence policy, the virtual jammer for VJ, threshold 3.9
for HST), so that distillation shows the student nothing its teacher was not trained on: a
no-defence student never sees a jammed state. `wide` is instead: no jammer, a continuous ground jammer at
(0, 0) and at `random_jammers` positions drawn from the seed, and a periodic jammer at (0, 0)
(measured on none_d100: that student did better under attack than its teacher, 70.6% against 67.3%
SR at (0, 0) on the same 5000 test episodes of seed 1000; fitted on attacked states, it is no longer a
clean no-defence policy, whatever the cause).

World seeds QAT_SEED_BASE + 100 x seed + round (held-out states: + 99) are disjoint from training
(1e6 + s), validation (2e6 + s; used here only for the reported SR/DR check), export calibration
(3e6) and evaluation (1000) seeds. The teacher is never changed.

Output. `policy.pt`: a state dict of the ordinary QNetwork (loads with uavjam_rl.evaluate.load_policy),
with the snapped grid weights in the linear layers and identity batch-norms (mean 0, var 1 - eps,
gain 1, shift 0). `provenance.json` beside it: the teacher's training provenance plus a "qat"
section (teacher path and sha256, arguments, command, the stored input scale, loss and agreement
figures, a validation-seed SR/DR check of teacher and student, timing). uavjam_rl.export reads that
section: with it, the first layer uses the stored input scale and the weights are rounded to
nearest, which recovers the student's grid exactly (checked there).

A defence against the intelligent UAV jammer (a teacher whose provenance has a frozen_jammer) is distilled in its
own training world with that jammer flying (its committed blob, found by sha256: uavjam_rl.defence.recorded_jammer),
and its SR/DR check flies the same world; the wide worlds are refused for it.
"""
from __future__ import annotations

import dataclasses
import json
import shlex
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import numpy.typing as npt
import torch
from tqdm import tqdm

from uavjam_rl import export as E
from uavjam_rl import provenance as prov
from uavjam_rl.d3qn import QNetwork
from uavjam_rl.evaluate import load_policy, run_episodes
from uavjam_rl.metrics import summarize
from uavjam_rl.scenario import load_scenario
from uavjam_rl.world import REPO_ROOT, JammerKind, WorldConfig

QAT_SEED_BASE = 4_000_000
DEAD_ROW = 1e-6  # a row whose largest weight is below this fraction of the layer's largest is flushed to 0
GENERATOR = "training/uavjam_rl/qat.py"


@dataclass
class Args:
    teacher: Path = Path("training/policies/none_d100/teacher.pt")
    out: Path = Path("training/policies/none_d100/policy.pt")
    seed: int = 1
    steps: int = 3000               # Adam steps per round
    dagger_rounds: int = 1          # rounds on the student's own rollouts after round 0
    batch: int = 1024
    lr: float = 3e-5
    gap_weight: float = 10.0
    episodes: int = 800             # greedy rollouts per round, split evenly over the distillation worlds
    worlds: str = "training"        # training: the teacher's training world only; wide: see the docstring
    random_jammers: int = 2         # wide: continuous ground jammers at positions drawn in [-30, 30]^2
    holdout_states: int = 30000     # held-out teacher-rollout states for the agreement figures
    check_episodes: int = 500       # validation-seed SR/DR check of teacher and student (0: skip)
    threads: int = 1
    progress: bool = True


def parse_args(argv: Sequence[str] | None = None) -> Args:
    import argparse
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for f in dataclasses.fields(Args):
        d = f.default
        if isinstance(d, bool):
            ap.add_argument(f"--{f.name.replace('_', '-')}", action=argparse.BooleanOptionalAction, default=d)
        else:
            ap.add_argument(f"--{f.name.replace('_', '-')}", type=type(d), default=d)
    a = Args(**vars(ap.parse_args(argv)))
    if a.steps < 1 or a.batch < 1 or a.episodes < 1 or a.dagger_rounds < 0 or not a.lr > 0:
        raise SystemExit("qat: steps, batch and episodes must be >= 1, dagger-rounds >= 0, lr > 0")
    if a.worlds not in ("training", "wide"):
        raise SystemExit(f"qat: --worlds must be training or wide, got {a.worlds!r}")
    if a.teacher.resolve() == a.out.resolve():
        raise SystemExit("qat: --out must differ from --teacher (the teacher is kept)")
    return a


# ----------------------------------------------------------------------------- worlds and states
def training_world(tmeta: dict[str, Any]) -> WorldConfig:
    """The teacher's training world, from the world_config its provenance records (uavjam_rl.train)."""
    wc = tmeta.get("world_config")
    if not isinstance(wc, dict):
        raise SystemExit("qat: the teacher's provenance.json has no world_config")
    return WorldConfig(**wc)


def distill_configs(meta: dict[str, Any], scenario: Path, seed: int, n_random: int) -> list[tuple[str, WorldConfig]]:
    """The `wide` distillation worlds: no jammer, continuous at (0,0) and at n_random drawn positions, and the
    scenario's first periodic jammer (jammers.periodic[0]) at (0,0)."""
    base, jam00 = E.world_configs(meta, scenario)
    rng = np.random.default_rng(QAT_SEED_BASE + seed)
    out = [("no jammer", base), ("continuous (0,0)", jam00)]
    for p in rng.uniform(-30.0, 30.0, size=(n_random, 2)).round(1):
        out.append((f"continuous ({p[0]:g},{p[1]:g})", replace(jam00, jammer_pos=(float(p[0]), float(p[1])))))
    per = load_scenario(scenario).jammers.periodic[0]
    out.append((f"periodic (0,0) 1e-3/{1e-3 / per.power_w:.2g} W {per.on_s_per_min:g} s",
                replace(jam00, jammer=JammerKind.PERIODIC, jammer_power_w=per.power_w, jammer_on_s=per.on_s_per_min)))
    return out


def rollout_states(policy: Any, cfgs: Sequence[tuple[str, WorldConfig]], episodes: int, seed: int,
                   scenario: Path, jammer: Any = None) -> npt.NDArray[np.float32]:
    """Observations of greedy rollouts of policy(obs) -> actions: `episodes` split evenly over the worlds (with the
    frozen UAV jammer `jammer` flying in them, for a defence)."""
    rec: list[npt.NDArray[np.float32]] = []

    def fn(obs: npt.NDArray[np.float32], world: Any) -> npt.NDArray[np.int64]:
        rec.append(np.array(obs, dtype=np.float32, copy=True))
        return policy(obs)

    per_world = max(1, -(-episodes // len(cfgs)))
    for _, c in cfgs:
        run_episodes(fn, per_world, seed, c, None if jammer is None else E.JAMMER_BATCH, scenario=scenario,
                     jammer=jammer)
    return np.concatenate(rec, axis=0)


# ----------------------------------------------------------------------------- student
class Student(torch.nn.Module):
    """Folded dueling MLP whose weights are fake-quantised to the export's int8 per-row grid."""

    def __init__(self, fm: dict[str, Any], in_scale: npt.NDArray[np.float64]) -> None:
        super().__init__()
        layers = list(fm["hidden"]) + [fm["adv"], fm["value"]]
        self.w = torch.nn.ParameterList([torch.nn.Parameter(torch.tensor(w, dtype=torch.float64)) for w, _ in layers])
        self.b = torch.nn.ParameterList([torch.nn.Parameter(torch.tensor(b, dtype=torch.float64)) for _, b in layers])
        self.register_buffer("col0", torch.tensor(in_scale, dtype=torch.float64))
        self.n_hidden = len(fm["hidden"])

    def qweight(self, k: int) -> torch.Tensor:
        """Layer k's weights on the grid: rows scaled by max|row| / 127 (layer 0 in units of the input scale)."""
        w = self.w[k]
        we = w * self.col0 if k == 0 else w
        m = we.detach().abs().amax(1, keepdim=True)
        live = m > DEAD_ROW * m.max()  # rows of ~0 weights (dead units left by weight decay) flush to 0
        sw = m.clamp_min(1e-30) / E.Q8
        wq = torch.where(live, torch.clamp(torch.round(we / sw), -E.Q8, E.Q8) * sw, torch.zeros_like(we))
        wq = we + (wq - we).detach()  # straight-through
        return wq / self.col0 if k == 0 else wq

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        h = x
        for k in range(self.n_hidden):
            h = torch.relu(h @ self.qweight(k).T + self.b[k])
        adv = h @ self.qweight(self.n_hidden).T + self.b[self.n_hidden]
        v = h @ self.qweight(self.n_hidden + 1).T + self.b[self.n_hidden + 1]
        return v + adv - adv.mean(1, keepdim=True)

    @torch.no_grad()
    def greedy(self, obs: npt.NDArray[np.float32]) -> npt.NDArray[np.int64]:
        return self(torch.as_tensor(obs, dtype=torch.float64)).argmax(1).numpy()

    @torch.no_grad()
    def to_qnetwork(self, template: QNetwork) -> QNetwork:
        """An ordinary QNetwork: the snapped grid weights in its linear layers, identity batch-norms."""
        net = QNetwork(template.obs_size, template.n_actions, template.hidden, template.dueling)
        lin = [m for m in net.body if isinstance(m, torch.nn.Linear)]
        bns = [m for m in net.body if isinstance(m, torch.nn.BatchNorm1d)]
        for k, (L, bn) in enumerate(zip(lin, bns)):
            L.weight.copy_(self.qweight(k).float())
            L.bias.copy_(self.b[k].float())
            bn.weight.fill_(1.0)
            bn.bias.zero_()
            bn.running_mean.zero_()
            bn.running_var.fill_(1.0 - bn.eps)
        net.advantage.weight.copy_(self.qweight(self.n_hidden).float())
        net.advantage.bias.copy_(self.b[self.n_hidden].float())
        net.value.weight.copy_(self.qweight(self.n_hidden + 1).float())
        net.value.bias.copy_(self.b[self.n_hidden + 1].float())
        net.eval()
        return net


def input_scale(states: npt.NDArray[np.float32]) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float64]]:
    """Per-feature input scale as the export defines it (max|x| / 32767; 1 / 32767 for a feature never seen
    non-zero): (in_scale_inv as float32, as C stores it; the scale it implies, exactly)."""
    amax = np.abs(states.astype(np.float64)).max(axis=0)
    inv = (1.0 / (np.where(amax > 0, amax, 1.0) / E.Q16)).astype(np.float32)
    return inv, 1.0 / inv.astype(np.float64)


def agreement(q_ref: npt.NDArray[np.float64], q: npt.NDArray[np.float64]) -> float:
    return float(np.mean(q_ref.argmax(1) == q.argmax(1)))


def check_sr_dr(net: QNetwork, cfgs: Sequence[tuple[str, WorldConfig]], episodes: int, seed: int,
                scenario: Path, jammer: Any = None) -> dict[str, dict[str, float]]:
    out = {}
    for lab, c in cfgs:
        m = summarize(run_episodes(net, episodes, seed, c, None if jammer is None else E.JAMMER_BATCH,
                                   scenario=scenario, jammer=jammer))
        out[lab] = {"sr": m.sr.value, "dr": m.dr.value, "tr": m.tr.value}
    return out


# ----------------------------------------------------------------------------- the run, section by section
@dataclass
class Teacher:
    """The trained float policy, its provenance and the distillation worlds."""

    net: QNetwork
    tmeta: dict[str, Any]          # its provenance.json
    meta: dict[str, Any]           # its training arguments (uavjam_rl.export.load_meta)
    scenario: Path
    cfgs: list[tuple[str, WorldConfig]]
    jammer: Any = None             # a defence's frozen UAV jammer (uavjam_rl.defence.recorded_jammer), else None

    def q(self, x: npt.NDArray[np.float32]) -> npt.NDArray[np.float64]:
        return E.torch_q(self.net, x)

    def greedy(self, x: npt.NDArray[np.float32]) -> npt.NDArray[np.int64]:
        return self.q(x).argmax(1)


def seed_everything(a: Args) -> None:
    torch.manual_seed(a.seed)
    np.random.seed(a.seed)
    torch.set_num_threads(a.threads)


def load_teacher(a: Args) -> Teacher:
    """The teacher and its worlds: its own training world, or the `wide` set."""
    net, tmeta = load_policy(a.teacher)
    if tmeta is None:
        raise SystemExit(f"qat: no provenance.json beside {a.teacher}")
    meta = E.load_meta(a.teacher)
    scenario = Path(meta["scenario"])
    tw = training_world(tmeta)
    jammer = None
    if "defence" in meta:  # a defence against the UAV jammer: only its training world, with its frozen jammer
        from uavjam_rl import defence as dfn
        if a.worlds != "training":
            raise SystemExit("qat: a defence against the UAV jammer distils in its training world only (--worlds "
                             "training)")
        try:
            jammer = dfn.recorded_jammer(meta["defence"]["frozen_jammer"])
        except ValueError as e:
            raise SystemExit(f"qat: {e}") from None
    cfgs = ([(f"training world{'' if jammer is None else ' against ' + jammer.name}", tw)] if a.worlds == "training"
            else distill_configs(meta, scenario, a.seed, a.random_jammers))
    print(f"qat: teacher {a.teacher} ({prov.sha256_file(a.teacher)[:12]}), worlds: " + "; ".join(l for l, _ in cfgs))
    return Teacher(net, tmeta, meta, scenario, cfgs, jammer)


def teacher_states(a: Args, t: Teacher, seed0: int) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float32]]:
    """Round 0's states (the teacher's rollouts) and the held-out states for the agreement figures."""
    xs = rollout_states(t.greedy, t.cfgs, a.episodes, seed0, t.scenario, t.jammer)
    hold = rollout_states(t.greedy, t.cfgs, max(8, a.episodes // 4), seed0 + 99, t.scenario, t.jammer)
    hold = hold[np.random.default_rng(a.seed).choice(len(hold), min(a.holdout_states, len(hold)), replace=False)]
    return xs, hold


def _agree_holdout(student: Student, q_hold: npt.NDArray[np.float64], hold: npt.NDArray[np.float32]) -> float:
    with torch.no_grad():
        return agreement(q_hold, student(torch.tensor(hold, dtype=torch.float64)).numpy())


def distil(a: Args, t: Teacher, student: Student, xs: npt.NDArray[np.float32], hold: npt.NDArray[np.float32],
           q_hold: npt.NDArray[np.float64], seed0: int, t0: float) -> list[dict[str, Any]]:
    """Round 0 on the teacher's states, then the DAgger rounds on the student's own; the per-round history."""
    opt = torch.optim.Adam(student.parameters(), lr=a.lr)
    gen = torch.Generator().manual_seed(a.seed)
    x_all = torch.tensor(xs, dtype=torch.float64)
    t_all = torch.tensor(t.q(xs))
    history: list[dict[str, Any]] = []
    for rnd in range(a.dagger_rounds + 1):
        if rnd > 0:  # DAgger: the student's own states, labelled by the teacher
            new = rollout_states(student.greedy, t.cfgs, a.episodes, seed0 + rnd, t.scenario, t.jammer)
            x_all = torch.cat([x_all, torch.tensor(new, dtype=torch.float64)])
            t_all = torch.cat([t_all, torch.tensor(t.q(new))])
        bar = tqdm(range(a.steps), desc=f"qat round {rnd}", unit="step", disable=not a.progress, mininterval=5)
        loss_sum = 0.0
        for it in bar:
            idx = torch.randint(0, x_all.shape[0], (a.batch,), generator=gen)
            q, tt = student(x_all[idx]), t_all[idx]
            gap = (q - q.max(1, keepdim=True).values) - (tt - tt.max(1, keepdim=True).values)
            loss = ((q - tt) ** 2).mean() + a.gap_weight * (gap ** 2).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
            loss_sum += float(loss.detach())
            if (it + 1) % 500 == 0:
                bar.set_postfix(loss=f"{loss_sum / 500:.3g}")
                loss_sum = 0.0
        ag = _agree_holdout(student, q_hold, hold)
        history.append({"round": rnd, "states": int(x_all.shape[0]), "agree_teacher_holdout": ag,
                        "wall_s": round(time.time() - t0, 1)})
        print(f"qat round {rnd}: {x_all.shape[0]} states, student vs teacher on held-out states {100 * ag:.2f}%")
    return history


def grid_checks(student: Student, t: Teacher, hold: npt.NDArray[np.float32], q_hold: npt.NDArray[np.float64],
                inv: npt.NDArray[np.float32]) -> tuple[QNetwork, dict[str, Any]]:
    """The saved float model is the student, and the export's int path decides like it; refuses weights off the grid."""
    net = student.to_qnetwork(t.net)
    q_net = E.torch_q(net, hold)
    with torch.no_grad():
        q_st = student(torch.tensor(hold, dtype=torch.float64)).numpy()
    qm = E.quantise(E.fold(net), hold[:4000], 16, bias_correction=False, gptq=False, in_scale_inv=inv)
    grid_err = E.round_error(qm)
    res_floored = E.floored_rows(qm)
    io = E.int_forward(qm, hold)
    res = {"student_vs_teacher": agreement(q_hold, q_net),
           "saved_vs_student": agreement(q_st, q_net), "saved_max_abs_dq": float(np.abs(q_st - q_net).max()),
           "int_vs_student": float(np.mean(io["action"] == q_net.argmax(1))),
           "grid_max_err_lsb": grid_err, "floored_rows": res_floored, "holdout_states": int(len(hold))}
    print(f"qat: held-out states: saved student vs teacher {100 * res['student_vs_teacher']:.2f}%, int path (Q16) vs "
          f"saved student {100 * res['int_vs_student']:.2f}%, max |w/step - round| {grid_err:.2g} LSB, "
          f"{res_floored} near-zero rows on a floored step")
    if grid_err > 1e-3:
        raise SystemExit(f"qat: saved weights are off the int8 grid by {grid_err:.3g} LSB")
    return net, res


def sr_dr_checks(a: Args, t: Teacher, net: QNetwork) -> dict[str, Any]:
    """SR / DR of teacher and student on validation-seed episodes, no jammer and continuous at (0,0) (0: skip)."""
    if not a.check_episodes:
        return {}
    vs = prov.VALID_SEED_BASE + a.seed
    if t.jammer is not None:
        cases = list(t.cfgs)
    else:
        two = E.world_configs(t.meta, t.scenario)
        cases = [("no jammer", two[0]), ("continuous (0,0)", two[1])]
    checks = {"seed": vs, "episodes": a.check_episodes,
              "teacher": check_sr_dr(t.net, cases, a.check_episodes, vs, t.scenario, t.jammer),
              "student": check_sr_dr(net, cases, a.check_episodes, vs, t.scenario, t.jammer)}
    for who in ("teacher", "student"):
        print(f"qat check ({a.check_episodes} episodes of validation seed {vs}) {who}: " + "; ".join(
            f"{lab} SR {100 * r['sr']:.1f} DR {100 * r['dr']:.1f}" for lab, r in checks[who].items()))
    return checks


def _rel(p: Path) -> str:
    try:
        return str(p.resolve().relative_to(REPO_ROOT))
    except ValueError:
        return str(p)


def write_outputs(a: Args, argv: Sequence[str] | None, t: Teacher, net: QNetwork, record: dict[str, Any],
                  t0: float) -> Path:
    """policy.pt, and provenance.json beside it: the teacher's with the "qat" section."""
    a.out.parent.mkdir(parents=True, exist_ok=True)
    torch.save(net.state_dict(), a.out)
    cmd = "python -m uavjam_rl.qat " + " ".join(shlex.quote(s) for s in (sys.argv[1:] if argv is None else argv))
    pj = a.out.parent / "provenance.json"
    tpj = a.teacher.parent / "provenance.json"
    out_meta = json.loads(tpj.read_text())
    out_meta["qat"] = {
        "generator": GENERATOR, "command": cmd, "teacher": _rel(a.teacher),
        "teacher_sha256": prov.sha256_file(a.teacher), "policy_sha256": prov.sha256_file(a.out),
        "args": {k: (str(v) if isinstance(v, Path) else v) for k, v in dataclasses.asdict(a).items()},
        "worlds": [lab for lab, _ in t.cfgs], "world_configs": [dataclasses.asdict(c) for _, c in t.cfgs],
        **record, "wall_s": round(time.time() - t0, 1), "git": prov.git_record(), "software": prov.software_record()}
    pj.write_text(json.dumps(out_meta, indent=2) + "\n")
    return pj


def main(argv: Sequence[str] | None = None) -> int:
    a = parse_args(argv)
    t0 = time.time()
    seed_everything(a)
    t = load_teacher(a)
    seed0 = QAT_SEED_BASE + 100 * a.seed
    xs, hold = teacher_states(a, t, seed0)
    inv, s_in = input_scale(np.concatenate([xs, hold]))
    student = Student(E.fold(t.net), s_in)
    q_hold = t.q(hold)
    init_agree = _agree_holdout(student, q_hold, hold)
    print(f"qat: {len(xs)} teacher-rollout states; student at init (teacher rounded to nearest) agrees with the "
          f"teacher on {100 * init_agree:.2f}% of {len(hold)} held-out states")
    history = distil(a, t, student, xs, hold, q_hold, seed0, t0)
    net, res = grid_checks(student, t, hold, q_hold, inv)
    checks = sr_dr_checks(a, t, net)
    record = {"world_seeds": [seed0 + r for r in range(a.dagger_rounds + 1)], "holdout_seed": seed0 + 99,
              "init_agree_teacher_holdout": init_agree, "rounds": history, **res,
              "in_scale_inv": [float(v) for v in inv], "check": checks}
    pj = write_outputs(a, argv, t, net, record, t0)
    print(f"wrote {a.out} and {pj} in {time.time() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
