"""Greedy evaluation of any policy (or the scripted pilot) over a fixed list of episodes.

Usage:
  python -m uavjam_rl.evaluate --policy training/runs/x/policy.pt --episodes 5000 --seed 1000 \
      --jammer none|continuous|periodic [--jammer-pos X Y] [--jammer-power W] [--jammer-on S] \
      [--threshold 3.5] [--deadline 100] [--json out.json] [--per-episode out.csv] [--pilot]
      [--engine torch|c [--c-policy NAME]]
  python -m uavjam_rl.evaluate --onnx model.onnx ...        # any ONNX policy, through onnxruntime
  python -m uavjam_rl.evaluate --callable mypkg.agents:act ...   # any Python function

The policy is one of: `--policy` (this project's policy.pt or a training checkpoint),
`--onnx` (a model with one float32 input (B, obs_size) whose first output is Q values
(B, n_actions), greedy argmax, or integer actions (B,); uavjam_rl.onnx_export writes such
files), `--callable module:function` (function(obs) -> actions, obs float32 (B, obs_size),
actions integers (B,) in [0, n_actions); the module is imported as `import module`, so it
must be on sys.path), or `--pilot`. Every one gets the same episodes, metrics and records.

Episodes 0..N-1 of world seed `--seed` (default 1000; training uses seeds >= 1_000_000,
see uavjam_rl.provenance) are played in a world of `--batch` slots (default: all episodes
at once, up to 5000) by uavjam_rl.rollout.evaluate, the same loop that evaluates the
scripted pilot: each step, the observations of every slot go through one forward pass of
the Q-network with batch-norm in eval mode, and the action is argmax Q. `--pilot` plays the
world's scripted pilot through the same loop instead of a network.

`--engine c` is the flight path: the decisions come from libuavjam itself (uavjam_step in each
slot's onboard context, with the committed policy header libuavjam/policies/<NAME>.h, fixed
point), not from PyTorch. NAME defaults to the name of the policy's folder (e.g.
training/policies/none_d100/policy.pt -> none_d100); the header must have been exported from
that very file (its source sha256 is checked).

Deterministic: the world is a pure function of (seed, episode, actions), the network is in
eval mode, and torch runs on a fixed number of threads (`--threads`, default 1) with a
batch of fixed size (finished slots are refilled, slots past the end play uncounted
fillers), so the same command gives the same per-episode outcomes.

Against the intelligent UAV jammer (paper Section VI-C, Tables VIII-IX): `--uav-jammer BLOB.ujpb|NAME`
flies a trained jammer (a blob from `python -m uavjam_rl.export --blob`, or a jammer policy header compiled
into the world) frozen inside the world by libuavjam's forward pass (uavjam_rl.defence.evaluate_vs_jammer),
at its training power (`--jammer-power` overrides it) and its own deadline (`--jammer-deadline`), both from
the jammer's provenance.json beside the blob. The typical UAV keeps its own deadline and layout (the policy's
provenance: an undefended base policy at its 100 s or 200 s, a pi^Vd at its loosened deadline on ijdef), and
its sensing assumption and jammer reward term default to its training world's
(`--jammer-always-sensed` / `--no-jammer-always-sensed`, `--jammer-reward` / `--no-jammer-reward`). A policy
trained in scenario v1 (no uav_jammer block) is flown in scenario_default.json, as uavjam_rl.train_jammer
does. The jammer's mean minimum distance, landing rate and return are printed and written to `--json`.
  python -m uavjam_rl.evaluate --policy training/policies/none_d100/policy.pt --uav-jammer training/runs/j1_s1/j1.ujpb
  python -m uavjam_rl.evaluate --policy training/runs/vd1_s1/policy_best.pt --uav-jammer training/runs/j1_s1/j1.ujpb

Prints SR, DR, TR, CR, NR and mean reward with 95% intervals (uavjam_rl.metrics) and writes
them with provenance (policy file sha256, its training provenance if beside it, scenario
hash, seeds, git commit) to `--json`; `--per-episode` writes one CSV row per episode.
"""
from __future__ import annotations

import argparse
import csv
import importlib
import json
import sys
import time
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import numpy.typing as npt
import torch

from uavjam_rl.rollout import (add_world_args, config_from_args, evaluate as play, onboard_policy, oracle_collect_all,
                               oracle_on_time, scripted_pilot)
