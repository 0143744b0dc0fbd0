"""Typed ctypes binding to the batched world simulator (firmware_sim/world/capi.h).

One `World` holds `n_envs` independent episode slots. Episode k of seed s is a
pure function of (s, k) and the actions taken, whatever the batch size or slot.

Buffers: every array the C side writes is allocated once, in `World.__init__`,
and passed by pointer. `reset`, `step` and `pilot_actions` return *views* of
those buffers: they are overwritten by the next call of the same kind (an
observation row by the next `reset` of that slot or the next `step`). Copy what
you keep. `positions` returns views too; `nodes` returns fresh arrays.

`scenario_struct(path)` is the raw uj_scenario_load binding (every validated field of a
scenario file); uavjam_rl.scenario builds the typed view on it.

Errors reported by the C side raise `WorldError` (a RuntimeError) carrying
`uj_world_last_error()`.
"""
from __future__ import annotations

import ctypes
import dataclasses
import enum
import os
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import numpy.typing as npt

REPO_ROOT = Path(__file__).resolve().parents[2]
DEFAULT_LIB = REPO_ROOT / "build" / "release" / "libujworld.so"
DEFAULT_SCENARIO = REPO_ROOT / "firmware_sim" / "world" / "scenario_default.json"

MAX_NODES_BUFFER = 256  # upper bound of UAVJAM_MAX_NODES (config.h range check)
ORACLE_MODES = {"collect-all": 0, "on-time": 1}  # UJ_ORACLE_COLLECT_ALL, UJ_ORACLE_ON_TIME (capi.h)

F32 = npt.NDArray[np.float32]
I32 = npt.NDArray[np.int32]
Bool = npt.NDArray[np.bool_]


class WorldError(RuntimeError):
    """An error reported by libujworld (the message is uj_world_last_error())."""


class LibraryNotFoundError(FileNotFoundError):
    """libujworld.so is not where it was looked for."""


class JammerKind(str, enum.Enum):
    """UJ_JAMMER_*: the jammer of an episode."""

    NONE = "none"
    CONTINUOUS = "continuous"  # ground, fixed position, always on
    PERIODIC = "periodic"      # ground, on [phase, phase + on_s) of every 60 s
    UAV = "uav"                # flying at altitude, velocity given to step()


class Layout(str, enum.Enum):
    """Feature layout of the observation (UAVJAM_LAYOUT_*)."""

    BASE = "base"
    IJDEF = "ijdef"
    JAMMER = "jammer"  # the UAV jammer agent's own layout (never the typical UAV's: the world refuses it)


_JAMMER_CODE = {JammerKind.NONE: 0, JammerKind.CONTINUOUS: 1, JammerKind.PERIODIC: 2, JammerKind.UAV: 3}
_LAYOUT_CODE = {Layout.BASE: 0, Layout.IJDEF: 1, Layout.JAMMER: 2}


class UjConfig(ctypes.Structure):
    """uj_config_t, field for field."""

    _fields_ = [
        ("jammer_kind", ctypes.c_int32),
        ("jammer_pos_m", ctypes.c_float * 2),
        ("jammer_power_w", ctypes.c_float),
        ("jammer_on_s", ctypes.c_float),
        ("jammer_altitude_m", ctypes.c_float),
        ("sinr_threshold", ctypes.c_float),
        ("vj_enabled", ctypes.c_int32),
        ("vj_random_pos", ctypes.c_int32),
        ("vj_pos_m", ctypes.c_float * 2),
        ("vj_power_w", ctypes.c_float),
        ("deadline_s", ctypes.c_float),
        ("layout", ctypes.c_uint32),
        ("jammer_reward", ctypes.c_int32),
        ("jammer_agent", ctypes.c_int32),
        ("jammer_deadline_s", ctypes.c_float),
        ("jammer_always_sensed", ctypes.c_int32),
        ("vj_intermittent", ctypes.c_int32),
        ("vj_on_min_s", ctypes.c_float),
        ("vj_on_max_s", ctypes.c_float),
        ("vj_equal_energy", ctypes.c_int32),
    ]


class UjInfo(ctypes.Structure):
    """uj_info_t, field for field (per-episode outcome)."""

    _fields_ = [
        ("seed", ctypes.c_uint64),
        ("episode", ctypes.c_uint64),
        ("ret", ctypes.c_float),
        ("t_s", ctypes.c_float),
        ("collected", ctypes.c_float),
        ("total", ctypes.c_float),
        ("arrived", ctypes.c_int32),
        ("on_time", ctypes.c_int32),
        ("n_collisions", ctypes.c_int32),
        ("n_nfz", ctypes.c_int32),
        ("steps", ctypes.c_int32),
        ("done", ctypes.c_int32),
    ]


