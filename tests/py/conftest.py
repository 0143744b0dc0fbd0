"""pytest set-up: repo root on sys.path, and the libraries under test.

$UAVJAM_LIB names libuavjam.so and $UAVJAM_WORLD_LIB libujworld.so (defaults: build/release/),
e.g. to run the suites on another build's libraries."""
from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
if str(REPO_ROOT) not in sys.path:
    sys.path.insert(0, str(REPO_ROOT))

from uavjam_rl.libuavjam import UavJam, load  # noqa: E402


@pytest.fixture(scope="session")
def lib_path() -> Path:
    """build/release/libuavjam.so, or $UAVJAM_LIB. Not skipped when missing: load() fails."""
    return Path(os.environ.get("UAVJAM_LIB", REPO_ROOT / "build" / "release" / "libuavjam.so"))


@pytest.fixture(scope="session")
def lib(lib_path: Path) -> UavJam:
    """The loaded library; raises LibraryNotFoundError (naming the path and `make all`)."""
    return load(lib_path)


@pytest.fixture(scope="session")
def scenario_path() -> Path:
    return REPO_ROOT / "firmware_sim" / "world" / "scenario_default.json"