from uavjam_rl import defence as dfn
from uavjam_rl import provenance as prov
from uavjam_rl.d3qn import QNetwork, greedy_actions
from uavjam_rl.env import outcome_arrays
from uavjam_rl.metrics import Metrics, summarize
from uavjam_rl.world import DEFAULT_SCENARIO, JammerKind, Layout, World, WorldConfig, policy_info
from uavjam_rl.scenario import ScenarioError, load_scenario, policy_scenario

PER_EPISODE_FIELDS = ("episode_index", "seed", "success", "on_time", "arrived", "collided",
                      "n_collisions", "nfz", "n_nfz", "collected", "total", "return", "t_s", "steps")


def load_policy(path: str | Path) -> tuple[QNetwork, dict[str, Any] | None]:
    """The Q-network of a policy.pt (a state dict), in eval mode, and the provenance.json beside it."""
    p = Path(path)
    sd = torch.load(p, map_location="cpu", weights_only=True)
    if isinstance(sd, dict) and "q" in sd and isinstance(sd["q"], dict):  # a training checkpoint
        sd = sd["q"]
    net = QNetwork.from_state_dict(sd)
    net.eval()
    meta = None
    pj = p.parent / "provenance.json"
    if pj.is_file():
        meta = json.loads(pj.read_text())
    return net, meta


def network_policy(net: QNetwork):
    """policy(obs, world) -> greedy actions, all slots in one forward pass (BN eval mode)."""
    net.eval()

    def policy(obs: npt.NDArray[np.float32], world: World) -> npt.NDArray[np.int64]:
        return greedy_actions(net, obs)
    return policy


def run_episodes(policy: Any, n_episodes: int, seed: int, config: WorldConfig, batch: int | None = None,
                 scenario: str | Path = DEFAULT_SCENARIO, lib: str | Path | None = None,
                 progress: bool = False, onboard: str | None = None,
                 jammer: dfn.FrozenJammer | None = None) -> npt.NDArray[Any]:
    """Episodes 0..n-1 of `seed` under `policy` (a QNetwork, 'pilot', 'oracle', 'oracle-on-time', 'onboard', or
    f(obs, world)); uj_info_t rows.

    policy 'onboard' with onboard=NAME: decisions by libuavjam with the committed header NAME.
    jammer: a frozen UAV jammer flying in the world (config a jammer-agent world, uavjam_rl.defence.defence_config);
    None: the ground world of `config`, as before."""
    fn = policy_function(policy, onboard)
    batch = min(n_episodes, 5000) if batch is None else batch
    if jammer is not None:
        return dfn.evaluate_vs_jammer(n_episodes, seed, config, jammer, fn, batch, scenario, lib, progress,
                                      onboard)[0]
    return play(n_episodes, seed, config, batch, scenario, lib, policy=fn, progress=progress, onboard=onboard)


def policy_function(policy: Any, onboard: str | None = None) -> Any:
    """The rollout loop's f(obs, world) -> actions for a run_episodes policy (see there)."""
    if isinstance(policy, str) and policy == "onboard":
        if not onboard:
            raise ValueError("policy 'onboard' needs onboard=<policy header name>")
        fn = onboard_policy
    elif isinstance(policy, QNetwork):
        fn = network_policy(policy)
    elif isinstance(policy, str) and policy == "pilot":
        fn = scripted_pilot
    elif isinstance(policy, str) and policy == "oracle":
        fn = oracle_collect_all
    elif isinstance(policy, str) and policy == "oracle-on-time":
        fn = oracle_on_time
    else:
        fn = policy
    return fn


def _integer_actions(a: Any, n: int, who: str) -> npt.NDArray[np.int64]:
    arr = np.asarray(a)
    if arr.dtype == np.bool_ or not np.issubdtype(arr.dtype, np.integer):
        raise TypeError(f"{who} returned actions of dtype {arr.dtype}; integers (B,) are needed")
    arr = arr.reshape(-1)
    if arr.shape != (n,):
        raise ValueError(f"{who} returned {arr.shape[0]} actions for {n} observations")
    return arr.astype(np.int64, copy=False)