INFO_DTYPE: np.dtype[Any] = np.dtype(UjInfo)
assert INFO_DTYPE.itemsize == ctypes.sizeof(UjInfo)


class UjJammerInfo(ctypes.Structure):
    """uj_jammer_info_t, field for field (the jammer agent's episode so far)."""

    _fields_ = [
        ("ret", ctypes.c_float),
        ("sinr_return", ctypes.c_float),
        ("closing_return", ctypes.c_float),
        ("min_dist_m", ctypes.c_float),
        ("landed", ctypes.c_int32),
        ("on_time", ctypes.c_int32),
        ("n_collisions", ctypes.c_int32),
        ("n_nfz", ctypes.c_int32),
        ("steps", ctypes.c_int32),
    ]


JAMMER_INFO_DTYPE: np.dtype[Any] = np.dtype(UjJammerInfo)
assert JAMMER_INFO_DTYPE.itemsize == ctypes.sizeof(UjJammerInfo)

SCENARIO_NAME_LEN, SCENARIO_MAX_NFZ, SCENARIO_MAX_LIST = 64, 4, 8  # UJ_SCENARIO_*


class UjRect(ctypes.Structure):
    """uj_rect_t."""

    _fields_ = [("min_m", ctypes.c_double * 2), ("max_m", ctypes.c_double * 2)]


def _f(name: str) -> tuple[str, Any]:
    return (name, ctypes.c_double)


def _i(name: str) -> tuple[str, Any]:
    return (name, ctypes.c_int32)


class UjScenario(ctypes.Structure):
    """uj_scenario_t, field for field (every field of a validated scenario file).

    Typed use goes through uavjam_rl.scenario.load_scenario; this is the raw C view.
    """

    _fields_ = [
        ("name", ctypes.c_char * SCENARIO_NAME_LEN), _i("version"), ("fnv1a32", ctypes.c_uint32),
        ("area_m", UjRect), _i("area_outside_is_no_fly"), _f("collision_tolerance_m"),
        ("n_no_fly_zones", ctypes.c_uint32), ("no_fly_zones_m", UjRect * SCENARIO_MAX_NFZ),
        _f("uav_altitude_m"), _f("path_loss_exponent"), _f("noise_w"), _f("node_power_w"),
        _f("sinr_threshold"), _f("sinr_threshold_train_hst"),
        _i("nodes_count_min"), _i("nodes_count_max"), ("nodes_area_m", UjRect),
        _f("nodes_min_separation_m"), _f("nodes_data_per_node"),
        _f("dt_s"), _i("channel_substeps"), _f("deadline_s"), _f("horizon_factor"),
        _f("uav_radius_m"), _f("uav_max_speed_mps"), _f("uav_max_turn_deg"), _f("uav_sensing_radius_m"),
        _i("uav_n_speeds"), _i("uav_n_headings"), ("uav_start_area_m", UjRect), ("uav_goal_area_m", UjRect),
        _f("uav_arrival_radius_m"),
        _i("other_count"), _f("other_radius_m"), _f("other_max_speed_mps"), _f("other_orca_time_horizon_s"),
        _f("other_orca_neighbour_dist_m"), _f("other_goal_reached_m"),
        _f("jam_ground_continuous_power_w"),
        ("n_jam_ground_positions_test", ctypes.c_uint32),
        ("jam_ground_positions_test_m", (ctypes.c_double * 2) * SCENARIO_MAX_LIST),
        ("n_jam_periodic", ctypes.c_uint32),
        ("jam_periodic_power_w", ctypes.c_double * SCENARIO_MAX_LIST),
        ("jam_periodic_on_s_per_min", ctypes.c_double * SCENARIO_MAX_LIST),
        ("vj_pos_m", ctypes.c_double * 2), _f("vj_power_w"), _f("jam_uav_altitude_m"),
        ("n_jam_uav_powers", ctypes.c_uint32), ("jam_uav_powers_w", ctypes.c_double * SCENARIO_MAX_LIST),
        _f("jam_uav_max_speed_mps"),
        _f("alpha1_data"), _f("alpha2_collision"), _f("collision_buffer_m"), _f("alpha3_nfz"), _f("alpha4_time"),
        _f("alpha5_goal"), _f("alpha6_step"), _f("alpha7_jammer"), _f("jammer_buffer_m"), _i("goal_on_time_only"),
        _i("has_uav_jammer"), _f("uj_radius_m"), _f("uj_sensing_radius_m"), _f("uj_max_turn_deg"), _i("uj_n_speeds"), _i("uj_n_headings"),
        ("uj_start_area_m", UjRect), ("uj_goal_area_m", UjRect), _f("uj_arrival_radius_m"), _f("uj_deadline_s"),
        _i("uj_tau"), _f("uj_sinr_floor"), _f("uj_alpha1_sinr"), _f("uj_alpha_closing_per_m"),
        _f("uj_alpha2_collision"), _f("uj_collision_buffer_m"), _f("uj_alpha3_nfz"), _f("uj_alpha4_time"),
        _f("uj_alpha5_goal"),
    ]


