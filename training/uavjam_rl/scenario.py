"""The scenario file, typed: the one Python view of firmware_sim/world/scenario_*.json.

    from uavjam_rl.scenario import load_scenario
    scn = load_scenario()                       # the default scenario
    scn.channel.noise_w, scn.time.deadline_s, scn.jammers.periodic[0].power_w

Python never parses a scenario file itself: `load_scenario` calls the world's own
validating loader (scenario.cpp) through the C ABI (uj_scenario_load in
firmware_sim/world/capi.h, bound in uavjam_rl.world), so every Python reader sees
exactly the values the world uses, and a broken file is refused with the loader's
message naming the field. The sections mirror the file's (channel, nodes, time,
typical_uav, other_uavs, jammers, uav_jammer, reward) and fields keep the file's key names.

Numbers: each real number is the file's value as the loader parsed it (a double,
so 0.01 reads 0.01); the world itself uses it rounded to float32.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Sequence

from uavjam_rl.world import DEFAULT_SCENARIO, WorldError, scenario_struct

Point = tuple[float, float]


class ScenarioError(WorldError, ValueError):
    """The world's loader refused the scenario file (the message names the file and the field)."""


def _f(x: float) -> float:
    return float(x)


def _pt(v: Sequence[float]) -> Point:
    return (_f(v[0]), _f(v[1]))


@dataclasses.dataclass(frozen=True)
class Rect:
    """Axis-aligned rectangle [lo, hi] in metres (the file's {min, max})."""

    lo: Point
    hi: Point

    def contains(self, p: Sequence[float]) -> bool:
        """p on or inside the rectangle."""
        return bool(self.lo[0] <= p[0] <= self.hi[0] and self.lo[1] <= p[1] <= self.hi[1])

    @property
    def size_m(self) -> Point:
        return (self.hi[0] - self.lo[0], self.hi[1] - self.lo[1])


@dataclasses.dataclass(frozen=True)
class Channel:
    uav_altitude_m: float
    path_loss_exponent: float
    noise_w: float
    node_power_w: float
    sinr_threshold: float              # the test threshold
    sinr_threshold_train_hst: float    # the HST defence's training threshold


@dataclasses.dataclass(frozen=True)
class Nodes:
    count_min: int
    count_max: int
    area_m: Rect
    min_separation_m: float
    data_per_node: float


@dataclasses.dataclass(frozen=True)
class Time:
    dt_s: float
    channel_substeps: int
    deadline_s: float                  # the mission deadline
    horizon_factor: float              # episode horizon = horizon_factor x deadline_s

    @property
    def horizon_s(self) -> float:
        return self.horizon_factor * self.deadline_s


@dataclasses.dataclass(frozen=True)
class TypicalUav:
    radius_m: float
    max_speed_mps: float
    max_turn_deg: float
    sensing_radius_m: float
    n_speeds: int
    n_headings: int
    start_area_m: Rect
    goal_area_m: Rect
    arrival_radius_m: float


@dataclasses.dataclass(frozen=True)
class OtherUavs:
    count: int
    radius_m: float
    max_speed_mps: float
    orca_time_horizon_s: float
    orca_neighbour_dist_m: float
    goal_reached_m: float


@dataclasses.dataclass(frozen=True)
class PeriodicJammer:
    """A periodic ground jammer of the test tables: on during on_s_per_min of every 60 s."""

    power_w: float
    on_s_per_min: float


@dataclasses.dataclass(frozen=True)
class VirtualJammer:
    """The VJ defence's training-only jammer."""

    pos_m: Point
    power_w: float


@dataclasses.dataclass(frozen=True)
class Jammers:
    ground_continuous_power_w: float
    ground_positions_test_m: tuple[Point, ...]   # ground jammer positions of the test tables
    periodic: tuple[PeriodicJammer, ...]
    virtual_jammer: VirtualJammer
    uav_jammer_altitude_m: float
    uav_jammer_powers_w: tuple[float, ...]
    uav_jammer_max_speed_mps: float


