"""uavjam_rl.evaluate evaluates any policy: an ONNX file through onnxruntime and a 'module:function'
callable get the same episodes, metrics and records as the project's own policy.pt. The committed
per-episode record of the no-defence policy (tests/data, 200 episodes of seed 1000) is the reference:
the same network exported to ONNX, or called from a plain function, must reproduce it."""
from __future__ import annotations

import csv
import json
import sys
import textwrap
from collections.abc import Iterator
from pathlib import Path

import pytest

from uavjam_rl import evaluate as ev
from uavjam_rl.onnx_export import export_policy
from uavjam_rl.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]
POLICY = ROOT / "training/policies/none_d100/policy.pt"
RECORD = ROOT / "tests/data/policy_none_d100_seed1000_200.csv"
COMMON = ["--episodes", "200", "--seed", "1000", "--deadline", "100", "--no-progress"]


def _rows(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def onnx_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("onnx") / "none_d100.onnx"
    export_policy(POLICY, out)
    return out


@pytest.fixture
def agent_module(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[str]:
    """A third party's module on sys.path: the committed network behind a plain function, and a hoverer."""
    (tmp_path / "third_party_agent.py").write_text(textwrap.dedent(f"""
        import numpy as np
        from uavjam_rl.d3qn import greedy_actions
        from uavjam_rl.evaluate import load_policy

        _net, _ = load_policy({str(POLICY)!r})

        def act(obs):
            return greedy_actions(_net, obs)

        def hover(obs):
            return np.zeros(len(obs), dtype=np.int64)

        def floats(obs):
            return np.zeros(len(obs))
    """))
    monkeypatch.syspath_prepend(str(tmp_path))
    yield "third_party_agent"
    sys.modules.pop("third_party_agent", None)


def test_onnx_policy_reproduces_the_committed_record(onnx_file: Path, tmp_path: Path) -> None:
    csv_path, js = tmp_path / "onnx.csv", tmp_path / "onnx.json"
    assert ev.main(["--onnx", str(onnx_file), *COMMON, "--per-episode", str(csv_path), "--json", str(js)]) == 0
    assert _rows(csv_path) == _rows(RECORD)
    rec = json.loads(js.read_text())
    assert rec["what"] == "onnx" and rec["episodes"] == 200
    assert rec["provenance"]["policy"]["metadata"]["source_policy"] == "training/policies/none_d100/policy.pt"
    assert len(rec["provenance"]["policy"]["sha256"]) == 64


def test_callable_reproduces_the_policy_pt_evaluation(agent_module: str, tmp_path: Path) -> None:
    a, b = tmp_path / "callable.json", tmp_path / "pt.json"
    csv_path = tmp_path / "callable.csv"
    assert ev.main(["--callable", f"{agent_module}:act", *COMMON, "--json", str(a),
                    "--per-episode", str(csv_path)]) == 0
    assert ev.main(["--policy", str(POLICY), *COMMON, "--json", str(b)]) == 0
    assert _rows(csv_path) == _rows(RECORD)
    ra, rb = json.loads(a.read_text()), json.loads(b.read_text())
    assert ra["metrics"] == rb["metrics"] and ra["what"] == "callable" and rb["what"] == "policy"
    assert ra["provenance"]["policy"]["callable"] == f"{agent_module}:act"
    assert ra["provenance"]["policy"]["module_file"].endswith("third_party_agent.py")


def test_a_hovering_callable_never_arrives(agent_module: str, tmp_path: Path) -> None:
    csv_path = tmp_path / "hover.csv"
    assert ev.main(["--callable", f"{agent_module}:hover", "--episodes", "12", "--seed", "1000",
                    "--no-progress", "--per-episode", str(csv_path)]) == 0
    rows = _rows(csv_path)
    assert [int(r["episode_index"]) for r in rows] == list(range(12))
    horizon = str(int(load_scenario().time.horizon_s))  # 1.5 x the scenario's deadline, in 1 s steps
    assert all(r["arrived"] == "0" and r["steps"] == horizon and float(r["collected"]) == 0.0 for r in rows)


def test_bad_policies_are_refused(agent_module: str, tmp_path: Path) -> None:
    with pytest.raises(TypeError, match="integers"):
        ev.main(["--callable", f"{agent_module}:floats", "--episodes", "4", "--no-progress"])
    for bad in ("no_colon", f"{agent_module}:missing", "no_such_module_xyz:act"):
        with pytest.raises(SystemExit):
            ev.main(["--callable", bad, "--episodes", "4", "--no-progress"])
    junk = tmp_path / "junk.onnx"
    junk.write_bytes(b"not a model")
    with pytest.raises(SystemExit):
        ev.main(["--onnx", str(junk), "--episodes", "4", "--no-progress"])
    with pytest.raises(SystemExit):
        ev.main(["--callable", f"{agent_module}:act", "--engine", "c", "--episodes", "4", "--no-progress"])
