"""Why the defences leave data behind against the intelligent jammer: per-episode causes, from flown episodes.

For each bold row of Table IX and of the arms race (a pi^Vd against the jammer it was retrained for), the first
N test episodes (world seed 1000) are flown as the tables fly them (tools/paper/intelligent.py resolves the world;
the typical UAV by PyTorch, the jammer by libuavjam's forward pass inside the world), recording every step:

- the horizontal distance between the jammer and the typical UAV, against the jammer's denial distance (inside
  it no node's link is reliable, not even straight above the node: tools/paper/intelligent_figs.denial_distances);
- the collection opportunities: steps that start with an active node within the no-jammer reliable radius of the
  UAV (libuavjam's channel model, the test threshold), i.e. steps in which data would flow without a jammer (a step
  that enters a disc only during the step is not counted);
- whether data flowed in those steps (the world's ledger of remaining data went down).

Per row: the share of mission steps inside the denial distance, the share of opportunities the jammer denied, and
the episodes' DR binned by how long the jammer stayed inside the denial distance. That separates "the UAV did not
go to the nodes" (few opportunities) from "it went, and the jammer was on it" (opportunities denied).
"""
from __future__ import annotations

from typing import Any, Mapping, Sequence

import numpy as np

from tools.paper import intelligent as pi
from tools.paper import report as rp

Record = dict[str, Any]
TABLES = ("9", "a")                            # their bold rows are analysed
BINS = (0.0, 0.25, 0.5, 0.75, 1.0 + 1e-9)     # share of the mission's steps inside the denial distance


def fly(got: pi.Flight, seed: int, n: int, r0_m: float, denial_m: float) -> list[Record]:
    """Episodes 0..n-1 of `seed` of one resolved row, one slot each; per episode the step counts above (a slot's
    last step is not counted as an opportunity: the world's ledger of a finished slot is not read)."""
    from uavjam_rl.env import outcome_arrays
    from uavjam_rl.evaluate import load_policy, network_policy
    from uavjam_rl.world import World

    assert got.jammer is not None and got.source.policy is not None
    net, _ = load_policy(rp.policy_path(got.source.policy))
    policy = network_policy(net)
    steps, inside, opp, flow = (np.zeros(n, np.int64) for _ in range(4))
    out: list[Record | None] = [None] * n
    with World(n, got.config, got.scenario) as world:
        got.jammer.install(world)
        eps = np.arange(n, dtype=np.int64)
        obs = world.reset(seed, eps)
        live = np.ones(n, np.bool_)
        while live.any():
            pos = world.positions()
            uav, jam = pos.uav.copy(), pos.jammer.copy()
            before = {i: world.nodes(i) for i in np.flatnonzero(live)}
            a = np.asarray(policy(obs, world)).astype(np.int32, copy=False)
            res = world.step_jammer(a, got.jammer.actions(world))
            obs, info = res[0], res[4]
            d = np.hypot(*(uav - jam).T)
            done_now = info["done"] != 0
            for i in np.flatnonzero(live):
                steps[i] += 1
                inside[i] += int(d[i] < denial_m)
                nd = before[i]
                near = (nd.remaining > 0) & (np.hypot(*(nd.xy - uav[i]).T) <= r0_m)
                if near.any() and not done_now[i]:
                    opp[i] += 1
                    flow[i] += int(float(nd.remaining.sum() - world.nodes(i).remaining.sum()) > 1e-6)
            done = np.flatnonzero(done_now & live)
            if done.size:
                o = outcome_arrays(info)
                for i in done:
                    tot = float(o["total"][i])
                    out[i] = {"episode": int(i), "success": bool(o["success"][i]),
                              "dr": float(o["collected"][i]) / tot if tot > 0 else 1.0,
                              "steps": int(steps[i]), "inside": int(inside[i]), "opportunities": int(opp[i]),
                              "flowed": int(flow[i])}
                live[done] = False
            if done_now.any():   # a finished slot starts its episode again and goes on stepping, no longer counted
                obs = world.reset(seed, eps, done_now.copy())
    return [r for r in out if r is not None]


