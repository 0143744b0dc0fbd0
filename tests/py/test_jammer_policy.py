"""The jammer's own policy inside the world (a second model slot): a D3QN (256, 128) with random
weights is exported by training/uavjam_rl/export.py (fold, quantise to Q16, the C header), turned into
a policy blob by libuavjam's uavjam_blob_write, loaded into the world (uj_world_set_jammer_policy_blob),
and flown by libuavjam's forward pass on the world's jammer observations: every decision equals the
Python integer reference (export.int_forward) on the same observation, so evaluation needs no PyTorch."""
from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import torch

from uavjam_rl import provenance as prov
from uavjam_rl.d3qn import QNetwork
from uavjam_rl.export import envelope_record, fold, int_forward, quantise, write_header
from uavjam_rl.jammer_env import PILOT, UavJammerVectorEnv, jammer_config
from uavjam_rl.world import DEFAULT_SCENARIO, REPO_ROOT, World, WorldError

CC = shutil.which("gcc") or shutil.which("cc")


def _libuavjam_so() -> Path:
    return Path(os.environ.get("UAVJAM_LIB") or REPO_ROOT / "build" / "release" / "libuavjam.so")


def _random_jammer_net() -> QNetwork:
    torch.manual_seed(7)
    net = QNetwork(164, 37, (256, 128))
    for m in net.body:
        if isinstance(m, torch.nn.BatchNorm1d):
            m.running_mean.uniform_(-0.2, 0.2)
            m.running_var.uniform_(0.5, 2.0)
    return net.eval()


def _calibration_states(n_steps: int = 150) -> np.ndarray:
    env = UavJammerVectorEnv(8, uav_policy=PILOT)
    obs, _ = env.reset(seed=4_000_321)
    states = [obs]
    for _ in range(n_steps):
        obs, *_ = env.step(env.action_space.sample())
        states.append(obs)
    env.close()
    return np.concatenate(states).astype(np.float32)


@pytest.fixture(scope="module")
def exported(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict, Path]:
    if CC is None or not _libuavjam_so().is_file():
        pytest.skip("needs a C compiler and libuavjam.so (make)")
    tmp = tmp_path_factory.mktemp("jammer_policy")
    qm = quantise(fold(_random_jammer_net()), _calibration_states(), 16)
    info = {"policy": "random D3QN (256, 128), torch seed 7 (tests/py/test_jammer_policy.py)", "sha256": "0" * 64,
            "scenario": prov.scenario_record(DEFAULT_SCENARIO), "layout": prov.layout_record("jammer"),
            "calib": "jammer observations of random actions, world seed 4000321", "rounding": "nearest",
            "command": "tests/py/test_jammer_policy.py", "envelope": envelope_record(DEFAULT_SCENARIO, {"deadline": 150.0})}
    write_header(tmp / "jam_test.h", qm, "jam_test", info)
    (tmp / "blob.c").write_text(
        '#include <stdio.h>\n#include <stdlib.h>\n#include "jam_test.h"\n#include "uavjam/blob.h"\n'
        "int main(int argc, char **argv) {\n  size_t len = 0; unsigned char *buf; FILE *f;\n"
        "  if (argc != 2 || uavjam_blob_write(&uavjam_policy_jam_test, NULL, 0, &len) != UAVJAM_ESCRATCH) return 1;\n"
        "  buf = malloc(len);\n  if (!buf || uavjam_blob_write(&uavjam_policy_jam_test, buf, len, &len) != UAVJAM_OK) return 1;\n"
        "  f = fopen(argv[1], \"wb\");\n  if (!f || fwrite(buf, 1, len, f) != len || fclose(f) != 0) return 1;\n"
        "  free(buf);\n  return 0;\n}\n")
    so = _libuavjam_so()
    exe = tmp / "blob"
    subprocess.run([CC, "-std=c99", "-O1", f"-I{REPO_ROOT / 'libuavjam' / 'include'}", f"-I{tmp}", str(tmp / "blob.c"),
                    str(so), f"-Wl,-rpath,{so.parent}", "-o", str(exe)], check=True, capture_output=True, timeout=300)
    subprocess.run([str(exe), str(tmp / "jam_test.ujpb")], check=True, timeout=60)
    return qm, tmp / "jam_test.ujpb"


def test_the_exported_jammer_flies_in_the_world_as_the_int_reference(exported: tuple[dict, Path]) -> None:
    qm, blob = exported
    world = World(4, jammer_config())
    world.set_jammer_policy_blob(blob)
    world.reset(1000, np.arange(4))
    n_checked = 0
    seen: set[int] = set()
    for _ in range(120):
        if not world.live.all():
            break
        jobs = world.jammer_obs().copy()
        actions = world.jammer_onboard_actions().copy()
        ref = int_forward(qm, jobs)
        assert np.array_equal(actions, ref["action"]), (actions, ref["action"])
        q, _ = world.jammer_onboard_q()
        assert np.allclose(q, ref["q"][np.arange(4), ref["action"]], rtol=1e-5, atol=1e-6)
        seen.update(actions.tolist())
        world.step_jammer(world.pilot_actions().copy(), None)  # the jammer flies its onboard decisions
        n_checked += 4
    assert n_checked >= 200 and len(seen) > 1  # many decisions, not all the same action
    world.close()


def test_a_policy_that_does_not_fit_is_refused(exported: tuple[dict, Path]) -> None:
    world = World(1, jammer_config())
    with pytest.raises(WorldError, match="does not fit this world's jammer"):
        world.set_jammer_policy("none_d100")  # the typical UAV's layout and 149 inputs
    with pytest.raises(WorldError, match="blob refused"):
        world.set_jammer_policy_blob(b"not a blob at all, not at all")
    world.reset(0, 0)
    with pytest.raises(WorldError, match="jammer policy"):
        world.step_jammer(np.zeros(1, np.int32), None)
    world.set_jammer_policy_blob(exported[1])
    world.set_jammer_policy_blob(None)  # back to outside decisions
    world.reset(0, 0)
    with pytest.raises(WorldError):
        world.jammer_onboard_actions()
    world.close()
    with pytest.raises(WorldError, match="layout 'jammer'"):
        World(1, jammer_config(layout="jammer"))
