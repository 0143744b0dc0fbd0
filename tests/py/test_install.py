"""`make install` gives headers, libuavjam.a and a pkg-config file that autopilot code links against."""
from __future__ import annotations

import os
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_install_and_link_with_pkg_config(tmp_path: Path) -> None:
    prefix = tmp_path / "prefix"
    subprocess.run(["make", "-s", "install", f"PREFIX={prefix}"], cwd=ROOT, check=True)
    assert (prefix / "include/uavjam/uavjam.h").is_file()
    assert (prefix / "lib/libuavjam.a").is_file()
    pc = (prefix / "lib/pkgconfig/uavjam.pc").read_text()
    cfg = (ROOT / "libuavjam/include/uavjam/config.h").read_text()
    version = ".".join(cfg.split(f"#define UAVJAM_VERSION_{k} ")[1].split()[0] for k in ("MAJOR", "MINOR", "PATCH"))
    assert f"prefix={prefix}" in pc and f"Version: {version}" in pc
    env = dict(os.environ, PKG_CONFIG_PATH=str(prefix / "lib/pkgconfig"))
    flags = subprocess.run(["pkg-config", "--cflags", "--static", "--libs", "uavjam"], env=env,
                           check=True, capture_output=True, text=True).stdout.split()
    exe = tmp_path / "autopilot"
    # link the static library explicitly so the test does not depend on the loader path
    flags = [f for f in flags if f != "-luavjam"] + [str(prefix / "lib/libuavjam.a")]
    subprocess.run(["cc", "-std=c99", "-Wall", "-Werror", str(ROOT / "tools/examples/autopilot.c"),
                    *flags, "-o", str(exe)], check=True)
    out = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout.splitlines()
    assert len(out) == 5
    assert all("err=0" in line for line in out)
    # the ledger subtracts what the radio reported: 30 units at start, 2 per step after the first
    remaining = [float(line.rsplit("remaining=", 1)[1]) for line in out]
    assert remaining[0] == 30.0
    assert remaining[-1] == 30.0 - 2.0 * 4
