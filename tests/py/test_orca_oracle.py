"""The committed ORCA oracle data (tests/data/orca) is what RVO2 (pyrvo) computes today."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_oracle_files_regenerate_identically() -> None:
    out = subprocess.run([sys.executable, str(ROOT / "tools/build/gen_orca_oracle.py"), "--check"], cwd=ROOT,
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "identical" in out.stdout