@dataclasses.dataclass(frozen=True)
class UavJammerReward:
    """The intelligent jammer's reward constants (paper Section IV-C, R^J)."""

    alpha1_sinr: float                 # x 1/S^V of the typical UAV, paid only above sinr_floor
    alpha_closing_per_m: float         # x (d_JV(t) - d_JV(t+1))
    alpha2_collision: float
    collision_buffer_m: float
    alpha3_nfz: float
    alpha4_time: float
    alpha5_goal: float


@dataclasses.dataclass(frozen=True)
class UavJammer:
    """The intelligent UAV jammer (altitude, powers, top speed: `Jammers.uav_jammer_*`)."""

    radius_m: float
    sensing_radius_m: float
    max_turn_deg: float
    n_speeds: int
    n_headings: int
    start_area_m: Rect
    goal_area_m: Rect
    arrival_radius_m: float
    deadline_s: float
    tau: int                           # history length of the jammer layout (= UAVJAM_TAU)
    sinr_floor: float                  # S_b
    reward: UavJammerReward


@dataclasses.dataclass(frozen=True)
class Reward:
    alpha1_data: float
    alpha2_collision: float
    collision_buffer_m: float
    alpha3_nfz: float
    alpha4_time: float
    alpha5_goal: float
    alpha6_step: float
    alpha7_jammer: float
    jammer_buffer_m: float
    goal_on_time_only: bool


@dataclasses.dataclass(frozen=True)
class Scenario:
    """Every field of a scenario file, as the world's loader validated it."""

    path: Path
    name: str                          # the file's "scenario"
    version: int
    fnv1a32: int                       # the world's scenario hash (FNV-1a 32 of the file bytes)
    area_m: Rect
    area_outside_is_no_fly: bool
    no_fly_zones_m: tuple[Rect, ...]
    collision_tolerance_m: float
    channel: Channel
    nodes: Nodes
    time: Time
    typical_uav: TypicalUav
    other_uavs: OtherUavs
    jammers: Jammers
    uav_jammer: UavJammer | None  # None: the file has no uav_jammer block (version 1: no jammer agent)
    reward: Reward

    @classmethod
    def from_c(cls, c: Any, path: str | Path) -> Scenario:
        """The typed view of a uavjam_rl.world.UjScenario."""
        def rect(r: Any) -> Rect:
            return Rect(_pt(r.min_m), _pt(r.max_m))

        return cls(
            path=Path(path), name=c.name.decode(), version=int(c.version), fnv1a32=int(c.fnv1a32),
            area_m=rect(c.area_m), area_outside_is_no_fly=bool(c.area_outside_is_no_fly),
            no_fly_zones_m=tuple(rect(c.no_fly_zones_m[i]) for i in range(c.n_no_fly_zones)),
            collision_tolerance_m=_f(c.collision_tolerance_m),
            channel=Channel(_f(c.uav_altitude_m), _f(c.path_loss_exponent), _f(c.noise_w), _f(c.node_power_w),
                            _f(c.sinr_threshold), _f(c.sinr_threshold_train_hst)),
            nodes=Nodes(int(c.nodes_count_min), int(c.nodes_count_max), rect(c.nodes_area_m),
                        _f(c.nodes_min_separation_m), _f(c.nodes_data_per_node)),
            time=Time(_f(c.dt_s), int(c.channel_substeps), _f(c.deadline_s), _f(c.horizon_factor)),
            typical_uav=TypicalUav(_f(c.uav_radius_m), _f(c.uav_max_speed_mps), _f(c.uav_max_turn_deg),
                                   _f(c.uav_sensing_radius_m), int(c.uav_n_speeds), int(c.uav_n_headings),
                                   rect(c.uav_start_area_m), rect(c.uav_goal_area_m), _f(c.uav_arrival_radius_m)),
            other_uavs=OtherUavs(int(c.other_count), _f(c.other_radius_m), _f(c.other_max_speed_mps),
                                 _f(c.other_orca_time_horizon_s), _f(c.other_orca_neighbour_dist_m),
                                 _f(c.other_goal_reached_m)),
            jammers=Jammers(
                ground_continuous_power_w=_f(c.jam_ground_continuous_power_w),
                ground_positions_test_m=tuple(_pt(c.jam_ground_positions_test_m[i])
                                              for i in range(c.n_jam_ground_positions_test)),
                periodic=tuple(PeriodicJammer(_f(c.jam_periodic_power_w[i]), _f(c.jam_periodic_on_s_per_min[i]))
                               for i in range(c.n_jam_periodic)),
                virtual_jammer=VirtualJammer(_pt(c.vj_pos_m), _f(c.vj_power_w)),
                uav_jammer_altitude_m=_f(c.jam_uav_altitude_m),
                uav_jammer_powers_w=tuple(_f(c.jam_uav_powers_w[i]) for i in range(c.n_jam_uav_powers)),
                uav_jammer_max_speed_mps=_f(c.jam_uav_max_speed_mps)),
            uav_jammer=None if not c.has_uav_jammer else UavJammer(
                _f(c.uj_radius_m), _f(c.uj_sensing_radius_m), _f(c.uj_max_turn_deg), int(c.uj_n_speeds),
                int(c.uj_n_headings), rect(c.uj_start_area_m), rect(c.uj_goal_area_m), _f(c.uj_arrival_radius_m),
                _f(c.uj_deadline_s), int(c.uj_tau), _f(c.uj_sinr_floor),
                UavJammerReward(_f(c.uj_alpha1_sinr), _f(c.uj_alpha_closing_per_m), _f(c.uj_alpha2_collision),
                                _f(c.uj_collision_buffer_m), _f(c.uj_alpha3_nfz), _f(c.uj_alpha4_time),
                                _f(c.uj_alpha5_goal))),
            reward=Reward(_f(c.alpha1_data), _f(c.alpha2_collision), _f(c.collision_buffer_m), _f(c.alpha3_nfz),
                          _f(c.alpha4_time), _f(c.alpha5_goal), _f(c.alpha6_step), _f(c.alpha7_jammer),
                          _f(c.jammer_buffer_m), bool(c.goal_on_time_only)),
        )


