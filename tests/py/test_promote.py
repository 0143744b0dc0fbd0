"""tools.promote: a finished run becomes a committed policy folder; a run whose policy_best.pt does not match its
provenance, or an unfinished run, is refused and nothing is written."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from tools import promote
from uavjam_rl import provenance as prov


def _run(tmp: Path, payload: bytes = b"weights") -> Path:
    run = tmp / "run"
    run.mkdir(parents=True)
    (run / "policy_best.pt").write_bytes(payload)
    (run / "validation.csv").write_text("env_steps,score,sr,dr,tr,cr\n1000,0.5,0.5,0.9,0.6,0.1\n2000,0.9,0.95,0.99,1.0,0.05\n")
    (run / "progress.csv").write_text("env_steps\n2000\n")
    pv = {"command": ["python", "-m", "uavjam_rl.train", "--recipe", "ground", "--seed", "1"],
          "args": {"eval_episodes": 1000}, "seeds": {"valid_world_seed": 2000001},
          "scenario": {"path": "firmware_sim/world/scenario_default.json", "sha256": "ab" * 32},
          "stop_reason": "steps", "wall_s": 600.0, "env_steps": 2000, "updates": 100, "episodes": 10,
          "policy_best": {"file": "policy_best.pt", "sha256": prov.sha256_file(run / "policy_best.pt"),
                          "score": 0.9, "env_steps": 2000, "updates": 100},
          "final_validation": {"env_steps": 2000, "score": 0.9, "sr": 0.95, "dr": 0.99}}
    (run / "provenance.json").write_text(json.dumps(pv))
    return run


def test_promote_copies_teacher_and_writes_readme(tmp_path: Path) -> None:
    run = _run(tmp_path)
    dest = tmp_path / "policies"
    assert promote.main(["--run", str(run), "--name", "x_d200", "--what", "a test policy", "--dest", str(dest),
                         "--note", "seed 1 of 3"]) == 0
    out = dest / "x_d200"
    assert (out / "teacher.pt").read_bytes() == b"weights"
    assert json.loads((out / "provenance.json").read_text())["env_steps"] == 2000
    md = (out / "README.md").read_text()
    assert "SR 95.0%" in md and "2,000 env steps" in md and "seed 1 of 3" in md and "make qat NAME=x_d200" in md
    # promoting the same run again keeps the folder (its student and QAT figures) as it is
    (out / "policy.pt").write_bytes(b"student")
    assert promote.main(["--run", str(run), "--name", "x_d200", "--what", "t", "--dest", str(dest), "--force"]) == 0
    assert (out / "policy.pt").read_bytes() == b"student" and "seed 1 of 3" in (out / "README.md").read_text()
    # another run's policy is not put over it without --force
    other = _run(tmp_path / "b", b"other weights")
    assert promote.main(["--run", str(other), "--name", "x_d200", "--what", "t", "--dest", str(dest)]) == 2
    assert (out / "teacher.pt").read_bytes() == b"weights"


def test_promote_refuses_a_mismatched_or_unfinished_run(tmp_path: Path) -> None:
    run = _run(tmp_path)
    (run / "policy_best.pt").write_bytes(b"other weights")
    dest = tmp_path / "policies"
    assert promote.main(["--run", str(run), "--name", "y", "--what", "t", "--dest", str(dest)]) == 2
    (run / "provenance.json").unlink()
    assert promote.main(["--run", str(run), "--name", "y", "--what", "t", "--dest", str(dest)]) == 2
    assert not (dest / "y").exists()


def test_promote_needs_a_run() -> None:
    with pytest.raises(SystemExit):
        promote.main(["--name", "z", "--what", "t"])