@dataclasses.dataclass(frozen=True)
class WorldConfig:
    """Episode configuration beside the scenario file (uj_config_t).

    Build it with `WorldConfig.from_scenario(path, **overrides)`, which starts
    from the C defaults (uj_config_default: no jammer, the scenario's ground
    jammer power, threshold and deadline) and replaces the fields given.
    """

    jammer: JammerKind
    jammer_pos: tuple[float, float]
    jammer_power_w: float
    jammer_on_s: float
    jammer_altitude_m: float
    sinr_threshold: float
    vj_enabled: bool
    vj_random_pos: bool
    vj_pos: tuple[float, float]
    vj_power_w: float
    deadline_s: float
    layout: Layout
    jammer_reward: bool
    jammer_agent: bool = False         # the UAV jammer is an agent (uavjam_rl.jammer_env; needs jammer="uav")
    jammer_deadline_s: float = 0.0     # its deadline (from_scenario: uav_jammer.deadline_s)
    jammer_always_sensed: bool = False  # the typical UAV senses the UAV jammer everywhere (assumption-1)
    # an intermittent virtual jammer (training only): per episode on for U[vj_on_min_s, vj_on_max_s] s of every
    # 60 s at a random phase, at vj_power_w or (vj_equal_energy) vj_power_w x 60 / on, the continuous VJ's
    # energy; off (the default): continuous, the paper's
    vj_intermittent: bool = False
    vj_on_min_s: float = 60.0
    vj_on_max_s: float = 60.0
    vj_equal_energy: bool = False

    def __post_init__(self) -> None:
        # Accept plain strings and sequences; store the canonical types.
        object.__setattr__(self, "jammer", JammerKind(self.jammer))
        object.__setattr__(self, "layout", Layout(self.layout))
        for name in ("jammer_pos", "vj_pos"):
            v = tuple(float(x) for x in getattr(self, name))
            if len(v) != 2:
                raise ValueError(f"WorldConfig.{name} must be (x, y), got {v!r}")
            object.__setattr__(self, name, v)

    @classmethod
    def from_scenario(cls, path: str | Path = DEFAULT_SCENARIO, lib: str | Path | None = None,
                      **overrides: Any) -> WorldConfig:
        """uj_config_default(path), then `dataclasses.replace(**overrides)`."""
        dll = load_library(lib)
        c = UjConfig()
        _check(dll, dll.uj_config_default(os.fsencode(str(path)), ctypes.byref(c)))
        return dataclasses.replace(cls.from_c(c), **overrides)

    @classmethod
    def from_c(cls, c: UjConfig) -> WorldConfig:
        kind = {v: k for k, v in _JAMMER_CODE.items()}.get(c.jammer_kind)
        layout = {v: k for k, v in _LAYOUT_CODE.items()}.get(c.layout)
        if kind is None or layout is None:
            raise ValueError(f"uj_config_t: unknown jammer_kind {c.jammer_kind} or layout {c.layout}")
        return cls(
            jammer=kind, jammer_pos=(c.jammer_pos_m[0], c.jammer_pos_m[1]),
            jammer_power_w=c.jammer_power_w, jammer_on_s=c.jammer_on_s,
            jammer_altitude_m=c.jammer_altitude_m, sinr_threshold=c.sinr_threshold,
            vj_enabled=bool(c.vj_enabled), vj_random_pos=bool(c.vj_random_pos),
            vj_pos=(c.vj_pos_m[0], c.vj_pos_m[1]), vj_power_w=c.vj_power_w,
            deadline_s=c.deadline_s, layout=layout, jammer_reward=bool(c.jammer_reward),
            jammer_agent=bool(c.jammer_agent), jammer_deadline_s=c.jammer_deadline_s,
            jammer_always_sensed=bool(c.jammer_always_sensed),
            vj_intermittent=bool(c.vj_intermittent), vj_on_min_s=c.vj_on_min_s, vj_on_max_s=c.vj_on_max_s,
            vj_equal_energy=bool(c.vj_equal_energy),
        )

    def to_c(self) -> UjConfig:
        c = UjConfig()
        c.jammer_kind = _JAMMER_CODE[self.jammer]
        c.jammer_pos_m[0], c.jammer_pos_m[1] = self.jammer_pos
        c.jammer_power_w = self.jammer_power_w
        c.jammer_on_s = self.jammer_on_s
        c.jammer_altitude_m = self.jammer_altitude_m
        c.sinr_threshold = self.sinr_threshold
        c.vj_enabled = int(self.vj_enabled)
        c.vj_random_pos = int(self.vj_random_pos)
        c.vj_pos_m[0], c.vj_pos_m[1] = self.vj_pos
        c.vj_power_w = self.vj_power_w
        c.deadline_s = self.deadline_s
        c.layout = _LAYOUT_CODE[self.layout]
        c.jammer_reward = int(self.jammer_reward)
        c.jammer_agent = int(self.jammer_agent)
        c.jammer_deadline_s = self.jammer_deadline_s
        c.jammer_always_sensed = int(self.jammer_always_sensed)
        c.vj_intermittent = int(self.vj_intermittent)
        c.vj_on_min_s = self.vj_on_min_s
        c.vj_on_max_s = self.vj_on_max_s
        c.vj_equal_energy = int(self.vj_equal_energy)
        return c


