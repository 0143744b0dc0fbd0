"""The intelligent-jammer figures (paper Figs. 8 and 10, and the trajectory figure of Section VI-C) from committed files.

Usage: python -m tools.paper.intelligent_figs [--out results] [--seed 1000] [--episode 0]
       python -m tools.paper.intelligent_figs --collect RUN...   (training/runs/<RUN> logs -> training/logs/defence)

- Trajectories (results/fig_intelligent_traj_{no_jammer,j2_vs_pi2,j2_vs_pid2}.png): one test episode (world seed
  1000, episode 0 unless told: not chosen by its outcome) flown three ways: pi^V_2 without a jammer, J2 against
  pi^V_2, J2 against pi^Vd_2, the jammer's path drawn. Every aircraft flies as in Tables VIII and IX
  (tools/paper/intelligent.py resolves the worlds), the jammer by libuavjam's forward pass inside the world.
- Fig. 8 (results/fig8_assumption.png): the training return of pi^Vd_2 against J2 under assumption-1 (the jammer
  sensed everywhere: training/policies/vd2_a1) and assumption-2 (sensed within 25 m, libuavjam's velocity filter
  outside: training/policies/vd2), beside their validation SR and DR. The final training reward is the mean
  over the last 10 logged points (the last 100k env steps) of the mean return of the last 100 training episodes.
- Fig. 10 (results/fig10_defence_convergence.png): the same curves for DQN, DDQN and D3QN training the defence
  pi^Vd_2 against J2 (training/logs/defence/vd2_w_{dqn,ddqn}_s1 and training/policies/vd2), all three warm-started
  from pi^V_2's weights (the dueling head rewritten as the same Q-function for the plain heads).
- Per-episode causes (tools/paper/intelligent_causes.py): on the first --cause-episodes test episodes of every bold
  row, how long the jammer stays within its denial distance and how many collection opportunities it denies.
The numbers go to results/intelligent/figures.json; make paper-intelligent's report shows them.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from tools.paper import intelligent as pi
from tools.paper import intelligent_causes as causes
from tools.paper import report as rp
from uavjam_rl import provenance as prov

REPO = Path(__file__).resolve().parents[2]
LOGS = REPO / "training" / "logs" / "defence"
FIGURES_JSON = "figures.json"
LOG_FILES = ("progress.csv", "validation.csv", "provenance.json")
TAIL = 10                                   # logged points averaged for the final training reward
Record = dict[str, Any]


@dataclass(frozen=True)
class Curve:
    """One training run's logs (a committed policy folder or training/logs/defence/<run>)."""

    label: str
    folder: Path

    def missing(self) -> str | None:
        return None if (self.folder / "progress.csv").is_file() else f"{pi.show(self.folder)}/progress.csv missing"


FIG8 = (Curve("assumption-1 (jammer sensed everywhere)", REPO / "training/policies/vd2_a1"),
        Curve("assumption-2 (sensed within 25 m, velocity filter outside)", REPO / "training/policies/vd2"))
FIG10 = (Curve("DQN", LOGS / "vd2_w_dqn_s1"), Curve("DDQN", LOGS / "vd2_w_ddqn_s1"),
         Curve("D3QN", REPO / "training/policies/vd2"))
TRAJ = (("fig_intelligent_traj_no_jammer.png", "pi2", None), ("fig_intelligent_traj_j2_vs_pi2.png", "pi2", "J2"),
        ("fig_intelligent_traj_j2_vs_pid2.png", "pid2", "J2"))


def read_csv(path: Path) -> list[dict[str, float]]:
    with open(path, newline="") as f:
        return [{k: (math.nan if v in ("", None) else float(v)) for k, v in r.items()} for r in csv.DictReader(f)]


def curve_summary(c: Curve) -> Record:
    """Final training reward (mean of the last TAIL logged mean returns), the best and last validation, the run."""
    prog = read_csv(c.folder / "progress.csv")
    val = read_csv(c.folder / "validation.csv") if (c.folder / "validation.csv").is_file() else []
    tail = [r["mean_return"] for r in prog[-TAIL:] if not math.isnan(r["mean_return"])]
    pj = c.folder / "provenance.json"
    pv = json.loads(pj.read_text()) if pj.is_file() else {}
    best = max(val, key=lambda v: v.get("score", -math.inf)) if val else None
    pick = lambda v: None if v is None else {k: v.get(k) for k in ("env_steps", "sr", "dr", "tr", "cr")}  # noqa: E731
    return {"label": c.label, "folder": pi.show(c.folder), "final_training_reward": float(np.mean(tail)) if tail else None,
            "final_window_env_steps": [prog[-TAIL]["env_steps"], prog[-1]["env_steps"]] if len(prog) >= TAIL else None,
            "best_validation": pick(best), "last_validation": pick(val[-1] if val else None),
            "env_steps": pv.get("env_steps"), "updates": pv.get("updates"), "wall_s": pv.get("wall_s"),
            "algo": (pv.get("agent_config") or {}).get("algo"), "command": pv.get("command"),
            "assumption": (pv.get("frozen_jammer") or {}).get("assumption")}


