"""Decision benchmark, Python side: PyTorch and onnxruntime at batch 1, one thread.

Usage:
  python -m tools.bench.policy --policy training/policies/none_d100/policy.pt --states 2000 \
      [--calls 20000] [--warmup 1000] [--profile-runs 3000] [--cpu K] [--onnx FILE] \
      [--c-json build/bench/c.json] [--json build/bench/policy.json]

Inputs: rollout states of the policy itself (uavjam_rl.onnx_export.check_states: world seed
`--seed`, half without a jammer, half with a continuous jammer at (0, 0)), one (1, obs_size)
float32 array each, cycled through. Every figure is nanoseconds per decision (one forward pass
of one observation), timed call by call with time.perf_counter_ns; medians with p10/p90, after
a warm-up, with the garbage collector off:

  * PyTorch: torch.set_num_threads(1), eval mode, no_grad, net(x).
  * onnxruntime: one CPUExecutionProvider session, intra_op 1, inter_op 1, sequential,
    default graph optimisation; sess.run(None, feed) (both outputs q and value).
  * onnxruntime compute time apart from the Python call overhead, two ways:
      - profiler: a second session with enable_profiling; per run, the sum of the "dur" of its
        Node events (microseconds as onnxruntime writes them, truncated per node), median over
        runs; the enclosing model_run event is reported too. Profiling itself adds time inside
        each node's "dur" (it builds type/shape strings and sizes there), so this is an upper
        bound of the unprofiled kernel time, at 1 us resolution per node; an estimate corrected
        for it subtracts (nodes per run) x (the identity-like model's profiled time per node);
      - identity subtraction: an identity-like model with the same input and output names,
        shapes and dtypes (q = obs[:, :n_actions], value = obs[:, 0]: a Slice and a Gather)
        timed in the same loop, interleaved call by call with the full models so load drifts hit
        all alike; compute = median(full) - median(identity) (p10/p90: differences of the quantiles).

`--c-json FILE` ({"int": {"instructions": N, "ns_median": X}, "float": {...}}, from
tools/bench/bench.sh / bench_step.c; optional entries "int8", "no_policy", and "forward_instructions",
"ns_p10", "ns_p90" are shown when present) adds the C paths to one table with every row's
ratio to the int C path.
Note the C figures are for a whole decision (features, scheduling, forward pass) while the
Python figures are the forward pass alone on ready features: the ratios favour Python.
The table is printed (markdown) and written with the raw figures and the machine load to --json.
"""
from __future__ import annotations

import argparse
import gc
import json
import os
import platform
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np
import numpy.typing as npt
import onnx
import onnxruntime as ort
import torch
from onnx import TensorProto, helper

from uavjam_rl import provenance as prov
from uavjam_rl.evaluate import load_policy
from uavjam_rl.onnx_export import INPUT, OUTPUTS, check_onnx, check_states, export_policy, ort_session

Stats = dict[str, float]


# ----------------------------------------------------------------------------- statistics
def stats_ns(samples: npt.NDArray[np.float64]) -> Stats:
    """median, p10, p90, mean (ns) and the count of per-call samples in ns."""
    return {"median": float(np.median(samples)), "p10": float(np.percentile(samples, 10)),
            "p90": float(np.percentile(samples, 90)), "mean": float(samples.mean()), "n": int(samples.size)}


def timer_overhead_ns(n: int = 20000) -> float:
    """Median ns of two back-to-back perf_counter_ns calls (not subtracted; reported)."""
    d = np.empty(n)
    for i in range(n):
        t0 = time.perf_counter_ns()
        d[i] = time.perf_counter_ns() - t0
    return float(np.median(d))


def time_interleaved(fns: Sequence[Callable[[Any], Any]], inputs: Sequence[Sequence[Any]], calls: int,
                     warmup: int) -> list[npt.NDArray[np.float64]]:
    """ns per call of each fn, the fns called in turn on input i % len for every i (gc off)."""
    n = len(inputs[0])
    for i in range(warmup):
        for fn, xs in zip(fns, inputs):
            fn(xs[i % n])
    out = [np.empty(calls) for _ in fns]
    gc_was = gc.isenabled()
    gc.disable()
    try:
        for i in range(calls):
            for k, (fn, xs) in enumerate(zip(fns, inputs)):
                x = xs[i % n]
                t0 = time.perf_counter_ns()
                fn(x)
                out[k][i] = time.perf_counter_ns() - t0
    finally:
        if gc_was:
            gc.enable()
    return out