def scenario_struct(path: str | Path = DEFAULT_SCENARIO, lib: str | Path | None = None) -> UjScenario:
    """uj_scenario_load(path): the validated scenario as the C struct; WorldError names the refused field."""
    dll = load_library(lib)
    _bind_scenario(dll)
    out = UjScenario()
    _check(dll, dll.uj_scenario_load(os.fsencode(str(path)), ctypes.byref(out)))
    return out


def _bind_scenario(dll: ctypes.CDLL) -> None:
    """Prototypes of the scenario calls, on first use (a library built before them still steps worlds)."""
    if getattr(dll, "_uj_scenario_bound", False):
        return
    if not hasattr(dll, "uj_scenario_load"):
        raise WorldError(f"{dll._name} has no uj_scenario_load: it predates the scenario ABI; rebuild it with "
                         f"`make world-release` in {REPO_ROOT}")
    _prototype(dll, "uj_scenario_load", ctypes.c_int, ctypes.c_char_p, ctypes.POINTER(UjScenario))
    _prototype(dll, "uj_scenario_size", ctypes.c_uint32)
    if dll.uj_scenario_size() != ctypes.sizeof(UjScenario):
        raise WorldError(f"{dll._name}: uj_scenario_t is {dll.uj_scenario_size()} bytes, the binding's "
                         f"{ctypes.sizeof(UjScenario)}: rebuild the library or update UjScenario")
    dll._uj_scenario_bound = True  # type: ignore[attr-defined]


def _bind_jammer(dll: ctypes.CDLL) -> None:
    """Prototypes of the jammer-agent calls, on first use (a library built before them still steps worlds)."""
    if getattr(dll, "_uj_jammer_bound", False):
        return
    if not hasattr(dll, "uj_world_step_jammer"):
        raise WorldError(f"{dll._name} has no uj_world_step_jammer: it predates the jammer agent; rebuild it with "
                         f"`make world-release` in {REPO_ROOT}")
    for name in ("uj_world_jammer_obs_size", "uj_world_jammer_n_actions"):
        _prototype(dll, name, ctypes.c_uint32, _VP)
    _prototype(dll, "uj_world_jammer_obs", ctypes.c_int, _VP, _VP)
    _prototype(dll, "uj_world_step_jammer", ctypes.c_int, *([_VP] * 13))
    _prototype(dll, "uj_world_set_jammer_policy", ctypes.c_int, _VP, ctypes.c_char_p)
    _prototype(dll, "uj_world_set_jammer_policy_blob", ctypes.c_int, _VP, ctypes.c_char_p, ctypes.c_uint64)
    _prototype(dll, "uj_world_jammer_onboard_actions", ctypes.c_int, _VP, _VP)
    _prototype(dll, "uj_world_jammer_onboard_q", ctypes.c_int, _VP, _VP, _VP)
    _prototype(dll, "uj_world_jammer_pursuer_actions", ctypes.c_int, _VP, _VP)
    dll._uj_jammer_bound = True  # type: ignore[attr-defined]


def policy_names(lib: str | Path | None = None) -> list[str]:
    """Names of the committed policy headers compiled into libujworld.so (libuavjam/policies/*.h)."""
    dll = load_library(lib)
    return [dll.uj_policy_name_at(i).decode() for i in range(int(dll.uj_policy_count()))]


POLICY_KINDS = {1: "f32", 2: "q8", 3: "q16"}


def policy_info(name: str, lib: str | Path | None = None) -> tuple[str, str]:
    """(kind, source sha256) of a committed policy header; KeyError if it is not in the registry."""
    dll = load_library(lib)
    kind = int(dll.uj_policy_kind(name.encode()))
    if kind == 0:
        raise KeyError(f"no policy header named {name!r} (have: {', '.join(policy_names(lib)) or 'none'})")
    src = dll.uj_policy_source_sha256(name.encode())
    return POLICY_KINDS.get(kind, str(kind)), (src.decode() if src else "")


# ---------------------------------------------------------------- library

_LIBS: dict[Path, ctypes.CDLL] = {}
_VP = ctypes.c_void_p


