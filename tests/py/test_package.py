"""The installed package as a third party uses it: gymnasium.make in a fresh interpreter outside the
repository, the spec's horizon against the world's own truncation, rendering, refused actions,
the failure message without the library, and the layering (nothing in uavjam_rl imports tools)."""
from __future__ import annotations

import ast
import json
import os
import shutil
import subprocess
import sys
import warnings
import zipfile
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from uavjam_rl.env import UavJamEnv, UavJamVectorEnv
from uavjam_rl.registration import ENV_ID, horizon_steps
from uavjam_rl.world import DEFAULT_SCENARIO, WorldConfig

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "training" / "uavjam_rl"


def _fresh(code: str, cwd: Path, **env: str) -> subprocess.CompletedProcess[str]:
    """Run `code` in a new interpreter of this venv, in `cwd` (outside the repository)."""
    e = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    e.update(env)
    return subprocess.run([sys.executable, "-c", code], cwd=cwd, env=e, capture_output=True, text=True,
                          timeout=120)


def test_gymnasium_make_in_a_fresh_interpreter_outside_the_repo(tmp_path: Path) -> None:
    code = ("import sys; assert 'uavjam_rl.env' not in sys.modules and 'numpy' not in sys.modules; "
            "import gymnasium as gym; env = gym.make('uavjam/UavJam-v0'); obs, _ = env.reset(seed=3); "
            "print(type(env.unwrapped).__name__, obs.shape, env.spec.max_episode_steps, "
            "sorted(m for m in sys.modules if m.startswith('uavjam_rl.')))")
    r = _fresh(code, tmp_path)
    assert r.returncode == 0, r.stderr
    name, *rest = r.stdout.split(" ", 1)
    assert name == "UavJamEnv" and f"(149,) {horizon_steps()}" in rest[0], r.stdout
    v = _fresh("import gymnasium as gym; v = gym.make_vec('uavjam/UavJam-v0', num_envs=5); "
               "print(type(v).__name__, v.reset(seed=1)[0].shape)", tmp_path)
    assert v.returncode == 0 and v.stdout.split() == ["UavJamVectorEnv", "(5,", "149)"], v.stderr


def test_start_up_hook_imports_nothing_heavy_and_can_be_switched_off(tmp_path: Path) -> None:
    r = _fresh("import sys; print('gymnasium' in sys.modules, 'numpy' in sys.modules, "
               "any(type(f).__name__ == 'RegisterAfterGymnasium' for f in sys.meta_path))", tmp_path)
    assert r.returncode == 0 and r.stdout.split() == ["False", "False", "True"], (r.stdout, r.stderr)
    off = _fresh("import gymnasium as gym\ntry:\n gym.make('uavjam/UavJam-v0'); print('made')\n"
                 "except gym.error.Error: print('not registered')\n"
                 "env = gym.make('uavjam_rl.env:uavjam/UavJam-v0'); print(type(env.unwrapped).__name__)",
                 tmp_path, UAVJAM_GYM_AUTOREGISTER="0")
    assert off.returncode == 0 and off.stdout.split() == ["not", "registered", "UavJamEnv"], off.stderr


def test_missing_world_library_names_the_make_target_and_the_variable(tmp_path: Path) -> None:
    r = _fresh("import gymnasium as gym; gym.make('uavjam/UavJam-v0')", tmp_path,
               UAVJAM_WORLD_LIB=str(tmp_path / "nowhere" / "libujworld.so"))
    assert r.returncode != 0
    last = r.stderr.strip().splitlines()[-1]
    assert "LibraryNotFoundError" in last and "make world-release" in last and "UAVJAM_WORLD_LIB" in last, last
    assert str(tmp_path / "nowhere") in last


def test_spec_horizon_is_where_the_world_truncates() -> None:
    spec = gym.spec(ENV_ID)
    doc = json.loads(DEFAULT_SCENARIO.read_text())["time"]
    assert (doc["dt_s"], doc["deadline_s"], doc["horizon_factor"]) == (1.0, 200.0, 1.5)
    assert spec.max_episode_steps == horizon_steps() == 300
    assert horizon_steps(deadline_s=80.0) == 120
    for deadline, want in ((100.0, 150), (60.0, 90)):
        env = UavJamEnv(WorldConfig.from_scenario(deadline_s=deadline))
        env.reset(seed=11)
        n, trunc = 0, False
        while not trunc:  # hovering (action 0) never arrives: the world's own truncation ends it
            _, _, term, trunc, info = env.step(0)
            n += 1
            assert not term and n <= 1000
        assert n == want == env.horizon_steps and info["steps"] == want
        env.close()
    wrapped = gym.make(ENV_ID)  # TimeLimit at the spec's 300 agrees with the world
    wrapped.reset(seed=11)
    for k in range(1, 301):
        _, _, _, trunc, _ = wrapped.step(0)
        assert trunc == (k == 300)
    wrapped.close()
    with pytest.raises(ValueError, match="max_episode_steps=300"):
        gym.make_vec(ENV_ID, num_envs=2, max_episode_steps=100)