# ----------------------------------------------------------------------------- models
def identity_model(obs_size: int, n_actions: int, opset: int = 17) -> onnx.ModelProto:
    """Same input/outputs as the policy graph: q = obs[:, :n_actions] (Slice), value = obs[:, 0] (Gather)."""
    if n_actions > obs_size:
        raise ValueError("identity-like model needs n_actions <= obs_size")
    c = [helper.make_tensor(nm, TensorProto.INT64, [1], [v])
         for nm, v in (("starts", 0), ("ends", n_actions), ("axes", 1))]
    c.append(helper.make_tensor("idx0", TensorProto.INT64, [], [0]))
    nodes = [helper.make_node("Slice", [INPUT, "starts", "ends", "axes"], [OUTPUTS[0]], name="slice_q"),
             helper.make_node("Gather", [INPUT, "idx0"], [OUTPUTS[1]], axis=1, name="gather_value")]
    g = helper.make_graph(nodes, "identity_like",
                          [helper.make_tensor_value_info(INPUT, TensorProto.FLOAT, ["batch", obs_size])],
                          [helper.make_tensor_value_info(OUTPUTS[0], TensorProto.FLOAT, ["batch", n_actions]),
                           helper.make_tensor_value_info(OUTPUTS[1], TensorProto.FLOAT, ["batch"])],
                          initializer=c)
    m = helper.make_model(g, opset_imports=[helper.make_opsetid("", opset)], producer_name="tools/bench/policy.py")
    onnx.checker.check_model(m, full_check=True)
    return m


def profile_runs(onnx_path: Path, feeds: Sequence[dict[str, Any]], runs: int, warmup: int,
                 tmp: Path) -> dict[str, Stats]:
    """Profiler figures (ns): per run, the sum of Node durations, and model_run's duration."""
    so = ort.SessionOptions()
    so.intra_op_num_threads, so.inter_op_num_threads = 1, 1
    so.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
    so.enable_profiling = True
    so.profile_file_prefix = str(tmp / onnx_path.stem)
    sess = ort.InferenceSession(str(onnx_path), sess_options=so, providers=["CPUExecutionProvider"])
    for i in range(warmup + runs):
        sess.run(None, feeds[i % len(feeds)])
    prof = Path(sess.end_profiling())
    events = json.loads(prof.read_text())
    prof.unlink()
    return parse_profile(events, skip=warmup)


def parse_profile(events: Sequence[dict[str, Any]], skip: int = 0) -> dict[str, Stats]:
    """Group Node events into their model_run (by time stamp); drop the first `skip` runs."""
    runs = sorted((e for e in events if e.get("cat") == "Session" and e.get("name") == "model_run"),
                  key=lambda e: e["ts"])
    nodes = sorted((e for e in events if e.get("cat") == "Node"), key=lambda e: e["ts"])
    starts = np.array([r["ts"] for r in runs])
    node_sum, node_n = np.zeros(len(runs)), np.zeros(len(runs))
    for e in nodes:
        k = int(np.searchsorted(starts, e["ts"], side="right")) - 1
        if k >= 0 and e["ts"] <= runs[k]["ts"] + runs[k]["dur"]:
            node_sum[k] += e["dur"]
            node_n[k] += 1
    run_dur = np.array([r["dur"] for r in runs], dtype=np.float64)
    return {"node_sum": stats_ns(node_sum[skip:] * 1e3), "model_run": stats_ns(run_dur[skip:] * 1e3),
            "nodes_per_run": float(np.median(node_n[skip:])) if len(runs) > skip else 0.0}


