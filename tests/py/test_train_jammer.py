"""The intelligent jammer's trainer (uavjam_rl.train_jammer) and the export of its policy.

A smoke training (a few thousand env steps, a small net) writes every artefact and is reproducible for a
seed; bad input is refused with a message naming it; the deadlines follow the frozen UAV policy. The
smoke-trained jammer is exported (uavjam_rl.export: calibration on jammer observations, the C header
and its blob) and flown inside the world by libuavjam's forward pass (World.set_jammer_policy_blob): its
greedy decisions are the PyTorch net's on >= 99% of the jammer states."""
from __future__ import annotations

import csv
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import torch

from uavjam_rl import export, train_jammer
from uavjam_rl.d3qn import QNetwork, greedy_actions
from uavjam_rl.evaluate import load_policy
from uavjam_rl.provenance import sha256_file
from uavjam_rl.scenario import load_scenario
from uavjam_rl.world import DEFAULT_SCENARIO, REPO_ROOT, World, WorldConfig

SMOKE = ["--total-steps", "3000", "--n-envs", "8", "--batch-size", "64",
         "--learning-starts", "500", "--log-every", "500", "--eval-every", "1500", "--eval-episodes", "8",
         "--seed", "3", "--no-progress"]
ARTEFACTS = ("progress.csv", "validation.csv", "curves.png", "policy.pt", "policy_best.pt", "provenance.json")


SMALL = ("--hidden", "32", "16")  # the reproducibility runs: a small net, about 3 s each


def _train(out: Path, *extra: str) -> Path:
    assert train_jammer.main([*SMOKE, *extra, "--out", str(out)]) == 0
    return out


def _validation(out: Path) -> list[dict[str, str]]:
    with open(out / "validation.csv", newline="") as f:
        return [{k: v for k, v in r.items() if k != "wall_s"} for r in csv.DictReader(f)]


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The paper's jammer net (256, 128), 3000 env steps (about 6 s)."""
    return _train(tmp_path_factory.mktemp("jammer_run") / "run")


def test_smoke_training_writes_every_artefact(run: Path) -> None:
    for name in ARTEFACTS:
        assert (run / name).is_file() and (run / name).stat().st_size > 0, name
    rec = json.loads((run / "provenance.json").read_text())
    assert rec["seeds"] == {**rec["seeds"], "train_world_seed": 1_000_003, "valid_world_seed": 2_000_003}
    assert rec["scenario"]["sha256"] == sha256_file(DEFAULT_SCENARIO)
    uav = rec["frozen_uav"]
    assert uav["name"] == "none_d100" and uav["deadline_s"] == 100.0
    assert uav["header_sha256"] == sha256_file(REPO_ROOT / "libuavjam" / "policies" / "none_d100.h")
    assert len(uav["policy_sha256"]) == 64
    assert rec["world_config"]["deadline_s"] == 100.0 and rec["world_config"]["jammer_deadline_s"] == 150.0
    assert rec["world_config"]["jammer_agent"] and rec["feature_layout"]["name"] == "jammer"
    assert rec["feature_layout"]["hash"] == "0x7dec7b62" and rec["network"]["hidden"] == [256, 128]
    assert rec["env_steps"] == 3000 and rec["updates"] > 0 and rec["wall_s"] > 0
    assert rec["policy_best"]["sha256"] == sha256_file(run / "policy_best.pt")
    rows = _validation(run)
    assert [int(r["env_steps"]) for r in rows] == [1504, 3000]
    best = max(float(r["jammer_return"]) for r in rows)
    assert rec["policy_best"]["jammer_return"] == pytest.approx(best, abs=1e-4)
    for r in rows:  # the typical UAV's SR and DR under the attack, and the jammer's return
        assert 0.0 <= float(r["uav_sr"]) <= 1.0 and r["jammer_return"] != ""
    net, _ = load_policy(run / "policy.pt")
    assert (net.obs_size, net.n_actions, net.hidden, net.dueling) == (164, 37, (256, 128), True)


def test_training_is_reproducible_for_a_seed(tmp_path: Path) -> None:
    first, again = _train(tmp_path / "first", *SMALL), _train(tmp_path / "again", *SMALL)
    assert _validation(again) == _validation(first)
    assert json.loads((first / "provenance.json").read_text())["network"]["hidden"] == [32, 16]
    a = torch.load(first / "policy.pt", weights_only=True)
    b = torch.load(again / "policy.pt", weights_only=True)
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


@pytest.mark.parametrize("argv, message", [
    (["--uav-policy", "no_such_policy"], "no committed policy header libuavjam/policies/no_such_policy.h"),
    (["--power", "0"], "--power must be a positive"),
    (["--power=-1e-4"], "--power must be a positive"),
    (["--deadline=-5"], "--deadline must be a positive"),
    (["--hidden", "0"], "--hidden sizes must be positive"),
])
def test_bad_input_is_refused_with_a_clear_error(argv: list[str], message: str,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as e:
        train_jammer.parse_args(argv)
    assert e.value.code == 2 and message in capsys.readouterr().err


def test_the_deadlines_follow_the_frozen_policy() -> None:
    a, uav = train_jammer.parse_args([])
    assert uav.name == "none_d100" and (a.deadline, a.jammer_deadline) == (100.0, 150.0)
    assert Path(a.scenario) == DEFAULT_SCENARIO  # none_d100's version 1 scenario has no uav_jammer block
    assert a.power == pytest.approx(load_scenario().jammers.uav_jammer_powers_w[0])
    p, _ = train_jammer.parse_args(["--uav-policy", "pilot", "--power", "1e-4"])
    assert (p.deadline, p.jammer_deadline, p.power) == (200.0, 300.0, 1e-4)  # the scenario's 200 s
    r, _ = train_jammer.parse_args(["--recipe", "jammer", "--total-steps", "5"])
    assert r.total_steps == 5 and r.n_step == train_jammer.RECIPES["jammer"].values["n_step"]


@pytest.mark.skipif(shutil.which("gcc") is None and shutil.which("cc") is None, reason="needs a C compiler")
def test_exported_blob_flies_the_trained_jammer_in_the_world(run: Path, tmp_path: Path) -> None:
    if not (REPO_ROOT / "build" / "release" / "libuavjam.a").is_file():
        pytest.skip("needs build/release/libuavjam.a (make)")
    header, blob, ag = tmp_path / "j_test.h", tmp_path / "j_test.ujpb", tmp_path / "agreement.json"
    assert export.main(["--policy", str(run / "policy_best.pt"), "--name", "j_test", "--out", str(header),
                        "--blob", str(blob), "--calib-episodes", "16", "--agreement", "1500",
                        "--agreement-json", str(ag)]) == 0
    text = header.read_text()
    assert "feature layout: jammer (hash 0x7dec7b62, size 164)" in text and "jammer states" in text
    assert json.loads(ag.read_text())["agree"] >= 0.99  # int reference vs float on jammer rollout states
    net, meta = load_policy(run / "policy_best.pt")
    assert isinstance(net, QNetwork) and meta is not None
    n = 32
    world = World(n, WorldConfig(**meta["world_config"]), onboard="none_d100")
    world.set_jammer_policy_blob(blob)
    world.reset(1000, np.arange(n))
    same = total = 0
    while world.live.all():
        c_actions = world.jammer_onboard_actions().copy()
        same += int((c_actions == greedy_actions(net, world.jammer_obs())).sum())
        total += n
        world.step_jammer(None, None)  # both aircraft fly their C decisions
    world.close()
    assert total >= 40 * n and same / total >= 0.99, (same, total)