def obs_policy(fn: Any, who: str = "policy"):
    """policy(obs, world) for the rollout loop from fn(obs) -> actions; refuses non-integer actions."""
    def policy(obs: npt.NDArray[np.float32], world: World) -> npt.NDArray[np.int64]:
        return _integer_actions(fn(obs), obs.shape[0], who)
    return policy


def load_callable(spec: str) -> Any:
    """The function named by 'module:function' (attribute paths such as 'mod:Agent.act' too)."""
    module, sep, attr = spec.partition(":")
    if not sep or not module or not attr:
        raise ValueError(f"a callable is named 'module:function', got {spec!r}")
    obj: Any = importlib.import_module(module)
    for part in attr.split("."):
        obj = getattr(obj, part)
    if not callable(obj):
        raise TypeError(f"{spec} is not callable")
    return obj


def onnx_actions(path: str | Path):
    """fn(obs) -> greedy actions of an ONNX policy through onnxruntime (CPU, one thread).

    The model's first input takes float32 (B, obs_size); its first output is either Q values
    (B, n_actions), whose argmax is taken (first maximum on ties, as torch), or integer
    actions (B,). A model whose batch axis is fixed to 1 is run one row at a time."""
    import onnxruntime as ort

    so = ort.SessionOptions()
    so.intra_op_num_threads, so.inter_op_num_threads = 1, 1
    so.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
    sess = ort.InferenceSession(str(path), sess_options=so, providers=["CPUExecutionProvider"])
    inp, out = sess.get_inputs()[0], sess.get_outputs()[0]
    one_row = inp.shape[0] == 1

    def run(x: npt.NDArray[np.float32]) -> npt.NDArray[Any]:
        y = sess.run([out.name], {inp.name: np.ascontiguousarray(x, np.float32)})[0]
        if y.ndim == 2 and np.issubdtype(y.dtype, np.floating):
            return np.argmax(y, axis=1)
        return y.reshape(-1)

    def act(obs: npt.NDArray[np.float32]) -> npt.NDArray[Any]:
        if one_row and obs.shape[0] != 1:
            return np.concatenate([run(obs[i:i + 1]) for i in range(obs.shape[0])])
        return run(obs)
    return act


def c_policy_name(policy_path: Path) -> str:
    """Default header name of a committed policy: its folder's name (training/policies/<name>/policy.pt)."""
    return Path(policy_path).resolve().parent.name


def check_c_policy(name: str, policy_path: Path, lib: str | Path | None = None) -> str:
    """The header's kind, after checking it was exported from policy_path (sha256); ValueError otherwise."""
    kind, src = policy_info(name, lib)
    sha = prov.sha256_file(policy_path)
    if src != sha:
        raise ValueError(f"libuavjam/policies/{name}.h was exported from sha256 {src or '?'}, but {policy_path} "
                         f"has {sha}: run `make export` to regenerate it")
    return kind


def per_episode_rows(rows: npt.NDArray[Any]) -> list[dict[str, Any]]:
    out = outcome_arrays(rows)
    cols = {k: out[k].tolist() for k in PER_EPISODE_FIELDS}
    return [{k: cols[k][i] for k in PER_EPISODE_FIELDS} for i in range(rows.shape[0])]


def write_per_episode(path: Path, rows: npt.NDArray[Any]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=PER_EPISODE_FIELDS)
        w.writeheader()
        for r in per_episode_rows(rows):
            r = {k: (int(v) if isinstance(v, bool) else v) for k, v in r.items()}
            w.writerow(r)


def onnx_metadata(path: Path) -> dict[str, str]:
    """metadata_props of an ONNX file (uavjam_rl.onnx_export writes its provenance there)."""
    import onnx

    return {q.key: q.value for q in onnx.load(str(path), load_external_data=False).metadata_props}


def callable_record(spec: str) -> dict[str, Any]:
    """'module:function' with the module's file and its sha256 (when it has a file)."""
    module = importlib.import_module(spec.partition(":")[0])
    f = getattr(module, "__file__", None)
    return {"callable": spec, "module_file": f, "sha256": prov.sha256_file(f) if f else None}


