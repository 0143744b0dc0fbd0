"""Training and evaluation: smoke training, TD-loss descent, dueling/double-DQN algebra, deterministic evaluation."""
from __future__ import annotations

import csv
import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest
import torch
from torch import nn

from uavjam_rl import evaluate as ev
from uavjam_rl import train as tr
from uavjam_rl.d3qn import Agent, AgentConfig, QNetwork, ReplayBuffer, greedy_actions, td_target
from uavjam_rl.scenario import committed_scenario

OBS, NA = 149, 37


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A few hundred env steps of training with a small network (the default one is slow to update)."""
    out = tmp_path_factory.mktemp("smoke")
    rc = tr.main(["--out", str(out), "--total-steps", "480", "--n-envs", "16", "--learning-starts", "160",
                  "--batch-size", "32", "--hidden", "32", "32", "--replay-ratio", "0.25", "--target-sync", "10",
                  "--log-every", "160", "--eval-every", "0", "--eval-episodes", "8",
                  "--checkpoint-every", "0", "--no-progress"])
    assert rc == 0
    return out


def test_smoke_training_writes_policy_and_provenance(smoke_run: Path) -> None:
    for name in ("policy.pt", "policy_best.pt", "provenance.json", "progress.csv", "validation.csv",
                 "curves.png", "checkpoint.pt"):
        assert (smoke_run / name).is_file(), name
    sd = torch.load(smoke_run / "policy.pt", weights_only=True)
    assert all(isinstance(v, torch.Tensor) for v in sd.values())  # a plain state dict
    net = QNetwork.from_state_dict(sd)
    assert (net.obs_size, net.n_actions, net.hidden, net.dueling) == (OBS, NA, (32, 32), True)
    p = json.loads((smoke_run / "provenance.json").read_text())
    # 30 batched steps of 16 slots; the 10th reaches env step 160 (learning starts), so 21 batched steps earn
    # 0.25 x 16 = 4 updates each: 84, as counted apart by Adam's own step counter in the checkpoint
    assert p["env_steps"] == 480 and p["updates"] == 84
    ck = torch.load(smoke_run / "checkpoint.pt", weights_only=False)
    assert {int(s["step"]) for s in ck["opt"]["state"].values()} == {84} and ck["updates"] == 84
    assert p["obs_size"] == OBS and p["n_actions"] == NA
    assert p["seeds"]["train_world_seed"] == 1_000_001
    assert p["agent_config"]["algo"] == "d3qn" and p["args"]["gamma"] == 0.99
    assert p["scenario"]["fnv1a32"].startswith("0x") and len(p["scenario"]["sha256"]) == 64
    assert p["feature_layout"]["name"] == "base" and p["feature_layout"]["size"] == OBS
    assert p["git"]["commit"] and isinstance(p["git"]["dirty"], bool)
    assert p["software"]["torch"] == torch.__version__
    rows = list(csv.DictReader(open(smoke_run / "progress.csv")))
    assert [int(r["env_steps"]) for r in rows] == [160, 320, 480]
    assert [int(r["updates"]) for r in rows] == [4, 44, 84]  # 1, 11 and 21 batched steps of 4 updates


def _random_batch(n: int, seed: int = 0) -> dict[str, torch.Tensor]:
    g = np.random.default_rng(seed)
    rb = ReplayBuffer(n, OBS, seed=seed)
    rb.add(g.normal(size=(n, OBS)).astype(np.float32), g.integers(0, NA, n), g.normal(size=n) * 3,
           g.normal(size=(n, OBS)).astype(np.float32), (g.random(n) < 0.1).astype(np.float32))
    return {"obs": torch.from_numpy(rb.obs), "actions": torch.from_numpy(rb.actions),
            "rewards": torch.from_numpy(rb.rewards), "next_obs": torch.from_numpy(rb.next_obs),
            "dones": torch.from_numpy(rb.dones)}


@pytest.mark.parametrize("algo,loss", [("d3qn", "huber"), ("dqn", "mse")])
def test_loss_falls_on_a_fixed_batch(algo: str, loss: str) -> None:
    torch.manual_seed(0)
    agent = Agent(OBS, NA, AgentConfig(algo=algo, loss=loss, target_sync=10**9))
    batch = _random_batch(256)
    with torch.no_grad():
        before = float(agent.loss(batch)[0])
    for _ in range(40):
        agent.update(batch)
    with torch.no_grad():
        after = float(agent.loss(batch)[0])
    assert after < 0.5 * before, (before, after)


def test_dueling_head_identity() -> None:
    torch.manual_seed(1)
    net = QNetwork(OBS, NA, (64, 32), dueling=True).eval()
    x = torch.randn(50, OBS)
    with torch.no_grad():
        v, a = net.heads(x)
        q = net(x)
    assert torch.allclose((q - v).mean(dim=1), torch.zeros(50), atol=1e-5)
    assert torch.equal(q.argmax(1), a.argmax(1))  # the greedy action is argmax of the advantage head


class _Table(nn.Module):
    """Q(s, .) = table[s] for integer states s (obs[:, 0]); records the mode it ran in."""

    def __init__(self, table: list[list[float]]) -> None:
        super().__init__()
        self.table = torch.tensor(table)
        self.modes: list[bool] = []

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        self.modes.append(self.training)
        return self.table[obs[:, 0].long()]

    def forward_bn(self, obs: torch.Tensor, bn_train: bool) -> torch.Tensor:
        self.modes.append(bn_train)
        return self.table[obs[:, 0].long()]


def test_double_target_uses_online_argmax_evaluated_by_target() -> None:
    online = _Table([[1.0, 5.0, 2.0], [0.0, 0.0, 9.0]])
    target = _Table([[10.0, 3.0, 7.0], [4.0, 8.0, 6.0]])
    online.train()
    target.train()
    s2 = torch.tensor([[0.0], [1.0], [0.0]])
    r = torch.tensor([1.0, 2.0, 3.0])
    done = torch.tensor([0.0, 0.0, 1.0])
    y = td_target(online, target, r, s2, done, gamma=0.5, double=True)  # type: ignore[arg-type]
    # s'=0: online argmax 1 -> target 3; s'=1: online argmax 2 -> target 6; done: r only
    assert torch.allclose(y, torch.tensor([1.0 + 0.5 * 3.0, 2.0 + 0.5 * 6.0, 3.0]))
    y_max = td_target(online, target, r, s2, done, gamma=0.5, double=False)  # type: ignore[arg-type]
    assert torch.allclose(y_max, torch.tensor([1.0 + 0.5 * 10.0, 2.0 + 0.5 * 8.0, 3.0]))
    # batch-norm in eval mode for targets, the modules' modes untouched
    assert online.modes and target.modes
    assert not any(online.modes) and not any(target.modes)
    assert online.training and target.training


@pytest.mark.parametrize("dueling", [True, False])
def test_forward_bn_is_forward_in_that_mode(dueling: bool) -> None:
    """forward_bn(x, train) computes what forward(x) computes in that module mode, and updates
    the running statistics (and num_batches_tracked) exactly as the module does."""
    torch.manual_seed(3)
    a = QNetwork(OBS, NA, (32, 16), dueling=dueling)
    b = QNetwork(OBS, NA, (32, 16), dueling=dueling)
    b.load_state_dict(a.state_dict())
    x = torch.randn(64, OBS)
    for _ in range(3):  # train mode: batch statistics, running statistics move
        ya = a.train()(x)
        yb = b.eval().forward_bn(x, bn_train=True)
        assert torch.allclose(ya, yb, atol=1e-6)
        x = x * 1.5 + 0.3
    for k, v in a.state_dict().items():
        assert torch.equal(v, b.state_dict()[k]), k
    assert int(a.body[1].num_batches_tracked) == 3
    ye = a.eval()(x)  # eval mode: running statistics, nothing moves
    yf = b.train().forward_bn(x, bn_train=False)
    assert torch.allclose(ye, yf, atol=1e-6)
    assert b.training
    for k, v in a.state_dict().items():
        assert torch.equal(v, b.state_dict()[k]), k


def test_acting_uses_eval_mode_batchnorm() -> None:
    torch.manual_seed(2)
    net = QNetwork(OBS, NA, (16,), dueling=True).train()
    x = np.random.default_rng(0).normal(size=(1, OBS)).astype(np.float32)
    greedy_actions(net, x)  # a batch of one fails in train-mode batch-norm; eval mode is used
    assert net.training
    with torch.no_grad():
        assert float(net.body[1].running_mean.abs().sum()) == 0.0  # running statistics untouched


def test_replay_ring_buffer_wraps() -> None:
    rb = ReplayBuffer(5, 2)
    for k in range(3):
        x = np.full((2, 2), k, np.float32)
        rb.add(x, [k, k], [k, k], x + 10, [0, 1])
    assert len(rb) == 5 and rb.pos == 1
    assert rb.actions.tolist() == [2, 0, 1, 1, 2] and rb.next_obs[0, 0] == 12.0


def test_epsilon_schedule() -> None:
    a = tr.Args(total_steps=1000, eps_decay_steps=100)
    assert tr.epsilon_at(0, a) == 0.5 and tr.epsilon_at(50, a) == pytest.approx(0.3)
    assert tr.epsilon_at(100, a) == pytest.approx(0.1) and tr.epsilon_at(900, a) == pytest.approx(0.1)


def test_evaluation_is_deterministic(smoke_run: Path, tmp_path: Path) -> None:
    outs = []
    for k in range(2):
        csv_path = tmp_path / f"ep{k}.csv"
        assert ev.main(["--policy", str(smoke_run / "policy.pt"), "--episodes", "20", "--seed", "1000",
                        "--per-episode", str(csv_path), "--json", str(tmp_path / f"m{k}.json"),
                        "--no-progress"]) == 0
        outs.append(csv_path.read_text())
    assert outs[0] == outs[1]
    rows = list(csv.DictReader(open(tmp_path / "ep0.csv")))
    assert [int(r["episode_index"]) for r in rows] == list(range(20))
    m = json.loads((tmp_path / "m0.json").read_text())
    assert m["provenance"]["policy"]["sha256"] and m["provenance"]["scenario"]["fnv1a32"]


def test_evaluate_pilot_matches_pilot_eval(tmp_path: Path) -> None:
    from uavjam_rl import rollout as pilot_eval
    assert ev.main(["--pilot", "--episodes", "64", "--seed", "1000", "--jammer", "continuous",
                    "--json", str(tmp_path / "a.json"), "--no-progress"]) == 0
    assert pilot_eval.main(["--episodes", "64", "--seed", "1000", "--jammer", "continuous",
                            "--json", str(tmp_path / "b.json"), "--no-progress"]) == 0
    a = json.loads((tmp_path / "a.json").read_text())["metrics"]
    b = json.loads((tmp_path / "b.json").read_text())["metrics"]
    assert a == b


def test_evaluate_refuses_training_seeds() -> None:
    with pytest.raises(SystemExit):
        ev.main(["--pilot", "--episodes", "4", "--seed", "1000001", "--no-progress"])


def test_n_step_collector_matches_a_direct_computation() -> None:
    from uavjam_rl.d3qn import NStepCollector
    n, gamma, E, T = 3, 0.5, 3, 12
    g = np.random.default_rng(3)
    rew = g.normal(size=(T, E))
    done = np.zeros((T, E), np.bool_)
    done[4, 0] = done[5, 1] = done[6, 1] = done[11, 2] = done[1, 2] = True
    obs = np.arange(T * E, dtype=np.float32).reshape(T, E, 1)   # obs id = t * E + e
    nxt = obs + 1000                                           # "next obs" id of step t
    col = NStepCollector(n, E, 1, gamma)
    got = []
    for t in range(T):
        o, a, r, s2, d = col.push(obs[t], np.full(E, t), rew[t], nxt[t], done[t])
        got += [(int(o_[0]), int(a_), round(float(r_), 5), int(s_[0]), int(d_)) for o_, a_, r_, s_, d_ in zip(o, a, r, s2, d)]
    want = []
    for e in range(E):
        # direct definition: the transition of step k ends at min(k + n - 1, its episode's end)
        ends = [t for t in range(T) if done[t, e]]
        starts = [0] + [t + 1 for t in ends]
        for s0, s1 in zip(starts, ends + [None]):
            last = T - 1 if s1 is None else s1
            for k in range(s0, last + 1):
                end = k + n - 1
                if s1 is not None and end >= s1:
                    r = sum(gamma ** (j - k) * rew[j, e] for j in range(k, s1 + 1))
                    want.append((int(obs[k, e, 0]), k, round(float(r), 5), int(nxt[s1, e, 0]), 1))
                elif end <= T - 1:
                    r = sum(gamma ** (j - k) * rew[j, e] for j in range(k, end + 1))
                    want.append((int(obs[k, e, 0]), k, round(float(r), 5), int(nxt[end, e, 0]), 0))
    assert sorted(got) == sorted(want)
    assert len(got) > 0


# ---------------------------------------------------------------- recipes and flags
REPO = Path(__file__).resolve().parents[2]
POLICIES = REPO / "training" / "policies"
# (provenance.json, the trainer recipe that made it): the committed policies of the ground-jamming and power
# studies, the Fig. 9 runs of the experiment matrix's store (and any committed v1 Fig. 9 logs)
COMMITTED: list[tuple[Path, str]] = sorted(
    [(pj, "ground-d100") for pj in POLICIES.glob("*_d100/provenance.json") if "_p1" not in pj.parent.name]
    + [(pj, "power-d100") for pj in POLICIES.glob("*_p1?_d100/provenance.json")]
    + [(pj, "ground") for pj in POLICIES.glob("*_d200/provenance.json") if "_p1" not in pj.parent.name]
    + [(pj, "power") for pj in POLICIES.glob("*_p1?_d200/provenance.json")]
    + [(pj, "fig9") for pj in (REPO / "training" / "logs" / "fig9").glob("*/provenance.json")]
    + [(pj, "fig9-d200") for pj in (REPO / "results" / "matrix" / "train").glob("fig9_*/provenance.json")])


@pytest.mark.parametrize("pj,recipe", COMMITTED, ids=lambda x: x.parent.name if isinstance(x, Path) else x)
def test_recipe_gives_the_committed_runs_arguments(pj: Path, recipe: str) -> None:
    """--recipe plus what the Makefile or the matrix still passes (defence, algo, seed, scenario, out; the matrix's
    --no-progress) is how each committed policy and Fig. 9 run was made: every argument its provenance
    records, the same value."""
    doc = json.loads(pj.read_text())
    rec = doc["args"]
    # the scenario by the bytes it was trained in (its recorded path may hold a newer version since)
    scn = committed_scenario(doc["scenario"]["sha256"])
    argv = ["--recipe", recipe, "--seed", str(rec["seed"]), "--out", rec["out"], "--scenario", str(scn),
            "--algo", rec["algo"]]
    if not recipe.startswith("fig9"):
        argv += ["--defence", rec["defence"]]
    argv += [] if rec.get("progress", True) else ["--no-progress"]
    got = tr._jsonable(dataclasses.asdict(tr.parse_args(argv)))
    # --lib (the world library the run loaded: the matrix passes its own) is where the run was, not how: it
    # must be a repository-relative path or the default, and is not parsed again (a clone has not built it)
    assert not Path(rec.get("lib") or "").is_absolute()
    diff = {k: (v, got.get(k)) for k, v in rec.items() if k not in ("scenario", "lib") and got.get(k) != v}
    assert diff == {}
    assert len(COMMITTED) >= 16


def test_explicit_flags_override_the_recipe() -> None:
    a = tr.parse_args(["--recipe", "ground-d100", "--n-step", "1", "--max-wall-s", "5"])
    assert (a.n_step, a.max_wall_s, a.reward_scale, a.total_steps) == (1, 5.0, 0.1, 3_000_000)
    assert a.recipe == "ground-d100"
    b = tr.parse_args([])
    assert (b.n_step, b.reward_scale, b.recipe) == (1, 1.0, "")
    assert b.deadline == 200.0  # the scenario's time.deadline_s (version 2)
    assert tr.parse_args(["--recipe", "ground-d100"]).deadline == 100.0  # scenario v1's
    with pytest.raises(SystemExit):
        tr.parse_args(["--recipe", "no-such-recipe"])


def test_every_flag_has_help(capsys: pytest.CaptureFixture[str]) -> None:
    p = tr._parser({f.name: f.default for f in dataclasses.fields(tr.Args)})
    flags = [a for a in p._actions if a.option_strings and a.dest != "help"]
    assert len(flags) == len(dataclasses.fields(tr.Args))
    assert all(a.help and len(a.help) > 8 for a in flags), [a.dest for a in flags if not a.help]
    with pytest.raises(SystemExit):
        tr.parse_args(["--help"])
    text = capsys.readouterr().out
    for name in tr.RECIPES:
        assert name in text


def test_recipe_is_recorded_in_provenance(tmp_path: Path) -> None:
    p18 = REPO / "firmware_sim/world/scenario_node_power_p18.json"  # as the Makefile passes it
    rc = tr.main(["--recipe", "power-d100", "--scenario", str(p18), "--out", str(tmp_path), "--total-steps", "96",
                  "--n-envs", "16",
                  "--learning-starts", "64", "--batch-size", "16", "--hidden", "16", "--eval-every", "0",
                  "--eval-episodes", "4", "--checkpoint-every", "0", "--log-every", "32", "--no-progress"])
    assert rc == 0
    p = json.loads((tmp_path / "provenance.json").read_text())
    assert p["recipe"]["name"] == "power-d100" and p["recipe"]["values"]["max_wall_s"] == 1200.0
    assert p["args"]["recipe"] == "power-d100" and p["args"]["n_step"] == 3 and p["args"]["total_steps"] == 96
    assert p["world_config"]["deadline_s"] == 100.0
