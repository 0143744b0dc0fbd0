"""Provenance helpers shared by training and evaluation: git state, file hashes, layout hash.

Seed convention (training and evaluation seeds are disjoint):
  * world seeds below TRAIN_SEED_BASE are reserved for evaluation (uavjam_rl.rollout and
    uavjam_rl.evaluate use seed 1000, episodes 0..N-1, by default);
  * training episodes come from world seed TRAIN_SEED_BASE + run seed;
  * in-training validation (greedy, for the curves and for picking the best checkpoint)
    uses world seed VALID_SEED_BASE + run seed.
An episode is a pure function of (world seed, episode index, actions), so disjoint world
seeds give disjoint episode streams.
"""
from __future__ import annotations

import ctypes
import hashlib
import platform
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np

from uavjam_rl.world import _LAYOUT_CODE, REPO_ROOT, Layout, load_library  # _LAYOUT_CODE: UAVJAM_LAYOUT_*, one table

TRAIN_SEED_BASE = 1_000_000
VALID_SEED_BASE = 2_000_000
EVAL_SEED_DEFAULT = 1000


def sha256_file(path: str | Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def fnv1a32(data: bytes) -> int:
    """FNV-1a 32 (the world's scenario hash: scenario.cpp hashes the file bytes)."""
    h = 0x811C9DC5
    for b in data:
        h = ((h ^ b) * 0x01000193) & 0xFFFFFFFF
    return h


def portable(obj: Any) -> Any:
    """A record with machine-specific paths made portable, so that a regeneration elsewhere compares byte for byte:
    the running interpreter becomes "python" and any absolute path inside the repository becomes repo-relative
    (also inside longer strings such as a command line). Dicts, lists and tuples are walked; other values pass."""
    if isinstance(obj, dict):
        return {k: portable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [portable(v) for v in obj]
    if isinstance(obj, Path):
        obj = str(obj)
    if isinstance(obj, str):
        if obj == sys.executable:
            return "python"
        root = str(REPO_ROOT)
        if obj == root:
            return "."
        return obj.replace(sys.executable + " ", "python ").replace(root + "/", "")
    return obj


def command(module: str, argv: list[str] | tuple[str, ...]) -> list[str]:
    """The command line of a `python -m module argv...` run as a record shows it (portable paths)."""
    return portable(["python", "-m", module, *argv])


def scenario_record(path: str | Path) -> dict[str, Any]:
    """Scenario path, FNV-1a 32 (as the world computes it) and sha256 of the file."""
    p = Path(path).resolve()
    data = p.read_bytes()
    try:
        shown = str(p.relative_to(REPO_ROOT))
    except ValueError:
        shown = str(p)
    return {"path": shown, "fnv1a32": f"0x{fnv1a32(data):08x}", "sha256": hashlib.sha256(data).hexdigest()}


def layout_record(layout: Layout | str, lib: str | Path | None = None) -> dict[str, Any]:
    """Feature layout name, size, hash and descriptor, from libuavjam (linked into the world)."""
    layout = Layout(layout)
    dll = load_library(lib)
    code = _LAYOUT_CODE[layout]
    dll.uavjam_features_hash.restype = ctypes.c_uint32
    dll.uavjam_features_hash.argtypes = [ctypes.c_uint32]
    dll.uavjam_features_size.restype = ctypes.c_uint32
    dll.uavjam_features_size.argtypes = [ctypes.c_uint32]
    dll.uavjam_features_descriptor.restype = ctypes.c_char_p
    dll.uavjam_features_descriptor.argtypes = [ctypes.c_uint32]
    desc = dll.uavjam_features_descriptor(code)
    return {"name": layout.value, "size": int(dll.uavjam_features_size(code)),
            "hash": f"0x{int(dll.uavjam_features_hash(code)):08x}",
            "descriptor": desc.decode() if desc else None}


def git_record(root: str | Path = REPO_ROOT) -> dict[str, Any]:
    """HEAD commit and whether the work tree differs from it (and in which files)."""
    def run(*args: str) -> str:
        return subprocess.run(["git", *args], cwd=root, capture_output=True, text=True,
                              check=True).stdout
    try:
        commit = run("rev-parse", "HEAD").strip()
        status = [ln for ln in run("status", "--porcelain", "--untracked-files=no").splitlines() if ln]
    except (OSError, subprocess.CalledProcessError) as e:
        return {"commit": None, "dirty": None, "error": str(e)}
    return {"commit": commit, "dirty": bool(status), "modified": [ln[3:] for ln in status]}


def software_record() -> dict[str, Any]:
    import torch
    return {"python": sys.version.split()[0], "torch": torch.__version__, "numpy": np.__version__,
            "platform": platform.platform(), "torch_threads": torch.get_num_threads()}