def describe(config: WorldConfig) -> str:
    jam = config.jammer.value
    if config.jammer_agent:
        jam = (f"uav (frozen agent), {config.jammer_power_w:.4g} W, its deadline {config.jammer_deadline_s:g} s, "
               f"assumption-{1 if config.jammer_always_sensed else 2}, R^V_J {'on' if config.jammer_reward else 'off'}")
    elif config.jammer is not JammerKind.NONE:
        jam += f" at ({config.jammer_pos[0]:g}, {config.jammer_pos[1]:g}), {config.jammer_power_w:.4g} W"
        if config.jammer is JammerKind.PERIODIC:
            jam += f", on {config.jammer_on_s:g} s/min"
    return f"jammer {jam}, deadline {config.deadline_s:g} s, threshold {config.sinr_threshold:g}"


def _policy_world_defaults(args: argparse.Namespace) -> None:
    """--scenario / --deadline left out: a policy with provenance is evaluated in the committed scenario it was
    trained in (found by its sha256: the v1 policies' scenario_default.json is now scenario_v1_d100.json) at
    its training deadline; anything else in the default scenario at its deadline."""
    meta = None
    if args.policy is not None:
        pj = Path(args.policy).with_name("provenance.json")
        if pj.exists():
            meta = json.loads(pj.read_text())
    if args.scenario is None:
        args.scenario = DEFAULT_SCENARIO
        if meta is not None:
            try:
                args.scenario = policy_scenario(meta)
            except LookupError as e:
                print(f"note: {e}; evaluating in {DEFAULT_SCENARIO.name}", file=sys.stderr)
            if args.scenario != DEFAULT_SCENARIO:
                print(f"note: the policy was trained in {args.scenario.name}, evaluated there (--scenario to "
                      f"override)", file=sys.stderr)
    if args.deadline is None and meta is not None:
        d = meta.get("world_config", {}).get("deadline_s")
        if d is not None:
            args.deadline = float(d)