def _prototype(dll: ctypes.CDLL, name: str, restype: Any, *argtypes: Any) -> None:
    fn = getattr(dll, name)
    fn.restype = restype
    fn.argtypes = list(argtypes)


def load_library(path: str | Path | None = None) -> ctypes.CDLL:
    """Load libujworld.so once per path (default $UAVJAM_WORLD_LIB, then build/release/libujworld.so)."""
    env = os.environ.get("UAVJAM_WORLD_LIB") or os.environ.get("UJWORLD_LIB")  # UJWORLD_LIB: the older name
    lib_path = Path(path) if path is not None else Path(env or DEFAULT_LIB)
    if not lib_path.is_file():
        raise LibraryNotFoundError(
            f"world simulator library not found at {lib_path}; build it with "
            f"`make world-release` in {REPO_ROOT}, or set UAVJAM_WORLD_LIB to its path")
    lib_path = lib_path.resolve()
    if lib_path in _LIBS:
        return _LIBS[lib_path]
    dll = ctypes.CDLL(str(lib_path))
    u32, c_int = ctypes.c_uint32, ctypes.c_int
    _prototype(dll, "uj_config_default", c_int, ctypes.c_char_p, ctypes.POINTER(UjConfig))
    _prototype(dll, "uj_world_create", _VP, ctypes.c_char_p, ctypes.POINTER(UjConfig), u32)
    _prototype(dll, "uj_world_destroy", None, _VP)
    _prototype(dll, "uj_world_last_error", ctypes.c_char_p)
    for name in ("uj_world_obs_size", "uj_world_n_actions", "uj_world_n_envs", "uj_world_n_other"):
        _prototype(dll, name, u32, _VP)
    _prototype(dll, "uj_world_reset", c_int, _VP, _VP, _VP, _VP, _VP)
    _prototype(dll, "uj_world_step", c_int, _VP, _VP, _VP, _VP, _VP, _VP, _VP, _VP)
    _prototype(dll, "uj_world_pilot_actions", c_int, _VP, _VP)
    if hasattr(dll, "uj_world_oracle_actions"):  # libraries built before the oracle lack it
        _prototype(dll, "uj_world_oracle_actions", c_int, _VP, ctypes.c_int32, _VP)
    _prototype(dll, "uj_world_set_policy", c_int, _VP, ctypes.c_char_p)
    _prototype(dll, "uj_world_onboard_actions", c_int, _VP, _VP)
    _prototype(dll, "uj_world_onboard_q", c_int, _VP, _VP, _VP)
    _prototype(dll, "uj_policy_count", u32)
    _prototype(dll, "uj_policy_name_at", ctypes.c_char_p, u32)
    _prototype(dll, "uj_policy_source_sha256", ctypes.c_char_p, ctypes.c_char_p)
    _prototype(dll, "uj_policy_kind", u32, ctypes.c_char_p)
    _prototype(dll, "uj_world_positions", c_int, _VP, _VP, _VP, _VP)
    _prototype(dll, "uj_world_nodes", c_int, _VP, u32, _VP, _VP, _VP)
    _LIBS[lib_path] = dll
    return dll


def _last_error(dll: ctypes.CDLL) -> str:
    msg = dll.uj_world_last_error()
    return msg.decode(errors="replace") if msg else "unknown error"


def _check(dll: ctypes.CDLL, rc: int) -> int:
    if rc < 0:
        raise WorldError(_last_error(dll))
    return rc


# ---------------------------------------------------------------- world

class Positions(NamedTuple):
    """Ground truth per slot: typical UAV (n, 2), other UAVs (n, n_other, 2), jammer (n, 2)."""

    uav: F32
    other: F32
    jammer: F32


class NodeLayout(NamedTuple):
    """Episode layout of one slot: node positions (k, 2), remaining data (k,), goal (2,)."""

    xy: F32
    remaining: F32
    goal: F32