def draw_curves(curves: Sequence[Curve], path: Path, title: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 3, figsize=(16, 4.6))
    for i, c in enumerate(curves):
        prog, val = read_csv(c.folder / "progress.csv"), read_csv(c.folder / "validation.csv")
        col = f"C{i}"
        x = [r["env_steps"] / 1e3 for r in prog]
        ax[0].plot(x, [r["mean_return"] for r in prog], color=col, lw=1.2, label=c.label)
        val = list({v["env_steps"]: v for v in val}.values())   # the final validation may repeat the last
        ax[1].plot([v["env_steps"] / 1e3 for v in val], [100 * v["sr"] for v in val], "o-", ms=3, color=col,
                   label=c.label)
        ax[2].plot([v["env_steps"] / 1e3 for v in val], [100 * v["dr"] for v in val], "o-", ms=3, color=col,
                   label=c.label)
    ax[0].set_ylabel("training return (mean of the last 100 episodes; symlog)")
    ax[0].set_yscale("symlog", linthresh=100.0)
    ax[1].set_ylabel("validation SR % (greedy, 1000 episodes)")
    ax[2].set_ylabel("validation DR % (over successful episodes)")
    for a in ax:
        a.set_xlabel("env steps (k)")
        a.grid(alpha=0.3)
        a.legend(fontsize=8, loc="lower right")
    ax[1].set_ylim(0, 101)
    ax[2].set_ylim(0, 101)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)


def curves_record(curves: Sequence[Curve], path: Path, title: str) -> Record:
    missing = [m for m in (c.missing() for c in curves) if m]
    if missing:
        return {"file": path.name, "missing": missing}
    draw_curves(curves, path, title)
    return {"file": path.name, "missing": [], "runs": [curve_summary(c) for c in curves]}


def assumption_check(rec: Record) -> Record | None:
    """Assumption-2's final training reward against assumption-1's: the bar is met when assumption-2's is at most
    10% (of |assumption-1's|) lower; relative_gap > 0 means assumption-2 ended higher."""
    if rec.get("missing"):
        return None
    a1, a2 = (r["final_training_reward"] for r in rec["runs"])
    if a1 is None or a2 is None:
        return None
    rel = (a2 - a1) / abs(a1) if a1 else math.inf   # > 0: assumption-2 ended higher
    return {"a1": a1, "a2": a2, "relative_gap": rel, "within_10pct": bool(rel >= -0.10)}


def trajectories(out: Path, seed: int, episode: int) -> list[Record]:
    """The three trajectory figures, each flown as Tables VIII and IX fly it."""
    from tools.paper.draw_episode import draw, episode_title, run_episode
    from tools.paper.region_map import load_scenario
    from uavjam_rl.evaluate import load_policy, network_policy
    from uavjam_rl.libuavjam import load as load_channel

    jammers = pi.committed_jammers([pi.tables()["9"]])
    ch = load_channel()
    recs: list[Record] = []
    for fname, source, jammer in TRAJ:
        pair = pi.Pair(source, jammer)
        got = pi.resolve(pair, "torch", jammers)
        if isinstance(got, list):
            recs.append({"file": fname, "label": pair.label, "missing": got})
            continue
        net, _ = load_policy(rp.policy_path(got.source.policy))
        traj = run_episode(seed, episode, got.config, got.scenario, policy=network_policy(net), jammer=got.jammer)
        who = got.source.label + (f" against {jammer}" if jammer else "")
        draw(out / fname, traj, load_scenario(got.scenario), got.config, ch, episode_title(seed, episode, who,
                                                                                            got.config, traj))
        d = np.hypot(*(traj.uav - traj.jammer).T) if jammer else None
        recs.append({"file": fname, "label": pair.label, "missing": [], "seed": seed, "episode": episode,
                     "world": pi.flight_world(got), "source": pi.source_record(got.source),
                     "outcome": {k: (v.item() if hasattr(v, "item") else v) for k, v in traj.outcome.items()},
                     "jammer_min_horizontal_distance_m": None if d is None else float(d.min()),
                     "jammer_median_horizontal_distance_m": None if d is None else float(np.median(d))})
    return recs


