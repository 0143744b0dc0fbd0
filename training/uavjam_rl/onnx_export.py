"""ONNX export of the float D3QN policy, checked with onnxruntime against PyTorch.

Usage:
  python -m uavjam_rl.onnx_export --policy training/policies/none_d100/policy.pt \
      --out build/onnx/none_d100.onnx [--fold-bn] [--check-states 4000] [--check-episodes 24] [--seed 1000]

The exported graph is the eval-mode QNetwork (batch-norm with its running statistics, as
when acting; with --fold-bn, folded into the Linear layers instead): input `obs` float32
(B, obs_size), outputs `q` float32 (B, n_actions) = V + A - mean(A) and `value` float32 (B,)
= V; the batch axis is dynamic. Opset 17.

Exporter: torch's TorchScript-based exporter (`dynamo=False`). torch 2.15's default
(dynamo) exporter needs onnxscript, which is not in requirements.txt; the legacy exporter
needs nothing beyond torch and handles this MLP exactly (Gemm, BatchNormalization in
inference mode, Relu, ReduceMean). torch marks it deprecated; its warnings are silenced here.

Provenance goes into the model's metadata_props: generator, source policy path and sha256,
feature layout (name, hash, size), scenario (path, fnv1a32, sha256), torch/onnx versions.

Check (`check_onnx`): onnxruntime (CPU, one thread) against PyTorch on rollout states of the
float policy (world seed `--seed`, half without a jammer, half with a continuous ground jammer
at (0, 0); uavjam_rl.export.rollout_states): every Q within rtol 1e-5 + atol 1e-4 x max|Q|
(max|Q| over the states, PyTorch), and the same greedy action (argmax Q) on every state
(a difference is excused only at a numerical tie, top-2 gap <= 2 x that state's Q error;
such cases are counted apart).
"""
from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import warnings
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import numpy.typing as npt
import onnx
import onnxruntime as ort
import torch
from torch import nn

from uavjam_rl import provenance as prov
from uavjam_rl.d3qn import QNetwork
from uavjam_rl.evaluate import load_policy
from uavjam_rl.export import load_meta, rollout_states, world_configs
from uavjam_rl.world import REPO_ROOT

GENERATOR = "training/uavjam_rl/onnx_export.py"
OPSET = 17
RTOL = 1e-5
ATOL_REL = 1e-4  # atol = ATOL_REL x max|Q| over the checked states
INPUT = "obs"
OUTPUTS = ("q", "value")


