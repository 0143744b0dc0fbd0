"""Seed corpora of the fuzz harnesses (tests/fuzz/corpus/<harness>/), reproducible: `make fuzz-seeds`.

api:  16 pseudo-random byte strings (random.Random(18), 64..1024 bytes) for fuzz_api.c's reader;
node: message sequences for fuzz_node.c cut from the committed LCM log tests/data/lcm_run.lcmlog
      (each record: kind u8, length u16 LE, bytes): the mission and the first 8 / 40 sensor-radio
      pairs, one of every message kind alone, a sequence with a repeated pair and a tick, and the
      mission with an embedded NUL in its policy string;
blob: written by fuzz_blob.c built with -DUJ_FUZZ_WRITE_SEED (the blob of the small test model).
Usage: python tests/fuzz/make_seeds.py OUT_DIR  (writes OUT_DIR/api and OUT_DIR/node)
"""
from __future__ import annotations

import random
import struct
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
KIND = {"UJ_MISSION": 0, "UJ_SENSOR": 1, "UJ_RADIO": 2}


def log_events(path: Path) -> list[tuple[str, bytes]]:
    """(channel, payload) of every event of an LCM log file."""
    d, i, out = path.read_bytes(), 0, []
    while i + 28 <= len(d):
        sync, _ev, _ts, cl, dl = struct.unpack(">IqqII", d[i:i + 28])
        if sync != 0xEDA1DA01:
            raise ValueError(f"{path}: bad sync word at byte {i}")
        i += 28
        ch = d[i:i + cl].decode()
        i += cl
        out.append((ch, d[i:i + dl]))
        i += dl
    return out


def record(kind: int, payload: bytes) -> bytes:
    return struct.pack("<BH", kind, len(payload)) + payload


def node_seeds(events: list[tuple[str, bytes]]) -> dict[str, bytes]:
    msgs = [(KIND[c], p) for c, p in events if c in KIND]
    mission = next(p for k, p in msgs if k == 0)
    reports = [(k, p) for k, p in msgs if k != 0]
    seq = lambda n: record(0, mission) + b"".join(record(k, p) for k, p in reports[:2 * n])
    repeat = record(0, mission) + b"".join(record(k, p) for k, p in reports[:4]) + \
        b"".join(record(k, p) for k, p in reports[2:4]) + record(3 + 4 * 63, b"") + \
        b"".join(record(k, p) for k, p in reports[4:6])
    seeds = {"pairs_8": seq(8), "pairs_40": seq(40), "repeat_tick": repeat, "mission_only": record(0, mission)}
    # the mission with its policy string "none_d100" made "none_d100\0abc" (length 14 with the
    # final NUL): the wire check must refuse it, not read it as none_d100
    name = b"none_d100\x00"
    at = mission.index(struct.pack(">i", len(name)) + name)
    seeds["mission_embedded_nul"] = record(0, mission[:at] + struct.pack(">i", len(name) + 4) + name[:-1] +
                                           b"\x00abc\x00" + mission[at + 4 + len(name):])
    seeds["sensor_only"] = record(1, next(p for k, p in reports if k == 1))
    seeds["radio_only"] = record(2, next(p for k, p in reports if k == 2))
    return seeds


def main() -> None:
    out = Path(sys.argv[1])
    rng = random.Random(18)
    (out / "api").mkdir(parents=True, exist_ok=True)
    for n in range(16):
        size = rng.randint(64, 1024)
        (out / "api" / f"random_{n:02d}").write_bytes(bytes(rng.getrandbits(8) for _ in range(size)))
    (out / "node").mkdir(parents=True, exist_ok=True)
    for name, data in node_seeds(log_events(ROOT / "tests/data/lcm_run.lcmlog")).items():
        (out / "node" / name).write_bytes(data)
    print(f"make_seeds: wrote {out}/api (16) and {out}/node")


if __name__ == "__main__":
    main()