def summarise(eps: Sequence[Mapping[str, Any]]) -> Record:
    """A row's per-episode records -> shares, and DR over the successful episodes per bin of time inside."""
    inside = np.array([e["inside"] / max(e["steps"], 1) for e in eps])
    opp = np.array([e["opportunities"] for e in eps], float)
    flowed = np.array([e["flowed"] for e in eps], float)
    dr = np.array([e["dr"] for e in eps])
    ok = np.array([e["success"] for e in eps])
    bins = []
    for lo, hi in zip(BINS[:-1], BINS[1:]):
        m = (inside >= lo) & (inside < hi)
        bins.append({"lo": lo, "hi": min(hi, 1.0), "episodes": int(m.sum()), "successes": int((m & ok).sum()),
                     "dr_success": float(dr[m & ok].mean()) if (m & ok).any() else None})
    return {"episodes": len(eps), "inside_share_mean": float(inside.mean()),
            "opportunities_per_episode": float(opp.mean()),
            "denied_share": float(1.0 - flowed.sum() / opp.sum()) if opp.sum() > 0 else None,
            "dr_success": float(dr[ok].mean()) if ok.any() else None, "sr": float(ok.mean()),
            "corr_inside_dr": float(np.corrcoef(inside[ok], dr[ok])[0, 1]) if ok.sum() > 2 and inside[ok].std() > 0
            and dr[ok].std() > 0 else None,
            "bins": bins}


def run(seed: int, n: int, denial: Sequence[Mapping[str, Any]]) -> list[Record]:
    """Every bold row of TABLES (a pi^Vd against its own jammer): its summary, or why it is missing."""
    from uavjam_rl.libuavjam import load as load_channel
    from tools.paper.region_map import load_scenario
    from uavjam_rl.world import DEFAULT_SCENARIO

    by_power = {float(d["power_w"]): float(d["denial_distance_m"]) for d in denial}
    ch, c = load_channel(), load_scenario(DEFAULT_SCENARIO).channel
    tabs = pi.tables()
    pairs = [p for t in TABLES for p in tabs[t].pairs if p.bold]
    jammers = pi.committed_jammers([tabs[t] for t in TABLES])
    out: list[Record] = []
    for pair in pairs:
        got = pi.resolve(pair, "torch", jammers)
        if isinstance(got, list):
            out.append({"label": pair.label, "missing": got})
            continue
        thr = got.config.sinr_threshold
        r0 = ch.reliable_radius_m(c.node_power_w, c.path_loss_exponent, c.uav_altitude_m, thr, c.noise_w)
        p_w = float(got.config.jammer_power_w)
        den = min(by_power.items(), key=lambda kv: abs(kv[0] - p_w))[1]   # the denial distance at its power
        eps = fly(got, seed, n, r0, den)
        out.append({"label": pair.label, "missing": [], "seed": seed, "episodes_flown": n, "reliable_radius_m": r0,
                    "denial_distance_m": den, "jammer_power_w": float(got.config.jammer_power_w),
                    **summarise(eps)})
    return out


def markdown(recs: Sequence[Mapping[str, Any]]) -> str:
    """The report's paragraph and table (empty if no record)."""
    if not recs:
        return ""
    rows = [r for r in recs if not r.get("missing")]
    n = rows[0]["episodes_flown"] if rows else 0
    out = ["### Why the defences leave data behind: per-episode causes", "",
           f"The first {n} test episodes of each bold row, flown as the tables fly them, every step recorded "
           "(tools/paper/intelligent_causes.py). *Inside*: the share of the mission's steps with the jammer "
           "horizontally within its denial distance of the UAV (no node reliable there). *Opportunities*: steps with "
           "an active node within the no-jammer reliable radius of the UAV, i.e. steps in which data would flow "
           "without a jammer; *denied*: the share of them in which no data flowed. DR over the successful episodes, "
           "by the share of steps inside.", "",
           "| row | SR % | DR % | inside % | opportunities per episode | denied % | DR %, inside < 25% | 25-50% | "
           "50-75% | >= 75% | corr(inside, DR) |", "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    pct = lambda v: "-" if v is None else f"{100 * v:.1f}"  # noqa: E731
    for r in recs:
        if r.get("missing"):
            out.append(f"| {r['label']} | not flown: {'; '.join(r['missing'])} |" + " |" * 9)
            continue
        cells = [f"{pct(b['dr_success'])} ({b['successes']})" for b in r["bins"]]
        cc = "-" if r["corr_inside_dr"] is None else f"{r['corr_inside_dr']:.2f}"
        out.append(f"| {r['label']} | {pct(r['sr'])} | {pct(r['dr_success'])} | {pct(r['inside_share_mean'])} | "
                   f"{r['opportunities_per_episode']:.1f} | {pct(r['denied_share'])} | " + " | ".join(cells)
                   + f" | {cc} |")
    out.append("")
    out.append("In brackets: the successful episodes in each bin.")
    return "\n".join(out) + "\n"