def denial_distances() -> list[Record]:
    """For each UAV jammer power of the scenario: the horizontal distance between the jammer (at its altitude) and
    the typical UAV inside which no node's link is reliable, not even straight above the node (libuavjam's channel
    model: the UAV's reliable radius is 0 there), and the reliable radius with the jammer 0 m and 25 m away."""
    from tools.paper.region_map import load_scenario
    from uavjam_rl.libuavjam import load as load_channel
    from uavjam_rl.world import DEFAULT_SCENARIO

    ch, scn = load_channel(), load_scenario(DEFAULT_SCENARIO)
    c = scn.channel
    h_j = scn.jammers.uav_jammer_altitude_m

    def radius(p_w: float, d_m: float) -> float:
        in_w = c.noise_w + ch.jammer_interference_w(p_w, c.path_loss_exponent, d_m, c.uav_altitude_m, h_j)
        return ch.reliable_radius_m(c.node_power_w, c.path_loss_exponent, c.uav_altitude_m, c.sinr_threshold, in_w)

    out = []
    for p_w in scn.jammers.uav_jammer_powers_w:
        lo, hi = 0.0, 1000.0
        if radius(p_w, lo) > 0:
            hi = 0.0
        else:
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if radius(p_w, mid) <= 0 else (lo, mid)
        out.append({"power_w": float(p_w), "denial_distance_m": hi, "radius_at_0_m": radius(p_w, 0.0),
                    "radius_at_25_m": radius(p_w, 25.0), "radius_no_jammer_m": ch.reliable_radius_m(
                        c.node_power_w, c.path_loss_exponent, c.uav_altitude_m, c.sinr_threshold, c.noise_w),
                    "jammer_altitude_m": h_j, "uav_altitude_m": c.uav_altitude_m, "threshold": c.sinr_threshold})
    return out


def collect(runs: Sequence[str]) -> int:
    """Copy the logs of finished runs training/runs/<RUN> to training/logs/defence/<RUN> (no weights)."""
    for run in runs:
        src = REPO / "training" / "runs" / run
        if not (src / "provenance.json").is_file():
            print(f"error: {pi.show(src)} has no provenance.json (not a finished run)", file=sys.stderr)
            return 2
        dst = LOGS / run
        dst.mkdir(parents=True, exist_ok=True)
        for f in LOG_FILES:
            shutil.copy2(src / f, dst / f)
        print(f"collected {pi.show(src)} -> {pi.show(dst)}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.paper.intelligent_figs", description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(REPO / "results"))
    ap.add_argument("--seed", type=int, default=prov.EVAL_SEED_DEFAULT, help="test seed of the trajectory figures")
    ap.add_argument("--episode", type=int, default=0, help="episode of the trajectory figures")
    ap.add_argument("--cause-episodes", type=int, default=500,
                    help="test episodes per bold row for the per-episode causes (0: none)")
    ap.add_argument("--collect", nargs="+", metavar="RUN", help="copy training/runs/RUN logs to training/logs/defence")
    ap.add_argument("--policy-dir", default=str(REPO / "training" / "policies"),
                    help="holds none_d200, vd2, vd2_a1 and the jammers (the trajectories fly from there)")
    a = ap.parse_args(sys.argv[1:] if argv is None else argv)
    if a.seed >= prov.TRAIN_SEED_BASE:
        ap.error(f"--seed {a.seed} is in the training/validation range")
    before = rp.POLICY_DIR
    rp.set_policy_dir(a.policy_dir)
    try:
        return run(a, argv)
    finally:
        rp.set_policy_dir(before)


def run(a: argparse.Namespace, argv: Sequence[str] | None) -> int:
    """The figures and results/intelligent/figures.json (main's work, with the policy dir set)."""
    if a.collect:
        return collect(a.collect)
    out = Path(a.out)
    (out / pi.SUBDIR).mkdir(parents=True, exist_ok=True)
    fig8 = curves_record(FIG8, out / "fig8_assumption.png",
                         "pi^Vd_2 against J2: assumption-1 (the jammer always sensed) vs assumption-2 (sensed within "
                         "25 m, libuavjam's velocity filter outside); same warm start, seed and budget")
    fig10 = curves_record(FIG10, out / "fig10_defence_convergence.png",
                          "pi^Vd_2 against J2 trained by DQN, DDQN and D3QN (each warm-started from pi^V_2's Q-function;"
                          " one seed each)")
    rec: Record = {"fig8": {**fig8, "check": assumption_check(fig8)}, "fig10": fig10,
                   "trajectories": trajectories(out, a.seed, a.episode), "tail_points": TAIL,
                   "denial": (den := denial_distances()),
                   "causes": causes.run(a.seed, a.cause_episodes, den) if a.cause_episodes > 0 else [],
                   "git": prov.git_record(), "command": prov.command("tools.paper.intelligent_figs",
                                                                      list(sys.argv[1:] if argv is None else argv))}
    path = out / pi.SUBDIR / FIGURES_JSON
    path.write_text(pi.record_file(rec, out))
    for k in ("fig8", "fig10"):
        print(f"{k}: " + ("missing " + "; ".join(rec[k]["missing"]) if rec[k]["missing"] else f"wrote {rec[k]['file']}"))
    for t in rec["trajectories"]:
        print(f"trajectory {t['label']}: " + ("missing " + "; ".join(t["missing"]) if t["missing"] else f"wrote {t['file']}"))
    print(f"wrote {path}")
    return 0