# ----------------------------------------------------------------------------- benchmark
def load_states(policy: Path, n: int, seed: int) -> npt.NDArray[np.float32]:
    """n rollout states (half without, half with a continuous jammer at (0, 0))."""
    episodes = max(4, n // 100 + 2)  # about 80-100 decisions per episode
    parts = check_states(policy, n, episodes, seed)
    return np.ascontiguousarray(np.concatenate(list(parts.values())), dtype=np.float32)


def load_record() -> dict[str, Any]:
    """Machine load now (1, 5, 15 min averages), CPU count and model name."""
    cpu = ""
    try:
        cpu = next((ln.split(":", 1)[1].strip() for ln in open("/proc/cpuinfo") if ln.startswith("model name")), "")
    except OSError:
        pass
    return {"loadavg": list(os.getloadavg()), "cpus": os.cpu_count(), "cpu_model": cpu,
            "utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}


def run_bench(policy: Path, models: dict[str, Path], states: npt.NDArray[np.float32], calls: int, warmup: int,
              prof_runs: int) -> dict[str, Any]:
    """All Python-side figures on `states` (ns per decision at batch 1).

    models: variant name ("bn", "folded") -> ONNX file; each is timed interleaved with the
    identity-like model, and profiled.
    """
    torch.set_num_threads(1)
    net, _ = load_policy(policy)
    net.eval()
    xs = [states[i:i + 1].copy() for i in range(states.shape[0])]
    ts = [torch.from_numpy(x) for x in xs]
    feeds = [{INPUT: x} for x in xs]
    with torch.no_grad():
        (pt,) = time_interleaved([net], [ts], calls, warmup)
    res: dict[str, Any] = {"pytorch": stats_ns(pt)}
    with tempfile.TemporaryDirectory() as td:
        tmp = Path(td)
        ident = tmp / "identity.onnx"
        onnx.save(identity_model(net.obs_size, net.n_actions), str(ident))
        sessions = [ort_session(p) for p in (*models.values(), ident)]
        fns = [(lambda f, s=s: s.run(None, f)) for s in sessions]
        times = time_interleaved(fns, [feeds] * len(fns), calls, warmup)
        idt = stats_ns(times[-1])
        res["ort_identity"] = idt
        for (name, path), t in zip(models.items(), times):
            f = stats_ns(t)
            res[f"ort_full_{name}"] = f
            res[f"ort_compute_identity_sub_{name}"] = {k: f[k] - idt[k] for k in ("median", "p10", "p90", "mean")}
            prof = profile_runs(path, feeds, prof_runs, warmup, tmp)
            res[f"ort_profile_node_sum_{name}"] = prof["node_sum"]
            res[f"ort_profile_model_run_{name}"] = prof["model_run"]
            res[f"ort_profile_nodes_{name}"] = prof["nodes_per_run"]
        pid = profile_runs(ident, feeds, prof_runs, warmup, tmp)
        res["ort_identity_profile_node_sum"] = pid["node_sum"]
        # The profiler's per-node bookkeeping (type/shape strings, sizes) falls inside each node's
        # "dur": estimated as the identity-like model's profiled time per (near-empty) node.
        per_node = pid["node_sum"]["median"] / max(pid["nodes_per_run"], 1.0)
        res["ort_profile_per_node_overhead_ns"] = per_node
        for name in models:
            ns = res[f"ort_profile_node_sum_{name}"]
            corr = per_node * res[f"ort_profile_nodes_{name}"]
            res[f"ort_profile_corrected_{name}"] = {k: ns[k] - corr for k in ("median", "p10", "p90", "mean")}
    res["timer_overhead_ns"] = timer_overhead_ns()
    return res


ROWS = (  # key, label; "bn": BatchNormalization nodes as exported, "folded": batch-norm folded into Gemm
    ("pytorch", "PyTorch forward (no_grad, 1 thread, batch 1)"),
    ("ort_full_bn", "onnxruntime session.run (1 thread, batch 1)"),
    ("ort_full_folded", "onnxruntime session.run, BN folded"),
    ("ort_identity", "onnxruntime identity-like model session.run (call overhead)"),
    ("ort_compute_identity_sub_bn", "onnxruntime compute = full - identity"),
    ("ort_compute_identity_sub_folded", "onnxruntime compute = full - identity, BN folded"),
    ("ort_profile_node_sum_bn", "onnxruntime compute, profiler: sum of node times"),
    ("ort_profile_node_sum_folded", "onnxruntime compute, profiler: sum of node times, BN folded"),
    ("ort_profile_corrected_bn", "onnxruntime compute, profiler less its per-node overhead (estimate)"),
    ("ort_profile_corrected_folded", "onnxruntime compute, profiler less its per-node overhead, BN folded (estimate)"),
    ("ort_profile_model_run_bn", "onnxruntime, profiler: model_run"),
)


def table(res: dict[str, Any], c: dict[str, Any] | None) -> tuple[str, list[dict[str, Any]]]:
    """Markdown table and its rows; with C figures, a ratio column against the int C path."""
    rows: list[dict[str, Any]] = []
    if c is not None:
        labels = {"int": "C int path", "int_v3": "C int path, x86-64-v3 build (AVX2 kernel)", "int8": "C int8 path",
                  "float": "C float32 path", "no_policy": "C, no policy"}
        for k in [k for k in labels if isinstance(c.get(k), dict)]:
            e = c[k]
            rows.append({"key": f"c_{k}", "what": f"{labels[k]} ('{k}'), one decision (bench_step.c)",
                         "median_ns": float(e["ns_median"]), "p10_ns": e.get("ns_p10"), "p90_ns": e.get("ns_p90"),
                         "instructions": int(e["instructions"]), "forward_instructions": e.get("forward_instructions")})
    for k, label in ROWS:
        s = res[k]
        rows.append({"key": k, "what": label, "median_ns": s["median"], "p10_ns": s["p10"], "p90_ns": s["p90"],
                     "instructions": None})
    base = float(c["int"]["ns_median"]) if c is not None else None
    head = "| path | median ns | p10 ns | p90 ns | instructions |" + (" / int C |" if base else "")
    sep = "| --- | ---: | ---: | ---: | ---: |" + (" ---: |" if base else "")
    lines = [head, sep]

    def fmt(v: float | None, d: int = 0) -> str:
        return "" if v is None else f"{v:,.{d}f}"
    for r in rows:
        if base:
            r["ratio_to_int_c"] = r["median_ns"] / base
        instr = fmt(r["instructions"])
        if r.get("forward_instructions") is not None:
            instr += f" (forward {fmt(r['forward_instructions'])})"
        line = f"| {r['what']} | {fmt(r['median_ns'])} | {fmt(r['p10_ns'])} | {fmt(r['p90_ns'])} | {instr} |"
        lines.append(line + (f" {r['ratio_to_int_c']:.2f} |" if base else ""))
    return "\n".join(lines) + "\n", rows


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.bench.policy", description=__doc__.split("\n")[0])
    ap.add_argument("--policy", required=True, type=Path)
    ap.add_argument("--states", type=int, default=2000, help="rollout states used as inputs")
    ap.add_argument("--seed", type=int, default=prov.EVAL_SEED_DEFAULT, help="world seed of the rollouts")
    ap.add_argument("--calls", type=int, default=20000, help="timed calls per path")
    ap.add_argument("--warmup", type=int, default=1000, help="untimed calls per path first")
    ap.add_argument("--profile-runs", type=int, default=3000, help="runs of the profiled session")
    ap.add_argument("--onnx", type=Path, default=None, help="existing export (default: export to a temp dir)")
    ap.add_argument("--cpu", type=int, default=None, help="pin the process to this CPU")
    ap.add_argument("--c-json", type=Path, default=None, help='{"int": {"instructions", "ns_median"}, "float": ...}')
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args(argv)
    np.random.seed(0)
    torch.manual_seed(0)
    if args.cpu is not None:
        os.sched_setaffinity(0, {args.cpu})
    load0 = load_record()
    with tempfile.TemporaryDirectory() as td:
        models = {"bn": args.onnx or Path(td) / "policy.onnx", "folded": Path(td) / "policy_folded.onnx"}
        if args.onnx is None:
            export_policy(args.policy, models["bn"])
        export_policy(args.policy, models["folded"], fold_bn=True)
        states = load_states(args.policy, args.states, args.seed)
        chk = {name: check_onnx(args.policy, path, states) for name, path in models.items()}
        if not all(c["ok"] for c in chk.values()):
            print(f"ONNX export does not match PyTorch: {chk}", file=sys.stderr)
            return 1
        res = run_bench(args.policy, models, states, args.calls, args.warmup, args.profile_runs)
    c = json.loads(args.c_json.read_text()) if args.c_json else None
    md, rows = table(res, c)
    load1 = load_record()
    note = (f"{states.shape[0]} rollout states (seed {args.seed}), {args.calls} timed calls per path after "
            f"{args.warmup} warm-up, {args.profile_runs} profiled runs; load average {load0['loadavg'][0]:.2f} "
            f"before, {load1['loadavg'][0]:.2f} after ({load0['cpus']} CPUs, {load0['cpu_model']}); "
            f"timer overhead {res['timer_overhead_ns']:.0f} ns (not subtracted); identity-like model's own "
            f"profiled node time {res['ort_identity_profile_node_sum']['median']:.0f} ns "
            f"({res['ort_profile_per_node_overhead_ns']:.0f} ns per node; profiled nodes per run: "
            f"{res['ort_profile_nodes_bn']:.0f} as exported, {res['ort_profile_nodes_folded']:.0f} folded); "
            f"p10/p90 of the derived rows (full - identity, corrected profiler) are differences of quantiles; "
            f"C rows: a whole decision (features, scheduling, forward pass), Python rows: the forward pass alone")
    print(md + "\n" + note)
    if args.json:
        rec = {"table_md": md, "rows": rows, "note": note, "python": res, "c": c, "onnx_check": chk,
               "load_before": load0, "load_after": load1,
               "config": {"policy": str(args.policy), "policy_sha256": prov.sha256_file(args.policy),
                          "states": int(states.shape[0]), "seed": args.seed, "calls": args.calls,
                          "warmup": args.warmup, "profile_runs": args.profile_runs, "cpu": args.cpu,
                          "torch": torch.__version__, "onnxruntime": ort.__version__,
                          "platform": platform.platform(), "torch_threads": torch.get_num_threads()},
               "command": prov.command("tools.bench.policy", (sys.argv[1:] if argv is None else argv))}
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(prov.portable(rec), indent=2))
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
