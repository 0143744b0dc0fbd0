"""The typed scenario view (uavjam_rl.scenario) over the world's loader (capi.h uj_scenario_load).

Every field of every committed scenario file is checked against the JSON text; broken files are
refused with the loader's message naming the field; no Python module reads a scenario file itself.
"""
from __future__ import annotations

import ctypes
import json
import re
from pathlib import Path
from typing import Any, Iterator

import numpy as np
import pytest

from uavjam_rl import provenance as prov
from uavjam_rl.scenario import Scenario, ScenarioError, load_scenario
from uavjam_rl.world import DEFAULT_SCENARIO, REPO_ROOT, UjScenario, WorldConfig, load_library, scenario_struct

SCENARIOS = sorted((REPO_ROOT / "firmware_sim" / "world").glob("scenario_*.json"))
TEXT_ONLY = {"notes", "changes"}          # free text of the file, not read by the world
RENAME = {"min": "lo", "max": "hi", "scenario": "name"}  # file key -> view attribute


def _leaves(doc: Any, path: tuple[Any, ...] = ()) -> Iterator[tuple[tuple[Any, ...], Any]]:
    if isinstance(doc, dict):
        for k, v in doc.items():
            if k not in TEXT_ONLY:
                yield from _leaves(v, path + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from _leaves(v, path + (i,))
    else:
        yield path, doc


def _view(scn: Scenario, path: tuple[Any, ...]) -> Any:
    cur: Any = scn
    for k in path:
        cur = cur[k] if isinstance(k, int) else getattr(cur, RENAME.get(k, k))
    return cur


def test_the_committed_scenarios_are_there() -> None:
    assert DEFAULT_SCENARIO in SCENARIOS and len(SCENARIOS) >= 3


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.name)
def test_every_field_as_in_the_file(path: Path) -> None:
    """Each value of the file (walked generically, so a field the view lacks fails) is in the view."""
    doc = json.loads(path.read_text())
    scn = load_scenario(path)
    n = 0
    for where, want in _leaves(doc):
        got = _view(scn, where)
        assert got == want, (where, got, want)  # the file's value exactly (numbers as parsed, doubles)
        assert type(got) is type(want) or isinstance(got, float) and isinstance(want, int), where
        n += 1
    assert n > 70
    assert scn.fnv1a32 == prov.fnv1a32(path.read_bytes())
    assert scn.path == path


def test_numbers_are_the_files_not_float32() -> None:
    """0.01 is 0.01 and 10^-1.6 W is the file's 0.025118864, not a float32 rounding of them."""
    scn = load_scenario()
    assert scn.channel.node_power_w == 0.01 and scn.channel.noise_w == 1e-6
    assert scn.jammers.periodic[0].power_w == 0.0004 and scn.channel.sinr_threshold_train_hst == 3.9
    assert scn.time.horizon_s == 300.0  # 1.5 x the 200 s deadline of version 2
    p16 = load_scenario(DEFAULT_SCENARIO.parent / "scenario_node_power_p16.json")
    assert p16.channel.node_power_w == 0.025118864 != float(np.float32(0.025118864))


def test_world_defaults_agree_with_the_view() -> None:
    """uj_config_default and the view read the same file with the same loader."""
    scn, cfg = load_scenario(), WorldConfig.from_scenario(DEFAULT_SCENARIO)
    assert np.float32(cfg.deadline_s) == np.float32(scn.time.deadline_s)
    assert np.float32(cfg.sinr_threshold) == np.float32(scn.channel.sinr_threshold)
    assert np.float32(cfg.vj_power_w) == np.float32(scn.jammers.virtual_jammer.power_w)
    assert np.float32(cfg.jammer_power_w) == np.float32(scn.jammers.ground_continuous_power_w)


def test_binding_layout_matches_the_library() -> None:
    scenario_struct()  # binds the scenario calls, checking the struct size
    dll = load_library()
    assert dll.uj_scenario_size() == ctypes.sizeof(UjScenario) and dll.uj_scenario_size.restype is ctypes.c_uint32


def test_views_are_frozen() -> None:
    scn = load_scenario()
    with pytest.raises(AttributeError):
        scn.channel.noise_w = 1.0  # type: ignore[misc]


def _edit(tmp_path: Path, fn: Any) -> Path:
    doc = json.loads(DEFAULT_SCENARIO.read_text())
    fn(doc)
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(doc))
    return p


def _drop(dotted: str) -> Any:
    def fn(doc: dict[str, Any]) -> None:
        *parents, last = dotted.split(".")
        cur = doc
        for k in parents:
            cur = cur[k]
        del cur[last]
    return fn


@pytest.mark.parametrize("field", ["channel.noise_w", "nodes.min_separation_m", "jammers.periodic",
                                   "jammers.ground_positions_test_m", "jammers.uav_jammer_powers_w",
                                   "typical_uav.goal_area_m", "no_fly_zones_m", "time.deadline_s",
                                   "reward.goal_on_time_only"])
def test_missing_field_is_named(tmp_path: Path, field: str) -> None:
    with pytest.raises(ScenarioError, match=f"missing field '{re.escape(field)}'"):
        load_scenario(_edit(tmp_path, _drop(field)))