def figures_markdown(rec: Mapping[str, Any]) -> str:
    """The report's section on the figures (tools/paper/intelligent.py's write_report calls it)."""
    out = ["## Figures: trajectories, Fig. 8 (assumptions) and Fig. 10 (convergence of the defence)", ""]
    den = rec.get("denial") or []
    if den:
        out.append("How close the UAV jammer may come before it denies every node (libuavjam's channel model, the "
                   "UAV at its altitude, the jammer at its own, threshold as in force):")
        out.append("")
        for d in den:
            r0 = "none" if d["radius_at_0_m"] <= 0 else f"{d['radius_at_0_m']:.1f} m"
            out.append(f"- {d['power_w']:.4g} W: inside {d['denial_distance_m']:.1f} m horizontally no node's link is "
                       f"reliable, not even straight above the node; the reliable radius is {r0} with the jammer "
                       f"right below the UAV and {max(d['radius_at_25_m'], 0.0):.1f} m with it 25 m away "
                       f"({d['radius_no_jammer_m']:.1f} m without it).")
        out.append("")
    cm = causes.markdown(rec.get("causes") or [])
    if cm:
        out += [cm, ""]
    for t in rec.get("trajectories", []):
        if t["missing"]:
            out.append(f"- {t['label']}: not drawn ({'; '.join(t['missing'])}).")
            continue
        o = t["outcome"]
        dist = ("" if t["jammer_min_horizontal_distance_m"] is None else
                f"; the jammer's horizontal distance to the UAV: min {t['jammer_min_horizontal_distance_m']:.1f} m, "
                f"median {t['jammer_median_horizontal_distance_m']:.1f} m")
        out.append(f"- ![{t['label']}]({t['file']}) {t['label']} (seed {t['seed']}, episode {t['episode']}): "
                   f"{'on time' if o['on_time'] else 'late' if o['arrived'] else 'did not arrive'} at "
                   f"{o['t_s']:.0f} s, data {o['collected']:.1f}/{o['total']:.0f}, {o['n_collisions']} collision steps"
                   f"{dist}.")
    for key, name in (("fig8", "Fig. 8"), ("fig10", "Fig. 10")):
        f = rec.get(key) or {}
        out.append("")
        if not f or f.get("missing"):
            out.append(f"{name}: not drawn ({'; '.join(f.get('missing', ['no record']))}).")
            continue
        out.append(f"{name}: ![{name}]({f['file']})")
        out.append("")
        out.append("| run | final training reward | best validation (env steps: SR, DR) | last validation SR, DR | "
                   "env steps | updates | wall s |")
        out.append("| --- | --- | --- | --- | --- | --- | --- |")
        for r in f["runs"]:
            b, lv = r["best_validation"] or {}, r["last_validation"] or {}
            pct = lambda v: "-" if v is None else f"{100 * v:.1f}%"  # noqa: E731
            out.append(f"| {r['label']} | {r['final_training_reward']:.1f} | {int(b.get('env_steps') or 0):,}: "
                       f"{pct(b.get('sr'))}, {pct(b.get('dr'))} | {pct(lv.get('sr'))}, {pct(lv.get('dr'))} | "
                       f"{int(r['env_steps'] or 0):,} | {int(r['updates'] or 0):,} | {float(r['wall_s'] or 0):.0f} |")
        chk = f.get("check")
        if chk:
            out.append("")
            rel = chk["relative_gap"]
            out.append(f"Assumption-2's final training reward ({chk['a2']:.1f}) is {100 * abs(rel):.1f}% of "
                       f"|assumption-1's| ({chk['a1']:.1f}) {'above' if rel >= 0 else 'below'} it: the bar (at most "
                       f"10% below) is {'met' if chk['within_10pct'] else 'not met'}.")
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    raise SystemExit(main())
