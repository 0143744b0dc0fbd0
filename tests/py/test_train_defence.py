"""The typical UAV's defence against the intelligent UAV jammer (pi^Vd; uavjam_rl.train --defence ijdef --uav-jammer).

A tiny jammer is trained (uavjam_rl.train_jammer, a (32, 16) net, 3000 env steps) and exported to a policy blob
(uavjam_rl.export --blob); the typical UAV is then smoke-trained against it, frozen inside the world. Checked:
the artefacts, the ijdef layout (174 features) and the frozen jammer in provenance (blob sha256, power, deadlines,
sensing assumption), that the jammer really flies (it moves, its validation columns, the sensing assumption
reaches the features, the UAV's outcomes differ from a world without it), evaluation against it (a pi^Vd and an
undefended policy, Table VIII), and that bad input is refused with a message naming it."""
from __future__ import annotations

import csv
import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from uavjam_rl import defence as dfn
from uavjam_rl import evaluate as ev
from uavjam_rl import export, train, train_jammer
from uavjam_rl.evaluate import load_policy, run_episodes
from uavjam_rl.provenance import sha256_file
from uavjam_rl.scenario import load_scenario
from uavjam_rl.world import REPO_ROOT, WorldConfig

BASE_FEATURES, IJDEF_FEATURES = 149, 174
JAMMER_SMOKE = ["--total-steps", "3000", "--n-envs", "8", "--batch-size", "64", "--learning-starts", "500",
                "--log-every", "1500", "--eval-every", "0", "--eval-episodes", "8", "--seed", "5", "--hidden", "32", "16",
                "--no-progress"]
DEFENCE_SMOKE = ["--total-steps", "1024", "--n-envs", "16", "--learning-starts", "256", "--batch-size", "32",
                 "--hidden", "32", "32", "--log-every", "512", "--eval-every", "512", "--eval-episodes", "16",
                 "--checkpoint-every", "0", "--seed", "3", "--no-progress"]
ARTEFACTS = ("progress.csv", "validation.csv", "curves.png", "policy.pt", "policy_best.pt", "provenance.json")