BROKEN = {
    "noise as text": (lambda d: d["channel"].__setitem__("noise_w", "1e-6"), r"'channel\.noise_w' is not a number"),
    "periodic power missing": (lambda d: d["jammers"]["periodic"][1].pop("power_w"),
                               r"missing field 'jammers\.periodic\[1\]\.power_w'"),
    "on-time above a minute": (lambda d: d["jammers"]["periodic"][0].__setitem__("on_s_per_min", 61.0),
                               r"'jammers\.periodic\[0\]\.on_s_per_min' = 61 outside"),
    "test position outside the area": (lambda d: d["jammers"]["ground_positions_test_m"][2].__setitem__(0, 70.0),
                                       r"'jammers\.ground_positions_test_m\[2\]' = \(70, 30\) outside area_m"),
    "test position not a pair": (lambda d: d["jammers"]["ground_positions_test_m"].__setitem__(1, [1.0]),
                                 r"'jammers\.ground_positions_test_m\[1\]' is not a pair"),
    "too many test positions": (lambda d: d["jammers"].__setitem__("ground_positions_test_m", [[0.0, 0.0]] * 9),
                                r"'jammers\.ground_positions_test_m' has 9 entries, at most 8"),
    "too many no-fly zones": (lambda d: d.__setitem__("no_fly_zones_m", d["no_fly_zones_m"] * 3),
                              r"'no_fly_zones_m' has 6 entries, at most 4"),
    "negative UAV jammer power": (lambda d: d["jammers"]["uav_jammer_powers_w"].__setitem__(1, -1.0),
                                  r"'jammers\.uav_jammer_powers_w\[1\]' = -1 outside"),
    "deadline out of range": (lambda d: d["time"].__setitem__("deadline_s", 0.0), r"'time\.deadline_s' = 0 outside"),
    "long name": (lambda d: d.__setitem__("scenario", "x" * 64), r"'scenario' is longer than 63"),
    "flag as number": (lambda d: d["reward"].__setitem__("goal_on_time_only", 1),
                       r"'reward\.goal_on_time_only' is not true/false"),
}


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_broken_file_is_refused_naming_the_field(tmp_path: Path, case: str) -> None:
    edit, msg = BROKEN[case]
    p = _edit(tmp_path, edit)
    with pytest.raises(ScenarioError, match=msg) as e:
        load_scenario(p)
    assert str(p) in str(e.value)


def test_unreadable_file(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match="cannot open file"):
        load_scenario(tmp_path / "none.json")
    (tmp_path / "t.json").write_text("{")
    with pytest.raises(ScenarioError, match="not valid JSON"):
        load_scenario(tmp_path / "t.json")


# A module that parses a scenario file itself, or types in one of its facts again.
READS_JSON = re.compile(r"json\.loads?\(.*(?:scenario|SCENARIO)")
TYPED_IN = {
    "test jammer positions": re.compile(r"\(-20\.0, -10\.0\)|\(-20\.0, 30\.0\)"),
    "periodic jammer powers": re.compile(r"1e-3 / 2\.5\b|\b4e-4\b|\b5e-4\b"),
    "the 100 s deadline": re.compile(r"deadline(?:_s)?\s*[=:]\s*(?:float\s*=\s*)?100(?:\.0)?\b"),
}
OWN = ["training/uavjam_rl/train.py", "training/uavjam_rl/qat.py", "training/uavjam_rl/world.py",
       "training/uavjam_rl/scenario.py", "tools/bench/numpy_baseline.py", "tools/paper/region_map.py",
       "tools/paper/draw_episode.py"]


# The one reader that may not need the C library: the Gymnasium hook registers the env at interpreter
# start-up, before libujworld.so may be built, and reads only the time block for max_episode_steps.
MAY_PARSE = {"training/uavjam_rl/registration.py"}


@pytest.mark.parametrize("rel", sorted(str(p.relative_to(REPO_ROOT)) for d in ("training/uavjam_rl", "tools")
                                       for p in (REPO_ROOT / d).rglob("*.py")))
def test_no_module_parses_a_scenario_file(rel: str) -> None:
    text = (REPO_ROOT / rel).read_text()
    if rel in MAY_PARSE:
        return
    assert not READS_JSON.search(text), f"{rel} parses a scenario file: use uavjam_rl.scenario.load_scenario"


def test_the_guard_sees_a_parse() -> None:
    assert READS_JSON.search("    doc = json.loads(Path(DEFAULT_SCENARIO).read_text())")
    assert READS_JSON.search("sc = json.loads(Path(scenario).read_text())")
    assert not READS_JSON.search("meta = json.loads(pj.read_text())")


@pytest.mark.parametrize("rel", OWN)
def test_no_scenario_fact_typed_in(rel: str) -> None:
    text = (REPO_ROOT / rel).read_text()
    for what, rx in TYPED_IN.items():
        m = rx.search(text)
        assert m is None, f"{rel} types in {what} ({m.group(0)!r}): read it from the scenario"


def test_the_v1_scenario_is_found_by_the_v1_policies_hash() -> None:
    """The v1 policies recorded scenario_default.json's sha256 at version 1; scenario_v1_d100.json is those
    bytes, so policy_scenario() finds it, and it differs from today's default in the deadline and the goal rule
    only (besides its version)."""
    from uavjam_rl.scenario import V1_SCENARIO, committed_scenario, policy_scenario
    meta = json.loads((REPO_ROOT / "training/policies/none_d100/provenance.json").read_text())
    assert policy_scenario(meta) == V1_SCENARIO
    assert committed_scenario(prov.sha256_file(DEFAULT_SCENARIO)) == DEFAULT_SCENARIO
    with pytest.raises(LookupError):
        committed_scenario("0" * 64)
    v1, v2 = load_scenario(V1_SCENARIO), load_scenario()
    assert (v1.time.deadline_s, v2.time.deadline_s) == (100.0, 200.0)
    assert (v1.reward.goal_on_time_only, v2.reward.goal_on_time_only) == (True, False)
    assert v1.channel == v2.channel and v1.nodes == v2.nodes and v1.jammers == v2.jammers