def _uav_jammer_world(p: argparse.ArgumentParser, args: argparse.Namespace, ground: WorldConfig,
                      scenario_given: bool) -> tuple[dfn.FrozenJammer, WorldConfig]:
    """--uav-jammer: the frozen jammer and the jammer-agent world it flies in (uavjam_rl.defence.defence_config).

    The typical UAV's deadline and threshold stay those of `ground` (the policy's own, else the scenario's);
    the jammer's power and deadline come from --jammer-power / --jammer-deadline, else its training provenance;
    assumption and R^V_J from the flags, else the policy's training world. A scenario without a uav_jammer block
    (version 1) that was not asked for is replaced by scenario_default.json. Bad input ends with p.error."""
    if args.jammer != "none":
        p.error("--uav-jammer flies a UAV jammer: leave --jammer at none")
    meta: dict[str, Any] = {}
    if args.policy is not None and Path(args.policy).with_name("provenance.json").is_file():
        meta = json.loads(Path(args.policy).with_name("provenance.json").read_text())
    wc = meta.get("world_config") or {}
    try:
        if not scenario_given and load_scenario(args.scenario, args.lib).uav_jammer is None:
            print(f"note: {Path(args.scenario).name} has no uav_jammer block; the jammer flies in "
                  f"{DEFAULT_SCENARIO.name} (which differs from scenario v1 in the deadline, the goal rule and that "
                  f"block)", file=sys.stderr)
            args.scenario = DEFAULT_SCENARIO
        jam = dfn.resolve_jammer(args.uav_jammer, args.lib)
        s = dfn.resolve_settings(jam, args.scenario, args.lib, power_w=args.jammer_power,
                                 deadline_s=ground.deadline_s, jammer_deadline_s=args.jammer_deadline)
        always = (args.jammer_always_sensed if args.jammer_always_sensed is not None
                  else bool(wc.get("jammer_always_sensed", False)))
        reward = args.jammer_reward if args.jammer_reward is not None else bool(wc.get("jammer_reward", False))
        config = dfn.defence_config(s, args.scenario, args.lib, layout=ground.layout, jammer_reward=reward,
                                    always_sensed=always, sinr_threshold=ground.sinr_threshold)
        dfn.check_jammer_flies(jam, config, args.scenario, args.lib)
    except (ValueError, ScenarioError) as e:
        p.error(str(e))
    return jam, config


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m uavjam_rl.evaluate", description=__doc__.splitlines()[0])
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--policy", type=Path, help="policy.pt (state dict) or a training checkpoint")
    src.add_argument("--pilot", action="store_true", help="evaluate the world's scripted pilot")
    src.add_argument("--onnx", type=Path, help="an ONNX policy (input obs (B, obs_size); Q (B, n_actions) or actions (B,))")
    src.add_argument("--callable", dest="callable_", metavar="MODULE:FUNCTION",
                     help="a Python function(obs) -> actions, imported from MODULE")
    p.add_argument("--episodes", type=int, default=5000)
    p.add_argument("--seed", type=int, default=prov.EVAL_SEED_DEFAULT,
                   help=f"world seed of the episode list (training uses >= {prov.TRAIN_SEED_BASE})")
    p.add_argument("--batch", type=int, default=None, help="world slots (default: min(episodes, 5000))")
    p.add_argument("--threads", type=int, default=1, help="torch threads (fixed for determinism)")
    p.add_argument("--json", type=Path, default=None)
    p.add_argument("--per-episode", type=Path, default=None, help="CSV, one row per episode")
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("--engine", choices=["torch", "c"], default="torch",
                   help="torch: PyTorch float decisions; c: libuavjam's uavjam_step with the committed header")
    p.add_argument("--c-policy", default=None, help="header name for --engine c (default: the policy's folder)")
    p.add_argument("--allow-train-seeds", action="store_true",
                   help=f"permit --seed >= {prov.TRAIN_SEED_BASE} (those are training/validation seeds)")
    add_world_args(p)
    p.add_argument("--uav-jammer", default=None, metavar="BLOB_OR_NAME",
                   help="fly this trained intelligent UAV jammer, frozen, in the world: a .ujpb blob (python -m "
                        "uavjam_rl.export --blob) or a jammer policy header compiled into the world; --jammer-power "
                        "then is its power (default: its training power, from the provenance.json beside the blob)")
    p.add_argument("--jammer-deadline", type=float, default=None,
                   help="--uav-jammer: the jammer's own deadline in s (default: its training deadline)")
    p.add_argument("--jammer-always-sensed", action=argparse.BooleanOptionalAction, default=None,
                   help="--uav-jammer: the typical UAV senses the jammer everywhere (assumption-1) or only within "
                        "its sensing radius, the velocity filter estimating it outside (assumption-2); default: "
                        "the policy's training world's, else assumption-2")
    p.add_argument("--jammer-reward", action=argparse.BooleanOptionalAction, default=None,
                   help="--uav-jammer: count the typical UAV's jammer term R^V_J in the reward (default: as the "
                        "policy was trained; SR, DR, TR, CR do not depend on it)")
    # --scenario and --deadline default to the policy's own (its provenance), else the scenario file's
    p.set_defaults(scenario=None)
    args = p.parse_args(argv)
    if args.seed >= prov.TRAIN_SEED_BASE and not args.allow_train_seeds:
        p.error(f"--seed {args.seed} is in the training/validation range (>= {prov.TRAIN_SEED_BASE})")
    torch.set_num_threads(args.threads)
    scenario_given = args.scenario is not None
    _policy_world_defaults(args)

    config = config_from_args(args)
    jam: dfn.FrozenJammer | None = None  # the frozen UAV jammer, with --uav-jammer
    if args.uav_jammer is not None:
        jam, config = _uav_jammer_world(p, args, config, scenario_given)
    elif any(v is not None for v in (args.jammer_deadline, args.jammer_always_sensed, args.jammer_reward)):
        p.error("--jammer-deadline, --jammer-always-sensed and --jammer-reward need --uav-jammer")
    meta = None
    onboard: str | None = None  # the committed header that flies, with --engine c
    if args.engine == "c" and (args.onnx is not None or args.callable_ is not None):
        p.error("--engine c flies a committed policy header: it needs --policy")
    if args.pilot:
        who = "scripted pilot"
        policy: Any = "pilot"
    elif args.onnx is not None:
        who = f"ONNX policy {args.onnx}"
        try:
            policy = obs_policy(onnx_actions(args.onnx), who)
            layout = onnx_metadata(args.onnx).get("layout_name")  # set by uavjam_rl.onnx_export
        except Exception as e:  # onnx and onnxruntime report a bad file in their own exception types
            p.error(f"--onnx {args.onnx}: {e}")
        if layout is not None:
            config = WorldConfig(**{**vars(config), "layout": Layout(layout)})
    elif args.callable_ is not None:
        who = f"callable {args.callable_}"
        try:
            policy = obs_policy(load_callable(args.callable_), who)
        except (ValueError, TypeError, ImportError, AttributeError) as e:
            p.error(f"--callable {args.callable_}: {e}")
    else:
        net, meta = load_policy(args.policy)
        if meta is not None:
            layout = meta.get("feature_layout", {}).get("name", "base")
            config = WorldConfig(**{**vars(config), "layout": Layout(layout)})
            trained_deadline = meta.get("world_config", {}).get("deadline_s")
            if trained_deadline is not None and float(trained_deadline) != float(config.deadline_s):
                print(f"note: policy trained with deadline {trained_deadline:g} s, evaluated with "
                      f"{config.deadline_s:g} s", file=sys.stderr)
        who = f"policy {args.policy}"
        policy = net
        if args.engine == "c":
            onboard = args.c_policy or c_policy_name(args.policy)
            try:
                kind = check_c_policy(onboard, args.policy, args.lib)
            except (KeyError, ValueError) as e:
                p.error(str(e))
            who += f" through libuavjam ({onboard}.h, {kind})"
            policy = "onboard"

    t0 = time.perf_counter()
    jsum: dict[str, float] | None = None
    if jam is None:
        rows = run_episodes(policy, args.episodes, args.seed, config, args.batch, args.scenario, args.lib,
                            progress=not args.no_progress,
                            onboard=onboard)
    else:
        batch = min(args.episodes, 5000) if args.batch is None else args.batch
        rows, jrows = dfn.evaluate_vs_jammer(args.episodes, args.seed, config, jam, policy_function(policy, onboard),
                                             batch, args.scenario, args.lib, not args.no_progress, onboard)
        jsum = dfn.jammer_summary(jrows)
    wall = time.perf_counter() - t0
    m: Metrics = summarize(rows)
    print(f"{who}: {args.episodes} episodes 0..{args.episodes - 1} of seed {args.seed}, {describe(config)}")
    for line in m.lines():
        print("  " + line)
    if jam is not None and jsum is not None:
        print(f"  frozen jammer {args.uav_jammer} ({jam.kind}): min distance to the UAV {jsum['min_dist_m']:.1f} m "
              f"(mean), landed {100 * jsum['landed']:.1f}%, return {jsum['jammer_return']:.1f} (SINR "
              f"{jsum['sinr_return']:.1f}, closing {jsum['closing_return']:.1f})")
    print(f"  wall {wall:.2f} s")

    if args.json is not None:
        what = ("pilot" if args.pilot else "onnx" if args.onnx is not None
                else "callable" if args.callable_ is not None else "policy")
        rec: dict[str, Any] = {
            "what": what,
            "episodes": args.episodes, "seed": args.seed, "episode_indices": [0, args.episodes - 1],
            "world_config": {k: (v.value if hasattr(v, "value") else v) for k, v in vars(config).items()},
            "metrics": m.as_dict(),
            "provenance": {
                "command": prov.command("uavjam_rl.evaluate", (sys.argv[1:] if argv is None else argv)),
                "scenario": prov.scenario_record(args.scenario),
                "feature_layout": prov.layout_record(config.layout, args.lib),
                "git": prov.git_record(), "software": prov.software_record(), "wall_s": wall,
            },
        }
        if jam is not None:
            rec["uav_jammer"] = {"frozen_jammer": jam.record(), "power_w": config.jammer_power_w,
                                 "jammer_deadline_s": config.jammer_deadline_s,
                                 "always_sensed": config.jammer_always_sensed,
                                 "assumption": 1 if config.jammer_always_sensed else 2, "metrics": jsum}
        if what == "onnx":
            rec["provenance"]["policy"] = {"onnx": str(args.onnx), "sha256": prov.sha256_file(args.onnx),
                                           "metadata": onnx_metadata(args.onnx)}
        elif what == "callable":
            rec["provenance"]["policy"] = callable_record(args.callable_)
        elif what == "policy":
            rec["provenance"]["policy"] = {"path": str(args.policy), "sha256": prov.sha256_file(args.policy),
                                           "training": meta}
            rec["engine"] = args.engine
            if args.engine == "c":
                rec["provenance"]["c_policy"] = onboard
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(prov.portable(rec), indent=2))
        print(f"  wrote {args.json}")
    if args.per_episode is not None:
        write_per_episode(args.per_episode, rows)
        print(f"  wrote {args.per_episode}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
