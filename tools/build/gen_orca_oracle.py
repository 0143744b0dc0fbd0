"""Generate the ORCA oracle data (tests/data/orca/*.csv) from RVO2 via pyrvo.

Usage: .venv/bin/python tools/build/gen_orca_oracle.py [--out tests/data/orca] [--check]

Needs the `pyrvo` wheel (it bundles RVO2 2.0.3), installed as a test oracle only:
    .venv/bin/pip install --no-deps pyrvo==0.4.3

Each CSV row is one agent at one recorded step: the state RVO2 held just before
RVOSimulator::doStep() (position, velocity, preferred velocity, parameters) and
what doStep() computed from it (the new velocity, the neighbour ids in RVO2's
order and, for the random scenes, the ORCA lines in order). All values are the
float32 numbers RVO2 holds, printed as shortest round-trip float32 decimals, so
the C++ test (tests/world/test_orca.cpp) reads back RVO2's exact
state and checks one step at a time, without accumulating error.

Columns: scene, step, dt, agent, controlled, px, py, vx, vy, pvx, pvy, radius,
max_speed, time_horizon, neighbor_dist, max_neighbors, nvx, nvy, neighbors, lines
  neighbors: neighbour ids separated by spaces ("" if none)
  lines:     "-" when not recorded, else 4 numbers per ORCA line
             (point.x point.y direction.x direction.y), separated by spaces
  controlled: 0 for an agent that is not driven by ORCA (the typical UAV): its
             velocity is its true velocity, set before each step; its RVO2
             output is recorded but not checked.
Rows of one (scene, step) list all agents of that snapshot in agent order.

Files: circle250.csv (RVO2's Circle example as shipped, 8 sampled steps),
circle100.csv (the same with 100 agents, the crowd at the centre; with 20 or 50
agents the symmetric ring deadlocks in RVO2), random.csv (seeded scenes: pairs
incl. exact head-on and overlapping ones, dense groups, crowds of 30 with
maxNeighbors 10, and the project scenario: an uncontrolled typical UAV with 2
ORCA UAVs, radius 1.5 m, 3 m/s, time horizon 5 s, neighbour distance 25 m).
The exact head-on pairs sit on ORCA's left/right-leg knife edge, decided by
rounding: matching them needs the same float32 arithmetic without contraction.

--check regenerates into a temporary folder and fails if any file differs.
"""
from __future__ import annotations

import argparse
import glob
import math
import os
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, List, Optional, Sequence, TextIO, Tuple

import numpy as np

try:
    import pyrvo
except ImportError:  # pragma: no cover - explained to the user
    sys.exit("gen_orca_oracle: pyrvo is missing; install it with "
             ".venv/bin/pip install --no-deps pyrvo==0.4.3")

REPO_ROOT = Path(__file__).resolve().parents[2]
DEFAULT_OUT = REPO_ROOT / "tests" / "data" / "orca"
PYRVO_VERSION_PINNED = "0.4.3"
SEED = 20240611

F32 = np.float32
COLUMNS = ("scene,step,dt,agent,controlled,px,py,vx,vy,pvx,pvy,radius,max_speed,"
           "time_horizon,neighbor_dist,max_neighbors,nvx,nvy,neighbors,lines")


def fmt(x: float) -> str:
    """Shortest decimal that reads back (strtof) as the same float32."""
    v = F32(x)
    if not np.isfinite(v):
        raise ValueError(f"non-finite value {x!r} in oracle data")
    s = str(v)
    return {"0.0": "0", "-0.0": "-0"}.get(s, s)


def pyrvo_version() -> str:
    try:
        from importlib.metadata import version
        return version("pyrvo")
    except Exception:  # pragma: no cover
        return "unknown"


def rvo2_version() -> str:
    """RVO2 version from the bundled shared library's file name (libRVO.so.X.Y.Z)."""
    libs = glob.glob(os.path.join(os.path.dirname(pyrvo.__file__), ".libs", "libRVO.so.*.*.*"))
    return libs[0].rsplit("libRVO.so.", 1)[1] if libs else "unknown"


@dataclass
class AgentSpec:
    pos: Tuple[float, float]
    vel: Tuple[float, float]
    pref: Tuple[float, float]
    radius: float
    max_speed: float
    time_horizon: float
    neighbor_dist: float
    max_neighbors: int
    controlled: bool = True