class _OnnxHead(nn.Module):
    """The QNetwork with two outputs: q (B, n_actions) and value (B,)."""

    def __init__(self, net: QNetwork) -> None:
        super().__init__()
        if not net.dueling:
            raise ValueError("ONNX export is defined for the dueling (d3qn) head")
        self.net = net

    def forward(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        v, a = self.net.heads(obs)
        return v + a - a.mean(dim=1, keepdim=True), v.squeeze(1)


class _FoldedHead(nn.Module):
    """The same function with each batch-norm folded into its Linear (eval statistics).

    W' = W g / sqrt(var + eps) per output row, b' = (b - mean) g / sqrt(var + eps) + beta,
    computed in float64 and stored in float32 (the deployment form; onnxruntime 1.32 does not
    fuse a BatchNormalization that follows a Gemm by itself).
    """

    def __init__(self, net: QNetwork) -> None:
        super().__init__()
        if not net.dueling:
            raise ValueError("ONNX export is defined for the dueling (d3qn) head")
        mods, layers = list(net.body), []
        for lin, bn in zip(mods[0::3], mods[1::3]):
            assert isinstance(lin, nn.Linear) and isinstance(bn, nn.BatchNorm1d)
            s = bn.weight.double() / torch.sqrt(bn.running_var.double() + bn.eps)
            f = nn.Linear(lin.in_features, lin.out_features)
            with torch.no_grad():
                f.weight.copy_((lin.weight.double() * s[:, None]).float())
                f.bias.copy_(((lin.bias.double() - bn.running_mean.double()) * s + bn.bias.double()).float())
            layers += [f, nn.ReLU()]
        self.body = nn.Sequential(*layers)
        self.value, self.advantage = net.value, net.advantage

    def forward(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        h = self.body(obs)
        v, a = self.value(h), self.advantage(h)
        return v + a - a.mean(dim=1, keepdim=True), v.squeeze(1)


def _shown(path: Path) -> str:
    """Path relative to the repository root when inside it."""
    try:
        return str(path.resolve().relative_to(REPO_ROOT))
    except ValueError:
        return str(path)


def provenance_props(policy: Path, sha256: str) -> dict[str, str]:
    """metadata_props of the exported model: generator, policy, layout and scenario records."""
    meta = load_meta(policy)
    layout = prov.layout_record(meta["layout"])
    scen = prov.scenario_record(meta["scenario"])
    return {"generator": GENERATOR, "source_policy": _shown(policy), "source_policy_sha256": sha256,
            "layout_name": layout["name"], "layout_hash": layout["hash"], "layout_size": str(layout["size"]),
            "scenario_path": scen["path"], "scenario_fnv1a32": scen["fnv1a32"], "scenario_sha256": scen["sha256"],
            "deadline_s": f"{meta['deadline']:g}", "torch": torch.__version__, "onnx": onnx.__version__,
            "opset": str(OPSET), "outputs": "q (B, n_actions) = V + A - mean(A); value (B,) = V"}


def export_onnx(net: QNetwork, out: Path, props: dict[str, str], fold_bn: bool = False) -> onnx.ModelProto:
    """Write the eval-mode network to `out` (dynamic batch), with `props` as metadata; checked.

    fold_bn: batch-norm folded into the Linear layers (no BatchNormalization nodes).
    """
    net.eval()
    out.parent.mkdir(parents=True, exist_ok=True)
    dummy = torch.zeros(1, net.obs_size, dtype=torch.float32)
    axes = {INPUT: {0: "batch"}, **{o: {0: "batch"} for o in OUTPUTS}}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the legacy exporter's deprecation notices
        module = _FoldedHead(net) if fold_bn else _OnnxHead(net)
        torch.onnx.export(module.eval(), (dummy,), str(out), input_names=[INPUT],
                          output_names=list(OUTPUTS), dynamic_axes=axes, opset_version=OPSET,
                          dynamo=False, do_constant_folding=True)
    model = onnx.load(str(out))
    del model.metadata_props[:]
    props = {**props, "batchnorm": "folded into Gemm (float64 fold, float32 weights)" if fold_bn
             else "BatchNormalization nodes, inference mode (running statistics)"}
    for k, v in props.items():
        model.metadata_props.add(key=k, value=v)
    model.producer_name, model.doc_string = GENERATOR, f"D3QN policy {props.get('source_policy', '')}"
    onnx.checker.check_model(model, full_check=True)
    for node in model.graph.node:  # batch-norm must run on its running statistics
        if node.op_type == "BatchNormalization":
            tm = [a.i for a in node.attribute if a.name == "training_mode"]
            if tm and tm[0] != 0:
                raise RuntimeError(f"{node.name} exported in training mode")
    onnx.save(model, str(out))
    return model


def export_policy(policy: Path, out: Path, fold_bn: bool = False) -> onnx.ModelProto:
    """Export policy.pt (snapshotted first: a training run may rewrite it) to `out`."""
    with tempfile.TemporaryDirectory() as td:
        snap = Path(td) / "policy.pt"
        shutil.copyfile(policy, snap)
        sha = prov.sha256_file(snap)
        net, _ = load_policy(snap)
    return export_onnx(net, out, provenance_props(policy, sha), fold_bn)


def metadata(onnx_path: Path) -> dict[str, str]:
    """metadata_props of an ONNX file as a dict."""
    return {p.key: p.value for p in onnx.load(str(onnx_path), load_external_data=False).metadata_props}


def ort_session(onnx_path: Path | str | bytes, profile: bool = False) -> ort.InferenceSession:
    """onnxruntime CPU session (file or serialised model), one intra-op and one inter-op thread, sequential."""
    so = ort.SessionOptions()
    so.intra_op_num_threads, so.inter_op_num_threads = 1, 1
    so.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
    so.enable_profiling = profile
    model = onnx_path if isinstance(onnx_path, bytes) else str(onnx_path)
    return ort.InferenceSession(model, sess_options=so, providers=["CPUExecutionProvider"])


@torch.no_grad()
def torch_q(net: QNetwork, x: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
    """PyTorch Q (B, n_actions), eval mode, float32."""
    net.eval()
    return net(torch.as_tensor(x, dtype=torch.float32)).numpy()


def compare_q(q_ref: npt.NDArray[np.float32], q: npt.NDArray[np.float32]) -> dict[str, Any]:
    """Errors of q against q_ref and greedy-action agreement, with the export tolerances (RTOL, ATOL_REL)."""
    ref, got = q_ref.astype(np.float64), q.astype(np.float64)
    err = np.abs(got - ref)
    max_q = float(np.abs(ref).max())
    atol = ATOL_REL * max_q
    a_ref, a_got = ref.argmax(axis=1), got.argmax(axis=1)
    srt = np.sort(ref, axis=1)
    within = bool(np.all(err <= atol + RTOL * np.abs(ref)))
    agree = float(np.mean(a_ref == a_got))
    gap = srt[:, -1] - srt[:, -2]
    # A differing action is excused only at a numerical tie: top-2 gap within twice the error.
    real_diff = int(np.sum((a_ref != a_got) & (gap > 2.0 * err.max(axis=1))))
    return {"states": int(ref.shape[0]), "max_abs_err": float(err.max()),
            "max_rel_err": float((err / np.maximum(np.abs(ref), 1e-30)).max()),
            "max_abs_q": max_q, "atol": atol, "rtol": RTOL, "within_tol": within,
            "action_agreement": agree, "action_disagreements": int(np.sum(a_ref != a_got)),
            "action_disagreements_beyond_ties": real_diff, "min_top2_gap": float(gap.min()),
            "ok": within and real_diff == 0}


def check_onnx(policy_path: Path | str, onnx_path: Path | str, states: npt.NDArray[np.float32]) -> dict[str, Any]:
    """onnxruntime vs PyTorch Q-values on `states` (B, obs_size): max abs/rel error, action agreement.

    Also checks the provenance: the policy file's sha256 must match the ONNX metadata.
    `ok` is True when every Q is within tolerance, every greedy action agrees (but at numerical
    ties, counted in action_disagreements) and the sha matches.
    """
    net, _ = load_policy(policy_path)
    x = np.ascontiguousarray(states, dtype=np.float32)
    q_ort, v_ort = ort_session(onnx_path).run(list(OUTPUTS), {INPUT: x})
    res = compare_q(torch_q(net, x), np.asarray(q_ort))
    with torch.no_grad():
        v_pt = net.heads(torch.as_tensor(x))[0][:, 0].numpy()
    res["max_abs_err_value"] = float(np.abs(np.asarray(v_ort, np.float64) - v_pt).max())
    res["sha256_match"] = metadata(Path(onnx_path)).get("source_policy_sha256") == prov.sha256_file(policy_path)
    res["ok"] = bool(res["ok"] and res["sha256_match"])
    return res


def check_states(policy: Path, n: int, episodes: int, seed: int) -> dict[str, npt.NDArray[np.float32]]:
    """Up to n/2 rollout states each without a jammer and with a continuous jammer at (0, 0)."""
    net, _ = load_policy(policy)
    meta = load_meta(policy)
    rng = np.random.default_rng(seed)
    out: dict[str, npt.NDArray[np.float32]] = {}
    for tag, cfg in zip(("no jammer", "continuous jammer (0,0)"), world_configs(meta, Path(meta["scenario"]))):
        x = rollout_states(net, episodes, seed, cfg, meta["scenario"])
        idx = rng.choice(x.shape[0], size=min(n // 2, x.shape[0]), replace=False)
        out[tag] = x[np.sort(idx)]
    return out


def format_check(tag: str, r: dict[str, Any]) -> str:
    return (f"{tag}: n={r['states']}, max|dQ| {r['max_abs_err']:.3g} (atol {r['atol']:.3g}, max|Q| "
            f"{r['max_abs_q']:.4g}), max rel {r['max_rel_err']:.3g}, max|dV| {r['max_abs_err_value']:.3g}, "
            f"greedy agreement {100 * r['action_agreement']:.2f}% ({r['action_disagreements']} differ, min top-2 gap "
            f"{r['min_top2_gap']:.3g}), sha256 match {r['sha256_match']}: {'OK' if r['ok'] else 'FAIL'}")


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m uavjam_rl.onnx_export", description=__doc__.split("\n")[0])
    ap.add_argument("--policy", required=True, type=Path)
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--fold-bn", action="store_true", help="fold batch-norm into the Linear layers")
    ap.add_argument("--check-states", type=int, default=4000, help="rollout states to check (0: no check)")
    ap.add_argument("--check-episodes", type=int, default=24, help="episodes per jammer case")
    ap.add_argument("--seed", type=int, default=prov.EVAL_SEED_DEFAULT, help="world seed of the rollouts")
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    torch.manual_seed(0)
    model = export_policy(args.policy, args.out, args.fold_bn)
    print(f"wrote {args.out} (opset {OPSET}, {len(model.graph.node)} nodes, "
          f"{args.out.stat().st_size / 1024:.1f} KiB)")
    if args.check_states <= 0:
        return 0
    parts = check_states(args.policy, args.check_states, args.check_episodes, args.seed)
    ok = True
    for tag, x in {**parts, "all": np.concatenate(list(parts.values()))}.items():
        r = check_onnx(args.policy, args.out, x)
        print("  " + format_check(f"{tag} (seed {args.seed})", r))
        ok &= r["ok"]
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