@pytest.fixture(scope="module")
def blob(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A smoke-trained jammer's blob, beside its training provenance.json (about 12 s)."""
    if shutil.which("gcc") is None and shutil.which("cc") is None:
        pytest.skip("needs a C compiler (export --blob)")
    if not (REPO_ROOT / "build" / "release" / "libuavjam.a").is_file():
        pytest.skip("needs build/release/libuavjam.a (make)")
    run = tmp_path_factory.mktemp("defence_jammer") / "j"
    assert train_jammer.main([*JAMMER_SMOKE, "--out", str(run)]) == 0
    out = run / "jtest.ujpb"
    assert export.main(["--policy", str(run / "policy_best.pt"), "--name", "jtest", "--out", str(run / "jtest.h"),
                        "--blob", str(out), "--calib-episodes", "4", "--calib-states", "500"]) == 0
    return out


@pytest.fixture(scope="module")
def vd_run(blob: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """pi^Vd against the tiny jammer, 1024 env steps (about 8 s)."""
    out = tmp_path_factory.mktemp("defence_run") / "vd"
    assert train.main([*DEFENCE_SMOKE, "--defence", "ijdef", "--uav-jammer", str(blob), "--out", str(out)]) == 0
    return out


def _validation(out: Path) -> list[dict[str, str]]:
    with open(out / "validation.csv", newline="") as f:
        return list(csv.DictReader(f))


def test_defence_run_writes_artefacts_and_records_the_frozen_jammer(vd_run: Path, blob: Path) -> None:
    for name in ARTEFACTS:
        assert (vd_run / name).is_file() and (vd_run / name).stat().st_size > 0, name
    rec = json.loads((vd_run / "provenance.json").read_text())
    assert rec["feature_layout"]["name"] == "ijdef" and rec["feature_layout"]["size"] == IJDEF_FEATURES
    assert rec["obs_size"] == IJDEF_FEATURES and rec["args"]["defence"] == "ijdef"
    jam_meta = json.loads((blob.parent / "provenance.json").read_text())
    power = jam_meta["world_config"]["jammer_power_w"]
    jdl = jam_meta["world_config"]["jammer_deadline_s"]
    assert jdl == 150.0  # the smoke jammer attacked none_d100 (100 s): its own deadline is the 150 s horizon
    fj = rec["frozen_jammer"]
    assert fj["kind"] == "blob" and fj["sha256"] == sha256_file(blob) and Path(fj["blob"]).name == blob.name
    assert fj["provenance_sha256"] == sha256_file(blob.parent / "provenance.json")
    assert fj["power_w"] == pytest.approx(power) and fj["trained"]["target"] == "none_d100"
    assert (fj["layout"], fj["always_sensed"], fj["assumption"]) == ("ijdef", False, 2)
    assert fj["jammer_deadline_s"] == jdl and fj["uav_deadline_s"] == jdl  # the loosened deadline
    rw = load_scenario().reward
    assert fj["jammer_reward"] == {"on": True, "alpha7_jammer": rw.alpha7_jammer, "jammer_buffer_m": rw.jammer_buffer_m}
    wc = rec["world_config"]
    assert wc["jammer"] == "uav" and wc["jammer_agent"] and wc["jammer_reward"] and not wc["jammer_always_sensed"]
    assert wc["layout"] == "ijdef" and wc["deadline_s"] == jdl and wc["jammer_deadline_s"] == jdl
    assert wc["jammer_power_w"] == pytest.approx(power)
    net, _ = load_policy(vd_run / "policy.pt")
    assert (net.obs_size, net.n_actions) == (IJDEF_FEATURES, 37)


def test_validation_flies_the_same_frozen_jammer(vd_run: Path) -> None:
    rows = _validation(vd_run)
    assert [int(r["env_steps"]) for r in rows] == [512, 1024, 1024]
    for r in rows:  # the jammer's columns: it flew every validation episode
        d = float(r["jammer_min_dist_m"])
        assert math.isfinite(d) and 0.0 <= d < 150.0
        assert 0.0 <= float(r["jammer_landed"]) <= 1.0 and r["jammer_sinr_return"] != ""


def test_the_jammer_moves_and_the_sensing_assumption_reaches_the_features(blob: Path) -> None:
    jam = dfn.resolve_jammer(str(blob))
    s = dfn.resolve_settings(jam)
    starts = {}
    for always in (False, True):
        env = dfn.DefenceVectorEnv(4, dfn.defence_config(s, always_sensed=always), jam)
        obs, _ = env.reset(seed=1000)
        assert obs.shape == (4, IJDEF_FEATURES)
        block = obs[:, BASE_FEATURES:]  # the jammer block: (present, position, distance, observed) x 5
        starts[always] = np.abs(block).sum()
        p0 = env.world.positions().jammer.copy()
        for _ in range(12):
            obs, *_ = env.step(env.world.pilot_actions().copy())
        moved = np.linalg.norm(env.world.positions().jammer - p0, axis=1)
        assert (moved > 1.0).all(), moved  # libuavjam's forward pass flies it
        env.close()
    # at the start the jammer is > 25 m away: only assumption-1 senses it
    assert starts[False] == 0.0 and starts[True] > 0.0


def test_the_jammer_changes_the_uavs_outcomes(blob: Path) -> None:
    jam = dfn.resolve_jammer(str(blob))
    s = dfn.resolve_settings(jam)
    with_jammer = run_episodes("pilot", 24, 1000, dfn.defence_config(s, layout="base"), jammer=jam)
    without = run_episodes("pilot", 24, 1000, WorldConfig.from_scenario(deadline_s=s.deadline_s))
    assert not np.array_equal(with_jammer["collected"], without["collected"])
    assert with_jammer["collected"].sum() < without["collected"].sum()  # its interference costs data


def test_evaluate_a_defence_and_an_undefended_policy_against_the_jammer(vd_run: Path, blob: Path,
                                                                         tmp_path: Path) -> None:
    out = tmp_path / "vd.json"
    assert ev.main(["--policy", str(vd_run / "policy_best.pt"), "--uav-jammer", str(blob), "--episodes", "16",
                    "--json", str(out), "--no-progress"]) == 0
    rec = json.loads(out.read_text())
    assert rec["world_config"]["layout"] == "ijdef" and rec["world_config"]["jammer_agent"]
    assert rec["world_config"]["deadline_s"] == 150.0 and rec["world_config"]["jammer_reward"]  # as trained
    assert rec["uav_jammer"]["frozen_jammer"]["sha256"] == sha256_file(blob) and rec["uav_jammer"]["assumption"] == 2
    assert math.isfinite(rec["uav_jammer"]["metrics"]["min_dist_m"])
    # Table VIII: the undefended none_d100 (base, 100 s, scenario v1 -> scenario_default.json) against it
    out2 = tmp_path / "none.json"
    assert ev.main(["--policy", str(REPO_ROOT / "training/policies/none_d100/policy.pt"), "--uav-jammer", str(blob),
                    "--episodes", "16", "--json", str(out2), "--no-progress"]) == 0
    rec2 = json.loads(out2.read_text())
    wc = rec2["world_config"]
    assert (wc["layout"], wc["deadline_s"], wc["jammer_deadline_s"], wc["jammer_reward"]) == ("base", 100.0, 150.0, False)
    assert rec2["provenance"]["scenario"]["path"].endswith("scenario_default.json")


def test_the_default_run_is_untouched() -> None:
    a = train.parse_args([])
    assert (a.uav_jammer, a.jammer_reward, a.layout, a.deadline) == ("", False, "base", 200.0)
    assert not train.world_config(a).jammer_agent and train.world_config(a).jammer.value == "none"


def test_assumption_and_overrides_resolve(blob: Path) -> None:
    a = train.parse_args(["--recipe", "ijdef", "--uav-jammer", str(blob), "--jammer-always-sensed",
                          "--no-jammer-reward", "--deadline", "180", "--uav-jammer-power", "1e-4"])
    assert (a.defence, a.layout, a.demo, a.deadline, a.jammer_deadline) == ("ijdef", "ijdef", "oracle", 180.0, 150.0)
    c = train.world_config(a)
    assert c.jammer_always_sensed and not c.jammer_reward and c.jammer_power_w == pytest.approx(1e-4)
    b = train.parse_args(["--uav-jammer", str(blob)])  # no defence: the base layout, R^V_J on by default
    assert (b.layout, b.jammer_reward, b.deadline) == ("base", True, 150.0)


@pytest.mark.parametrize("argv, message", [
    (["--defence", "ijdef"], "--defence ijdef (pi^Vd) trains against a frozen intelligent jammer"),
    (["--layout", "ijdef"], "--layout ijdef carries the UAV jammer's last positions: it needs --uav-jammer"),
    (["--jammer-always-sensed"], "--jammer-always-sensed needs --uav-jammer"),
    (["--uav-jammer-power", "1e-4"], "--uav-jammer-power needs --uav-jammer"),
    (["--uav-jammer", "/nonexistent/j1.ujpb"], "--uav-jammer /nonexistent/j1.ujpb: no such blob file"),
    (["--uav-jammer", "no_such_jammer"], "neither a blob file nor a policy header compiled into the world"),
    (["--uav-jammer", "none_d100"], "the world refused it"),  # a typical UAV's header, not a jammer's
])
def test_bad_input_is_refused_with_a_clear_error(argv: list[str], message: str,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as e:
        train.parse_args(argv)
    assert e.value.code == 2 and message in capsys.readouterr().err


@pytest.mark.parametrize("extra, message", [
    (["--uav-jammer-power", "0"], "--uav-jammer-power must be a positive finite number"),
    (["--uav-jammer-power=-1e-4"], "--uav-jammer-power must be a positive finite number"),
    (["--jammer-deadline", "0"], "--jammer-deadline must be a positive finite number"),
    (["--defence", "vj"], "--defence vj trains without a real jammer"),
    (["--defence", "ijdef", "--layout", "base"], "--defence ijdef uses the ijdef layout"),
])
def test_bad_jammer_settings_are_refused(blob: Path, extra: list[str], message: str,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as e:
        train.parse_args(["--uav-jammer", str(blob), *extra])
    assert e.value.code == 2 and message in capsys.readouterr().err


def test_a_malformed_blob_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.ujpb"
    bad.write_bytes(b"not a policy blob" * 8)
    with pytest.raises(SystemExit):
        train.parse_args(["--uav-jammer", str(bad)])
    assert "the world refused it" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        ev.main(["--pilot", "--uav-jammer", str(bad), "--episodes", "2", "--no-progress"])
    assert "the world refused it" in capsys.readouterr().err
    empty = tmp_path / "empty.ujpb"
    empty.write_bytes(b"")
    with pytest.raises(SystemExit):
        train.parse_args(["--uav-jammer", str(empty)])
    assert "the blob file is empty" in capsys.readouterr().err


def test_defence_training_is_reproducible_for_a_seed(blob: Path, tmp_path: Path) -> None:
    small = ["--total-steps", "512", "--eval-every", "0", "--hidden", "16", "--defence", "ijdef",
             "--uav-jammer", str(blob), "--jammer-always-sensed"]
    runs = [tmp_path / "first", tmp_path / "again"]
    for out in runs:
        assert train.main([*DEFENCE_SMOKE, *small, "--out", str(out)]) == 0
    strip = lambda rows: [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]  # noqa: E731
    assert strip(_validation(runs[0])) == strip(_validation(runs[1]))
    assert (runs[0] / "policy.pt").read_bytes() == (runs[1] / "policy.pt").read_bytes()
    rec = json.loads((runs[0] / "provenance.json").read_text())
    assert rec["frozen_jammer"]["assumption"] == 1 and rec["world_config"]["jammer_always_sensed"]


def test_warm_start_extends_the_first_layer_with_zero_weights(tmp_path: Path) -> None:
    """--init-from: a base-layout policy (149 inputs) starts an ijdef run (174): the jammer block's inputs get zero
    weights, so the warm-started net decides as the loaded one whatever the jammer features say; a network of
    another shape is refused."""
    import torch

    from uavjam_rl.d3qn import Agent, AgentConfig, QNetwork

    torch.manual_seed(0)
    src = QNetwork(149, 37, (32, 16))
    src.eval()
    path = tmp_path / "base.pt"
    torch.save(src.state_dict(), path)
    agent = Agent(174, 37, AgentConfig(hidden=(32, 16)))
    train.warm_start(agent, path)
    w = agent.q.state_dict()["body.0.weight"]
    assert torch.equal(w[:, :149], src.state_dict()["body.0.weight"]) and torch.count_nonzero(w[:, 149:]) == 0
    assert all(torch.equal(a, b) for a, b in zip(agent.q.state_dict().values(), agent.target.state_dict().values()))
    agent.q.eval()
    x = torch.randn(8, 149)
    jam = torch.cat([x, torch.randn(8, 25) * 10.0], dim=1)
    with torch.no_grad():
        assert torch.allclose(agent.q(jam), src(x), atol=1e-5)
    with pytest.raises(SystemExit, match="shape"):
        train.warm_start(Agent(174, 37, AgentConfig(hidden=(64, 16))), path)
    with pytest.raises(SystemExit, match="no such file"):
        train.warm_start(agent, tmp_path / "missing.pt")


@pytest.mark.parametrize("algo", ["dqn", "ddqn"])
def test_warm_start_of_a_plain_head_from_a_dueling_policy_keeps_its_q_values(tmp_path: Path, algo: str) -> None:
    """--init-from a D3QN policy into a DQN or DDQN run (a plain head): the head is rewritten as the same
    Q-function (train.plain_head), so the warm-started network's Q-values equal the loaded one's, on the base
    inputs and with the extra ijdef inputs at zero weight."""
    import torch

    from uavjam_rl.d3qn import Agent, AgentConfig, QNetwork

    torch.manual_seed(1)
    src = QNetwork(149, 37, (32, 16))
    with torch.no_grad():  # a dueling head with non-trivial value and advantage parts
        src.value.bias.fill_(3.0)
        src.advantage.bias.copy_(torch.linspace(-1.0, 1.0, 37))
    src.eval()
    path = tmp_path / "d3qn.pt"
    torch.save(src.state_dict(), path)
    agent = Agent(174, 37, AgentConfig(hidden=(32, 16), algo=algo))
    assert not agent.q.dueling
    train.warm_start(agent, path)
    agent.q.eval()
    x = torch.randn(16, 149)
    with torch.no_grad():
        got, want = agent.q(torch.cat([x, torch.randn(16, 25)], dim=1)), src(x)
    assert torch.allclose(got, want, atol=1e-5) and torch.equal(got.argmax(1), want.argmax(1))


def test_pursuer_mixture_flies_the_pursuer_in_every_nth_slot(blob: Path, tmp_path: Path) -> None:
    """--pursuer-every n: the scripted pursuer takes every n-th slot, the trained jammer the others (their actions
    are the world's own decisions slot by slot), and the provenance records it; without --uav-jammer it is refused."""
    from uavjam_rl import defence as dfn
    from uavjam_rl.world import World

    jam = dfn.resolve_jammer(str(blob))
    mix = dfn.WithPursuer(jam, 2)
    cfg = dfn.defence_config(dfn.resolve_settings(jam))
    with World(6, cfg) as w:
        mix.install(w)
        w.reset(1000, np.arange(6))
        got, own, pur = mix.actions(w), w.jammer_onboard_actions().copy(), w.jammer_pursuer_actions()
    assert np.array_equal(got[::2], pur[::2]) and np.array_equal(got[1::2], own[1::2])
    assert mix.kind == jam.kind and mix.record()["pursuer_every"] == 2
    with pytest.raises(ValueError):
        dfn.WithPursuer(dfn.pursuer(1e-4), 2)
    out = tmp_path / "mix"
    assert train.main([*DEFENCE_SMOKE, "--total-steps", "512", "--eval-every", "0", "--hidden", "16", "--defence",
                       "ijdef", "--uav-jammer", str(blob), "--pursuer-every", "2", "--out", str(out)]) == 0
    assert json.loads((out / "provenance.json").read_text())["frozen_jammer"]["pursuer_every"] == 2
    with pytest.raises(SystemExit):
        train.main([*DEFENCE_SMOKE, "--pursuer-every", "2", "--out", str(tmp_path / "bad")])


def test_qat_distils_a_defence_in_its_training_world_against_its_jammer(vd_run: Path, tmp_path: Path) -> None:
    """make qat on a pi^Vd: the student is distilled on rollouts with the defence's own frozen jammer flying (found
    from its provenance), the SR/DR check flies the same world, and the wide worlds are refused."""
    from uavjam_rl import qat

    pol = tmp_path / "vd"
    shutil.copytree(vd_run, pol)
    args = ["--teacher", str(pol / "policy_best.pt"), "--out", str(pol / "student.pt"), "--episodes", "8",
            "--check-episodes", "8", "--steps", "20", "--holdout-states", "500", "--no-progress"]
    assert qat.main(args) == 0
    q = json.loads((pol / "provenance.json").read_text())["qat"]
    assert q["worlds"] == ["training world against jtest"] and q["world_configs"][0]["jammer_agent"]
    assert set(q["check"]["student"]) == {"training world against jtest"}
    with pytest.raises(SystemExit, match="training world only"):
        qat.main([*args, "--worlds", "wide"])