class World:
    """A batch of `n_envs` episode slots of the world simulator.

    A slot must be reset before its first step and after its episode ends
    (uj_world_step steps every slot); `step` refuses, before calling C, if any
    slot is not live, so a refused call never half-steps the batch.
    """

    def __init__(self, n_envs: int, config: WorldConfig | None = None,
                 scenario: str | Path = DEFAULT_SCENARIO, lib: str | Path | None = None,
                 onboard: str | None = None) -> None:
        self._handle: int | None = None
        self._dll = load_library(lib)
        self.scenario = Path(scenario)
        self.config = config if config is not None else WorldConfig.from_scenario(scenario, lib)
        if not 1 <= n_envs <= 65536:
            raise ValueError(f"n_envs must be in [1, 65536], got {n_envs}")
        c = self.config.to_c()
        handle = self._dll.uj_world_create(os.fsencode(str(scenario)), ctypes.byref(c), n_envs)
        if not handle:
            raise WorldError(_last_error(self._dll))
        self._handle = handle
        self.onboard = onboard or None
        if self.onboard is not None:  # decisions by libuavjam (uavjam_step) with a committed policy header
            if self._dll.uj_world_set_policy(handle, self.onboard.encode()) < 0:
                err = _last_error(self._dll)
                self._dll.uj_world_destroy(handle)
                self._handle = None
                raise WorldError(err)
        self.n_envs = int(self._dll.uj_world_n_envs(handle))
        self.obs_size = int(self._dll.uj_world_obs_size(handle))
        self.n_actions = int(self._dll.uj_world_n_actions(handle))
        self.n_other = int(self._dll.uj_world_n_other(handle))
        n = self.n_envs
        # Caller-owned buffers, allocated once.
        self._seeds = np.zeros(n, np.uint64)
        self._episodes = np.zeros(n, np.uint64)
        self._mask = np.zeros(n, np.uint8)
        self._obs = np.zeros((n, self.obs_size), np.float32)
        self._actions = np.zeros(n, np.int32)
        self._jvel = np.zeros((n, 2), np.float32)
        self._reward = np.zeros(n, np.float32)
        self._term = np.zeros(n, np.uint8)
        self._trunc = np.zeros(n, np.uint8)
        self._info = np.zeros(n, INFO_DTYPE)
        self._pilot = np.zeros(n, np.int32)
        self._oracle = np.zeros(n, np.int32)
        self._onboard = np.zeros(n, np.int32)
        self._onboard_q = np.zeros(n, np.float32)
        self._onboard_v = np.zeros(n, np.float32)
        self._uav_xy = np.zeros((n, 2), np.float32)
        self._other_xy = np.zeros((n, self.n_other, 2), np.float32)
        self._jam_xy = np.zeros((n, 2), np.float32)
        self._node_xy = np.zeros((MAX_NODES_BUFFER, 2), np.float32)
        self._node_rem = np.zeros(MAX_NODES_BUFFER, np.float32)
        self._goal = np.zeros(2, np.float32)
        self._live = np.zeros(n, np.bool_)
        # The UAV jammer agent (config.jammer_agent): its observation, actions, reward and episode.
        self.jammer_obs_size = self.jammer_n_actions = 0
        if self.config.jammer_agent:
            _bind_jammer(self._dll)
            self.jammer_obs_size = int(self._dll.uj_world_jammer_obs_size(handle))
            self.jammer_n_actions = int(self._dll.uj_world_jammer_n_actions(handle))
        self._jobs = np.zeros((n, max(self.jammer_obs_size, 1)), np.float32)
        self._jactions = np.zeros(n, np.int32)
        self._jreward = np.zeros(n, np.float32)
        self._jterm = np.zeros(n, np.uint8)
        self._jtrunc = np.zeros(n, np.uint8)
        self._jinfo = np.zeros(n, JAMMER_INFO_DTYPE)
        self._jonboard = np.zeros(n, np.int32)
        self._jonboard_q = np.zeros(n, np.float32)
        self._jonboard_v = np.zeros(n, np.float32)
        self._p = {k: v.ctypes.data for k, v in vars(self).items() if isinstance(v, np.ndarray)}
        if self.n_other == 0:  # a zero-size buffer may have a dangling address
            self._p["_other_xy"] = None

    # -- lifetime
    def close(self) -> None:
        """Destroy the C world (idempotent)."""
        if getattr(self, "_handle", None):
            self._dll.uj_world_destroy(self._handle)
            self._handle = None

    def __enter__(self) -> World:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        self.close()

    def _h(self) -> int:
        if not self._handle:
            raise WorldError("world is closed")
        return self._handle

    @property
    def live(self) -> Bool:
        """Slots whose episode is running (a copy)."""
        return self._live.copy()

    # -- episodes
    def reset(self, seeds: npt.ArrayLike, episodes: npt.ArrayLike,
              mask: npt.ArrayLike | None = None) -> F32:
        """Start episode episodes[i] of seeds[i] in every slot i with mask[i] (None: all).

        seeds and episodes broadcast to (n_envs,). Returns the observation
        buffer (n_envs, obs_size), a view: rows of masked slots hold their
        first observation, the others are unchanged.
        """
        h = self._h()
        self._seeds[:] = np.asarray(seeds, dtype=np.uint64)
        self._episodes[:] = np.asarray(episodes, dtype=np.uint64)
        if mask is None:
            p_mask = None
            sel: Bool | slice = slice(None)
        else:
            self._mask[:] = np.asarray(mask, dtype=np.bool_)
            p_mask = self._p["_mask"]
            sel = self._mask.astype(np.bool_)
        rc = self._dll.uj_world_reset(h, self._p["_seeds"], self._p["_episodes"], p_mask, self._p["_obs"])
        if rc < 0:  # some masked slots may have been reset: treat all of them as not live
            self._live[sel] = False
            raise WorldError(_last_error(self._dll))
        self._live[sel] = True
        return self._obs

    def step(self, actions: npt.ArrayLike, jammer_vel: npt.ArrayLike | None = None
             ) -> tuple[F32, F32, Bool, Bool, npt.NDArray[Any]]:
        """Step every slot. Returns (obs, reward, terminated, truncated, info), views.

        obs row i is the next observation, or the final one if slot i's episode
        ended; info is a structured array of uj_info_t (INFO_DTYPE), whose
        fields are the episode outcome where info["done"] is 1. jammer_vel
        (n_envs, 2) is the UAV jammer's velocity (UJ_JAMMER_UAV only).
        """
        h = self._h()
        if not self._live.all():
            dead = np.flatnonzero(~self._live)
            raise WorldError(f"step on slots whose episode ended or never started: {dead[:8].tolist()}"
                             f"{' ...' if dead.size > 8 else ''}; reset them first")
        a = np.asarray(actions)
        if a.shape != (self.n_envs,):
            raise ValueError(f"actions must have shape ({self.n_envs},), got {a.shape}")
        if a.size and (a.min() < 0 or a.max() >= self.n_actions):
            raise ValueError(f"actions must be in [0, {self.n_actions}), got [{a.min()}, {a.max()}]")
        self._actions[:] = a
        p_jv = None
        if jammer_vel is not None:
            self._jvel[:] = np.asarray(jammer_vel, dtype=np.float32).reshape(self.n_envs, 2)
            p_jv = self._p["_jvel"]
        p = self._p
        rc = self._dll.uj_world_step(h, p["_actions"], p_jv, p["_obs"], p["_reward"], p["_term"],
                                     p["_trunc"], p["_info"])
        if rc < 0:  # state of the batch unknown: no slot may be stepped again before a reset
            self._live[:] = False
            raise WorldError(_last_error(self._dll))
        self._live &= self._info["done"] == 0
        return self._obs, self._reward, self._term.view(np.bool_), self._trunc.view(np.bool_), self._info

    # -- the UAV jammer agent (config.jammer_agent)
    def _need_jammer(self) -> None:
        if not self.config.jammer_agent:
            raise WorldError("this world has no jammer agent: WorldConfig(jammer='uav', jammer_agent=True)")

    def jammer_obs(self) -> F32:
        """The jammer agent's current observation per slot, (n_envs, jammer_obs_size), a view."""
        self._need_jammer()
        _check(self._dll, self._dll.uj_world_jammer_obs(self._h(), self._p["_jobs"]))
        return self._jobs

    def set_jammer_policy(self, name: str | None) -> None:
        """The jammer's own policy from the next reset on: a committed header by name (None: outside decisions)."""
        self._need_jammer()
        _check(self._dll, self._dll.uj_world_set_jammer_policy(self._h(), (name or "").encode()))

    def set_jammer_policy_blob(self, blob: bytes | Path | None) -> None:
        """The jammer's own policy from a policy blob (its bytes, or a .ujpb path; None: outside decisions)."""
        self._need_jammer()
        data = Path(blob).read_bytes() if isinstance(blob, (str, Path)) else (blob or b"")
        _check(self._dll, self._dll.uj_world_set_jammer_policy_blob(self._h(), data or None, len(data)))

    def jammer_onboard_actions(self) -> I32:
        """The jammer's onboard decision per slot (libuavjam's forward pass on its observation). A view."""
        _check(self._dll, self._dll.uj_world_jammer_onboard_actions(self._h(), self._p["_jonboard"]))
        return self._jonboard

    def jammer_pursuer_actions(self) -> I32:
        """The scripted pursuer's jammer action per slot (a baseline jammer; fresh array)."""
        self._need_jammer()
        out = np.zeros(self.n_envs, np.int32)
        _check(self._dll, self._dll.uj_world_jammer_pursuer_actions(self._h(), out.ctypes.data))
        return out

    def jammer_onboard_q(self) -> tuple[F32, F32]:
        """Q of the jammer's onboard action and V per slot (views)."""
        _check(self._dll, self._dll.uj_world_jammer_onboard_q(self._h(), self._p["_jonboard_q"], self._p["_jonboard_v"]))
        return self._jonboard_q, self._jonboard_v

    def step_jammer(self, actions: npt.ArrayLike | None, jammer_actions: npt.ArrayLike | None
                    ) -> tuple[F32, F32, Bool, Bool, npt.NDArray[Any], F32, F32, Bool, Bool, npt.NDArray[Any]]:
        """Step every slot with the typical UAV's actions (None: its onboard policy) and the jammer's
        (None: the jammer's own policy, set_jammer_policy / set_jammer_policy_blob).

        Returns (obs, reward, terminated, truncated, info, jammer_obs, jammer_reward,
        jammer_terminated, jammer_truncated, jammer_info), views; jammer_info is a structured
        array of uj_jammer_info_t (JAMMER_INFO_DTYPE). The jammer's episode ends with the slot's.
        """
        self._need_jammer()
        h = self._h()
        if not self._live.all():
            dead = np.flatnonzero(~self._live)
            raise WorldError(f"step on slots whose episode ended or never started: {dead[:8].tolist()}; reset them first")
        p = self._p
        p_a = None
        if actions is not None:
            a = np.asarray(actions)
            if a.shape != (self.n_envs,) or (a.size and (a.min() < 0 or a.max() >= self.n_actions)):
                raise ValueError(f"actions must have shape ({self.n_envs},) and lie in [0, {self.n_actions})")
            self._actions[:] = a
            p_a = p["_actions"]
        elif self.onboard is None:
            raise WorldError("actions=None needs an onboard policy (World(onboard=name))")
        p_ja = None
        if jammer_actions is not None:
            ja = np.asarray(jammer_actions)
            if ja.shape != (self.n_envs,) or (ja.size and (ja.min() < 0 or ja.max() >= self.jammer_n_actions)):
                raise ValueError(f"jammer_actions must have shape ({self.n_envs},) and lie in [0, {self.jammer_n_actions})")
            self._jactions[:] = ja
            p_ja = p["_jactions"]
        rc = self._dll.uj_world_step_jammer(h, p_a, p_ja, p["_obs"], p["_reward"], p["_term"], p["_trunc"],
                                            p["_info"], p["_jobs"], p["_jreward"], p["_jterm"], p["_jtrunc"],
                                            p["_jinfo"])
        if rc < 0:
            self._live[:] = False
            raise WorldError(_last_error(self._dll))
        self._live &= self._info["done"] == 0
        return (self._obs, self._reward, self._term.view(np.bool_), self._trunc.view(np.bool_), self._info,
                self._jobs, self._jreward, self._jterm.view(np.bool_), self._jtrunc.view(np.bool_), self._jinfo)

    # -- helpers for baselines and plots
    def pilot_actions(self) -> I32:
        """The scripted pilot's action per slot (a view)."""
        _check(self._dll, self._dll.uj_world_pilot_actions(self._h(), self._p["_pilot"]))
        return self._pilot

    def oracle_actions(self, mode: str | int = "collect-all") -> I32:
        """The full-knowledge oracle planner's action per slot (a view); mode 'collect-all' or 'on-time'
        (or UJ_ORACLE_* as an int). Call once per step, before step()."""
        m = ORACLE_MODES[mode] if isinstance(mode, str) else int(mode)
        if not hasattr(self._dll, "uj_world_oracle_actions"):
            raise WorldError("this libujworld.so has no uj_world_oracle_actions: rebuild it")
        _check(self._dll, self._dll.uj_world_oracle_actions(self._h(), m, self._p["_oracle"]))
        return self._oracle

    def onboard_actions(self) -> I32:
        """The onboard decision per slot (uavjam_step in each slot's context; needs `onboard`). A view."""
        _check(self._dll, self._dll.uj_world_onboard_actions(self._h(), self._p["_onboard"]))
        return self._onboard

    def onboard_q(self) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float32]]:
        """Q of the onboard action and V per slot, as libuavjam reports them (views)."""
        _check(self._dll, self._dll.uj_world_onboard_q(self._h(), self._p["_onboard_q"], self._p["_onboard_v"]))
        return self._onboard_q, self._onboard_v

    def positions(self) -> Positions:
        """Ground-truth positions per slot (views, overwritten by the next call)."""
        p = self._p
        _check(self._dll, self._dll.uj_world_positions(self._h(), p["_uav_xy"], p["_other_xy"], p["_jam_xy"]))
        return Positions(self._uav_xy, self._other_xy, self._jam_xy)

    def nodes(self, slot: int) -> NodeLayout:
        """Node positions, remaining data and goal of `slot`'s episode (fresh arrays)."""
        if not 0 <= slot < self.n_envs:
            raise IndexError(f"slot {slot} out of range [0, {self.n_envs})")
        p = self._p
        k = _check(self._dll, self._dll.uj_world_nodes(self._h(), slot, p["_node_xy"], p["_node_rem"], p["_goal"]))
        return NodeLayout(self._node_xy[:k].copy(), self._node_rem[:k].copy(), self._goal.copy())

    def __repr__(self) -> str:
        return (f"World(n_envs={self.n_envs}, obs_size={self.obs_size}, n_actions={self.n_actions}, "
                f"jammer={self.config.jammer.value}, scenario={self.scenario})")