def load_scenario(path: str | Path = DEFAULT_SCENARIO, lib: str | Path | None = None) -> Scenario:
    """Load and validate `path` with the world's loader (libujworld.so: `lib`, default as uavjam_rl.world).

    Raises ScenarioError with the loader's message (file and field) for an unreadable file or a
    missing, mistyped or out-of-range field.
    """
    try:
        c = scenario_struct(path, lib)
    except WorldError as e:
        raise ScenarioError(str(e)) from None
    return Scenario.from_c(c, path)


SCENARIO_DIR = DEFAULT_SCENARIO.parent
# The scenario of the v1 policies (none/vj/hst_d100, Table V, Fig. 9): scenario_default.json as it was at
# version 1 (deadline 100 s, goal reward on time only), kept byte for byte so their recorded sha256 finds it.
V1_SCENARIO = SCENARIO_DIR / "scenario_v1_d100.json"


def committed_scenario(sha256: str) -> Path:
    """The committed scenario file (firmware_sim/world/*.json) whose bytes have this sha256.

    A policy's provenance records its scenario's path and sha256; the path may since hold a newer
    version, the hash names the file it was trained in. Raises LookupError if none matches."""
    import hashlib
    for p in sorted(SCENARIO_DIR.glob("*.json")):
        if hashlib.sha256(p.read_bytes()).hexdigest() == sha256:
            return p
    raise LookupError(f"no committed scenario in {SCENARIO_DIR} has sha256 {sha256}")


def policy_scenario(meta: dict[str, Any]) -> Path:
    """The committed scenario a policy was trained in, from its provenance (training/policies/*/provenance.json)."""
    rec = meta.get("scenario") or {}
    if "sha256" not in rec:
        raise LookupError("provenance has no scenario sha256")
    return committed_scenario(str(rec["sha256"]))
