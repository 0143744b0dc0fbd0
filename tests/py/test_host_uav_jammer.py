"""uj_host's intelligent UAV jammer (--jammer-blob): the host's in-process C path flies the defence pi^Vd_2 against
the committed jammer J2 exactly as the Python evaluation does with the same policy onboard (Table IX's C path),
episode by episode, bit for bit; bad jammer arguments are refused with a message.

The LCM half (node and host as processes, every command bit-equal) is tests/lcm/lcm_net_tap.py's test_uav_jammer.
"""
from __future__ import annotations

import csv
import subprocess
from pathlib import Path

import numpy as np
import pytest

from uavjam_rl import defence as dfn
from uavjam_rl.evaluate import policy_function
from uavjam_rl.world import DEFAULT_SCENARIO, REPO_ROOT, Layout

HOST = REPO_ROOT / "build" / "release" / "uj_host"
BLOB = REPO_ROOT / "training" / "policies" / "j2" / "j2.ujpb"
ARGS = ["--jammer-blob", str(BLOB), "--jammer-power", "1e-3/3", "--jammer-deadline", "300", "--jammer-reward"]
N = 12

pytestmark = pytest.mark.skipif(not HOST.is_file(), reason="build/release/uj_host is not built (make lcm-release)")


def _host(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(HOST), *args], capture_output=True, text=True, timeout=120, cwd=REPO_ROOT)


def test_host_flies_the_defence_against_j2_as_the_python_c_path(tmp_path: Path) -> None:
    out = tmp_path / "host.csv"
    r = _host("--inproc", "vd2", "--episodes", str(N), "--seed", "1000", "--quiet", "--csv", str(out), *ARGS)
    assert r.returncode == 0, r.stdout + r.stderr
    host = list(csv.DictReader(out.open()))
    jam = dfn.resolve_jammer(str(BLOB))
    s = dfn.resolve_settings(jam, DEFAULT_SCENARIO, deadline_s=300.0)
    assert s.jammer_deadline_s == 300.0 and np.float32(s.power_w) == np.float32(1e-3 / 3)  # the flags above
    cfg = dfn.defence_config(s, DEFAULT_SCENARIO, layout=Layout.IJDEF, jammer_reward=True)
    rows, jrows = dfn.evaluate_vs_jammer(N, 1000, cfg, jam, policy_function("onboard", "vd2"), N, DEFAULT_SCENARIO,
                                         None, False, "vd2")
    assert len(host) == N
    f32 = lambda v: float(np.float32(v))  # noqa: E731
    for h, p in zip(host, rows):
        assert int(h["episode"]) == int(p["episode"]) and int(h["steps"]) == int(p["steps"])
        for k in ("t_s", "ret", "collected", "total"):
            assert float.fromhex(h[k]) == f32(p[k]), (h["episode"], k)
        assert (int(h["on_time"]), int(h["n_collisions"]), int(h["n_nfz"])) == \
            (int(p["on_time"]), int(p["n_collisions"]), int(p["n_nfz"]))
    # the jammer did attack: it came within the typical UAV's sensing radius (25 m) in every episode
    assert float(np.max(jrows["min_dist_m"])) < 25.0


@pytest.mark.parametrize("args, message", [
    (["--jammer-blob", "README.md"], "not a jammer policy"),
    (["--jammer-blob", "/nonexistent.ujpb"], "cannot open"),
    (["--jammer-blob", str(BLOB), "--jammer", "continuous"], "cannot go with --jammer continuous"),
    (["--jammer-power", "1e-3/0"], "not a positive power"),
    (["--jammer-deadline", "300"], "--jammer-deadline needs --jammer-blob"),
    (["--jammer-reward"], "need a UAV jammer"),
])
def test_host_refuses_bad_jammer_arguments(args: list[str], message: str) -> None:
    r = _host("--inproc", "vd2", "--episodes", "1", *args)
    assert r.returncode != 0 and message in r.stderr, r.stderr