@dataclass
class Writer:
    out: TextIO
    rows: int = 0
    scenes: int = 0

    def snapshot(self, scene: int, step: int, dt: float, sim: "pyrvo.RVOSimulator",
                 pre: Sequence[Tuple[float, ...]], controlled: Sequence[bool],
                 with_lines: bool) -> None:
        """Write one row per agent: `pre` is the state before do_step, `sim` is after."""
        for i, (px, py, vx, vy, pvx, pvy, r, ms, th, nd, mn) in enumerate(pre):
            nv = sim.get_agent_velocity(i)
            nn = sim.get_agent_num_agent_neighbors(i)
            nbs = " ".join(str(sim.get_agent_agent_neighbor(i, k)) for k in range(nn))
            if with_lines:
                nl = sim.get_agent_num_orca_lines(i)
                vals: List[str] = []
                for k in range(nl):
                    (dx, dy), (lx, ly) = sim.get_agent_orca_line(i, k)
                    vals += [fmt(lx), fmt(ly), fmt(dx), fmt(dy)]
                lines = " ".join(vals)
            else:
                lines = "-"
            self.out.write(",".join([
                str(scene), str(step), fmt(dt), str(i), "1" if controlled[i] else "0",
                fmt(px), fmt(py), fmt(vx), fmt(vy), fmt(pvx), fmt(pvy),
                fmt(r), fmt(ms), fmt(th), fmt(nd), str(mn),
                fmt(nv.x), fmt(nv.y), nbs, lines]) + "\n")
            self.rows += 1


def read_state(sim: "pyrvo.RVOSimulator") -> List[Tuple[float, ...]]:
    """The state RVO2 holds (float32 values), read back through the getters."""
    st = []
    for i in range(sim.get_num_agents()):
        p = sim.get_agent_position(i)
        v = sim.get_agent_velocity(i)
        pv = sim.get_agent_pref_velocity(i)
        st.append((p.x, p.y, v.x, v.y, pv.x, pv.y, sim.get_agent_radius(i),
                   sim.get_agent_max_speed(i), sim.get_agent_time_horizon(i),
                   sim.get_agent_neighbor_dist(i), sim.get_agent_max_neighbors(i)))
    return st


def header(out: TextIO, what: str, extra: Iterable[str] = ()) -> None:
    out.write(f"# ORCA oracle: {what}\n")
    out.write(f"# generated by: .venv/bin/python tools/build/gen_orca_oracle.py (seed {SEED})\n")
    out.write(f"# oracle: RVO2 {rvo2_version()} via pyrvo {pyrvo_version()} "
              f"(pip install --no-deps pyrvo=={PYRVO_VERSION_PINNED}); numpy {np.__version__}\n")
    for line in extra:
        out.write(f"# {line}\n")
    out.write(COLUMNS + "\n")


# ---------------------------------------------------------------- Circle example

def circle(out: TextIO, n_agents: int, record_steps: Sequence[int], scene: int) -> Writer:
    """RVO2's examples/Circle.cc: agents on a circle of radius 200 swap to antipodes."""
    w = Writer(out)
    sim = pyrvo.RVOSimulator()
    sim.set_time_step(0.25)
    sim.set_agent_defaults(15.0, 10, 10.0, 10.0, 1.5, 2.0)
    two_pi = F32(6.28318530717958647692)
    goals = []
    for i in range(n_agents):
        a = F32(i) * two_pi / F32(n_agents)
        sim.add_agent((float(F32(200.0) * np.cos(a)), float(F32(200.0) * np.sin(a))))
        p = sim.get_agent_position(i)
        goals.append((F32(-p.x), F32(-p.y)))
    todo = set(record_steps)
    last = max(record_steps)
    controlled = [True] * n_agents
    for step in range(last + 1):
        for i in range(n_agents):  # setPreferredVelocities, in float32
            p = sim.get_agent_position(i)
            gx, gy = goals[i][0] - F32(p.x), goals[i][1] - F32(p.y)
            if gx * gx + gy * gy > F32(1.0):
                inv = F32(1.0) / np.sqrt(gx * gx + gy * gy)
                gx, gy = gx * inv, gy * inv
            sim.set_agent_pref_velocity(i, (float(gx), float(gy)))
        pre = read_state(sim) if step in todo else None
        sim.do_step()
        if pre is not None:
            w.snapshot(scene, step, 0.25, sim, pre, controlled, with_lines=False)
    w.scenes = 1
    return w


# ---------------------------------------------------------------- random scenes

def unit(rng: np.random.Generator) -> np.ndarray:
    a = rng.uniform(0.0, 2.0 * math.pi)
    return np.array([math.cos(a), math.sin(a)])


