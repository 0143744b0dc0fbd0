"""The intermittent virtual jammer (training only): its on-time, phase and power come from their own stream,
so the edge cases reduce exactly to the continuous VJ and to no VJ, and everything else of an episode stays."""
from __future__ import annotations

import dataclasses

import numpy as np
import numpy.typing as npt
import pytest

from uavjam_rl.world import World, WorldConfig, WorldError

N = 24
SEED = 4242


def _fly(config: WorldConfig, pilot: str = "pilot") -> npt.NDArray[np.void]:
    """The world's scripted pilot (or its oracle, "collect-all") over N episodes of SEED; the uj_info_t row of each
    episode's end."""
    rows: list[npt.NDArray[np.void] | None] = [None] * N
    with World(N, config) as w:
        w.reset(SEED, np.arange(N))
        live = np.ones(N, bool)
        while live.any():
            acts = w.pilot_actions() if pilot == "pilot" else w.oracle_actions(pilot)
            _, _, _, _, info = w.step(acts.copy())
            for i in np.flatnonzero(live & (info["done"] == 1)):
                rows[i] = info[i].copy()
            live &= info["done"] == 0
            if live.any() and not live.all():  # ended slots are reset so the batch can step; ignored
                w.reset(SEED, np.arange(N) + 10_000, mask=~live)
    return np.array(rows)


def _key(rows: npt.NDArray[np.void]) -> list[tuple[float, float, int, int]]:
    return [(float(r["ret"]), float(r["collected"]), int(r["steps"]), int(r["on_time"])) for r in rows]


@pytest.fixture(scope="module")
def vj() -> WorldConfig:
    return WorldConfig.from_scenario(vj_enabled=True)


def test_default_config_is_the_continuous_paper_vj(vj: WorldConfig) -> None:
    assert not vj.vj_intermittent
    assert vj.vj_on_min_s == vj.vj_on_max_s == 60.0
    assert not vj.vj_equal_energy


def test_always_on_fixed_power_is_the_continuous_vj(vj: WorldConfig) -> None:
    same = dataclasses.replace(vj, vj_intermittent=True, vj_on_min_s=60.0, vj_on_max_s=60.0, vj_equal_energy=True)
    assert _key(_fly(same)) == _key(_fly(vj))


def test_never_on_is_no_vj(vj: WorldConfig) -> None:
    never = dataclasses.replace(vj, vj_intermittent=True, vj_on_min_s=0.0, vj_on_max_s=0.0)
    none = dataclasses.replace(vj, vj_enabled=False)
    assert _key(_fly(never)) == _key(_fly(none))


def test_intermittent_lies_between_none_and_continuous(vj: WorldConfig) -> None:
    none = _fly(dataclasses.replace(vj, vj_enabled=False))
    cont = _fly(vj)
    half = _fly(dataclasses.replace(vj, vj_intermittent=True, vj_on_min_s=30.0, vj_on_max_s=30.0))
    assert _key(half) != _key(cont) and _key(half) != _key(none)
    steps = lambda r: float(np.mean(r["steps"]))  # noqa: E731  (the pilot hovers while a node is jammed)
    assert steps(none) <= steps(half) <= steps(cont)
    assert all(int(a["seed"]) == int(b["seed"]) and float(a["total"]) == float(b["total"])
               for a, b in zip(half, cont))  # same episodes: same nodes, same data


def test_equal_energy_jams_harder_while_on(vj: WorldConfig) -> None:
    """At 30 s a minute, the equal-energy VJ transmits at twice the power: the pilot, which hovers over a node
    until it is silent, needs longer than at the continuous VJ's power."""
    half = dict(vj_intermittent=True, vj_on_min_s=30.0, vj_on_max_s=30.0)
    plain = _fly(dataclasses.replace(vj, **half))
    strong = _fly(dataclasses.replace(vj, **half, vj_equal_energy=True))
    assert float(np.mean(strong["steps"])) > float(np.mean(plain["steps"]))


def test_the_oracle_waits_for_an_intermittent_vj(vj: WorldConfig) -> None:
    """The oracle plans with the VJ's on-time and phase, as with a periodic jammer: where a node near the VJ has no
    reliable position while it is on (twice the power, 30 s a minute), it still collects everything."""
    world = dataclasses.replace(vj, vj_intermittent=True, vj_on_min_s=30.0, vj_on_max_s=30.0, vj_equal_energy=True)
    rows = _fly(world, "collect-all")
    assert float(np.sum(rows["collected"]) / np.sum(rows["total"])) > 0.995
    assert float(np.mean(rows["arrived"])) == 1.0
@pytest.mark.parametrize("lo,hi,equal", [(-1.0, 60.0, False), (40.0, 30.0, False), (0.0, 61.0, False),
                                         (0.0, 60.0, True)])
def test_bad_intermittent_settings_are_refused(vj: WorldConfig, lo: float, hi: float, equal: bool) -> None:
    bad = dataclasses.replace(vj, vj_intermittent=True, vj_on_min_s=lo, vj_on_max_s=hi, vj_equal_energy=equal)
    with pytest.raises((WorldError, RuntimeError), match="intermittent virtual jammer"):
        World(2, bad)
