"""`make demo`: the mission flown through libuavjam's C path with the committed policies.

For each committed policy header that exists (the ground tables' no-defence and HST policies, none_v3_long
and hst_v4: deadline 200 s, the collision term alpha2 100 with a 6 m buffer, and for hst_v4 the data term alpha1 2;
flown in the tables' scenario v3), on no jammer and on a continuous 1e-3/3 W ground jammer at (0, 0): episodes 0..N-1 of world
seed 1000 (default N = 1000; never training seeds), every decision made by `uavjam_step` in
fixed point (Q16: int8 weights, int16 activations) inside the world's onboard contexts. No
PyTorch and no training: only the committed headers compiled into libujworld.so. Prints the
SR / DR / TR / CR table with 95% intervals and writes one trajectory PNG per case (episode 0,
flown the same way) and results/demo/demo.json.
"""
from __future__ import annotations

import argparse
import json
import time
from dataclasses import replace
from pathlib import Path
from typing import Any, Sequence

from tools.paper.draw_episode import draw, episode_title, run_episode
from tools.paper.ground import GROUND_SCENARIO, ground_policy
from uavjam_rl.rollout import evaluate, onboard_policy
from uavjam_rl.scenario import load_scenario
from uavjam_rl.libuavjam import load
from uavjam_rl.metrics import summarize
from uavjam_rl.world import JammerKind, WorldConfig, policy_info, policy_names

# the ground-jamming tables' committed policies and the scenario they were trained and are tested in
POLICIES = [(ground_policy("none"), "no defence"), (ground_policy("hst"), "HST defence")]
SCENARIO = GROUND_SCENARIO
CASES = [("no jammer", JammerKind.NONE, (0.0, 0.0)), ("jammer (0, 0)", JammerKind.CONTINUOUS, (0.0, 0.0))]



def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tools.demo", description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=int, default=1000)
    p.add_argument("--seed", type=int, default=1000)
    p.add_argument("--out", type=Path, default=Path("results/demo"))
    p.add_argument("--lib", type=Path, default=None, help="libujworld.so")
    p.add_argument("--channel-lib", type=Path, default=None, help="libuavjam.so (reliable discs in the PNGs)")
    p.add_argument("--no-progress", action="store_true")
    args = p.parse_args(argv)
    have = set(policy_names(args.lib))
    todo = [(n, what) for n, what in POLICIES if n in have]
    if not todo:
        p.error(f"no committed policy header among {[n for n, _ in POLICIES]} (have {sorted(have)})")
    args.out.mkdir(parents=True, exist_ok=True)
    base = WorldConfig.from_scenario(SCENARIO, args.lib)  # the scenario's deadline (200 s)
    scn = load_scenario(SCENARIO, args.lib)
    ch = load(args.channel_lib)
    rows: list[dict[str, Any]] = []
    print(f"== the mission through libuavjam (uavjam_step, fixed point): {args.episodes} episodes of seed "
          f"{args.seed} per case, deadline {base.deadline_s:g} s, test threshold {base.sinr_threshold:g}")
    for name, what in todo:
        kind, src = policy_info(name, args.lib)
        for case, jk, pos in CASES:
            cfg = replace(base, jammer=jk, jammer_pos=pos)
            t0 = time.perf_counter()
            info = evaluate(args.episodes, args.seed, cfg, batch=min(args.episodes, 1000), lib=args.lib,
                            policy=onboard_policy, progress=not args.no_progress, onboard=name)
            wall = time.perf_counter() - t0
            m = summarize(info)
            png = args.out / f"demo_{name}_{'nojam' if jk is JammerKind.NONE else 'jam00'}.png"
            traj = run_episode(args.seed, 0, cfg, SCENARIO, args.lib, policy=onboard_policy, onboard=name)
            draw(png, traj, scn, cfg, ch, episode_title(args.seed, 0, f"{name}.h through libuavjam ({kind})", cfg, traj))
            rows.append({"policy": name, "what": what, "kind": kind, "source_sha256": src, "case": case,
                         "metrics": m.as_dict(), "wall_s": wall, "png": str(png)})
            print(f"  {name} ({what}), {case}: done in {wall:.1f} s -> {png}")
    print()
    print("| policy | case | SR % | DR % | TR % | CR % |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        m = r["metrics"]
        cells = []
        for k in ("sr", "dr", "tr", "cr"):
            e = m[k]
            cells.append("-" if e["n"] == 0 else f"{100 * e['value']:.1f} [{100 * e['lo']:.1f}, {100 * e['hi']:.1f}]")
        print(f"| {r['policy']} ({r['what']}) | {r['case']} | " + " | ".join(cells) + " |")
    (args.out / "demo.json").write_text(json.dumps({"episodes": args.episodes, "seed": args.seed, "rows": rows},
                                                   indent=2) + "\n")
    print(f"\nwrote {args.out / 'demo.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