def f32t(v: Sequence[float]) -> Tuple[float, float]:
    return (float(F32(v[0])), float(F32(v[1])))


def run_scene(w: Writer, scene: int, dt: float, agents: Sequence[AgentSpec], steps: int) -> None:
    """Record `steps` consecutive RVO2 steps. Uncontrolled agents keep their true
    velocity: it is set again before every step and they move with it."""
    sim = pyrvo.RVOSimulator()
    sim.set_time_step(dt)
    for a in agents:
        sim.add_agent(f32t(a.pos), float(F32(a.neighbor_dist)), int(a.max_neighbors),
                      float(F32(a.time_horizon)), float(F32(a.time_horizon)),
                      float(F32(a.radius)), float(F32(a.max_speed)), f32t(a.vel))
    for i, a in enumerate(agents):
        sim.set_agent_pref_velocity(i, f32t(a.pref))
    controlled = [a.controlled for a in agents]
    true_vel = [np.array(f32t(a.vel), dtype=F32) for a in agents]
    true_pos = [np.array(f32t(a.pos), dtype=F32) for a in agents]
    for step in range(steps):
        pre = read_state(sim)
        sim.do_step()
        w.snapshot(scene, step, dt, sim, pre, controlled, with_lines=True)
        for i, c in enumerate(controlled):
            if not c:  # the typical UAV flies its own velocity: pos += vel * dt, in float32
                true_pos[i] = true_pos[i] + true_vel[i] * F32(dt)
                sim.set_agent_position(i, f32t(true_pos[i]))
                sim.set_agent_velocity(i, f32t(true_vel[i]))
    w.scenes += 1


def random_agent(rng: np.random.Generator, pos: np.ndarray, n_others: int,
                 radius: Optional[float] = None, max_speed: Optional[float] = None) -> AgentSpec:
    r = float(rng.uniform(0.3, 2.0)) if radius is None else radius
    ms = float(rng.uniform(0.5, 4.0)) if max_speed is None else max_speed
    vel = unit(rng) * ms * rng.uniform(0.0, 1.0)
    pref = unit(rng) * ms * rng.uniform(0.0, 1.5)  # up to 1.5 x max speed: clipping
    if rng.uniform() < 0.2:
        mn = int(rng.integers(1, max(2, n_others + 1)))  # fewer than the candidates
    else:
        mn = 10
    return AgentSpec(tuple(pos), tuple(vel), tuple(pref), r, ms, 5.0, 25.0, mn)


def border_point(rng: np.random.Generator) -> np.ndarray:
    """A uniform point on the border of the area [-50, 50]^2."""
    t = float(rng.uniform(-50.0, 50.0))
    side = int(rng.integers(0, 4))
    return np.array([(t, -50.0), (t, 50.0), (-50.0, t), (50.0, t)][side])


def random_scenes(out: TextIO, rng: np.random.Generator) -> Writer:
    w = Writer(out)
    scene = 0
    # 1. Pairs: head-on, crossing, overlapping (collision branch), both time steps.
    for k in range(60):
        dt = 1.0 if k % 2 == 0 else 0.25
        a = random_agent(rng, np.zeros(2), 1)
        d = float(rng.uniform(0.0, 1.3)) * (a.radius + 1.5) if k % 3 == 0 else float(rng.uniform(2.0, 26.0))
        b = random_agent(rng, unit(rng) * d, 1, radius=1.5)
        if k % 4 == 1:  # head-on towards each other
            dirv = np.array(b.pos) / max(np.linalg.norm(b.pos), 1e-6)
            a.pref = tuple(dirv * a.max_speed)
            b.pref = tuple(-dirv * b.max_speed)
            a.vel, b.vel = a.pref, b.pref
        a.max_neighbors = b.max_neighbors = 10
        run_scene(w, scene, dt, [a, b], steps=1)
        scene += 1
    # 2. Dense random groups, with close and overlapping agents.
    for k in range(70):
        dt = 1.0 if k % 3 else 0.25
        n = int(rng.integers(3, 11))
        side = float(rng.uniform(4.0, 30.0))
        pts = rng.uniform(-side / 2, side / 2, size=(n, 2))
        if n >= 2 and rng.uniform() < 0.5:  # force an overlapping pair
            pts[1] = pts[0] + unit(rng) * rng.uniform(0.2, 2.0)
        agents = [random_agent(rng, pts[i], n - 1) for i in range(n)]
        if rng.uniform() < 0.3:
            agents[0].controlled = False
        run_scene(w, scene, dt, agents, steps=1 if k % 5 else 2)
        scene += 1
    # 3. Crowds: more candidates than max neighbours, infeasible programs (LP3).
    for k in range(2):
        n = 30
        pts = rng.uniform(-8.0, 8.0, size=(n, 2))
        agents = [random_agent(rng, pts[i], n - 1) for i in range(n)]
        for a in agents:
            a.max_neighbors = 10
        run_scene(w, scene, 1.0 if k % 2 == 0 else 0.25, agents, steps=1)
        scene += 1
    # 4. The project's scenario: typical UAV (not ORCA-controlled, true velocity)
    #    and 2 other UAVs heading to border goals; radius 1.5 m, 3 m/s, 5 s, 25 m, dt 1 s.
    for k in range(40):
        typ_pos = rng.uniform(-40.0, 40.0, size=2)
        typ_vel = unit(rng) * 3.0 * rng.choice([0.0, 0.25, 0.5, 0.75, 1.0])
        agents = [AgentSpec(tuple(typ_pos), tuple(typ_vel), tuple(typ_vel), 1.5, 3.0, 5.0, 25.0, 10,
                            controlled=False)]
        for _ in range(2):
            p = typ_pos + unit(rng) * rng.uniform(2.0, 24.0)
            goal = border_point(rng)
            g = goal - p
            pref = g / np.linalg.norm(g) * 3.0
            vel = pref if rng.uniform() < 0.5 else unit(rng) * 3.0 * rng.uniform()
            agents.append(AgentSpec(tuple(p), tuple(vel), tuple(pref), 1.5, 3.0, 5.0, 25.0, 10))
        run_scene(w, scene, 1.0, agents, steps=3)
        scene += 1
    return w


