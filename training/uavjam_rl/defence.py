"""The typical UAV's defence against the intelligent UAV jammer (paper Sections V and VI-C-3): pi^Vd.

    from uavjam_rl.defence import DefenceVectorEnv, defence_config, resolve_jammer, resolve_settings
    jam = resolve_jammer("training/runs/j1_s1/j1.ujpb")            # a blob (python -m uavjam_rl.export --blob)
    cfg = defence_config(resolve_settings(jam), layout="ijdef")       # J1's power and deadlines, ijdef, R^V_J
    env = DefenceVectorEnv(64, cfg, jam)                              # the typical UAV learns, J1 flies in C

The world is the batched C world with `WorldConfig.jammer_agent` (uavjam_rl.jammer_env.jammer_config), seen
from the other side: the typical UAV's actions come from outside (the learner, or any evaluated policy) and
the jammer is FROZEN, flown inside the world by libuavjam's forward pass on its own observation (the
`jammer` layout), from a policy blob (`World.set_jammer_policy_blob`) or a jammer policy header compiled
into the world (`World.set_jammer_policy`); every step is `uj_world_step_jammer(actions, NULL)`.

What the typical UAV sees and is paid (the world implements both, uj_config_t):
  * layout `ijdef` (174 features): `base` plus the jammer's last tau = 5 positions in the UAV's frame; the
    jammer is sensed inside the UAV's sensing radius and estimated by libuavjam's velocity filter outside
    it (assumption-2, Section VI-C-3), or sensed everywhere with `always_sensed` (assumption-1, Section V-A,
    uj_config_t.jammer_always_sensed);
  * R^V_J (uj_config_t.jammer_reward, world.cpp World::reward): -reward.alpha7_jammer x (1 - d / d_b2) per
    step while the horizontal distance d to the jammer at the step's end is within d_b2 =
    reward.jammer_buffer_m (scenario_default.json: alpha7 1, d_b2 15 m). The world pays it whenever the
    jammer is a UAV, a landed jammer included (it lands in [40, 50]^2, beside the UAV's goal area).

Deadlines. The jammer flies at its own deadline (its training `jammer_deadline_s`, from the jammer's
provenance.json, else the scenario's uav_jammer.deadline_s), since its observation holds its time left.
The typical UAV's deadline is loosened (Section VI-C: "we loosen the mission completion deadline", no value
given): by default to the jammer's own deadline, i.e. the horizon of the policy the jammer was trained
against (1.5 x its deadline: 150 s for J1/J3 against pi^V_1's 100 s, 300 s for J2/J4 against 200 s). So
the mission ends when the jammer's does: the jammer is attacking, inside the time range it was trained on,
for the UAV's whole mission, and the loosening is the scenario's own horizon factor.

Errors: ValueError with a message naming the input (missing or malformed blob, unknown header, a model that
is not a jammer's, a scenario without a uav_jammer block).
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import sys
from pathlib import Path
from typing import Any, Callable

import numpy as np
import numpy.typing as npt
from tqdm import tqdm

from uavjam_rl import provenance as prov
from uavjam_rl.env import UavJamVectorEnv, _check_actions, outcome_arrays
from uavjam_rl.jammer_env import jammer_config, jammer_outcome_arrays
from uavjam_rl.scenario import ScenarioError, load_scenario
from uavjam_rl.world import (DEFAULT_SCENARIO, INFO_DTYPE, JAMMER_INFO_DTYPE, REPO_ROOT, Layout, World,
                             WorldConfig, WorldError, policy_info, policy_names)

F32 = npt.NDArray[np.float32]
BLOB_SUFFIX = ".ujpb"
POLICIES_DIR = REPO_ROOT / "training" / "policies"
HEADERS_DIR = REPO_ROOT / "libuavjam" / "policies"
Policy = Callable[[F32, World], npt.ArrayLike]


def _rel(p: Path) -> str:
    """A path as a record shows it: repo-relative inside the repository, absolute elsewhere."""
    p = p.resolve()
    try:
        return str(p.relative_to(REPO_ROOT))
    except ValueError:
        return str(p)


@dataclasses.dataclass(frozen=True)
class FrozenJammer:
    """A trained intelligent jammer to fly inside the world, and what its training provenance says.

    kind "blob": `path` is a .ujpb file, `data` its bytes as read once (what every world of the run loads, so a
    file rewritten during a run changes nothing), `sha256` theirs. kind "header": `name` is a policy header
    compiled into the world (libuavjam/policies/<name>.h), `sha256` the sha256 of the policy file it was
    exported from (the registry's), `header_sha256` the header file's where it is here. The training fields
    (power, deadlines, target, scenario) are None where no jammer provenance was found."""

    spec: str                      # as given on the command line
    kind: str                      # "blob" | "header" | "pursuer" (the scripted baseline, pursuer())
    name: str                      # the header's name, or the blob's file stem
    path: Path | None              # the blob file (kind "blob")
    sha256: str | None
    header_sha256: str | None
    provenance: Path | None        # the jammer's training provenance.json (uavjam_rl.train_jammer's)
    power_w: float | None          # its training power (world_config.jammer_power_w)
    deadline_s: float | None       # the deadline of the typical UAV it was trained against
    jammer_deadline_s: float | None  # its own training deadline
    target: str | None             # the frozen typical UAV it was trained against (frozen_uav.name)
    scenario_sha256: str | None    # the scenario it was trained in
    data: bytes | None = dataclasses.field(default=None, repr=False, compare=False)  # the blob's bytes

    def install(self, world: World) -> None:
        """Make this jammer fly `world`'s jammer from the world's next reset on; ValueError if refused."""
        try:
            if self.kind == "pursuer":
                world.set_jammer_policy_blob(None)  # its actions come from outside, every step (actions())
            elif self.kind == "blob":
                assert self.data is not None
                world.set_jammer_policy_blob(self.data)
            else:
                world.set_jammer_policy(self.name)
        except WorldError as e:
            raise ValueError(f"--uav-jammer {self.spec}: the world refused it: {e}") from None

    def actions(self, world: World) -> npt.NDArray[np.int32] | None:
        """The jammer actions to step `world` with: None (the trained jammer decides inside the world), or the
        world's scripted pursuer's decision per slot (kind "pursuer")."""
        return world.jammer_pursuer_actions() if self.kind == "pursuer" else None

    def record(self) -> dict[str, Any]:
        """The provenance entry of this jammer (paths repo-relative where inside the repository)."""
        return {"spec": self.spec, "kind": self.kind, "name": self.name,
                "blob": _rel(self.path) if self.path is not None else None, "sha256": self.sha256,
                "header": f"libuavjam/policies/{self.name}.h" if self.kind == "header" else None,
                "header_sha256": self.header_sha256,
                "provenance": _rel(self.provenance) if self.provenance is not None else None,
                "provenance_sha256": prov.sha256_file(self.provenance) if self.provenance is not None else None,
                "trained": {"power_w": self.power_w, "deadline_s": self.deadline_s,
                            "jammer_deadline_s": self.jammer_deadline_s, "target": self.target,
                            "scenario_sha256": self.scenario_sha256}}


def pursuer(power_w: float) -> FrozenJammer:
    """The world's scripted pursuer as a jammer (a baseline no training produced): each step the action that ends
    nearest to where the typical UAV will be at its current velocity, and home to its destination when its time
    runs short (uj_world_jammer_pursuer_actions); it flies at power_w with the scenario's jammer deadline."""
    if not (math.isfinite(power_w) and power_w > 0):
        raise ValueError(f"the pursuer's power must be a positive finite number, got {power_w!r}")
    return FrozenJammer("pursuer", "pursuer", "pursuer", None, None, None, None, float(power_w), None, None, None,
                        None)


@dataclasses.dataclass(frozen=True)
class WithPursuer:
    """A trained jammer in most slots and the scripted pursuer (same power and deadline) in every `every`-th slot
    (slots 0, every, 2 every, ...): a defence trained against both is not tuned to one jammer's habits. It flies
    like a FrozenJammer (install, actions, record); the other attributes are the trained jammer's."""

    base: FrozenJammer
    every: int

    def __post_init__(self) -> None:
        if self.base.kind == "pursuer" or self.every < 1:
            raise ValueError("WithPursuer mixes a trained jammer with the pursuer in every n-th slot (n >= 1)")

    def __getattr__(self, name: str) -> Any:
        return getattr(self.base, name)

    def install(self, world: World) -> None:
        self.base.install(world)

    def actions(self, world: World) -> npt.NDArray[np.int32]:
        a = np.array(world.jammer_onboard_actions(), dtype=np.int32, copy=True)
        a[::self.every] = world.jammer_pursuer_actions()[::self.every]
        return a

    def record(self) -> dict[str, Any]:
        return {**self.base.record(), "pursuer_every": self.every}


def _jammer_provenance(path: Path) -> dict[str, Any] | None:
    """A train_jammer provenance.json (its feature layout is the jammer's), else None."""
    if not path.is_file():
        return None
    try:
        meta = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return None
    if (meta.get("feature_layout") or {}).get("name") != Layout.JAMMER.value:
        return None
    return meta


def _from_meta(meta: dict[str, Any] | None) -> dict[str, Any]:
    wc = (meta or {}).get("world_config") or {}
    num = lambda k: float(wc[k]) if wc.get(k) is not None else None  # noqa: E731
    return {"power_w": num("jammer_power_w"), "deadline_s": num("deadline_s"),
            "jammer_deadline_s": num("jammer_deadline_s"),
            "target": ((meta or {}).get("frozen_uav") or {}).get("name"),
            "scenario_sha256": ((meta or {}).get("scenario") or {}).get("sha256")}


def is_blob_spec(spec: str) -> bool:
    """A --uav-jammer value names a blob file (a .ujpb suffix, a path separator, or an existing file)."""
    return spec.endswith(BLOB_SUFFIX) or "/" in spec or Path(spec).is_file()


def resolve_jammer(spec: str, lib: str | Path | None = None) -> FrozenJammer:
    """--uav-jammer: a blob path, or the name of a policy header compiled into the world.

    The jammer's training provenance is the provenance.json beside the blob (train_jammer's run folder, where
    `python -m uavjam_rl.export --blob` writes it), or training/policies/<name>/provenance.json for a header.
    ValueError naming the problem: no such file, an empty file, an unknown header name."""
    if not spec:
        raise ValueError("--uav-jammer is empty")
    if is_blob_spec(spec):
        path = Path(spec)
        if not path.is_file():
            raise ValueError(f"--uav-jammer {spec}: no such blob file (export a trained jammer with `python -m "
                             f"uavjam_rl.export --policy <run>/policy_best.pt --name NAME --blob {spec}`)")
        data = path.read_bytes()
        if not data:
            raise ValueError(f"--uav-jammer {spec}: the blob file is empty")
        pj = path.parent / "provenance.json"
        meta = _jammer_provenance(pj)
        return FrozenJammer(spec, "blob", path.stem, path.resolve(), hashlib.sha256(data).hexdigest(), None,
                            pj.resolve() if meta is not None else None, **_from_meta(meta), data=data)
    have = policy_names(lib)
    if spec not in have:
        raise ValueError(f"--uav-jammer {spec!r}: neither a blob file nor a policy header compiled into the world "
                         f"(it has: {', '.join(have) or 'none'}); pass a .ujpb path from `python -m uavjam_rl.export "
                         f"--blob`")
    _, src = policy_info(spec, lib)
    hdr = HEADERS_DIR / f"{spec}.h"
    pj = POLICIES_DIR / spec / "provenance.json"
    meta = _jammer_provenance(pj)
    return FrozenJammer(spec, "header", spec, None, src or None, prov.sha256_file(hdr) if hdr.is_file() else None,
                        pj.resolve() if meta is not None else None, **_from_meta(meta))


def recorded_jammer(fj: dict[str, Any]) -> FrozenJammer:
    """The jammer a defence was trained against, from its provenance's frozen_jammer entry: the recorded blob if it
    is still there with the recorded sha256, else the committed jammer blob (training/policies/*/*.ujpb) of that
    sha256 (a run folder is not committed; promote copies the blob it flew), else a header of that name.
    ValueError naming what was looked for."""
    sha, blob = fj.get("sha256"), fj.get("blob")
    if fj.get("kind") == "header":
        return resolve_jammer(str(fj.get("name")))
    cands = [REPO_ROOT / blob] if blob else []
    cands += sorted(POLICIES_DIR.glob(f"*/*{BLOB_SUFFIX}"))
    for c in cands:
        if c.is_file() and (sha is None or prov.sha256_file(c) == sha):
            return resolve_jammer(str(c))
    raise ValueError(f"the jammer blob {blob} (sha256 {str(sha)[:16]}...) is neither there nor among the committed "
                     f"jammers {POLICIES_DIR}/*/*{BLOB_SUFFIX}")


@dataclasses.dataclass(frozen=True)
class DefenceSettings:
    """The resolved jammer settings of a defence world (every value filled, checked positive)."""

    power_w: float
    deadline_s: float          # the typical UAV's (loosened) deadline
    jammer_deadline_s: float   # the jammer's own


def resolve_settings(jammer: FrozenJammer, scenario: str | Path = DEFAULT_SCENARIO, lib: str | Path | None = None,
                     *, power_w: float | None = None, deadline_s: float | None = None,
                     jammer_deadline_s: float | None = None) -> DefenceSettings:
    """Fill what is not given (None or NaN): power and jammer deadline from the jammer's training (else the
    scenario's first uav_jammer_powers_w and uav_jammer.deadline_s), the UAV's deadline = the jammer deadline
    (the loosened deadline, module docstring). ValueError for a scenario without a uav_jammer block or a value
    that is not a positive finite number."""
    def given(v: float | None) -> bool:
        return v is not None and not math.isnan(v)
    try:
        scn = load_scenario(scenario, lib)
    except ScenarioError as e:
        raise ValueError(f"--scenario {scenario}: {e}") from None
    if scn.uav_jammer is None:
        raise ValueError(f"scenario {scenario} has no uav_jammer block (a version 1 file): no UAV jammer can fly "
                         f"in it; use {DEFAULT_SCENARIO.name}")
    p = power_w if given(power_w) else (jammer.power_w or scn.jammers.uav_jammer_powers_w[0])
    jd = jammer_deadline_s if given(jammer_deadline_s) else (jammer.jammer_deadline_s or scn.uav_jammer.deadline_s)
    d = deadline_s if given(deadline_s) else jd
    for flag, v in (("power", p), ("deadline", d), ("jammer deadline", jd)):
        if not (v is not None and math.isfinite(v) and v > 0):
            raise ValueError(f"the UAV jammer's {flag} must be a positive finite number, got {v!r}")
    return DefenceSettings(float(p), float(d), float(jd))  # type: ignore[arg-type]


def defence_config(settings: DefenceSettings, scenario: str | Path = DEFAULT_SCENARIO,
                   lib: str | Path | None = None, *, layout: Layout | str = Layout.IJDEF, jammer_reward: bool = True,
                   always_sensed: bool = False, **overrides: Any) -> WorldConfig:
    """The world of a defence: a UAV jammer agent (jammer_config) at the settings' power and deadlines
    (resolve_settings), the typical UAV's `layout` (base or ijdef), R^V_J on or off, assumption-1
    (always_sensed) or -2; other WorldConfig fields as overrides. The jammer itself is installed per world
    (FrozenJammer.install; DefenceVectorEnv and evaluate_vs_jammer do it)."""
    if Layout(layout) is Layout.JAMMER:
        raise ValueError("the typical UAV's layout is base or ijdef, not the jammer's")
    return jammer_config(scenario, lib, power_w=settings.power_w, deadline_s=settings.deadline_s,
                         jammer_deadline_s=settings.jammer_deadline_s, layout=Layout(layout),
                         jammer_reward=bool(jammer_reward), jammer_always_sensed=bool(always_sensed), **overrides)


def check_jammer_flies(jammer: FrozenJammer, config: WorldConfig, scenario: str | Path = DEFAULT_SCENARIO,
                       lib: str | Path | None = None) -> None:
    """Load the jammer into a one-slot world of `config` (the world validates a blob completely and checks the
    model's layout and sizes); ValueError with the world's reason if it is refused."""
    with World(1, config, scenario, lib) as w:
        jammer.install(w)


class DefenceVectorEnv(UavJamVectorEnv):
    """UavJamVectorEnv (the typical UAV's observation, actions, reward, SAME_STEP autoreset, seeds and episode
    numbering) in a world whose UAV jammer is `jammer`, frozen, flown by libuavjam inside the world.

    `config` must be a jammer-agent world (defence_config). info["final_info"] holds the typical UAV's outcome
    (uavjam_rl.env.OUTCOME_FIELDS) and the jammer's (jammer_env.jammer_outcome_arrays: jammer_return,
    sinr_return, closing_return, min_dist_m, landed, jammer_collisions, jammer_nfz)."""

    def __init__(self, num_envs: int, config: WorldConfig, jammer: FrozenJammer,
                 scenario: str | Path = DEFAULT_SCENARIO, lib: str | Path | None = None,
                 max_episode_steps: int | None = None) -> None:
        if not config.jammer_agent:
            raise ValueError("DefenceVectorEnv needs a jammer-agent world (defence_config)")
        super().__init__(num_envs, config, scenario, lib, max_episode_steps)
        self.jammer = jammer
        jammer.install(self.world)  # before the first reset: it flies from there on

    def step(self, actions: npt.ArrayLike, jammer_vel: npt.ArrayLike | None = None
             ) -> tuple[F32, F32, npt.NDArray[np.bool_], npt.NDArray[np.bool_], dict[str, Any]]:
        """Step all slots: the typical UAV's `actions`, the frozen jammer's own decisions (no jammer_vel)."""
        if jammer_vel is not None:
            raise ValueError("DefenceVectorEnv: the jammer flies its own policy; jammer_vel is not accepted")
        if self._seed is None:
            raise RuntimeError("DefenceVectorEnv.step before reset")
        out = self.world.step_jammer(_check_actions(actions, (self.num_envs,)), self.jammer.actions(self.world))
        obs, reward, term, trunc, winfo, jinfo = out[0], out[1], out[2], out[3], out[4], out[9]
        done = term | trunc
        reward, term, trunc = reward.copy(), term.copy(), trunc.copy()
        infos: dict[str, Any] = {}
        if done.any():
            final = {**outcome_arrays(winfo), **jammer_outcome_arrays(jinfo)}
            infos["final_obs"] = obs.copy()
            infos["_final_obs"] = done.copy()
            infos["final_info"] = {**final, **{f"_{k}": done.copy() for k in final}}
            infos["_final_info"] = done.copy()
            obs = self.world.reset(self._seed, self._next_episode, mask=done)
            self._episode[done] = self._next_episode[done]
            self._next_episode[done] += np.uint64(self.num_envs)
        infos["episode_index"] = self._episode.copy()
        return obs.copy(), reward, term, trunc, infos


def evaluate_vs_jammer(n_episodes: int, seed: int, config: WorldConfig, jammer: FrozenJammer, policy: Policy,
                       batch: int = 256, scenario: str | Path = DEFAULT_SCENARIO, lib: str | Path | None = None,
                       progress: bool = False, onboard: str | None = None
                       ) -> tuple[npt.NDArray[Any], npt.NDArray[Any]]:
    """Episodes 0..n-1 of `seed` with the typical UAV flown by `policy(obs, world)` and `jammer` frozen in the
    world: (uj_info_t rows, uj_jammer_info_t rows), in episode order. The loop is uavjam_rl.rollout.evaluate's
    (a finished slot takes the next episode of the list, fillers past the end are not counted), stepping with
    uj_world_step_jammer(actions, NULL). onboard: a typical-UAV policy header flying in libuavjam (the policy
    may read world.onboard_actions())."""
    if n_episodes <= 0:
        raise ValueError("n_episodes must be > 0")
    if not config.jammer_agent:
        raise ValueError("evaluate_vs_jammer needs a jammer-agent world (defence_config)")
    results = np.zeros(n_episodes, INFO_DTYPE)
    jresults = np.zeros(n_episodes, JAMMER_INFO_DTYPE)
    with World(min(batch, n_episodes), config, scenario, lib, onboard=onboard) as world:
        jammer.install(world)
        n = world.n_envs
        slot_ep = np.arange(n, dtype=np.int64)
        obs = world.reset(seed, slot_ep)
        next_ep, finished = n, 0
        bar = tqdm(total=n_episodes, unit="ep", disable=not progress, file=sys.stderr)
        while finished < n_episodes:
            a = np.asarray(policy(obs, world)).astype(np.int32, copy=False)
            out = world.step_jammer(a, jammer.actions(world))
            info, jinfo = out[4], out[9]
            obs = out[0]
            done = np.flatnonzero(info["done"] != 0)
            if done.size == 0:
                continue
            real = done[slot_ep[done] >= 0]
            results[slot_ep[real]] = info[real]
            jresults[slot_ep[real]] = jinfo[real]
            finished += real.size
            bar.update(real.size)
            if finished == n_episodes:
                break
            take = min(done.size, n_episodes - next_ep)
            slot_ep[done[:take]] = np.arange(next_ep, next_ep + take)
            slot_ep[done[take:]] = -1
            next_ep += take
            mask = np.zeros(n, np.bool_)
            mask[done] = True
            obs = world.reset(seed, np.maximum(slot_ep, 0), mask)
        bar.close()
    return results, jresults


def jammer_summary(jrows: npt.NDArray[Any]) -> dict[str, float]:
    """Means over episodes of the jammer's outcome: return, SINR and closing parts, minimum distance to the
    typical UAV (m), landed, collided and no-fly rates."""
    j = jammer_outcome_arrays(jrows)
    return {"jammer_return": float(j["jammer_return"].mean()), "sinr_return": float(j["sinr_return"].mean()),
            "closing_return": float(j["closing_return"].mean()), "min_dist_m": float(j["min_dist_m"].mean()),
            "landed": float(j["landed"].mean()), "jammer_collided": float((j["jammer_collisions"] > 0).mean()),
            "jammer_nfz": float((j["jammer_nfz"] > 0).mean())}


__all__ = ["BLOB_SUFFIX", "DefenceSettings", "DefenceVectorEnv", "FrozenJammer", "check_jammer_flies",
           "defence_config", "evaluate_vs_jammer", "is_blob_spec", "jammer_summary", "resolve_jammer",
           "resolve_settings"]