def test_rgb_array_frames_follow_the_episode() -> None:
    env = gym.make(ENV_ID, render_mode="rgb_array")
    env.reset(seed=1000)
    first = env.render()
    assert isinstance(first, np.ndarray) and first.shape == (480, 480, 3) and first.dtype == np.uint8
    pilot = env.unwrapped
    for _ in range(20):
        env.step(pilot.pilot_action())
    later = env.render()
    assert later.shape == first.shape and np.count_nonzero(np.any(later != first, axis=2)) > 500
    assert 0 < later.mean() < 255  # something drawn on a white canvas
    env.close()
    plain = UavJamEnv()
    plain.reset(seed=1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert plain.render() is None
    plain.close()
    with pytest.raises(ValueError, match="render_mode"):
        UavJamEnv(render_mode="ansi")


def test_human_mode_shows_each_frame() -> None:
    import matplotlib

    matplotlib.use("Agg")  # headless: the window is not drawn on screen, its image is kept
    env = gym.make(ENV_ID, render_mode="human")
    env.reset(seed=1000)
    win = env.unwrapped._window
    first = np.asarray(win.image.get_array()).copy()
    assert first.shape == (480, 480, 3)
    env.step(env.unwrapped.pilot_action())
    env.step(env.unwrapped.pilot_action())
    assert env.render() is None
    assert not np.array_equal(np.asarray(win.image.get_array()), first)  # steps redrew the window
    env.close()
    assert env.unwrapped._window is None


def test_non_integer_actions_are_refused() -> None:
    env = UavJamEnv()
    env.reset(seed=2)
    for bad in (1.0, np.float32(2.0), True, "3", np.array([1])):
        with pytest.raises((TypeError, ValueError)):
            env.step(bad)
    _, _, _, _, _ = env.step(np.int64(3))
    _, _, _, _, _ = env.step(4)
    assert env.world._info["steps"][0] == 2  # only the two integer actions stepped
    env.close()
    venv = UavJamVectorEnv(3)
    venv.reset(seed=2)
    with pytest.raises(TypeError, match="integers"):
        venv.step(np.array([0.0, 1.0, 2.0]))
    with pytest.raises(ValueError, match="shape"):
        venv.step(np.array([0, 1]))
    venv.step(np.array([0, 1, 2], np.int16))
    venv.close()


def test_a_wheel_carries_the_start_up_hook(tmp_path: Path) -> None:
    """setup.py puts uavjam_rl-gymnasium.pth at the wheel's root (site-packages); built from a copy of the
    sources so that the build leaves nothing in the working tree."""
    src = tmp_path / "src"
    (src / "training").mkdir(parents=True)
    for name in ("pyproject.toml", "setup.py", "README.md"):
        shutil.copy(ROOT / name, src / name)
    shutil.copy(ROOT / "training" / "uavjam_rl-gymnasium.pth", src / "training")
    shutil.copytree(PACKAGE, src / "training" / "uavjam_rl", ignore=shutil.ignore_patterns("__pycache__"))
    r = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation",
                        str(src), "-w", str(tmp_path / "dist")], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    (wheel,) = (tmp_path / "dist").glob("uavjam_rl-*.whl")
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
        pth = z.read("uavjam_rl-gymnasium.pth").decode()
        eps = next(z.read(n).decode() for n in names if n.endswith(".dist-info/entry_points.txt"))
    assert {"uavjam_rl/registration.py", "uavjam_rl/_gymnasium_hook.py", "uavjam_rl/sb3.py"} <= names
    assert pth == (ROOT / "training" / "uavjam_rl-gymnasium.pth").read_text() and "install()" in pth
    assert "[gymnasium.envs]" in eps and "uavjam_rl.registration:register_envs" in eps


def test_the_package_does_not_import_tools() -> None:
    offenders = []
    for path in sorted(PACKAGE.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) and node.level == 0 else [])
            offenders += [f"{path.name}: {n}" for n in names if n == "tools" or n.startswith("tools.")]
    assert len(list(PACKAGE.glob("*.py"))) > 10 and offenders == []