CIRCLE250_STEPS = (0, 600, 900, 1200, 1500, 1900, 2400, 3000)
CIRCLE100_STEPS = tuple(range(720, 1280, 40))


def generate(out_dir: Path) -> List[Tuple[str, int, int]]:
    out_dir.mkdir(parents=True, exist_ok=True)
    done = []
    with open(out_dir / "circle250.csv", "w", newline="\n") as f:
        header(f, "RVO2 examples/Circle.cc, 250 agents (timeStep 0.25, neighborDist 15, "
               "maxNeighbors 10, timeHorizon 10, radius 1.5, maxSpeed 2), steps "
               + " ".join(map(str, CIRCLE250_STEPS)))
        w = circle(f, 250, CIRCLE250_STEPS, scene=0)
        done.append(("circle250.csv", w.scenes, w.rows))
    with open(out_dir / "circle100.csv", "w", newline="\n") as f:
        header(f, "RVO2 examples/Circle.cc with 100 agents (same parameters), the crowd at the "
               f"centre, steps {CIRCLE100_STEPS[0]}..{CIRCLE100_STEPS[-1]} every 40",
               ["(with 20 or 50 agents the symmetric ring deadlocks at the centre in RVO2)"])
        w = circle(f, 100, CIRCLE100_STEPS, scene=0)
        done.append(("circle100.csv", w.scenes, w.rows))
    with open(out_dir / "random.csv", "w", newline="\n") as f:
        header(f, "random scenes: pairs, dense groups (close and overlapping agents), crowds, "
               "and the project scenario (typical UAV uncontrolled + 2 ORCA UAVs)",
               ["time horizon 5 s, neighbour distance 25 m; dt 1 s or 0.25 s"])
        w = random_scenes(f, np.random.default_rng(SEED))
        done.append(("random.csv", w.scenes, w.rows))
    return done


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT)
    ap.add_argument("--check", action="store_true",
                    help="regenerate into a temporary folder and compare with --out")
    args = ap.parse_args(argv)
    if pyrvo_version() != PYRVO_VERSION_PINNED:
        print(f"gen_orca_oracle: warning: pyrvo {pyrvo_version()} != pinned {PYRVO_VERSION_PINNED}",
              file=sys.stderr)
    if args.check:
        with tempfile.TemporaryDirectory() as tmp:
            done = generate(Path(tmp))
            bad = [name for name, _, _ in done
                   if (Path(tmp) / name).read_bytes() != (args.out / name).read_bytes()]
        if bad:
            print(f"gen_orca_oracle: differs from {args.out}: {' '.join(bad)}")
            return 1
        print(f"gen_orca_oracle: {len(done)} files identical to {args.out}")
        return 0
    for name, scenes, rows in generate(args.out):
        size = (args.out / name).stat().st_size
        print(f"{args.out / name}: {scenes} scenes, {rows} rows, {size} bytes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
