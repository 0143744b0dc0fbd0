"""Export a trained D3QN policy to a fixed-point C header for libuavjam (kind UAVJAM_MODEL_Q16 or Q8).

Usage:
  python -m uavjam_rl.export --policy training/runs/x/policy_best.pt --name NAME \
      [--calib-states 4000] [--in-bits 8|16] [--golden tests/data/golden_NAME.h] [--agreement N] \
      [--out NAME.h] [--blob NAME.ujpb]

Writes libuavjam/policies/<NAME>.h (and, with --golden, the golden vectors of the integer
arithmetic; with --blob, the policy blob of that header, written by tools/build/write_blob.c as
`make blobs` does). The arithmetic, identical in this file (`int_forward`, integer numpy) and in
libuavjam/src/policy.c:

  * Batch-norm folded into its linear layer with the eval statistics:
    W' = W * g / sqrt(var + eps) (per output row), b' = (b - mean) * g / sqrt(var + eps) + beta.
  * Input: a per-feature scale s_j = max|x_j| / QIN over the calibration states (QIN = 127 for
    int8 inputs, 32767 for int16; a feature that is always 0 in the calibration gets the range
    +-1 of a normalised feature, s_j = 1 / QIN). The C side stores
    in_scale_inv[j] = float32(1 / s_j) and quantises q_j = sat(rnd(x_j * in_scale_inv[j])) in
    float32 (the product, then a clamp to [-QIN, QIN], then round half away from zero by
    truncation and comparison of the exact fraction; NaN -> -QIN). The per-feature scale is
    folded into the columns of the first layer's weights (W'[:, j] * s_j), so features of small
    range (e.g. normalised powers near 1e-3) keep their precision instead of sharing the scale of
    the largest feature.
  * Weights: int8, symmetric, per output channel: sw_o = max_i |W'_oi| / 127, w in [-127, 127],
    rounded by GPTQ (default, --rounding gptq: column by column, each column's rounding error fed
    back into the columns not yet rounded through the inverse Hessian x^T x of the layer's
    calibration inputs) or to nearest (--rounding nearest). Biases: int32 in the accumulator scale s_acc_o = s_in_layer * sw_o, with bias
    correction (unless --no-bias-correction): b += mean over the calibration inputs of the layer
    of (W - dequantised W) h, which cancels the mean error of the weight rounding.
  * Hidden activations: int8 in [0, 127] (--in-bits 8, kind Q8) or int16 in [0, 32767] (--in-bits 16,
    kind Q16, the default for the committed policies) with one scale per layer s_h = max(h) / QA over the
    calibration states (h = the folded float model's post-ReLU output). Requantisation of the
    int32 accumulator: y = rnd(acc * M_o / 2^shift_o) with M_o in [2^30, 2^31) (Q31 mantissa of
    s_acc_o / s_h) and shift_o in [1, 62], the product in int64, rounding half away from zero on
    the magnitude (no right shift of a negative number), then ReLU as the clamp to [0, 127].
  * Advantage head: int32 outputs in one common scale s_A = min_o s_acc_o (every multiplier >= 1,
    so no precision is lost after the accumulator), saturating to +-(2^31 - 1); the greedy action
    is the integer argmax (ties to the lowest index), equal to the argmax of the real advantages up
    to quantisation. Value head: int32 in its accumulator scale, kept for reporting Q
    (Q = V + A[a] - mean(A) in float from adv_scale and value_scale).
  * Bound checked at export and by uavjam_model_check: per row |b_q| + sum_i |w_i| * QA <= 2^31 - 1,
    so no partial sum of the int32 accumulator of C can overflow.

Why int16 activations, and why the committed policies are int8-grid students (measured on the
trained no-defence policy, now training/policies/none_d100/teacher.pt, 100k rollout states of seed
1000): same greedy action as the float model 83.3% with int8 activations and nearest rounding (85.2%
with GPTQ), 90.7% with int16 activations, 96.7% with int16 + GPTQ (mean regret 4.6e-5 in Q). The rest
is the int8 weights themselves: the float top-2 Q gap has median 0.008 (0.1% of max|Q|); 12-bit
weights would be needed for 99.3%. So the committed policy.pt of each policy is made
int8-representable by training/uavjam_rl/qat.py (quantisation-aware distillation of the trained teacher.pt);
its provenance.json carries the input scale of its grid ("qat" section), and this exporter then uses
that scale and nearest rounding (--rounding auto), which recover the student's int8 weights exactly
(checked: max |w/step - w_int| < 1e-3 LSB, else the export stops). The int path then differs from
the float model only by the int16 activations and the rounding of the biases; results/export/*.json
has the agreement per committed policy. GPTQ stays for a policy that is not on a grid (and for Q8).

Calibration states: observations recorded from greedy rollouts of the float policy in the world
(uavjam_rl.evaluate.run_episodes), world seed CALIB_SEED (outside the training, validation and
evaluation seeds of uavjam_rl.provenance), half of the episodes without a jammer and half with a
continuous ground jammer at (0, 0); a random subset of --calib-states of them.

The intelligent jammer's policy (uavjam_rl.train_jammer; its provenance's feature_layout is `jammer`,
164 inputs) is exported the same way; its calibration and agreement states are jammer observations
from greedy rollouts of the float jammer policy in uavjam_rl.jammer_env.UavJammerVectorEnv, against the
frozen typical UAV and in the world configuration (power, deadlines) its provenance records (one case,
--calib-episodes episodes), and its envelope carries the jammer's deadline, speed, turn and power.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import shlex
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import numpy.typing as npt
import torch

from uavjam_rl import provenance as prov
from uavjam_rl.d3qn import QNetwork
from uavjam_rl.evaluate import load_policy, run_episodes
from uavjam_rl.jammer_env import UavJammerVectorEnv
from uavjam_rl.scenario import load_scenario, policy_scenario
from uavjam_rl.world import DEFAULT_SCENARIO, REPO_ROOT, JammerKind, Layout, WorldConfig

GENERATOR = "training/uavjam_rl/export.py"
MAGIC = 0x4D4A5655
FORMAT_VERSION = 2
KIND_Q8 = 2
KIND_Q16 = 3
CALIB_SEED = 3_000_000
Q8 = 127
Q16 = 32767
I32_MAX = 2**31 - 1


def act_max(in_bits: int) -> int:
    """Largest activation magnitude: 127 for int8 activations (kind Q8), 32767 for int16 (Q16)."""
    return Q8 if in_bits == 8 else Q16


# ----------------------------------------------------------------------------- integer helpers
def rnd_half_away(x: npt.NDArray[np.float64]) -> npt.NDArray[np.int64]:
    """Round half away from zero (offline: weights, biases)."""
    return (np.sign(x) * np.floor(np.abs(x) + 0.5)).astype(np.int64)


def quant_mult(m: float) -> tuple[int, int]:
    """m ~= M * 2^-shift with M in [2^30, 2^31), shift in [1, 62]."""
    if not (m > 0.0 and math.isfinite(m)):
        raise ValueError(f"requantisation multiplier {m!r} not positive and finite")
    f, e = math.frexp(m)  # m = f * 2^e, f in [0.5, 1)
    mant = int(round(f * 2**31))
    if mant == 2**31:
        mant, e = 2**30, e + 1
    shift = 31 - e
    if not (1 <= shift <= 62):
        raise ValueError(f"requantisation multiplier {m!r} needs shift {shift} outside [1, 62]")
    return mant, shift


def requant(acc: npt.NDArray[np.int64], mult: npt.NDArray[np.int64],
            shift: npt.NDArray[np.int64]) -> npt.NDArray[np.int64]:
    """rnd(acc * mult / 2^shift), half away from zero, on the magnitude (as policy.c)."""
    prod = acc.astype(np.int64) * mult.astype(np.int64)  # |acc| < 2^31, mult < 2^31: < 2^62
    mag = np.abs(prod)
    r = (mag + (np.int64(1) << (shift - 1))) >> shift
    return np.where(prod < 0, -r, r)


def quantise_input(x: npt.NDArray[Any], in_scale_inv: npt.NDArray[np.float32], qmax: int) -> npt.NDArray[np.int64]:
    """float32 x * in_scale_inv, clamp to [-qmax, qmax] (NaN -> -qmax), round half away (as policy.c)."""
    v = np.asarray(x, dtype=np.float32) * in_scale_inv.astype(np.float32)
    q = np.float32(qmax)
    v = np.where(v > q, q, v)
    v = np.where(~(v >= -q), -q, v).astype(np.float32)
    t = np.trunc(v).astype(np.float32)
    frac = (v - t).astype(np.float32)  # exact: |v| < 2^23
    out = t.astype(np.int64) + (frac >= np.float32(0.5)).astype(np.int64) - (frac <= np.float32(-0.5)).astype(np.int64)
    return out


# ----------------------------------------------------------------------------- model
def fold(net: QNetwork) -> dict[str, Any]:
    """Float64 folded model: hidden [(W, b)], adv (W, b), value (W, b)."""
    sd = {k: v.detach().double().numpy() for k, v in net.state_dict().items()}
    mods = list(net.body)
    hidden = []
    for i, m in enumerate(mods):
        if isinstance(m, torch.nn.Linear):
            bn = mods[i + 1]
            assert isinstance(bn, torch.nn.BatchNorm1d)
            w, b = sd[f"body.{i}.weight"], sd[f"body.{i}.bias"]
            g, beta = sd[f"body.{i + 1}.weight"], sd[f"body.{i + 1}.bias"]
            mean, var = sd[f"body.{i + 1}.running_mean"], sd[f"body.{i + 1}.running_var"]
            s = g / np.sqrt(var + bn.eps)
            hidden.append((w * s[:, None], (b - mean) * s + beta))
    if not net.dueling:
        raise ValueError("only the dueling head is exported")
    return {"hidden": hidden, "adv": (sd["advantage.weight"], sd["advantage.bias"]),
            "value": (sd["value.weight"], sd["value.bias"])}


def float_forward(fm: dict[str, Any], x: npt.NDArray[Any]) -> tuple[list[npt.NDArray[np.float64]], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    h = np.asarray(x, dtype=np.float64)
    hs = []
    for w, b in fm["hidden"]:
        h = np.maximum(h @ w.T + b, 0.0)
        hs.append(h)
    a = h @ fm["adv"][0].T + fm["adv"][1]
    v = (h @ fm["value"][0].T + fm["value"][1])[:, 0]
    return hs, a, v


def gptq_round(w: npt.NDArray[np.float64], sw: npt.NDArray[np.float64], x: npt.NDArray[np.float64],
               damp: float = 0.01) -> npt.NDArray[np.int64]:
    """int8 weights w ~= q * sw[:, None] chosen column by column so that the layer's output on the
    calibration inputs x (N, n_in; the layer's integer-domain inputs) stays close to the float one
    (GPTQ, Frantar et al. 2023): after rounding column i, its error is spread over the columns not
    yet rounded through the inverse Hessian of the layer's least-squares problem, H = x^T x / N.
    The per-channel scales sw are kept. Plain rounding is the special case H = identity."""
    w = np.array(w, dtype=np.float64, copy=True)
    n_in = w.shape[1]
    h = x.T @ x / max(1, x.shape[0])
    dead = np.diag(h) <= 0.0
    h[dead, dead] = 1.0          # an input never seen non-zero: its column is rounded plainly
    h += damp * float(np.mean(np.diag(h))) * np.eye(n_in)
    u = np.linalg.cholesky(np.linalg.inv(h)).T  # upper: inverse-Hessian rows for the updates
    q = np.zeros(w.shape, np.int64)
    for i in range(n_in):
        qi = np.clip(rnd_half_away(w[:, i] / sw), -Q8, Q8)
        q[:, i] = qi
        err = (w[:, i] - qi * sw) / u[i, i]
        w[:, i + 1:] -= np.outer(err, u[i, i + 1:])
    return q


def quantise(fm: dict[str, Any], calib: npt.NDArray[np.float32], in_bits: int = 8,
             bias_correction: bool = True, gptq: bool = False,
             in_scale_inv: npt.NDArray[np.float32] | None = None) -> dict[str, Any]:
    """The integer model (numpy int arrays, scales) from the folded float model and the calibration states.

    in_scale_inv: the input scale to use instead of calibrating it (a student of training/uavjam_rl/qat.py, whose
    first-layer weights lie on the grid of that scale). Each layer records round_err, the largest
    |w / step - w_int| of its weights in LSB: 0 (to float rounding) for a model on the int8 grid."""
    qin = act_max(in_bits)
    if in_scale_inv is None:
        amax = np.abs(calib.astype(np.float64)).max(axis=0)
        s_in = np.where(amax > 0, amax, 1.0) / qin  # a feature never seen non-zero: assume the range +-1
        in_scale_inv = (1.0 / s_in).astype(np.float32)
    else:
        in_scale_inv = np.asarray(in_scale_inv, dtype=np.float32)
        if in_scale_inv.shape != (calib.shape[1],) or not np.all(np.isfinite(in_scale_inv) & (in_scale_inv > 0)):
            raise ValueError(f"in_scale_inv must be {calib.shape[1]} positive finite values")
    s_in = 1.0 / in_scale_inv.astype(np.float64)  # the scale C applies, exactly
    hs, _, _ = float_forward(fm, calib)

    def qweights(w: npt.NDArray[np.float64], b: npt.NDArray[np.float64],
                 s_out: float) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.float64]]:
        # Per-channel scale: max|w| / 127, but never so small that the bias would need more than
        # 2^29 accumulator units (a channel whose folded weights are ~0 but whose bias is not, e.g.
        # a near-constant unit after batch-norm folding); 2^29 leaves room for the 149 x 127 x 127 sum.
        m = np.abs(w).max(axis=1)
        # Also at least s_out * 2^-29, so the requantisation multiplier stays representable (shift <= 62)
        # for a channel whose weights decayed to ~0 (its weights then quantise to 0: a constant unit).
        sw = np.maximum(np.where(m > 0, m / Q8, 1.0), np.maximum(np.abs(b) / 2.0**29, s_out * 2.0**-29))
        return np.clip(rnd_half_away(w / sw[:, None]), -Q8, Q8), sw

    def qbias(b: npt.NDArray[np.float64], s_acc: npt.NDArray[np.float64], wq: npt.NDArray[np.int64],
              qx: int) -> npt.NDArray[np.int64]:
        bq = rnd_half_away(b / s_acc)
        bound = np.abs(bq) + np.abs(wq).sum(axis=1) * qx  # the check uavjam_model_check makes
        if np.any(bound > I32_MAX):
            raise ValueError(f"a row of |bias| + sum|w| * {qx} exceeds the int32 accumulator")
        return bq

    layers = []
    s_prev = None  # None: the input (its scale is folded into the first layer's weights)
    qx = qin
    ins = [calib.astype(np.float64)] + hs

    def bias_corr(w: npt.NDArray[np.float64], b: npt.NDArray[np.float64], wq: npt.NDArray[np.int64],
                  sw: npt.NDArray[np.float64], col: Any, h_in: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """b + E[(W - deq(Wq)) h] over the calibration (cancels the mean weight-rounding error)."""
        if not bias_correction:
            return b
        return b + (h_in @ (w - wq * sw[:, None] / col).T).mean(axis=0)

    for k, (w, b) in enumerate(fm["hidden"]):
        col = s_in[None, :] if s_prev is None else s_prev
        w_eff = w * col
        hmax = float(hs[k].max())
        s_out = hmax / qin if hmax > 0 else 1.0
        wq, sw = qweights(w_eff, b, s_out)
        if gptq:
            wq = gptq_round(w_eff, sw, ins[k] / col)
        s_acc = sw
        b = bias_corr(w, b, wq, sw, col, ins[k])
        bq = qbias(b, s_acc, wq, qx)
        ms = [quant_mult(float(sa / s_out)) for sa in s_acc]
        layers.append({"w": wq, "b": bq, "mult": np.array([m for m, _ in ms], np.int64),
                       "shift": np.array([s for _, s in ms], np.int64), "s_out": s_out,
                       **rounding_record(w_eff, sw, wq)})
        s_prev, qx = s_out, qin

    def head(w: npt.NDArray[np.float64], b: npt.NDArray[np.float64]) -> tuple[dict[str, Any], float]:
        m = np.abs(w * s_prev).max(axis=1)
        wq, sw = qweights(w * s_prev, b, float(np.where(m > 0, m / Q8, 1.0).min()) * 2.0**-8)
        if gptq:
            wq = gptq_round(w * s_prev, sw, hs[-1] / s_prev)
        s_acc = sw  # w * s_prev already carries the input scale
        b = bias_corr(w, b, wq, sw, s_prev, hs[-1])
        s_common = float(s_acc.min())
        ms = [quant_mult(float(sa / s_common)) for sa in s_acc]
        return ({"w": wq, "b": qbias(b, s_acc, wq, qin), "mult": np.array([m for m, _ in ms], np.int64),
                 "shift": np.array([s for _, s in ms], np.int64), "s_out": s_common,
                 **rounding_record(w * s_prev, sw, wq)}, s_common)

    adv, s_a = head(*fm["adv"])
    value, s_v = head(*fm["value"])
    return {"in_bits": in_bits, "qin": qin, "in_scale_inv": in_scale_inv, "hidden": layers,
            "adv": adv, "value": value, "adv_scale": np.float32(s_a), "value_scale": np.float32(s_v),
            "n_inputs": int(calib.shape[1]), "n_actions": int(fm["adv"][0].shape[0])}


def rounding_record(w_eff: npt.NDArray[np.float64], sw: npt.NDArray[np.float64],
                    wq: npt.NDArray[np.int64]) -> dict[str, Any]:
    """round_err: the largest |w / step - w_int| in LSB over the rows whose step is max|row| / 127 (for an
    int8-grid model: 0 to float rounding); floored_rows: rows whose step the bias or multiplier floor of
    qweights raised above max|row| / 127 (near-zero weights: weight-decayed dead units), not counted."""
    m = np.abs(w_eff).max(axis=1)
    floored = sw > np.where(m > 0, m / Q8, 1.0) * (1 + 1e-12)
    err = np.abs(w_eff / sw[:, None] - wq)[~floored]
    return {"round_err": float(err.max()) if err.size else 0.0, "floored_rows": int(floored.sum())}


def round_error(qm: dict[str, Any]) -> float:
    """Largest round_err over the layers of an integer model, in LSB (0 for an int8-grid model)."""
    return max(L["round_err"] for L in list(qm["hidden"]) + [qm["adv"], qm["value"]])


def floored_rows(qm: dict[str, Any]) -> int:
    return sum(L["floored_rows"] for L in list(qm["hidden"]) + [qm["adv"], qm["value"]])


def int_matmul(h: npt.NDArray[np.int64], w: npt.NDArray[np.int64]) -> npt.NDArray[np.int64]:
    """h @ w.T exactly, through float64 BLAS: every product and partial sum is an integer below
    2^31 (the bound uavjam_model_check enforces), far inside float64's exact range 2^53, so the
    result does not depend on the summation order."""
    return (h.astype(np.float64) @ w.T.astype(np.float64)).astype(np.int64)


def int_forward(qm: dict[str, Any], x: npt.NDArray[Any]) -> dict[str, Any]:
    """Python reference of the C integer arithmetic; x (B, n_in) or (n_in,). Per-layer int outputs."""
    x = np.atleast_2d(np.asarray(x, dtype=np.float32))
    q = quantise_input(x, qm["in_scale_inv"], qm["qin"])
    out: dict[str, Any] = {"q_in": q, "hidden": []}
    h = q
    for L in qm["hidden"]:
        acc = int_matmul(h, L["w"]) + L["b"]
        assert np.all(np.abs(acc) < 2**31)
        h = np.clip(requant(acc, L["mult"], L["shift"]), 0, qm["qin"])
        out["hidden"].append(h)
    for name in ("adv", "value"):
        L = qm[name]
        acc = int_matmul(h, L["w"]) + L["b"]
        out[name] = np.clip(requant(acc, L["mult"], L["shift"]), -I32_MAX, I32_MAX)
    out["value"] = out["value"][:, 0]
    out["action"] = np.argmax(out["adv"], axis=1)  # first maximum: ties to the lowest index
    a = out["adv"].astype(np.float64) * float(qm["adv_scale"])
    v = out["value"].astype(np.float64) * float(qm["value_scale"])
    out["q"] = v[:, None] + a - a.mean(axis=1, keepdims=True)
    return out


# ----------------------------------------------------------------------------- states
@dataclasses.dataclass(frozen=True)
class JammerRollout:
    """A jammer-agent world (config.jammer_agent) and the frozen typical UAV in it (a header name or 'pilot')."""

    config: WorldConfig
    uav_policy: str


# Episodes side by side in a world with a frozen UAV jammer (uavjam_rl.defence.evaluate_vs_jammer's default), the
# batch the committed defence headers and students were made with: the states come in this order.
JAMMER_BATCH = 256


@dataclasses.dataclass(frozen=True)
class DefenceRollout:
    """A defence policy's training world (a jammer-agent world, ijdef layout) and the frozen jammer it was trained
    against (its provenance's frozen_jammer entry, uavjam_rl.defence.recorded_jammer)."""

    config: WorldConfig
    frozen_jammer: dict[str, Any]


def jammer_rollout_states(net: QNetwork, n_episodes: int, seed: int, case: JammerRollout,
                          scenario: str | Path = DEFAULT_SCENARIO) -> npt.NDArray[np.float32]:
    """Jammer observations seen by the greedy float jammer policy over episodes 0..n_episodes-1 of world seed
    `seed` (one UavJammerVectorEnv slot per episode; a slot's states after its first episode are not kept)."""
    env = UavJammerVectorEnv(n_episodes, case.uav_policy, case.config, scenario)
    obs, _ = env.reset(seed=seed)
    live = np.ones(n_episodes, bool)
    rec: list[npt.NDArray[np.float32]] = []
    with torch.no_grad():
        while live.any():
            rec.append(np.array(obs[live], dtype=np.float32, copy=True))
            obs, _, term, trunc, _ = env.step(net(torch.as_tensor(obs, dtype=torch.float32)).argmax(dim=1).numpy())
            live &= ~(term | trunc)
    env.close()
    return np.concatenate(rec, axis=0)


def rollout_states(net: QNetwork, n_episodes: int, seed: int, config: WorldConfig | JammerRollout | DefenceRollout,
                   scenario: str | Path = DEFAULT_SCENARIO) -> npt.NDArray[np.float32]:
    """Observations seen by the greedy float policy over n_episodes of world seed `seed` (a JammerRollout:
    the jammer's, jammer_rollout_states; a DefenceRollout: the typical UAV's with its frozen jammer flying)."""
    if isinstance(config, JammerRollout):
        return jammer_rollout_states(net, n_episodes, seed, config, scenario)
    jam, batch = None, None
    if isinstance(config, DefenceRollout):  # the defence's training world, its frozen jammer flying in it
        from uavjam_rl import defence as dfn
        try:
            jam = dfn.recorded_jammer(config.frozen_jammer)
        except ValueError as e:
            raise SystemExit(f"calibration world of the defence: {e}") from None
        config, batch = config.config, JAMMER_BATCH
    rec: list[npt.NDArray[np.float32]] = []

    @torch.no_grad()
    def policy(obs: npt.NDArray[np.float32], world: Any) -> npt.NDArray[np.int64]:
        rec.append(np.array(obs, dtype=np.float32, copy=True))
        return net(torch.as_tensor(obs, dtype=torch.float32)).argmax(dim=1).numpy()

    run_episodes(policy, n_episodes, seed, config, batch, scenario=scenario, jammer=jam)
    return np.concatenate(rec, axis=0)


def world_configs(meta: dict[str, Any], scenario: Path
                  ) -> tuple[WorldConfig, WorldConfig] | tuple[JammerRollout] | tuple[DefenceRollout]:
    """The worlds of the calibration and agreement states: without and with a continuous jammer at (0, 0) for the
    typical UAV; for a jammer policy (meta["jammer"]), its training world against its frozen typical UAV; for a
    defence against the UAV jammer (meta["defence"]), its training world against its frozen jammer."""
    if "jammer" in meta:
        return (JammerRollout(WorldConfig(**meta["jammer"]["world_config"]), meta["jammer"]["uav_policy"]),)
    if "defence" in meta:
        return (DefenceRollout(WorldConfig(**meta["defence"]["world_config"]), meta["defence"]["frozen_jammer"]),)
    deadline = float(meta["deadline"]) if "deadline" in meta else load_scenario(scenario).time.deadline_s
    over = {"deadline_s": deadline, "layout": Layout(meta.get("layout", "base"))}
    base = WorldConfig.from_scenario(scenario, **over)
    jam = WorldConfig.from_scenario(scenario, **over, jammer=JammerKind.CONTINUOUS, jammer_pos=(0.0, 0.0))
    return base, jam


def sample_states(net: QNetwork, n: int, seed: int, cfgs: Sequence[WorldConfig | JammerRollout], scenario: Path,
                  episodes: int) -> npt.NDArray[np.float32]:
    parts = [rollout_states(net, episodes, seed, c, scenario) for c in cfgs]
    allx = np.concatenate(parts, axis=0)
    rng = np.random.default_rng(seed)
    idx = rng.choice(allx.shape[0], size=min(n, allx.shape[0]), replace=False)
    return allx[np.sort(idx)]


@torch.no_grad()
def torch_q(net: QNetwork, x: npt.NDArray[np.float32]) -> npt.NDArray[np.float64]:
    net.eval()
    return net(torch.as_tensor(x, dtype=torch.float32)).double().numpy()


def agreement(net: QNetwork, qm: dict[str, Any], x: npt.NDArray[np.float32]) -> dict[str, float]:
    return agreement_of(torch_q(net, x), int_forward(qm, x))


def agreement_of(qf: npt.NDArray[np.float64], io: dict[str, Any]) -> dict[str, float]:
    """Agreement figures of the int path's outputs io (int_forward) against the float Q-values qf."""
    fa = qf.argmax(axis=1)
    ia = io["action"]
    rows = np.arange(len(fa))
    srt = np.sort(qf, axis=1)
    gap = srt[:, -1] - srt[:, -2]
    big = gap > 0.01 * np.abs(qf).max()
    return {"states": int(qf.shape[0]), "agree": float(np.mean(fa == ia)),
            "regret": float(np.mean(qf[rows, fa] - qf[rows, ia])),
            "median_gap": float(np.median(gap)),
            "agree_clear": float(np.mean(fa[big] == ia[big])) if big.any() else float("nan"),
            "frac_clear": float(np.mean(big)),
            "mean_abs_q_err": float(np.mean(np.abs(io["q"] - qf))),
            "mean_abs_q_err_greedy": float(np.mean(np.abs(io["q"][np.arange(len(fa)), fa] - qf[np.arange(len(fa)), fa]))),
            "max_abs_q": float(np.abs(qf).max())}


# ----------------------------------------------------------------------------- C output
def c_array(ctype: str, name: str, values: npt.NDArray[Any], per_line: int = 24, fmt: str = "{}") -> str:
    flat = [fmt.format(v) for v in np.asarray(values).ravel().tolist()]
    lines = [", ".join(flat[i:i + per_line]) for i in range(0, len(flat), per_line)]
    return f"static const {ctype} {name}[{len(flat)}] = {{\n  " + ",\n  ".join(lines) + "\n};\n"


def c_float(v: float) -> str:
    """Exact C99 hex literal of the float32 value."""
    v = float(np.float32(v))
    if v == 0:
        return "0.0f"
    m, e = v.hex().split("p")
    m = m.rstrip("0").rstrip(".") if "." in m else m
    return f"{m}p{e}f"


def c_i32(v: int) -> str:
    return f"{int(v)}" if int(v) > -2**31 else "(-2147483647 - 1)"


def kind_name(qm: dict[str, Any]) -> str:
    return "Q8" if qm["in_bits"] == 8 else "Q16"


def envelope_record(scenario: Path, meta: dict[str, Any]) -> dict[str, Any]:
    """The operating envelope of a policy (uavjam_envelope_t, policy.h) from its training scenario and
    training arguments: the missions it was trained for, and the radio environment it assumed."""
    sc = load_scenario(scenario)  # the world's validated values (uavjam_rl.scenario)
    uav, ch, nodes = sc.typical_uav, sc.channel, sc.nodes
    thr = meta.get("sinr_threshold")
    if "jammer" in meta:  # the intelligent jammer's own envelope: its deadline, speed, turn, altitude and power
        wc, uj = meta["jammer"]["world_config"], sc.uav_jammer
        if uj is None:
            raise ValueError(f"{scenario} has no uav_jammer block: not the scenario of a jammer policy")
        return {**envelope_record(scenario, {k: v for k, v in meta.items() if k != "jammer"}),
                "deadline_s": float(wc["jammer_deadline_s"]), "vmax_mps": sc.jammers.uav_jammer_max_speed_mps,
                "max_turn_rad": math.radians(uj.max_turn_deg), "altitude_m": float(wc["jammer_altitude_m"]),
                "jammer_power_w": float(wc["jammer_power_w"])}
    return {
        "area_min_m": list(sc.area_m.lo), "area_max_m": list(sc.area_m.hi),
        "node_area_min_m": list(nodes.area_m.lo), "node_area_max_m": list(nodes.area_m.hi),
        "n_nodes_min": nodes.count_min, "n_nodes_max": nodes.count_max,
        "nfz_m": [[z.lo[0], z.lo[1], z.hi[0], z.hi[1]] for z in sc.no_fly_zones_m],
        "deadline_s": float(meta.get("deadline", sc.time.deadline_s)), "dt_s": sc.time.dt_s,
        "vmax_mps": uav.max_speed_mps, "max_turn_rad": math.radians(uav.max_turn_deg),
        "data_per_node": nodes.data_per_node, "altitude_m": ch.uav_altitude_m,
        "node_power_w": ch.node_power_w, "noise_w": ch.noise_w,
        "jammer_power_w": sc.jammers.ground_continuous_power_w,
        "sinr_threshold": ch.sinr_threshold,
        "train_sinr_threshold": float(ch.sinr_threshold if thr is None else thr),
    }


def envelope_c(p: str, env: dict[str, Any]) -> str:
    """C definitions of `<p>_envelope` (and its no-fly zones) for a generated header."""
    def pair(v: list[float]) -> str:
        return "{" + ", ".join(c_float(x) for x in v) + "}"

    zones = [c_float(x) for z in env["nfz_m"] for x in z]
    out = c_array("float", f"{p}_envelope_nfz", zones, 4) if zones else ""
    scal = ["deadline_s", "dt_s", "vmax_mps", "max_turn_rad", "data_per_node", "altitude_m", "node_power_w",
            "noise_w", "jammer_power_w", "sinr_threshold", "train_sinr_threshold"]
    fields = [f"  .area_min_m = {pair(env['area_min_m'])},", f"  .area_max_m = {pair(env['area_max_m'])},",
              f"  .node_area_min_m = {pair(env['node_area_min_m'])},",
              f"  .node_area_max_m = {pair(env['node_area_max_m'])},",
              f"  .n_nodes_min = {env['n_nodes_min']}u,", f"  .n_nodes_max = {env['n_nodes_max']}u,",
              f"  .n_nfz = {len(env['nfz_m'])}u,", f"  .nfz_m = {p + '_envelope_nfz' if zones else 'NULL'},"]
    fields += [f"  .{k} = {c_float(env[k])}, /* {env[k]:.9g} */" for k in scal]
    return out + f"static const uavjam_envelope_t {p}_envelope = {{\n" + "\n".join(fields) + "\n};\n"


def envelope_comment(env: dict[str, Any]) -> str:
    zones = "; ".join(f"[{z[0]:g}, {z[2]:g}] x [{z[1]:g}, {z[3]:g}]" for z in env["nfz_m"]) or "none"
    return (f" * operating envelope (uavjam_envelope_t): destination in [{env['area_min_m'][0]:g}, {env['area_max_m'][0]:g}] x "
            f"[{env['area_min_m'][1]:g}, {env['area_max_m'][1]:g}] m, {env['n_nodes_min']}-{env['n_nodes_max']} nodes in "
            f"[{env['node_area_min_m'][0]:g}, {env['node_area_max_m'][0]:g}] x [{env['node_area_min_m'][1]:g}, "
            f"{env['node_area_max_m'][1]:g}] m,\n * no-fly zones {zones}; deadline {env['deadline_s']:g} s, dt "
            f"{env['dt_s']:g} s, vmax {env['vmax_mps']:g} m/s, turn {math.degrees(env['max_turn_rad']):g} deg per step;\n"
            f" * altitude {env['altitude_m']:g} m, node power {env['node_power_w']:g} W, noise {env['noise_w']:g} W, "
            f"ground jammer {env['jammer_power_w']:.6g} W, threshold {env['sinr_threshold']:g} (training "
            f"{env['train_sinr_threshold']:g})\n")


def write_header(path: Path, qm: dict[str, Any], name: str, info: dict[str, Any]) -> None:
    p = f"uavjam_policy_{name}"
    guard = f"UAVJAM_POLICY_{name.upper()}_H"
    out = [f"/* Generated by {GENERATOR}: do not edit.\n"
           f" * source policy: {info['policy']}\n * policy sha256: {info['sha256']}\n"
           f" * scenario: {info['scenario']['path']} (fnv1a32 {info['scenario']['fnv1a32']}, sha256 {info['scenario']['sha256']})\n"
           f" * feature layout: {info['layout']['name']} (hash {info['layout']['hash']}, size {info['layout']['size']})\n"
           f" * calibration: {info['calib']}\n * weight rounding: {info['rounding']}\n"
           f" * command: {info['command']}\n"
           f" * kind {kind_name(qm)}: int8 weights per output channel, int{qm['in_bits']} inputs (per-feature scale) and\n"
           f" * hidden activations, int32 biases and accumulators, requantisation by Q31 multiplier and shift.\n"
           f"{envelope_comment(info['envelope'])} */\n",
           f"#ifndef {guard}\n#define {guard}\n\n#include \"uavjam/policy.h\"\n\n"]
    out.append(envelope_c(p, info["envelope"]))
    out.append(c_array("float", f"{p}_in_scale_inv", [c_float(v) for v in qm["in_scale_inv"]], 6))
    layers = list(qm["hidden"]) + [qm["adv"], qm["value"]]
    names = [f"h{k}" for k in range(len(qm["hidden"]))] + ["adv", "value"]
    for nm, L in zip(names, layers):
        out.append(c_array("int8_t", f"{p}_{nm}_w", L["w"], 32))
        out.append(c_array("int32_t", f"{p}_{nm}_b", [c_i32(v) for v in L["b"]], 12))
        out.append(c_array("int32_t", f"{p}_{nm}_mult", L["mult"], 8))
        out.append(c_array("int8_t", f"{p}_{nm}_shift", L["shift"], 32))

    def layer_init(nm: str, L: dict[str, Any]) -> str:
        n_out, n_in = L["w"].shape
        return (f"{{{n_in}u, {n_out}u, NULL, NULL, {p}_{nm}_w, {p}_{nm}_b, {p}_{nm}_mult, {p}_{nm}_shift}}")

    hid = ",\n  ".join(layer_init(nm, L) for nm, L in zip(names, qm["hidden"]))
    out.append(f"static const uavjam_layer_t {p}_hidden[{len(qm['hidden'])}] = {{\n  {hid}\n}};\n")
    out.append(f"/* hidden activation scales (informative): "
               + ", ".join(f"{L['s_out']:.9g}" for L in qm["hidden"]) + " */\n")
    out.append(f"static const uavjam_model_t {p} = {{\n"
               f"  .magic = UAVJAM_MODEL_MAGIC,\n  .format_version = UAVJAM_MODEL_FORMAT_VERSION,\n"
               f"  .kind = UAVJAM_MODEL_{kind_name(qm)},\n"
               f"  .layout_hash = {info['layout']['hash']}u, /* uavjam_features_hash({info['layout']['name']}) */\n"
               f"  .scenario_hash = {info['scenario']['fnv1a32']}u, /* fnv1a32 of {info['scenario']['path']} */\n"
               f"  .n_inputs = {qm['n_inputs']}u,\n  .n_actions = {qm['n_actions']}u,\n"
               f"  .n_hidden = {len(qm['hidden'])}u,\n  .hidden = {p}_hidden,\n"
               f"  .adv = {layer_init('adv', qm['adv'])},\n  .value = {layer_init('value', qm['value'])},\n"
               f"  .name = \"{name}\",\n  .source_sha256 = \"{info['sha256']}\",\n  .in_scale_inv = {p}_in_scale_inv,\n  .in_bits = {qm['in_bits']}u,\n"
               f"  .adv_scale = {c_float(float(qm['adv_scale']))}, /* {float(qm['adv_scale']):.9g} */\n"
               f"  .value_scale = {c_float(float(qm['value_scale']))}, /* {float(qm['value_scale']):.9g} */\n"
               f"  .envelope = &{p}_envelope\n}};\n")
    out.append(f"\n#endif /* {guard} */\n")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("".join(out))


def write_header_f32(path: Path, fm: dict[str, Any], name: str, info: dict[str, Any]) -> None:
    """The folded float model as a UAVJAM_MODEL_F32 header (the float32 C reference path; benchmarks)."""
    p = f"uavjam_policy_{name}"
    guard = f"UAVJAM_POLICY_{name.upper()}_H"
    out = [f"/* Generated by {GENERATOR}: do not edit. Float32 reference (batch-norm folded) of\n"
           f" * {info['policy']} (sha256 {info['sha256']}).\n * command: {info['command']}\n */\n",
           f"#ifndef {guard}\n#define {guard}\n\n#include \"uavjam/policy.h\"\n\n"]
    layers = list(fm["hidden"]) + [fm["adv"], fm["value"]]
    names = [f"h{k}" for k in range(len(fm["hidden"]))] + ["adv", "value"]
    for nm, (w, b) in zip(names, layers):
        out.append(c_array("float", f"{p}_{nm}_w", [c_float(v) for v in w.astype(np.float32).ravel()], 8))
        out.append(c_array("float", f"{p}_{nm}_b", [c_float(v) for v in b.astype(np.float32).ravel()], 8))

    def layer_init(nm: str, w: npt.NDArray[Any]) -> str:
        return f"{{{w.shape[1]}u, {w.shape[0]}u, {p}_{nm}_w, {p}_{nm}_b, NULL, NULL, NULL, NULL}}"

    hid = ",\n  ".join(layer_init(nm, w) for nm, (w, _) in zip(names, fm["hidden"]))
    out.append(f"static const uavjam_layer_t {p}_hidden[{len(fm['hidden'])}] = {{\n  {hid}\n}};\n")
    out.append(f"static const uavjam_model_t {p} = {{\n"
               f"  .magic = UAVJAM_MODEL_MAGIC,\n  .format_version = UAVJAM_MODEL_FORMAT_VERSION,\n"
               f"  .kind = UAVJAM_MODEL_F32,\n  .layout_hash = {info['layout']['hash']}u,\n"
               f"  .scenario_hash = {info['scenario']['fnv1a32']}u,\n"
               f"  .n_inputs = {fm['hidden'][0][0].shape[1]}u,\n  .n_actions = {fm['adv'][0].shape[0]}u,\n"
               f"  .n_hidden = {len(fm['hidden'])}u,\n  .hidden = {p}_hidden,\n"
               f"  .adv = {layer_init('adv', fm['adv'][0])},\n  .value = {layer_init('value', fm['value'][0])},\n"
               f"  .name = \"{name}\",\n  .source_sha256 = \"{info['sha256']}\"\n}};\n\n#endif /* {guard} */\n")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("".join(out))


def write_golden(path: Path, qm: dict[str, Any], x: npt.NDArray[np.float32], float_q: npt.NDArray[np.float64],
                 check_action: npt.NDArray[np.bool_], tol: float, name: str, info: dict[str, Any]) -> None:
    io = int_forward(qm, x)
    float_action = float_q.argmax(axis=1)
    n = x.shape[0]
    out = [f"/* Golden vectors of the integer arithmetic of policy '{name}', generated by {GENERATOR}\n"
           f" * (int_forward, the Python reference of libuavjam/src/policy.c) from {info['policy']}\n"
           f" * (sha256 {info['sha256']}). Inputs: {info['golden']}.\n"
           f" * golden_float_q, golden_float_action: Q and argmax Q of the PyTorch float model;\n"
           f" * golden_check_action: 1 where the float top-2 gap exceeds GOLDEN_Q_TOL (1% of max|Q| over the\n"
           f" * calibration states), so the int path must pick the float action; on every rollout state\n"
           f" * (the first GOLDEN_N_REAL) the int action must be within GOLDEN_Q_TOL of the float best Q. */\n"
           f"#ifndef GOLDEN_{name.upper()}_H\n#define GOLDEN_{name.upper()}_H\n\n#include <stdint.h>\n\n"
           f"#define GOLDEN_N {n}\n#define GOLDEN_N_IN {qm['n_inputs']}\n#define GOLDEN_N_ACT {qm['n_actions']}\n"
           f"#define GOLDEN_N_HIDDEN {len(qm['hidden'])}\n#define GOLDEN_N_REAL {info['n_real']}\n"
           f"#define GOLDEN_Q_TOL {tol:.9g}\n"]
    out.append(c_array("float", "golden_x", [c_float(v) for v in x.ravel()], 6))  # [GOLDEN_N * GOLDEN_N_IN]
    out.append(c_array("int16_t", "golden_q_in", io["q_in"], 24))
    for k, h in enumerate(io["hidden"]):
        out.append(f"#define GOLDEN_H{k} {h.shape[1]}\n")
        out.append(c_array("int16_t", f"golden_h{k}", h, 24))
    out.append(c_array("int32_t", "golden_adv", [c_i32(v) for v in io["adv"].ravel()], 10))
    out.append(c_array("int32_t", "golden_value", [c_i32(v) for v in io["value"]], 10))
    out.append(c_array("uint32_t", "golden_int_action", [f"{int(v)}u" for v in io["action"]], 16))
    out.append(c_array("uint32_t", "golden_float_action", [f"{int(v)}u" for v in float_action], 16))
    out.append(c_array("float", "golden_float_q", [c_float(v) for v in float_q.ravel()], 6))
    out.append(c_array("uint8_t", "golden_check_action", [f"{int(v)}" for v in check_action], 32))
    out.append(f"\n#endif\n")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("".join(out))


def report(tag: str, ag: dict[str, float]) -> None:
    print(f"{tag}: n={ag['states']}, same greedy action {100 * ag['agree']:.2f}%, mean |Q err| "
          f"{ag['mean_abs_q_err']:.4g} (at the float action {ag['mean_abs_q_err_greedy']:.4g}; max |Q| "
          f"{ag['max_abs_q']:.4g}); mean regret Q_f(a_f) - Q_f(a_int) {ag['regret']:.3g}; median top-2 gap "
          f"{ag['median_gap']:.3g}; on the {100 * ag['frac_clear']:.1f}% of states with gap > 1% of max|Q|: "
          f"{100 * ag['agree_clear']:.2f}%")


def load_meta(policy: Path) -> dict[str, Any]:
    """Training args (deadline, layout, scenario) from provenance.json or checkpoint.pt beside the policy."""
    _, meta = load_policy(policy)
    if meta and isinstance(meta.get("feature_layout"), dict):
        wc = meta.get("world_config")
        try:  # the committed file with the recorded sha256 (scenario_v1_d100.json for the v1 policies)
            scen = str(policy_scenario(meta))
        except LookupError:
            scen = str(REPO_ROOT / meta["scenario"]["path"])
        has_dl = isinstance(wc, dict) and "deadline_s" in wc
        dl = float(wc["deadline_s"]) if has_dl else load_scenario(scen).time.deadline_s
        thr = wc.get("sinr_threshold") if isinstance(wc, dict) else None
        out = {"layout": meta["feature_layout"]["name"], "deadline": dl, "scenario": scen,
               "sinr_threshold": None if thr is None else float(thr)}
        if out["layout"] == Layout.JAMMER.value:  # uavjam_rl.train_jammer: its world and frozen typical UAV
            if not isinstance(wc, dict) or not isinstance(meta.get("frozen_uav"), dict):
                raise SystemExit(f"{policy}: a jammer policy's provenance needs world_config and frozen_uav")
            out["jammer"] = {"world_config": wc, "uav_policy": str(meta["frozen_uav"]["name"])}
        elif isinstance(meta.get("frozen_jammer"), dict):  # uavjam_rl.train --uav-jammer: a defence (pi^Vd)
            if not isinstance(wc, dict) or not wc.get("jammer_agent"):
                raise SystemExit(f"{policy}: a defence policy's provenance needs its jammer-agent world_config")
            out["defence"] = {"world_config": wc, "frozen_jammer": meta["frozen_jammer"]}
        return out
    ck = policy.parent / "checkpoint.pt"
    if ck.is_file():
        a = torch.load(ck, map_location="cpu", weights_only=False).get("args", {})
        scen = a.get("scenario", str(DEFAULT_SCENARIO))
        dl = float(a["deadline"]) if "deadline" in a else load_scenario(scen).time.deadline_s
        return {"layout": a.get("layout", "base"), "deadline": dl, "scenario": scen}
    return {"layout": "base", "deadline": load_scenario().time.deadline_s, "scenario": str(DEFAULT_SCENARIO)}


def teacher_comparison(policy: Path, qs: npt.NDArray[np.float64], ai: npt.NDArray[np.int64],
                       xs: npt.NDArray[np.float32]) -> dict[str, Any]:
    """How the int8-grid student (Q-values qs on xs) and the int path (actions ai) decide against the
    trained teacher (qat.teacher) on xs."""
    q = json.loads((policy.parent / "provenance.json").read_text())["qat"]
    tpath = REPO_ROOT / q["teacher"] if not Path(q["teacher"]).is_absolute() else Path(q["teacher"])
    if prov.sha256_file(tpath) != q["teacher_sha256"]:
        raise SystemExit(f"{tpath} is not the teacher recorded in {policy.parent / 'provenance.json'}")
    teacher, _ = load_policy(tpath)
    qt = torch_q(teacher, xs)
    at, as_ = qt.argmax(1), qs.argmax(1)
    rows = np.arange(len(at))
    dis = at != as_
    gap = (qt[rows, at] - qt[rows, as_])[dis] / np.abs(qt).max()
    return {"teacher": q["teacher"], "teacher_sha256": q["teacher_sha256"],
            "student_agree": float(np.mean(~dis)), "int_agree": float(np.mean(ai == at)),
            "teacher_regret_student": float(np.mean(qt[rows, at] - qt[rows, as_])),
            "disagree_median_gap_rel": float(np.median(gap)) if gap.size else 0.0,
            "disagree_clear": float(np.mean(gap > 0.01)) if gap.size else 0.0}


def qat_grid(policy: Path, sha: str) -> npt.NDArray[np.float32] | None:
    """The stored input scale of a training/uavjam_rl/qat.py student, if provenance.json beside `policy` describes this
    very file (its qat.policy_sha256 equals `sha`); None otherwise (e.g. for the teacher beside it)."""
    pj = policy.parent / "provenance.json"
    if not pj.is_file():
        return None
    q = json.loads(pj.read_text()).get("qat")
    if not isinstance(q, dict) or q.get("policy_sha256") != sha:
        return None
    return np.asarray(q["in_scale_inv"], dtype=np.float32)


def write_blob(header: Path, blob: Path, libuavjam_a: Path | None = None) -> int:
    """The policy blob of a generated header (<name>.h defines uavjam_policy_<name>), written as `make blobs`
    writes the committed ones: tools/build/write_blob.c linked with a one-policy registry
    (tools/build/gen_registry.sh) and libuavjam.a (default: $UAVJAM_LIB's folder, else build/release), compiled
    with $CC (default gcc or cc). Returns the blob's size in bytes; SystemExit with the tool's message on failure."""
    cc = os.environ.get("CC") or shutil.which("gcc") or shutil.which("cc")
    lib_dir = Path(os.environ["UAVJAM_LIB"]).parent if os.environ.get("UAVJAM_LIB") else REPO_ROOT / "build" / "release"
    lib = libuavjam_a or lib_dir / "libuavjam.a"
    if cc is None or not lib.is_file():
        raise SystemExit(f"--blob needs a C compiler and {lib} (make all)")
    header, name = header.resolve(), header.stem
    with tempfile.TemporaryDirectory() as td:
        reg = Path(td) / "registry.c"
        reg.write_text(subprocess.run(["bash", str(REPO_ROOT / "tools" / "build" / "gen_registry.sh"), str(header)],
                                      check=True, capture_output=True, text=True).stdout)
        exe = Path(td) / "write_blob"
        cmd = [cc, "-std=c99", "-O1", f"-I{header.parent}", f"-I{REPO_ROOT / 'libuavjam' / 'include'}",
               f"-I{REPO_ROOT / 'libuavjam' / 'policies'}", str(REPO_ROOT / "tools" / "build" / "write_blob.c"),
               str(reg), str(lib), "-o", str(exe)]
        for step in (cmd, [str(exe), name, str(blob)]):
            if step[0] == str(exe):
                blob.parent.mkdir(parents=True, exist_ok=True)
            r = subprocess.run(step, capture_output=True, text=True, timeout=300)
            if r.returncode != 0:
                raise SystemExit(f"writing the blob of {header} failed: {' '.join(step)}\n{r.stdout}{r.stderr}")
    return blob.stat().st_size


def parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--policy", required=True, type=Path)
    ap.add_argument("--name", required=True)
    ap.add_argument("--calib-states", type=int, default=4000)
    ap.add_argument("--calib-episodes", type=int, default=32, help="per jammer case")
    ap.add_argument("--in-bits", type=int, choices=(8, 16), default=16)
    ap.add_argument("--no-bias-correction", action="store_true")
    ap.add_argument("--rounding", choices=("auto", "gptq", "nearest"), default="auto",
                    help="weight rounding: GPTQ error feedback on the calibration states, or nearest; auto: "
                         "nearest on the stored grid for a training/uavjam_rl/qat.py student exported as Q16, else gptq")
    ap.add_argument("--out", type=Path, default=None, help="default libuavjam/policies/<name>.h")
    ap.add_argument("--blob", type=Path, default=None,
                    help="also write the policy blob (.ujpb, blob.h) of the generated header here, as make blobs does "
                         "(tools/build/write_blob.c, compiled with $CC against build/release/libuavjam.a)")
    ap.add_argument("--golden", type=Path, default=None, help="write golden vectors here (C header)")
    ap.add_argument("--golden-n", type=int, default=40)
    ap.add_argument("--float-header", type=Path, default=None,
                    help="also write the folded float model as a UAVJAM_MODEL_F32 header here (name <name>_f32)")
    ap.add_argument("--agreement-json", type=Path, default=None, help="write the agreement figures here")
    ap.add_argument("--agreement", type=int, default=0,
                    help="also report int vs float agreement on this many rollout states of world seed 1000")
    return ap.parse_args(argv)


def quantised_model(args: argparse.Namespace, fm: dict[str, Any], calib: npt.NDArray[np.float32],
                    sha: str) -> tuple[dict[str, Any], npt.NDArray[np.float32] | None]:
    """The integer model: nearest rounding on the stored grid of an int8-grid student, else GPTQ or nearest
    (args.rounding is resolved in place)."""
    grid = qat_grid(args.policy, sha) if args.in_bits == 16 and args.rounding in ("auto", "nearest") else None
    if grid is not None:  # an int8-grid student: its stored input scale, nearest rounding, no bias correction
        args.rounding = "nearest"
        qm = quantise(fm, calib, 16, bias_correction=False, gptq=False, in_scale_inv=grid)
        if round_error(qm) > 1e-3:
            raise SystemExit(f"{args.policy}: weights off the stored int8 grid by {round_error(qm):.3g} LSB")
        print(f"int8-grid student (training/uavjam_rl/qat.py): stored input scale, nearest rounding, "
              f"max |w/step - w_int| {round_error(qm):.2g} LSB ({floored_rows(qm)} near-zero rows on a floored step)")
    else:
        args.rounding = "gptq" if args.rounding == "auto" else args.rounding
        qm = quantise(fm, calib, args.in_bits, not args.no_bias_correction, gptq=args.rounding == "gptq")
    return qm, grid


def header_info(args: argparse.Namespace, argv: Sequence[str] | None, sha: str, meta: dict[str, Any],
                scenario: Path, layout: dict[str, Any], calib: npt.NDArray[np.float32], qm: dict[str, Any],
                grid: npt.NDArray[np.float32] | None) -> dict[str, Any]:
    """What the generated header's comment and model record: sources, command, calibration, rounding, envelope."""
    try:
        shown = str(args.policy.resolve().relative_to(REPO_ROOT))
    except ValueError:
        shown = str(args.policy)
    cmd = "python -m uavjam_rl.export " + " ".join(shlex.quote(a) for a in (sys.argv[1:] if argv is None else argv))
    calib_text = (f"{calib.shape[0]} states of greedy rollouts, world seed {CALIB_SEED}, "
                  f"{args.calib_episodes} episodes without jammer + {args.calib_episodes} with a continuous jammer at "
                  f"(0,0), deadline {meta['deadline']} s")
    if "jammer" in meta:
        jw = meta["jammer"]["world_config"]
        calib_text = (f"{calib.shape[0]} jammer states of greedy jammer rollouts, world seed {CALIB_SEED}, "
                      f"{args.calib_episodes} episodes against {meta['jammer']['uav_policy']} (deadline "
                      f"{meta['deadline']} s), jammer {float(jw['jammer_power_w']):.6g} W, deadline "
                      f"{float(jw['jammer_deadline_s']):g} s")
    if "defence" in meta:
        dw, fj = meta["defence"]["world_config"], meta["defence"]["frozen_jammer"]
        calib_text = (f"{calib.shape[0]} states of greedy rollouts, world seed {CALIB_SEED}, {args.calib_episodes} "
                      f"episodes against the frozen jammer {fj.get('name')} (blob sha256 {str(fj.get('sha256'))[:16]}"
                      f"...) at {float(dw['jammer_power_w']):.6g} W, deadline {meta['deadline']} s")
    return {"policy": shown, "sha256": sha, "scenario": prov.scenario_record(scenario), "layout": layout,
            "command": cmd, "calib": calib_text,
            "rounding": ("nearest, on the int8 grid of the training/uavjam_rl/qat.py student (stored input scale; max "
                         f"|w/step - w_int| {round_error(qm):.2g} LSB)") if grid is not None else
                        f"{args.rounding}{'' if args.no_bias_correction else ', bias correction'}",
            "envelope": envelope_record(scenario, meta)}


def golden_section(args: argparse.Namespace, net: QNetwork, qm: dict[str, Any], calib: npt.NDArray[np.float32],
                   info: dict[str, Any]) -> None:
    """Golden vectors: 20 random calibration states and the 20 of clearest decision (largest top-2 gap of the
    float Q), then 4 synthetic vectors (saturation, zeros)."""
    rng = np.random.default_rng(7)
    qc = torch_q(net, calib)
    srt = np.sort(qc, axis=1)
    gap = srt[:, -1] - srt[:, -2]
    tol = 0.01 * float(np.abs(qc).max())
    half = args.golden_n // 2
    rand = rng.choice(calib.shape[0], size=min(half, calib.shape[0]), replace=False)
    clear = np.argsort(-gap)[~np.isin(np.argsort(-gap), rand)][:args.golden_n - half]
    pick = calib[np.concatenate([np.sort(rand), clear])]
    extra = np.stack([np.zeros(net.obs_size, np.float32), pick[0] * np.float32(3.0), -pick[1],
                      np.full(net.obs_size, 1e6, np.float32)])
    gx = np.concatenate([pick, extra]).astype(np.float32)
    qg = torch_q(net, gx)
    sg = np.sort(qg, axis=1)
    check = np.concatenate([(sg[:len(pick), -1] - sg[:len(pick), -2]) > tol, np.zeros(len(extra), bool)])
    info["golden"] = (f"{len(rand)} random calibration states, the {len(clear)} of largest top-2 gap of the "
                      f"float Q, then 4 synthetic: zeros, 3 x state 0, -state 1, all 1e6")
    info["n_real"] = len(pick)
    write_golden(args.golden, qm, gx, qg, check, tol, args.name, info)
    print(f"wrote {args.golden} ({int(check.sum())} of {len(gx)} vectors with a top-2 gap > {tol:.4g})")


def agreement_section(args: argparse.Namespace, net: QNetwork, qm: dict[str, Any], calib: npt.NDArray[np.float32],
                      cfgs: Sequence[WorldConfig], scenario: Path, grid: npt.NDArray[np.float32] | None,
                      info: dict[str, Any], out: Path) -> None:
    """int vs float agreement on args.agreement rollout states (and the teacher comparison of a student)."""
    n_ep = max(8, args.agreement // 150)
    xs = sample_states(net, args.agreement, prov.EVAL_SEED_DEFAULT, cfgs, scenario, n_ep)
    qf, io = torch_q(net, xs), int_forward(qm, xs)
    ag = agreement_of(qf, io)
    what = (f"greedy float-policy rollouts of world seed {prov.EVAL_SEED_DEFAULT}, {n_ep} episodes without jammer + "
            f"{n_ep} with a continuous jammer at (0,0), {xs.shape[0]} sampled")
    if isinstance(cfgs[0], JammerRollout):
        what = (f"greedy float jammer rollouts of world seed {prov.EVAL_SEED_DEFAULT}, {n_ep} episodes against "
                f"{cfgs[0].uav_policy}, {xs.shape[0]} jammer states sampled")
        report(f"jammer rollout states (seed {prov.EVAL_SEED_DEFAULT}, against {cfgs[0].uav_policy})", ag)
    elif isinstance(cfgs[0], DefenceRollout):
        jn = cfgs[0].frozen_jammer.get("name")
        what = (f"greedy float-policy rollouts of world seed {prov.EVAL_SEED_DEFAULT}, {n_ep} episodes against the "
                f"frozen jammer {jn}, {xs.shape[0]} sampled")
        report(f"rollout states (seed {prov.EVAL_SEED_DEFAULT}, against the jammer {jn})", ag)
    else:
        report(f"rollout states (seed {prov.EVAL_SEED_DEFAULT}, half with a continuous jammer)", ag)
    if grid is not None:
        ag["teacher"] = teacher_comparison(args.policy, qf, io["action"], xs)
        t = ag["teacher"]
        print(f"the trained teacher ({t['teacher']}) on the same states: the student takes its action in "
              f"{100 * t['student_agree']:.2f}% (the int path {100 * t['int_agree']:.2f}%); where they differ the "
              f"teacher's own Q gap between the two actions has median {t['disagree_median_gap_rel']:.2g} of max|Q| "
              f"and exceeds 1% of max|Q| in {100 * t['disagree_clear']:.1f}% of those states")
    if args.agreement_json:
        rec = {"policy": info["policy"], "sha256": info["sha256"],
               "header": str(out.relative_to(REPO_ROOT)) if out.is_relative_to(REPO_ROOT) else str(out),
               "kind": kind_name(qm), "rounding": args.rounding, "calib_states": int(calib.shape[0]),
               "state_source": what,
               "command": info["command"], **ag}
        args.agreement_json.parent.mkdir(parents=True, exist_ok=True)
        args.agreement_json.write_text(json.dumps(rec, indent=2) + "\n")
        print(f"wrote {args.agreement_json}")


def main(argv: Sequence[str] | None = None) -> int:
    args = parse_args(argv)
    torch.set_num_threads(1)
    with tempfile.TemporaryDirectory() as td:  # one snapshot: the file may be rewritten by a training run
        snap = Path(td) / "policy.pt"
        shutil.copyfile(args.policy, snap)
        sha = prov.sha256_file(snap)
        net, _ = load_policy(snap)
    meta = load_meta(args.policy)
    scenario = Path(meta["scenario"])
    layout = prov.layout_record(meta["layout"])
    if layout["size"] != net.obs_size:
        raise SystemExit(f"policy has {net.obs_size} inputs, layout {layout['name']} has {layout['size']}")
    cfgs = world_configs(meta, scenario)
    calib = sample_states(net, args.calib_states, CALIB_SEED, cfgs, scenario, args.calib_episodes)
    fm = fold(net)
    qm, grid = quantised_model(args, fm, calib, sha)
    info = header_info(args, argv, sha, meta, scenario, layout, calib, qm, grid)
    out = args.out or (REPO_ROOT / "libuavjam" / "policies" / f"{args.name}.h")
    write_header(out, qm, args.name, info)
    print(f"wrote {out}")
    if args.blob:
        print(f"wrote {args.blob} ({write_blob(out, args.blob)} bytes)")
    if args.float_header:
        write_header_f32(args.float_header, fm, f"{args.name}_f32", info)
        print(f"wrote {args.float_header}")
    report("calibration states", agreement(net, qm, calib))
    if args.golden:
        golden_section(args, net, qm, calib, info)
    if args.agreement:
        agreement_section(args, net, qm, calib, cfgs, scenario, grid, info, out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
