"""Committed records (provenance, results, agreement JSONs) are portable: no absolute path of the machine
that wrote them, so a regeneration elsewhere compares byte for byte."""
from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

from uavjam_rl import provenance as prov
from uavjam_rl.world import REPO_ROOT

ABSOLUTE = re.compile(r'"/(work|root|home|tmp|usr|opt|var)/')


def committed_json() -> list[Path]:
    out = subprocess.run(["git", "ls-files", "*.json"], cwd=REPO_ROOT, capture_output=True, text=True, check=True)
    return [REPO_ROOT / f for f in out.stdout.split()]


def test_committed_records_have_no_absolute_paths() -> None:
    files = committed_json()
    assert len(files) > 20  # the records are there to be checked
    bad = [str(f.relative_to(REPO_ROOT)) for f in files if ABSOLUTE.search(f.read_text())]
    assert bad == []


def test_portable_rewrites_interpreter_and_repo_paths() -> None:
    rec = {"command": [sys.executable, "-m", "uavjam_rl.evaluate", "--lib", str(REPO_ROOT / "build/release/x.so")],
           "scenario": REPO_ROOT / "firmware_sim/world/scenario_default.json",
           "line": f"{sys.executable} -m tools.demo --out {REPO_ROOT}/results/demo",
           "other": "/opt/elsewhere/file", "n": 3, "root": str(REPO_ROOT)}
    got = prov.portable(rec)
    assert got["command"] == ["python", "-m", "uavjam_rl.evaluate", "--lib", "build/release/x.so"]
    assert got["scenario"] == "firmware_sim/world/scenario_default.json"
    assert got["line"] == "python -m tools.demo --out results/demo"
    assert got["other"] == "/opt/elsewhere/file"  # outside the repository: left as it is
    assert got["n"] == 3 and got["root"] == "."
    json.dumps(got)  # still a JSON record


def test_command_is_portable() -> None:
    assert prov.command("uavjam_rl.train", ["--out", str(REPO_ROOT / "training/runs/x")]) == \
        ["python", "-m", "uavjam_rl.train", "--out", "training/runs/x"]
