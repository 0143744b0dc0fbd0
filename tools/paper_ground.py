"""Paper Table II (ground jamming, no defence) from a committed policy: `make paper-ground`.

Evaluates the policy and the scripted pilot on the same episodes (default: episodes 0..4999
of seed 1000, disjoint from the training seeds >= 1_000_000) with no jammer and with a
continuous 1e-3/3 W ground jammer at each of the paper's five positions, and writes
results/ground_jamming.md (the table with 95% intervals, the paper's numbers beside ours and
provenance), results/ground/*.json (every figure with its provenance) and the trajectory
figures of paper Fig. 3 a, b (results/fig3a_no_jammer.png, results/fig3b_jammer_0_0.png).
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import time
from dataclasses import replace
from pathlib import Path
from typing import Any, Sequence

from training import provenance as prov
from training.evaluate import load_policy, network_policy, run_episodes
from training.metrics import Metrics, summarize
from training.world import DEFAULT_SCENARIO, JammerKind, WorldConfig

REPO = Path(__file__).resolve().parents[1]
DEFAULT_POLICY = REPO / "training/policies/none_d100/policy.pt"
POSITIONS = [(0.0, 0.0), (20.0, 20.0), (-20.0, 30.0), (-20.0, -10.0), (10.0, -10.0)]

# Paper Table II: SR, DR, TR, CR (%), reward.
PAPER_TABLE2: dict[str, tuple[float, float, float, float, float]] = {
    "no jammer": (99.4, 100.0, 100.0, 0.6, 81.9),
    "(0, 0)": (84.8, 98.1, 85.3, 0.5, 18.66),
    "(20, 20)": (95.1, 98.7, 96.0, 0.9, 41.89),
    "(-20, 30)": (97.2, 99.2, 97.7, 0.5, 53.44),
    "(-20, -10)": (90.8, 99.8, 91.2, 0.4, 7.61),
    "(10, -10)": (87.2, 96.1, 87.8, 0.6, 24.83),
}


def rows_configs(base: WorldConfig) -> list[tuple[str, WorldConfig]]:
    out = [("no jammer", replace(base, jammer=JammerKind.NONE))]
    for x, y in POSITIONS:
        out.append((f"({x:g}, {y:g})", replace(base, jammer=JammerKind.CONTINUOUS, jammer_pos=(x, y))))
    return out


def pct(m: dict[str, Any]) -> str:
    if m["n"] == 0 or m["value"] != m["value"]:
        return "-"
    return f"{100 * m['value']:.1f} [{100 * m['lo']:.1f}, {100 * m['hi']:.1f}]"


def num(m: dict[str, Any]) -> str:
    return f"{m['value']:.1f} [{m['lo']:.1f}, {m['hi']:.1f}]"


def metrics_dict(m: Metrics) -> dict[str, Any]:
    return m.as_dict()


def evaluate_rows(policy: Any, episodes: int, seed: int, base: WorldConfig) -> list[dict[str, Any]]:
    out = []
    for name, cfg in rows_configs(base):
        t0 = time.perf_counter()
        rows = run_episodes(policy, episodes, seed, cfg)
        m = metrics_dict(summarize(rows))
        out.append({"row": name, "config": json.loads(json.dumps(dataclasses.asdict(cfg), default=str)),
                    "metrics": m, "wall_s": round(time.perf_counter() - t0, 2)})
        print(f"  {name:>11}: SR {pct(m['sr'])}  DR {pct(m['dr'])}  TR {pct(m['tr'])}  CR {pct(m['cr'])}"
              f"  NR {pct(m['nr'])}  reward {num(m['reward'])}", flush=True)
    return out


def table(ours: list[dict[str, Any]], pilot: list[dict[str, Any]]) -> str:
    head = ("| jammer | who | SR % | DR % | TR % | CR % | NR % | reward |\n"
            "| --- | --- | --- | --- | --- | --- | --- | --- |\n")
    lines = []
    for o, p in zip(ours, pilot):
        name = o["row"]
        ps = PAPER_TABLE2[name]
        for who, r in (("D3QN (ours)", o), ("scripted pilot", p)):
            m = r["metrics"]
            lines.append(f"| {name} | {who} | {pct(m['sr'])} | {pct(m['dr'])} | {pct(m['tr'])} | {pct(m['cr'])} "
                         f"| {pct(m['nr'])} | {num(m['reward'])} |")
        lines.append(f"| {name} | paper | {ps[0]} | {ps[1]} | {ps[2]} | {ps[3]} | - | {ps[4]} |")
    return head + "\n".join(lines) + "\n"


def draw_figures(net: Any, base: WorldConfig, out_dir: Path, seed: int, episode: int) -> list[Path]:
    from tools.draw_episode import draw, episode_title, run_episode  # matplotlib only when drawing
    from tools.region_map import load_scenario
    from tools.uavjam_ctypes import load as load_channel

    scn, ch = load_scenario(DEFAULT_SCENARIO), load_channel()
    paths = []
    for fname, cfg in (("fig3a_no_jammer.png", replace(base, jammer=JammerKind.NONE)),
                       ("fig3b_jammer_0_0.png", replace(base, jammer=JammerKind.CONTINUOUS, jammer_pos=(0.0, 0.0)))):
        traj = run_episode(seed, episode, cfg, policy=network_policy(net))
        p = out_dir / fname
        draw(p, traj, scn, cfg, ch, episode_title(seed, episode, "D3QN, no defence", cfg, traj))
        paths.append(p)
    return paths


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--policy", default=str(DEFAULT_POLICY))
    ap.add_argument("--episodes", type=int, default=5000)
    ap.add_argument("--seed", type=int, default=1000)
    ap.add_argument("--out", default=str(REPO / "results"))
    ap.add_argument("--fig-episode", type=int, default=3, help="episode of --seed drawn in the figures")
    a = ap.parse_args(argv)
    out = Path(a.out)
    (out / "ground").mkdir(parents=True, exist_ok=True)
    net, meta = load_policy(a.policy)
    base = WorldConfig.from_scenario(DEFAULT_SCENARIO, deadline_s=100.0)
    print(f"Table II: {a.episodes} episodes of seed {a.seed}, policy {a.policy}")
    t0 = time.perf_counter()
    ours = evaluate_rows(net, a.episodes, a.seed, base)
    print("scripted pilot on the same episodes:")
    pilot = evaluate_rows("pilot", a.episodes, a.seed, base)
    record = {"policy": str(Path(a.policy).relative_to(REPO)) if Path(a.policy).is_absolute() else a.policy,
              "policy_sha256": prov.sha256_file(a.policy), "training_provenance": meta,
              "scenario": prov.scenario_record(DEFAULT_SCENARIO), "git": prov.git_record(),
              "episodes": a.episodes, "seed": a.seed, "ours": ours, "pilot": pilot,
              "wall_s": round(time.perf_counter() - t0, 1)}
    (out / "ground" / "table2.json").write_text(json.dumps(record, indent=2, default=str))
    figs = draw_figures(net, base, out, a.seed, a.fig_episode)
    md = out / "ground_jamming.md"
    notes = out / "ground_jamming.notes.md"  # hand-written discussion, appended verbatim
    sc = record["scenario"]
    md.write_text(
        "# Ground jamming: paper Table II (no defence, deadline 100 s)\n\n"
        f"Generated by `make paper-ground` (tools/paper_ground.py) from `{record['policy']}` "
        f"(sha256 {record['policy_sha256'][:16]}...), scenario `{sc.get('path', DEFAULT_SCENARIO)}` "
        f"(hash {sc.get('fnv1a32', sc.get('sha256', '?'))}), episodes 0..{a.episodes - 1} of seed {a.seed} "
        f"(training used seeds >= 1,000,000), git {record['git'].get('commit', '?')[:12]}"
        f"{' (dirty tree)' if record['git'].get('dirty') else ''}. Continuous jammer 1e-3/3 W on the ground; "
        "threshold 3.5. Figures are percentages with 95% intervals (Wilson for rates, normal for DR and "
        "reward); DR is over successful episodes; NR (no-fly-zone entries, ours) has no paper column.\n\n"
        + table(ours, pilot) + "\n"
        + "Trajectories (paper Fig. 3 a, b): " + ", ".join(f"`{p.name}`" for p in figs) + "\n"
        + (("\n" + notes.read_text()) if notes.is_file() else ""))
    print(f"wrote {md}, {out / 'ground' / 'table2.json'}, " + ", ".join(str(p) for p in figs))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
