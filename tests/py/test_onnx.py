"""uavjam_rl.onnx_export: the committed policy exported to ONNX decides like PyTorch under
onnxruntime (the export tolerances), carries its provenance, and a tampered file is caught."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import numpy.typing as npt
import onnx
import pytest
from onnx import numpy_helper

from uavjam_rl import provenance as prov
from uavjam_rl.onnx_export import OUTPUTS, check_onnx, check_states, export_policy, metadata, ort_session

REPO_ROOT = Path(__file__).resolve().parents[2]
POLICY = REPO_ROOT / "training" / "policies" / "none_d100" / "policy.pt"


@pytest.fixture(scope="module")
def exported(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("onnx") / "none_d100.onnx"
    export_policy(POLICY, out)
    return out


@pytest.fixture(scope="module")
def states() -> npt.NDArray[np.float32]:
    """About 600 rollout states, half without a jammer and half with one at (0, 0)."""
    parts = check_states(POLICY, 600, episodes=4, seed=prov.EVAL_SEED_DEFAULT)
    assert all(len(x) >= 200 for x in parts.values())
    return np.concatenate(list(parts.values()))


def test_onnx_matches_pytorch(exported: Path, states: npt.NDArray[np.float32]) -> None:
    r = check_onnx(POLICY, exported, states)
    assert r["within_tol"], r
    assert r["action_agreement"] == 1.0, r
    assert r["sha256_match"] and r["ok"], r


def test_dynamic_batch_and_outputs(exported: Path, states: npt.NDArray[np.float32]) -> None:
    sess = ort_session(exported)
    assert [i.name for i in sess.get_inputs()] == ["obs"]
    assert [o.name for o in sess.get_outputs()] == list(OUTPUTS)
    for b in (1, 7):
        q, v = sess.run(list(OUTPUTS), {"obs": states[:b]})
        assert q.shape == (b, 37) and v.shape == (b,)


def test_provenance_metadata(exported: Path) -> None:
    md = metadata(exported)
    assert md["generator"] == "training/uavjam_rl/onnx_export.py"
    assert md["source_policy"] == "training/policies/none_d100/policy.pt"
    assert md["source_policy_sha256"] == prov.sha256_file(POLICY)
    assert md["layout_name"] == "base" and md["layout_hash"] == prov.layout_record("base")["hash"]
    assert md["scenario_fnv1a32"].startswith("0x") and len(md["scenario_sha256"]) == 64


def test_tampered_weight_is_detected(exported: Path, states: npt.NDArray[np.float32], tmp_path: Path) -> None:
    model = onnx.load(str(exported))
    init = next(t for t in model.graph.initializer if t.name.endswith("advantage.weight"))
    w = numpy_helper.to_array(init).copy()
    w[3, 5] += 0.05 * float(np.abs(w).max())  # one weight of one action, 5% of the largest
    init.CopyFrom(numpy_helper.from_array(w, init.name))
    bad = tmp_path / "tampered.onnx"
    onnx.save(model, str(bad))
    r = check_onnx(POLICY, bad, states)
    assert not r["within_tol"] and not r["ok"], r


def test_tampered_provenance_is_detected(exported: Path, states: npt.NDArray[np.float32], tmp_path: Path) -> None:
    model = onnx.load(str(exported))
    for p in model.metadata_props:
        if p.key == "source_policy_sha256":
            p.value = "0" * 64
    bad = tmp_path / "wrong_sha.onnx"
    onnx.save(model, str(bad))
    r = check_onnx(POLICY, bad, states[:50])
    assert r["within_tol"] and not r["sha256_match"] and not r["ok"], r


def test_folded_export_matches_and_has_no_batchnorm(states: npt.NDArray[np.float32], tmp_path: Path) -> None:
    out = tmp_path / "folded.onnx"
    model = export_policy(POLICY, out, fold_bn=True)
    assert not any(n.op_type == "BatchNormalization" for n in model.graph.node)
    assert "folded" in metadata(out)["batchnorm"]
    r = check_onnx(POLICY, out, states)
    assert r["ok"] and r["action_agreement"] == 1.0, r


def test_bench_helpers_identity_model_and_c_table(states: npt.NDArray[np.float32]) -> None:
    from tools.bench.policy import ROWS, identity_model, parse_profile, table
    sess = ort_session(identity_model(149, 37).SerializeToString())
    q, v = sess.run(None, {"obs": states[:3]})
    assert np.array_equal(q, states[:3, :37]) and np.array_equal(v, states[:3, 0])
    ev = [{"cat": "Session", "name": "model_run", "ts": 0, "dur": 10},
          {"cat": "Node", "name": "a_kernel_time", "ts": 1, "dur": 3}, {"cat": "Node", "name": "b", "ts": 5, "dur": 4},
          {"cat": "Session", "name": "model_run", "ts": 20, "dur": 10},
          {"cat": "Node", "name": "a_kernel_time", "ts": 21, "dur": 2}]
    p = parse_profile(ev)
    assert p["node_sum"]["n"] == 2 and p["node_sum"]["median"] == 4500.0  # ns
    s = {"median": 2000.0, "p10": 1000.0, "p90": 3000.0, "mean": 2000.0, "n": 1}
    c = {"int": {"instructions": 50000, "ns_median": 1000.0}, "float": {"instructions": 90000, "ns_median": 4000.0}}
    md, rows = table({k: s for k, _ in ROWS}, c)
    assert rows[0]["ratio_to_int_c"] == 1.0 and rows[1]["ratio_to_int_c"] == 4.0
    assert all(r["ratio_to_int_c"] == 2.0 for r in rows[2:]) and "/ int C" in md
    c["int8"] = {"instructions": 1, "forward_instructions": 1, "ns_median": 500.0}
    md, rows = table({k: s for k, _ in ROWS}, c)
    assert [r["key"] for r in rows[:3]] == ["c_int", "c_int8", "c_float"] and rows[1]["ratio_to_int_c"] == 0.5
