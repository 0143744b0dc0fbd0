"""uavjam_rl.qat: the int8-grid student, its hand-over to uavjam_rl.export, and the committed policies."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import torch

from uavjam_rl import export as E
from uavjam_rl import provenance as prov
from uavjam_rl import qat as Q
from uavjam_rl.d3qn import QNetwork
from uavjam_rl.evaluate import load_policy
from uavjam_rl.world import REPO_ROOT

POLICIES = REPO_ROOT / "training" / "policies"
COMMITTED = sorted(p.parent.name for p in POLICIES.glob("*/teacher.pt"))


def random_net(seed: int = 0, obs: int = 12, acts: int = 5) -> QNetwork:
    torch.manual_seed(seed)
    net = QNetwork(obs, acts, (32, 16))
    for m in net.body:
        if isinstance(m, torch.nn.BatchNorm1d):
            m.running_mean.uniform_(-0.5, 0.5)
            m.running_var.uniform_(0.5, 2.0)
    net.eval()
    return net


def test_student_weights_lie_on_the_export_grid_and_survive_the_round_trip() -> None:
    net = random_net()
    rng = np.random.default_rng(1)
    x = (rng.standard_normal((3000, 12)) * np.linspace(0.01, 3.0, 12)).astype(np.float32)
    inv, s_in = Q.input_scale(x)
    fm = E.fold(net)
    fm["hidden"][1][0][3] *= 1e-9  # a dead unit: its row must flush to exactly 0
    st = Q.Student(fm, s_in)
    w0 = st.qweight(0).detach().numpy() * s_in[None, :]
    step = np.abs(w0).max(1, keepdims=True) / 127
    assert np.abs(w0 / step - np.round(w0 / step)).max() < 1e-9
    assert np.all(st.qweight(1).detach().numpy()[3] == 0.0)
    saved = st.to_qnetwork(net)
    with torch.no_grad():
        q_st = st(torch.tensor(x, dtype=torch.float64)).numpy()
    q_saved = E.torch_q(saved, x)
    assert np.abs(q_st - q_saved).max() < 1e-4 * np.abs(q_st).max()
    # the export, given the stored input scale, recovers the grid (nearest rounding) ...
    qm = E.quantise(E.fold(saved), x, 16, bias_correction=False, gptq=False, in_scale_inv=inv)
    assert E.round_error(qm) < 1e-3 and E.floored_rows(qm) == 0
    # ... so the int path decides like the saved float model, far better than the teacher's own export
    io = E.int_forward(qm, x)
    assert np.mean(io["action"] == q_saved.argmax(1)) > 0.995
    # while the calibrated scale (another grid in layer 0) does not
    qc = E.quantise(E.fold(saved), x[:100], 16, bias_correction=False, gptq=False)
    assert E.round_error(qc) > 0.1


def test_quantise_refuses_a_bad_stored_scale() -> None:
    fm = E.fold(random_net())
    x = np.zeros((4, 12), np.float32)
    for bad in (np.ones(11, np.float32), np.full(12, np.nan, np.float32), np.zeros(12, np.float32)):
        with pytest.raises(ValueError):
            E.quantise(fm, x, 16, in_scale_inv=bad)


def test_args_refuse_bad_values(tmp_path: Path) -> None:
    with pytest.raises(SystemExit):
        Q.parse_args(["--teacher", str(tmp_path / "a.pt"), "--out", str(tmp_path / "a.pt")])
    with pytest.raises(SystemExit):
        Q.parse_args(["--steps", "0"])


@pytest.mark.parametrize("name", COMMITTED)
def test_committed_policy_is_its_teachers_int8_grid_student(name: str) -> None:
    d = POLICIES / name
    meta = json.loads((d / "provenance.json").read_text())
    q = meta.get("qat")
    assert q, f"{name}: policy.pt has no qat section (make qat NAME={name})"
    assert q["policy_sha256"] == prov.sha256_file(d / "policy.pt")
    assert q["teacher_sha256"] == prov.sha256_file(d / "teacher.pt")
    inv = E.qat_grid(d / "policy.pt", q["policy_sha256"])
    assert inv is not None and E.qat_grid(d / "teacher.pt", prov.sha256_file(d / "teacher.pt")) is None
    net, _ = load_policy(d / "policy.pt")
    qm = E.quantise(E.fold(net), np.zeros((2, net.obs_size), np.float32), 16, False, False, in_scale_inv=inv)
    assert E.round_error(qm) < 1e-3
    assert q["int_vs_student"] >= 0.995


def test_qat_cli_then_export_uses_the_grid_and_refuses_a_tampered_student(tmp_path: Path,
                                                                            capsys: pytest.CaptureFixture[str]) -> None:
    src = POLICIES / "none_d100"
    d = tmp_path / "none_d100"
    d.mkdir()
    shutil.copyfile(src / "teacher.pt", d / "teacher.pt")
    shutil.copyfile(src / "provenance.json", d / "provenance.json")
    assert Q.main(["--teacher", str(d / "teacher.pt"), "--out", str(d / "policy.pt"), "--steps", "30",
                   "--episodes", "4", "--dagger-rounds", "1", "--check-episodes", "0", "--no-progress"]) == 0
    q = json.loads((d / "provenance.json").read_text())["qat"]
    assert q["policy_sha256"] == prov.sha256_file(d / "policy.pt") and len(q["rounds"]) == 2
    assert q["rounds"][1]["states"] > q["rounds"][0]["states"]  # DAgger added the student's states
    h = tmp_path / "x.h"
    capsys.readouterr()
    assert E.main(["--policy", str(d / "policy.pt"), "--name", "x", "--out", str(h), "--calib-states", "500",
                   "--calib-episodes", "4"]) == 0
    assert "int8-grid student" in capsys.readouterr().out
    assert "weight rounding: nearest, on the int8 grid" in h.read_text()
    # a weight moved off the grid (provenance updated, so the file is still "the student"): refused
    sd = torch.load(d / "policy.pt", weights_only=True)
    w = sd["body.0.weight"]
    step = (w.double() * torch.tensor(1.0 / np.asarray(q["in_scale_inv"], np.float64))).abs().amax(1) / 127
    w[0, int(w[0].abs().argmin())] += float(0.4 * step[0] * q["in_scale_inv"][int(w[0].abs().argmin())])
    torch.save(sd, d / "policy.pt")
    meta = json.loads((d / "provenance.json").read_text())
    meta["qat"]["policy_sha256"] = prov.sha256_file(d / "policy.pt")
    (d / "provenance.json").write_text(json.dumps(meta))
    with pytest.raises(SystemExit, match="off the stored int8 grid"):
        E.main(["--policy", str(d / "policy.pt"), "--name", "x", "--out", str(h), "--calib-states", "500",
                "--calib-episodes", "4"])
